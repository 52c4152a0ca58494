"""RLlib's PPO on the merging environment through RLlib's PettingZoo wrapper: one policy shared by every slot.

The multi-agent path of RLlib (docs/learning.md, "Training with a mainstream library"): the environment with a
fixed agent set (:class:`~rampgame_learning.slots.SlotEnv`), wrapped by RLlib's ``ParallelPettingZooEnv`` (a
``MultiAgentEnv``), every slot mapped to one module ``"cav"`` (parameter sharing), the game's moves as actions and
the merge's shared reward. It builds the algorithm and runs ``--iterations`` training iterations, printing what
each sampled; it writes nothing.

Not a project dependency, and not installable beside it: RLlib 2.60 pins gymnasium 1.2.2 (the project pins 1.3.0).
In a separate environment,

    python3 -m venv /tmp/rllib && /tmp/rllib/bin/pip install --no-deps -r requirements.lock \\
        && /tmp/rllib/bin/pip install torch==2.13.0 "ray[rllib]==2.60.0"

then, with that interpreter and the workspace sourced (``source scripts/env.sh``):
``python examples/train_rllib_ppo.py --iterations 2``.
"""

from __future__ import annotations

import argparse


def main() -> None:
    """Build PPO on the slots and train a few iterations."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--iterations", type=int, default=2, help="training iterations (default 2)")
    parser.add_argument("--slots", type=int, default=64, help="the fixed agent set's size (default 64)")
    parser.add_argument("--duration", type=float, default=30.0, help="each episode's demand window, s (default 30)")
    args = parser.parse_args()

    import ray
    from ray.rllib.algorithms.ppo import PPOConfig
    from ray.rllib.env.wrappers.pettingzoo_env import ParallelPettingZooEnv
    from ray.tune.registry import register_env

    from rampgame_learning.merging_env import EnvConfig, MergingEnv
    from rampgame_learning.moves_training import MOVES_DECISION_INTERVAL_STEPS
    from rampgame_learning.reward import RewardConfig
    from rampgame_learning.slots import SlotEnv

    def make(_context) -> ParallelPettingZooEnv:
        return ParallelPettingZooEnv(SlotEnv(MergingEnv(EnvConfig(
            demand=3400.0, penetration=0.7, duration=args.duration, end_time=4 * args.duration, actions="moves",
            decision_interval_steps=MOVES_DECISION_INTERVAL_STEPS, reward=RewardConfig(kind="merge"))),
            slots=args.slots))

    ray.init(num_cpus=1, include_dashboard=False, log_to_driver=False)
    register_env("rampgame_slots", make)
    config = (PPOConfig()
              .environment("rampgame_slots")
              .env_runners(num_env_runners=0)  # sample in this process: one libsumo per process
              .multi_agent(policies={"cav"}, policy_mapping_fn=lambda agent_id, episode, **kwargs: "cav")
              .training(train_batch_size_per_learner=1024, minibatch_size=256, num_epochs=1))
    algorithm = config.build_algo()
    try:
        for iteration in range(args.iterations):
            result = algorithm.train()
            runners = result.get("env_runners", {})
            print(f"iteration {iteration + 1}: {runners.get('num_env_steps_sampled_lifetime')} slot-steps sampled, "
                  f"{runners.get('num_episodes_lifetime')} episodes, mean return "
                  f"{runners.get('episode_return_mean')}")
    finally:
        algorithm.stop()
        ray.shutdown()


if __name__ == "__main__":
    main()

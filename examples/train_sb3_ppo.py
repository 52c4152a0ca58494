"""Stable-Baselines3's PPO on the merging environment, through SuperSuit, and the result as ``policy:FILE``.

The path a reinforcement-learning user takes (docs/learning.md, "Training with a mainstream library"): the
environment with a fixed agent set (:class:`~rampgame_learning.slots.SlotEnv`, one slot per CAV seat), SuperSuit's
vector environment over the slots (one row per slot), one PPO policy shared by every slot, the game's moves as
actions and the merge's shared reward. Then the trained actor is written as a ``"moves"`` policy file (SB3's
``MlpPolicy`` actor is tanh layers and a linear logit layer, the file's own form: the slot's ``present`` input, 1
whenever the slot drives a CAV, folds into the first bias) and driven by ``rampgame run --strategy policy:FILE``.

Not a project dependency: PyTorch and Stable-Baselines3 are installed beside the project's pinned environment,

    python3 -m venv /tmp/sb3 && /tmp/sb3/bin/pip install --no-deps -r requirements.lock \\
        && /tmp/sb3/bin/pip install torch==2.13.0 stable-baselines3==2.9.2

then, with that interpreter and the workspace sourced (``source scripts/env.sh`` puts the workspace's packages on
its path): ``python examples/train_sb3_ppo.py --timesteps 4096 --out /tmp/sb3_moves.npz``.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np


def main() -> None:
    """Train, export, report."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--timesteps", type=int, default=4096, help="PPO's total slot-steps (default 4096)")
    parser.add_argument("--slots", type=int, default=64, help="the fixed agent set's size (default 64)")
    parser.add_argument("--duration", type=float, default=30.0, help="each episode's demand window, s (default 30)")
    parser.add_argument("--seed", type=int, default=1, help="PPO's and the first episode's seed (default 1)")
    parser.add_argument("--out", type=Path, required=True, help="the moves policy file to write (.npz)")
    args = parser.parse_args()

    import supersuit
    import torch
    from stable_baselines3 import PPO
    from stable_baselines3.common.utils import set_random_seed

    from rampgame_cav.strategy.network import PolicyNetwork
    from rampgame_learning.merging_env import EnvConfig, MergingEnv
    from rampgame_learning.moves_training import MOVES_DECISION_INTERVAL_STEPS
    from rampgame_learning.reward import RewardConfig
    from rampgame_learning.slots import SlotEnv

    env = SlotEnv(MergingEnv(EnvConfig(demand=3400.0, penetration=0.7, seed=args.seed, duration=args.duration,
                                       end_time=4 * args.duration, actions="moves",
                                       decision_interval_steps=MOVES_DECISION_INTERVAL_STEPS,
                                       reward=RewardConfig(kind="merge"))), slots=args.slots)
    vector = supersuit.concat_vec_envs_v1(supersuit.pettingzoo_env_to_vec_env_v1(env), 1, num_cpus=0,
                                          base_class="stable_baselines3")
    torch.set_num_threads(1)
    set_random_seed(args.seed)  # not PPO(seed=...): it would call the vector's seed(), which SuperSuit's lacks
    model = PPO("MlpPolicy", vector, n_steps=32, batch_size=256, verbose=1)
    model.learn(total_timesteps=args.timesteps)
    observations = vector.reset()
    seated = observations[observations[:, 0] == 1.0]  # the slots driving a CAV (present = 1)
    with torch.no_grad():
        logits = model.policy.get_distribution(torch.as_tensor(seated)).distribution.logits.double().numpy()
    vector.close()

    # the actor: mlp_extractor.policy_net (Linear, Tanh, ...) then action_net (Linear): tanh layers, linear logits
    linears = [m for m in model.policy.mlp_extractor.policy_net if isinstance(m, torch.nn.Linear)]
    linears.append(model.policy.action_net)
    weights = [m.weight.detach().double().numpy().T.copy() for m in linears]
    biases = [m.bias.detach().double().numpy().copy() for m in linears]
    biases[0] = biases[0] + weights[0][0]  # the slot's "present" input is 1 for every CAV it drives
    weights[0] = weights[0][1:]
    network = PolicyNetwork(tuple(weights), tuple(biases), {
        "method": "Stable-Baselines3 PPO over SuperSuit's vector of SlotEnv slots (examples/train_sb3_ppo.py)",
        "timesteps": args.timesteps, "slots": args.slots, "duration": args.duration, "seed": args.seed},
        actions="moves", decision_interval_steps=MOVES_DECISION_INTERVAL_STEPS)
    network.save(args.out)
    exported = network.outputs(seated[:, 1:])
    # softmax logits are defined up to a constant per row: compare the differences to the first
    drift = np.abs((exported - exported[:, :1]) - (logits - logits[:, :1])).max()
    print(f"the file's logits against PPO's own on {len(seated)} seated slots: largest difference {drift:.2e}")
    probe = np.zeros(network.observation_size)
    print(f"policy written to {args.out}: layers {[w.shape for w in weights]}, logits at a zero observation "
          f"{np.round(network.outputs(probe), 3).tolist()}; run it with --strategy policy:{args.out}")


if __name__ == "__main__":
    main()

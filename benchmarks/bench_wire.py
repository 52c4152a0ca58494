"""What the DDS graph's per-step messages cost, against direct mode's whole step.

Runs a direct-mode scenario (default: 3400 veh/h, 100 % CAVs, seed 1, 120 s of demand), keeps
every 10th step's data and commands, then sends those steps' messages through rclpy in this one
process, one publisher and one subscriber per topic on one EventsExecutor, in the lockstep's order
as in the composed graph: /cav_states, /radar and /step from the bridge, then /cav_commands back.
It prints the time per step to build each message (rampgame_wire.conversions) and to publish it
(rclpy's conversion and serialisation), the time for each side's messages to be taken (delivery,
deserialisation, conversion), and their sum against direct mode's time per step in the same run.
That sum is the least the composed graph adds to direct mode with rclpy's transport (rclpy has no
intra-process path), before its executor's other dispatch and the nodes' own bookkeeping.

Run: ``source scripts/env.sh && python benchmarks/bench_wire.py``.
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
import time
from pathlib import Path

import rclpy
from rampgame_msgs.msg import CavCommands
from rclpy.experimental import EventsExecutor

from rampgame_bringup.direct import DirectAgents
from rampgame_wire.conversions import radar_detections, set_commands, step_info, vehicle_states
from rampgame_wire.protocol import STEP_QOS, TOPIC_CAV_STATES, TOPIC_COMMANDS, TOPIC_RADAR, TOPIC_STEP
from sumo_bridge.scenario_run import ScenarioRun
from sumo_bridge.scenario import ScenarioConfig

KEEP_EVERY = 10


def capture(scenario: ScenarioConfig, work: Path) -> tuple[float, list[tuple]]:
    """Direct mode's seconds per step, and every KEEP_EVERY-th step's (StepData, commands) with active CAVs."""
    core = ScenarioRun(scenario, work)
    agents = DirectAgents(core)
    kept, steps, start = [], 0, time.perf_counter()
    try:
        while not core.finished:
            data = core.current
            commands, declared = agents.step(data)
            if data.active_cavs and data.step % KEEP_EVERY == 0:
                kept.append((data, commands))
            core.advance(commands, declared)
            steps += 1
    finally:
        core.close()
    return (time.perf_counter() - start) / steps, kept


def command_batch(step: int, commands) -> CavCommands:
    """The fleet's CavCommands of one step."""
    batch = CavCommands(step=step, host="/cav_fleet", partition_index=0, partition_count=1)
    set_commands(batch, commands)
    return batch


BUILDERS = {
    TOPIC_CAV_STATES: lambda data, commands: vehicle_states(data, data.is_cav),
    TOPIC_RADAR: lambda data, commands: radar_detections(data),
    TOPIC_STEP: lambda data, commands: step_info(data, 0.02),
    TOPIC_COMMANDS: lambda data, commands: command_batch(data.step, commands),
}


class Wire:
    """One publisher and one subscriber per topic in one node, on one EventsExecutor (the composed graph's)."""

    def __init__(self, node, executor, first_step: tuple) -> None:
        self.executor = executor
        self.received: list = []
        self.publishers = {}
        for topic, build in BUILDERS.items():
            kind = type(build(*first_step))
            self.publishers[topic] = node.create_publisher(kind, topic, STEP_QOS)
            node.create_subscription(kind, topic, self.received.append, STEP_QOS)
        self.deliver(0)

    def deliver(self, count: int) -> None:
        """Spin until ``count`` messages were taken (at once, if none is awaited: until every topic is matched)."""
        deadline = time.monotonic() + 10.0
        while time.monotonic() < deadline:
            if count and len(self.received) >= count:
                self.received.clear()
                return
            if not count and all(p.get_subscription_count() for p in self.publishers.values()):
                return
            self.executor.spin_once(timeout_sec=0.01)
        raise RuntimeError("messages not delivered within 10 s")


def time_steps(wire: Wire, steps: list[tuple]) -> dict[str, float]:
    """Seconds per step to build and publish each topic's message, and for each side's messages to be taken
    (the bridge's three, then the fleet's commands, as in the lockstep)."""
    totals = dict.fromkeys([f"build {t}" for t in BUILDERS] + [f"publish {t}" for t in BUILDERS]
                           + ["take bridge -> fleet", "take fleet -> bridge"], 0.0)
    bridge_topics = [t for t in BUILDERS if t != TOPIC_COMMANDS]
    for s in steps:
        for topics, side in ((bridge_topics, "take bridge -> fleet"), ([TOPIC_COMMANDS], "take fleet -> bridge")):
            for topic in topics:
                t0 = time.perf_counter()
                message = BUILDERS[topic](*s)
                t1 = time.perf_counter()
                wire.publishers[topic].publish(message)
                totals[f"build {topic}"] += t1 - t0
                totals[f"publish {topic}"] += time.perf_counter() - t1
            t0 = time.perf_counter()
            wire.deliver(len(topics))
            totals[side] += time.perf_counter() - t0
    return {k: v / len(steps) for k, v in totals.items()}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--demand", type=float, default=3400.0, help="veh/h (default 3400)")
    parser.add_argument("--penetration", type=float, default=1.0, help="CAV share, 0..1 (default 1)")
    parser.add_argument("--duration", type=float, default=120.0, help="demand window, s (default 120)")
    parser.add_argument("--repeats", type=int, default=3, help="timings of each topic, the median kept (default 3)")
    args = parser.parse_args()
    scenario = ScenarioConfig().replace("demand", flow_veh_per_h=args.demand, penetration=args.penetration,
                                        duration=args.duration, seed=1)
    with tempfile.TemporaryDirectory() as work:
        direct_step, steps = capture(scenario, Path(work))
    cavs = statistics.mean(len(data.active_cavs) for data, _ in steps)
    detections = statistics.mean(len(data.radar.distance) for data, _ in steps)
    print(f"{len(steps)} steps kept, {cavs:.1f} CAVs and {detections:.0f} radar returns per step; "
          f"direct mode {1e6 * direct_step:.0f} us per step")
    rclpy.init()
    node = rclpy.create_node("bench_wire", start_parameter_services=False)
    executor = EventsExecutor()
    executor.add_node(node)
    try:
        wire = Wire(node, executor, steps[0])
        runs = [time_steps(wire, steps) for _ in range(args.repeats)]
    finally:
        executor.shutdown()
        node.destroy_node()
        rclpy.try_shutdown()
    rows = {k: statistics.median(r[k] for r in runs) for k in runs[0]}
    for name, seconds in rows.items():
        print(f"{name:>28} {1e6 * seconds:>7.1f} us")
    wire_time = sum(rows.values())
    print(f"per step: {1e6 * wire_time:.0f} us of messages against {1e6 * direct_step:.0f} us of direct mode: "
          f"a composed graph's wall time is at least {(direct_step + wire_time) / direct_step:.2f}x direct's")


if __name__ == "__main__":
    main()

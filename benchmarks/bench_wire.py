"""What the DDS graph's per-step messages cost, typed (rclpy's conversion) against the CDR codec.

Runs a direct-mode scenario (default: 3400 veh/h, 100 % CAVs, seed 1, 120 s of demand), keeps
every 10th step's data and commands, then sends those steps' messages through rclpy in this one
process, one publisher and one subscriber per topic on one EventsExecutor, in the lockstep's order
as in the composed graph: /cav_states, /radar and /step from the bridge, then /cav_commands back.
Each message goes both ways in this one invocation: as a typed message (built field by field,
converted and serialised by rclpy on publish, deserialised and converted on take) and as the graph
sends it, CDR bytes from rampgame_wire.cdr (encoded from the arrays, published raw, taken raw and
decoded into arrays). It prints, per step, the time to build each message, to publish it and for
each side's messages to be taken, both ways, and their sums against direct mode's time per step in
the same run: the least the composed graph adds to direct mode, before its executor's other
dispatch and the nodes' own bookkeeping.

Run: ``source scripts/env.sh && python benchmarks/bench_wire.py``.
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
import time
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np
import rclpy
from bench_args import add_cell_arguments
from rampgame_msgs.msg import CavCommands, RadarDetections, StepInfo, VehicleStates
from rclpy.experimental import EventsExecutor

from rampgame_run.direct import DirectAgents, run_direct
from rampgame_wire.cdr import Codec
from rampgame_wire.conversions import codec_of, command_batch, decode, radar_detections, step_info, vehicle_states
from rampgame_wire.protocol import STEP_QOS, TOPIC_CAV_STATES, TOPIC_COMMANDS, TOPIC_RADAR, TOPIC_STEP
from sumo_bridge.scenario_run import ScenarioRun
from sumo_bridge.scenario import ScenarioConfig

KEEP_EVERY = 10


def to_message(values: Mapping[str, Any], codec: Codec) -> Any:
    """The typed message of field values in the codec's form (the typed side of the comparison)."""
    message = codec.message_type()
    for name, kind, _ in codec.fields:
        value = values[name]
        if kind == "header":
            message.header.stamp.sec, message.header.stamp.nanosec, message.header.frame_id = value
        elif kind == "array":
            setattr(message, name, np.asarray(value).tolist())
        elif kind == "strings":
            setattr(message, name, list(value))
        else:
            setattr(message, name, value)
    return message


def capture(scenario: ScenarioConfig, work: Path) -> tuple[float, list[tuple]]:
    """Direct mode's seconds per step (:func:`~rampgame_run.direct.run_direct`), and every KEEP_EVERY-th step's
    (StepData, commands, declared V2V) with active CAVs."""
    core = ScenarioRun(scenario, work)
    agents = DirectAgents(core)
    kept, decide = [], agents.step

    def keeping(data):
        commands, declared = decide(data)
        if data.active_cavs and data.step % KEEP_EVERY == 0:
            kept.append((data, commands, declared))
        return commands, declared

    agents.step = keeping
    start = time.perf_counter()
    try:
        run_direct(core, agents)
    finally:
        core.close()
    return (time.perf_counter() - start) / core.current.step, kept


# each topic's message type and serialized message, as the bridge and the fleet make it
TOPICS = {
    TOPIC_CAV_STATES: (VehicleStates, lambda data, commands, declared: vehicle_states(data, data.is_cav)),
    TOPIC_RADAR: (RadarDetections, lambda data, commands, declared: radar_detections(data)),
    TOPIC_STEP: (StepInfo, lambda data, commands, declared: step_info(data, 0.02)),
    TOPIC_COMMANDS: (CavCommands, lambda data, commands, declared: command_batch(
        data.step, data.time, "/cav_fleet", (0, 1), commands, declared)),
}


class Wire:
    """One publisher and one subscriber per topic in one node, on one EventsExecutor (the composed graph's),
    carrying typed messages or (``raw``) the codec's bytes."""

    def __init__(self, node, executor, raw: bool) -> None:
        self.executor, self.raw = executor, raw
        self.received: list = []
        self.publishers = {}
        prefix = "/bench_raw" if raw else "/bench_typed"
        for topic, (message_type, _) in TOPICS.items():
            self.publishers[topic] = node.create_publisher(message_type, prefix + topic, STEP_QOS)
            take = (lambda data, t=message_type: self.received.append(decode(t, data))) if raw \
                else self.received.append
            node.create_subscription(message_type, prefix + topic, take, STEP_QOS, raw=raw)
        self.deliver(0)

    def build(self, topic: str, step: tuple):
        """The message of a topic at a step, as this wire sends it."""
        message_type, serialized = TOPICS[topic]
        if self.raw:
            return serialized(*step)
        return to_message(decode(message_type, serialized(*step)).__dict__, codec_of(message_type))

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
    totals = dict.fromkeys([f"build {t}" for t in TOPICS] + [f"publish {t}" for t in TOPICS]
                           + ["take bridge -> fleet", "take fleet -> bridge"], 0.0)
    bridge_topics = [t for t in TOPICS if t != TOPIC_COMMANDS]
    for s in steps:
        for topics, side in ((bridge_topics, "take bridge -> fleet"), ([TOPIC_COMMANDS], "take fleet -> bridge")):
            for topic in topics:
                if not wire.raw:  # a typed message is built from the values; their decoding is not its cost
                    values = decode(TOPICS[topic][0], TOPICS[topic][1](*s)).__dict__
                t0 = time.perf_counter()
                message = wire.build(topic, s) if wire.raw else to_message(values, codec_of(TOPICS[topic][0]))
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
    add_cell_arguments(parser, duration=120.0)
    parser.add_argument("--repeats", type=int, default=3, help="timings of each topic, the median kept (default 3)")
    args = parser.parse_args()
    scenario = ScenarioConfig().replace("demand", flow_veh_per_h=args.demand, penetration=args.penetration,
                                        duration=args.duration, seed=1)
    with tempfile.TemporaryDirectory() as work:
        direct_step, steps = capture(scenario, Path(work))
    cavs = statistics.mean(len(data.active_cavs) for data, *_ in steps)
    detections = statistics.mean(len(data.radar.distance) for data, *_ in steps)
    print(f"{len(steps)} steps kept, {cavs:.1f} CAVs and {detections:.0f} radar returns per step; "
          f"direct mode {1e6 * direct_step:.0f} us per step")
    rclpy.init()
    node = rclpy.create_node("bench_wire", start_parameter_services=False)
    executor = EventsExecutor()
    executor.add_node(node)
    try:
        wires = {"typed": Wire(node, executor, raw=False), "codec": Wire(node, executor, raw=True)}
        runs: dict[str, list[dict[str, float]]] = {name: [] for name in wires}
        for _ in range(args.repeats):  # the two ways alternate: the machine's noise falls on both
            for name, wire in wires.items():
                runs[name].append(time_steps(wire, steps))
    finally:
        executor.shutdown()
        node.destroy_node()
        rclpy.try_shutdown()
    rows = {name: {k: statistics.median(r[k] for r in timings) for k in timings[0]} for name, timings in runs.items()}
    print(f"{'us per step':>28} {'typed':>8} {'codec':>8}")
    for key in rows["typed"]:
        print(f"{key:>28} {1e6 * rows['typed'][key]:>8.1f} {1e6 * rows['codec'][key]:>8.1f}")
    totals = {name: sum(row.values()) for name, row in rows.items()}
    print(f"{'sum':>28} {1e6 * totals['typed']:>8.0f} {1e6 * totals['codec']:>8.0f}   (codec / typed "
          f"{totals['codec'] / totals['typed']:.2f})")
    for name, total in totals.items():
        print(f"{name}: {1e6 * total:.0f} us of messages against {1e6 * direct_step:.0f} us of direct mode: a composed "
              f"graph's wall time is at least {(direct_step + total) / direct_step:.2f}x direct's")


if __name__ == "__main__":
    main()

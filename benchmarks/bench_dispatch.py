"""What one wake-up per sample costs: the EventsExecutor's dispatch of a raw sample against a raw take.

Issue 38's item 2 asked whether a fleet should be woken once per step (by /step) and take the step's other
samples (/cav_states, /radar, the V2V batches: 2.85 per step at 100 % CAVs) itself, from subscriptions no
executor spins. This measures both ways of receiving the same sample in one invocation, alternately: a raw
subscription of a node on an EventsExecutor (``spin_once`` until its callback has run: the executor's wake-up,
its take and the Python callback) and ``Subscription.handle.take_message`` on a subscription of a node no
executor is given (what the fleet would call in its /step callback). The sample is a /cav_states message of
``--vehicles`` vehicles; both subscriptions match the one publisher, so every sample reaches both.

Run: ``source scripts/env.sh && python benchmarks/bench_dispatch.py``.
"""

from __future__ import annotations

import argparse
import time

import numpy as np
import rclpy
from rampgame_msgs.msg import VehicleStates
from rclpy.experimental import EventsExecutor
from rclpy.node import Node
from rclpy.serialization import serialize_message

from rampgame_wire.protocol import STEP_QOS

TOPIC = "/bench_dispatch/cav_states"


def sample(vehicles: int) -> bytes:
    """A /cav_states message of ``vehicles`` vehicles, serialised."""
    values = np.linspace(0.0, 100.0, vehicles)
    msg = VehicleStates(step=1, id=[f"ramp.{i}" for i in range(vehicles)], origin=[1] * vehicles,
                        lane=[0] * vehicles, s=values, speed=values, acceleration=values, length=[5.0] * vehicles,
                        x=values, y=values, heading=values, controlled=[True] * vehicles)
    return serialize_message(msg)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--samples", type=int, default=5000, help="samples published (default 5000)")
    parser.add_argument("--vehicles", type=int, default=25, help="vehicles in a sample (default 25)")
    args = parser.parse_args()
    rclpy.init()
    publisher_node, spun, unspun = Node("bench_publisher"), Node("bench_spun"), Node("bench_unspun")
    executor = EventsExecutor()
    executor.add_node(spun)
    executor.add_node(publisher_node)
    try:
        publisher = publisher_node.create_publisher(VehicleStates, TOPIC, STEP_QOS)
        dispatched: list[bytes] = []
        spun.create_subscription(VehicleStates, TOPIC, dispatched.append, STEP_QOS, raw=True)
        taken_from = unspun.create_subscription(VehicleStates, TOPIC, lambda _: None, STEP_QOS, raw=True)
        deadline = time.monotonic() + 10.0
        while publisher.get_subscription_count() < 2 and time.monotonic() < deadline:
            executor.spin_once(timeout_sec=0.05)
        if publisher.get_subscription_count() < 2:
            raise SystemExit("the subscriptions were not matched within 10 s")
        data, dispatch, take, taken = sample(args.vehicles), 0.0, 0.0, 0
        for _ in range(args.samples):
            publisher.publish(data)
            start = time.perf_counter()
            count = len(dispatched)
            while len(dispatched) == count:
                executor.spin_once(timeout_sec=1.0)
            middle = time.perf_counter()
            with taken_from.handle:
                taken += taken_from.handle.take_message(VehicleStates, True) is not None
            take += time.perf_counter() - middle
            dispatch += middle - start
    finally:
        for node in (spun, unspun, publisher_node):
            node.destroy_node()
        rclpy.try_shutdown()
    if taken != args.samples:
        raise SystemExit(f"only {taken} of {args.samples} samples were there to take")
    per_dispatch, per_take = dispatch / args.samples * 1e6, take / args.samples * 1e6
    print(f"{args.samples} samples of {len(data)} bytes ({args.vehicles} vehicles)")
    print(f"executor dispatch (spin_once, take, callback): {per_dispatch:6.1f} us per sample")
    print(f"raw take outside the executor:                 {per_take:6.1f} us per sample")
    print(f"saved by taking 2.85 samples per step:         {2.85 * (per_dispatch - per_take):6.1f} us per step")


if __name__ == "__main__":
    main()

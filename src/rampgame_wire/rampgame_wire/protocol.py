"""The lockstep protocol on the wire: topic names and QoS profiles, defined once.

Every per-step topic is reliable and volatile, 2000 deep (40 s of simulation) so that a slow
subscriber such as a recorder writing a bag can lag without losing samples; the
scenario description is latched (transient local) so a late-joining agent still gets it.
Step k's messages may arrive in any order across topics: receivers match them by step id.
See docs/architecture.md for one step's sequence.
"""

from __future__ import annotations

from builtin_interfaces.msg import Time
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

TOPIC_CLOCK = "/clock"
TOPIC_LEGACY_STATES = "/legacy_states"
TOPIC_CAV_STATES = "/cav_states"
TOPIC_RADAR = "/radar"
TOPIC_STEP = "/step"
TOPIC_SCENARIO = "/scenario"
TOPIC_RUN_STATUS = "/run_status"
TOPIC_COMMANDS = "/cav_commands"
TOPIC_INVITATIONS = "/v2v/invitations"
TOPIC_RESPONSES = "/v2v/responses"
TOPIC_DECISIONS = "/game_decisions"
TOPIC_DRIVER_INPUT = "/driver_input"
TOPIC_MARKERS = "/game_markers"
TOPIC_RECORDER_PROGRESS = "/recorder/progress"  # std_msgs/UInt64: the last step a recorder has whole
RECORDER_PROGRESS_EVERY = 25  # steps between two progress messages

STEP_QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=2000, reliability=ReliabilityPolicy.RELIABLE,
                      durability=DurabilityPolicy.VOLATILE)
LATCHED_QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1, reliability=ReliabilityPolicy.RELIABLE,
                         durability=DurabilityPolicy.TRANSIENT_LOCAL)
# /clock once per step, as deep as the step topics: a reliable subscriber that lags (a recorder) still
# gets every sample; use_sim_time readers keep only the newest anyway
CLOCK_QOS = STEP_QOS
INPUT_QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=10, reliability=ReliabilityPolicy.RELIABLE,
                       durability=DurabilityPolicy.VOLATILE)  # a person's key presses: few, small, none to lose


def stamp_fields(time_s: float) -> tuple[int, int]:
    """(sec, nanosec) of a simulation time in seconds."""
    sec = int(time_s)
    return sec, int(round((time_s - sec) * 1e9))


def stamp(time_s: float) -> Time:
    """builtin_interfaces/Time of a simulation time in seconds."""
    sec, nanosec = stamp_fields(time_s)
    return Time(sec=sec, nanosec=nanosec)

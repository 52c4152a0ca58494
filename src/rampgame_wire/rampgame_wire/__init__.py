"""The wire contract of rampgame, shared by the bridge, the agents and the tools.

Pure Python (the strategy library imports them without ROS): ``enums`` (every enum value and sentinel),
``records`` (the records that cross the lockstep), ``partitions`` (which fleet hosts which CAV) and ``config``
(typed configuration trees from mappings and YAML). On ROS: ``protocol`` (topic names and QoS profiles),
``conversions`` (every message <-> record translation), ``cdr`` (the per-step messages as whole arrays, CDR bytes
straight from and into numpy), ``parameters`` (ROS parameters from a config tree and back) and ``node_main`` (the
entry-point skeleton of every node executable).
"""

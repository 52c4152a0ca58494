"""The wire contract of rampgame, shared by the bridge, the agents and the tools.

``enums`` (pure Python: the strategy library imports it without ROS), ``protocol`` (topic
names and QoS profiles) and ``conversions`` (every message <-> record translation).
"""

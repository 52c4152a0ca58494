"""The observer nodes of the graph: what watches a run without taking part in the lockstep.

``recorder_node`` (every topic into an MCAP bag, ``bag`` reads and writes them), ``markers_node`` with
``markers`` (the games as MarkerArray for RViz / Foxglove), ``dashboard`` (a live line on the terminal),
``teleop_node`` with ``keyboard`` (a person drives one vehicle). None of them is needed for a run's numbers.
"""

"""The merge frame: SUMO (edge, lane, position) to (s, logical lane) and back.

``s`` is the distance along the route from the merge point (the start of the merge edge,
where the ramp lane becomes the acceleration lane); upstream is negative. Logical lanes are
``LANE_RAMP`` (-1) for the ramp and the acceleration lane, 0..n-1 for mainline lanes
counted from the right. Works for the generated network and for any net whose merge edge
has the mainline's lanes plus acceleration lane(s) on the right (an OSM import, say): the
routes name the edges.
"""

from __future__ import annotations

import xml.sax
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path

from rampgame_wire.enums import LANE_RAMP


@dataclass(frozen=True)
class Routes:
    """Edge lists of the two routes through the study section; both contain ``merge_edge``."""

    ramp: tuple[str, ...]
    mainline: tuple[str, ...]
    merge_edge: str

    def __post_init__(self) -> None:
        for name, route in (("ramp", self.ramp), ("mainline", self.mainline)):
            if self.merge_edge not in route:
                raise ValueError(f"network.{name}_edges must contain the merge edge {self.merge_edge!r}")
        if self.ramp[self.ramp.index(self.merge_edge):] != self.mainline[self.mainline.index(self.merge_edge):]:
            raise ValueError("network: ramp and mainline routes must share every edge from the merge edge on")


@dataclass(frozen=True)
class MergeFrame:
    """Offsets of every route edge in the merge frame, and the lane mapping."""

    edge_offset: dict[str, float]    # s of the start of each edge
    edge_length: dict[str, float]
    edge_lanes: dict[str, int]
    ramp_edges: frozenset[str]       # every lane of these is LANE_RAMP
    merge_edge: str
    acceleration_lanes: int          # lanes of the merge edge that are LANE_RAMP (from the right)
    merge_zone_length: float
    mainline_lanes: int
    ramp_entry_s: float
    mainline_entry_s: float
    exit_s: float
    speed_limit: float

    def s(self, edge: str, lane_position: float) -> float:
        """Merge-frame position of a point ``lane_position`` m along ``edge``."""
        return self.edge_offset[edge] + lane_position

    def logical_lane(self, edge: str, lane_index: int) -> int:
        """Logical lane of SUMO lane ``lane_index`` of ``edge``."""
        if edge in self.ramp_edges:
            return LANE_RAMP
        if edge == self.merge_edge:
            return LANE_RAMP if lane_index < self.acceleration_lanes else lane_index - self.acceleration_lanes
        return lane_index

    @cached_property
    def lane_tables(self) -> dict[str, tuple[int, ...]]:
        """Per route edge, the logical lane of each SUMO lane index (:meth:`logical_lane` as a lookup, for the
        bridge's per-vehicle loop)."""
        return {edge: tuple(self.logical_lane(edge, index) for index in range(lanes))
                for edge, lanes in self.edge_lanes.items()}

    def sumo_lane(self, edge: str, logical: int) -> int:
        """SUMO lane index on ``edge`` of a logical lane (for lane-change commands)."""
        if edge == self.merge_edge:
            return 0 if logical == LANE_RAMP else logical + self.acceleration_lanes
        return max(0, logical)

    def lanes_of(self, edge: str) -> int:
        """Number of SUMO lanes of ``edge``."""
        return self.edge_lanes[edge]

    def covers(self, edge: str) -> bool:
        """Whether ``edge`` is part of the study section."""
        return edge in self.edge_offset


def build_frame(net_file: Path, routes: Routes) -> MergeFrame:
    """Read the net and compute the frame of ``routes``; ``ValueError`` if they do not fit it."""
    if not Path(net_file).is_file():
        raise ValueError(f"network file {net_file} does not exist")
    import sumolib  # here, not at the top: what only reads a run's records (rampgame analyze) needs no SUMO

    try:
        net = sumolib.net.readNet(str(net_file))
    except (OSError, xml.sax.SAXException, KeyError, AttributeError, ValueError) as error:
        # sumolib's SAX handlers raise KeyError/AttributeError on elements missing attributes
        raise ValueError(f"cannot read network file {net_file}: {type(error).__name__}: {error}") from error
    edges = {}
    for edge_id in (*routes.ramp, *routes.mainline):
        if not net.hasEdge(edge_id):
            raise ValueError(f"network has no edge {edge_id!r} (named in the routes)")
        edges[edge_id] = net.getEdge(edge_id)
    offsets: dict[str, float] = {}
    lengths = {e: edges[e].getLength() for e in edges}
    for route in (routes.ramp, routes.mainline):
        at = route.index(routes.merge_edge)
        start = -sum(lengths[e] for e in route[:at])
        for edge_id in route:
            offsets.setdefault(edge_id, start)
            start += lengths[edge_id]
    merge = edges[routes.merge_edge]
    upstream_mainline = edges[routes.mainline[routes.mainline.index(routes.merge_edge) - 1]] \
        if routes.mainline.index(routes.merge_edge) > 0 else None
    mainline_lanes = upstream_mainline.getLaneNumber() if upstream_mainline else merge.getLaneNumber() - 1
    acceleration_lanes = merge.getLaneNumber() - mainline_lanes
    if acceleration_lanes < 1:
        raise ValueError(f"merge edge {routes.merge_edge!r} has {merge.getLaneNumber()} lanes: it needs the "
                         f"mainline's {mainline_lanes} plus at least one acceleration lane")
    ramp_at = routes.ramp.index(routes.merge_edge)
    return MergeFrame(
        edge_offset=offsets,
        edge_length=lengths,
        edge_lanes={e: edges[e].getLaneNumber() for e in edges},
        ramp_edges=frozenset(routes.ramp[:ramp_at]),
        merge_edge=routes.merge_edge,
        acceleration_lanes=acceleration_lanes,
        merge_zone_length=lengths[routes.merge_edge],
        mainline_lanes=mainline_lanes,
        ramp_entry_s=offsets[routes.ramp[0]],
        mainline_entry_s=offsets[routes.mainline[0]],
        exit_s=offsets[routes.mainline[-1]] + lengths[routes.mainline[-1]],
        speed_limit=merge.getSpeed(),
    )


def road_of(net_file: Path, frame: MergeFrame) -> dict:
    """The road as the live view draws it: every lane of the net (its shape in the map frame, its width and
    whether it is ramp, merging zone or mainline by ``frame``) and every junction's outline; plain lists."""
    import sumolib

    net = sumolib.net.readNet(str(net_file))
    lanes = []
    for edge in net.getEdges():
        for lane in edge.getLanes():
            kind = "mainline"
            if edge.getID() in frame.ramp_edges:
                kind = "ramp"
            elif edge.getID() == frame.merge_edge and lane.getIndex() < frame.acceleration_lanes:
                kind = "zone"
            lanes.append({"id": lane.getID(), "kind": kind, "width": lane.getWidth(),
                          "shape": [[round(x, 2), round(y, 2)] for x, y in lane.getShape()]})
    junctions = [[[round(x, 2), round(y, 2)] for x, y in node.getShape()] for node in net.getNodes()
                 if len(node.getShape()) >= 3]
    return {"lanes": lanes, "junctions": junctions}

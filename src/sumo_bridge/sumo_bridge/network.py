"""Generate the on-ramp merge network from plain SUMO XML with netconvert.

Layout (x grows downstream, the merge point is x = 0):

    mainline_in (n lanes) ──► merge_zone (n+1 lanes: lane 0 is the acceleration lane) ──► mainline_out (n lanes)
    ramp_in (1 lane)  ──────┘

The merging zone is the acceleration lane of ``merge_zone``; it has no successor, so
ramp vehicles must change into the mainline before its end. Junctions have no internal
lanes (``--no-internal-links``), so every edge is exactly as long as the paper's geometry
says (ramp 250 m and mainline 280 m to the merge point, zone 89 m).
"""

from __future__ import annotations

import hashlib
import math
import re
import subprocess
from dataclasses import dataclass
from pathlib import Path


RAMP_EDGE = "ramp_in"
MAINLINE_IN_EDGE = "mainline_in"
MERGE_EDGE = "merge_zone"
MAINLINE_OUT_EDGE = "mainline_out"
RAMP_LATERAL_OFFSET_M = 10.0
LANE_WIDTH = 3.2  # SUMO's default lane width, m
_GENERATED_HEADER = re.compile(r"<!-- generated on .*?-->", re.DOTALL)


@dataclass(frozen=True)
class NetworkGeometry:
    """Lengths (m), lane count and speed limit (m/s) of the generated merge network."""

    mainline_lanes: int = 2
    merge_zone_length: float = 89.0
    ramp_length: float = 250.0
    mainline_upstream_length: float = 280.0
    downstream_length: float = 300.0
    speed_limit: float = 20.0

    def __post_init__(self) -> None:
        if not 1 <= self.mainline_lanes <= 6:
            raise ValueError(f"mainline_lanes must be in [1, 6], got {self.mainline_lanes}")
        for name in ("merge_zone_length", "ramp_length", "mainline_upstream_length",
                     "downstream_length", "speed_limit"):
            value = getattr(self, name)
            if not math.isfinite(value) or value <= 0:
                raise ValueError(f"{name} must be a positive finite number, got {value}")
        if self.merge_zone_length < 20.0:
            raise ValueError(f"merge_zone_length must be >= 20 m, got {self.merge_zone_length}")
        road = self.mainline_upstream_length + self.downstream_length
        if self.merge_zone_length >= road:
            raise ValueError(f"merge_zone_length ({self.merge_zone_length} m) must be shorter than the mainline "
                             f"road around it (mainline_upstream_length + downstream_length = {road} m)")
        if self.ramp_length <= RAMP_LATERAL_OFFSET_M * 2:
            raise ValueError(f"ramp_length must be > {2 * RAMP_LATERAL_OFFSET_M} m, got {self.ramp_length}")


def plain_xml(geometry: NetworkGeometry) -> dict[str, str]:
    """Return the plain-XML node, edge and connection files (name -> text) of the network."""
    g = geometry
    n = g.mainline_lanes
    ramp_dx = math.sqrt(g.ramp_length ** 2 - RAMP_LATERAL_OFFSET_M ** 2)
    zone_end = g.merge_zone_length
    exit_x = zone_end + g.downstream_length
    nodes = [
        ("mainline_start", -g.mainline_upstream_length, 0.0),
        ("ramp_start", -ramp_dx, -(n + 0.5) * LANE_WIDTH - RAMP_LATERAL_OFFSET_M),
        ("merge", 0.0, 0.0),
        ("zone_end", zone_end, 0.0),
        ("exit", exit_x, 0.0),
    ]
    node_lines = [f'    <node id="{nid}" x="{x:.3f}" y="{y:.3f}" type="priority"/>' for nid, x, y in nodes]
    edges = [
        (MAINLINE_IN_EDGE, "mainline_start", "merge", n, 2),
        (RAMP_EDGE, "ramp_start", "merge", 1, 1),
        (MERGE_EDGE, "merge", "zone_end", n + 1, 2),
        (MAINLINE_OUT_EDGE, "zone_end", "exit", n, 2),
    ]
    edge_lines = [
        f'    <edge id="{eid}" from="{a}" to="{b}" numLanes="{lanes}" priority="{prio}" '
        f'speed="{g.speed_limit:.3f}" spreadType="right"/>'
        for eid, a, b, lanes, prio in edges if eid != RAMP_EDGE
    ]
    # the ramp is drawn into the start of the acceleration lane (the lane right of the mainline)
    lane_y = -(n + 0.5) * LANE_WIDTH
    edge_lines.append(
        f'    <edge id="{RAMP_EDGE}" from="ramp_start" to="merge" numLanes="1" priority="1" '
        f'speed="{g.speed_limit:.3f}" spreadType="center" length="{g.ramp_length:.3f}" '
        f'shape="{-ramp_dx:.3f},{lane_y - RAMP_LATERAL_OFFSET_M:.3f} 0.000,{lane_y:.3f}"/>')
    connection_lines = [f'    <connection from="{RAMP_EDGE}" to="{MERGE_EDGE}" fromLane="0" toLane="0"/>']
    connection_lines += [
        f'    <connection from="{MAINLINE_IN_EDGE}" to="{MERGE_EDGE}" fromLane="{i}" toLane="{i + 1}"/>'
        for i in range(n)
    ]
    connection_lines += [
        f'    <connection from="{MERGE_EDGE}" to="{MAINLINE_OUT_EDGE}" fromLane="{i + 1}" toLane="{i}"/>'
        for i in range(n)
    ]
    return {
        "merge.nod.xml": "<nodes>\n" + "\n".join(node_lines) + "\n</nodes>\n",
        "merge.edg.xml": "<edges>\n" + "\n".join(edge_lines) + "\n</edges>\n",
        "merge.con.xml": "<connections>\n" + "\n".join(connection_lines) + "\n</connections>\n",
    }


def netconvert_path() -> Path:
    """Path of the netconvert binary shipped by the pinned eclipse-sumo wheel (imported here: the geometry
    alone, a scenario's configuration, needs no SUMO)."""
    import sumo

    return Path(sumo.SUMO_HOME) / "bin" / "netconvert"


def build_network(geometry: NetworkGeometry, out_dir: Path) -> Path:
    """Write the plain XML into ``out_dir`` and run netconvert; return the ``.net.xml`` path.

    The output name carries a digest of the inputs, so a network is generated once per
    geometry and reused; generation is deterministic (same geometry, same bytes).
    """
    files = plain_xml(geometry)
    digest = hashlib.sha256("".join(files[k] for k in sorted(files)).encode()).hexdigest()[:12]
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    net_file = out_dir / f"merge-{digest}.net.xml"
    if net_file.exists():
        return net_file
    for name, text in files.items():
        (out_dir / name).write_text(text)
    tmp_file = net_file.with_suffix(".tmp.xml")
    command = [
        str(netconvert_path()),
        "--node-files", str(out_dir / "merge.nod.xml"),
        "--edge-files", str(out_dir / "merge.edg.xml"),
        "--connection-files", str(out_dir / "merge.con.xml"),
        "--offset.disable-normalization", "true",
        "--no-turnarounds", "true",
        "--no-internal-links", "true",
        "--output.street-names", "false",
        "--output-file", str(tmp_file),
    ]
    result = subprocess.run(command, capture_output=True, text=True, check=False)
    if result.returncode != 0:
        raise RuntimeError(f"netconvert failed ({result.returncode}): {result.stderr.strip()}")
    # netconvert's header names the date and the input paths; replace it with a stable one
    from sumo_bridge.simulation import sumo_version

    text = _GENERATED_HEADER.sub(f"<!-- rampgame merge network {digest}, netconvert {sumo_version()} -->",
                                 tmp_file.read_text(), count=1)
    net_file.write_text(text)
    tmp_file.unlink()
    return net_file


def describe(geometry: NetworkGeometry) -> str:
    """One line naming the geometry, for logs."""
    return (f"{geometry.mainline_lanes}-lane mainline, {geometry.merge_zone_length:g} m merging zone, "
            f"ramp {geometry.ramp_length:g} m, limit {geometry.speed_limit:g} m/s")


__all__ = ["NetworkGeometry", "build_network", "plain_xml", "netconvert_path", "describe",
           "RAMP_EDGE", "MAINLINE_IN_EDGE", "MERGE_EDGE", "MAINLINE_OUT_EDGE"]

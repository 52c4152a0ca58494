"""Figures: the network, and (with the experiment) the report's plots."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (backend first)
import sumolib  # noqa: E402

from sumo_bridge.frame import MergeFrame  # noqa: E402


def plot_network(net_file: Path, frame: MergeFrame, out_png: Path) -> Path:
    """Draw every lane of the net, the merge point and the merging zone; return the PNG path."""
    net = sumolib.net.readNet(str(net_file))
    fig, (overview, zoom) = plt.subplots(2, 1, figsize=(11, 5.5), gridspec_kw={"height_ratios": [1, 1.4]})
    for ax in (overview, zoom):
        for edge in net.getEdges():
            for lane in edge.getLanes():
                xs, ys = zip(*lane.getShape())
                is_ramp = edge.getID() in frame.ramp_edges or (
                    edge.getID() == frame.merge_edge and lane.getIndex() < frame.acceleration_lanes)
                ax.plot(xs, ys, color="tab:orange" if is_ramp else "0.35", linewidth=lane.getWidth() * 1.3,
                        solid_capstyle="butt", alpha=0.85)
        ax.axvline(0.0, color="tab:red", linestyle="--", linewidth=1)
        ax.axvline(frame.merge_zone_length, color="tab:red", linestyle=":", linewidth=1)
        ax.set_xlabel("x (m)")
        ax.set_ylabel("y (m)")
    overview.set_title(f"generated network: {frame.mainline_lanes}-lane mainline, on-ramp (orange), "
                       f"merging zone {frame.merge_zone_length:g} m between the red lines")
    overview.set_aspect("auto")
    zoom.set_xlim(-60, frame.merge_zone_length + 40)
    zoom.set_ylim(-14, 4 + 3.2 * frame.mainline_lanes)
    zoom.set_title("merge area (zoom; merge point s = 0 at the dashed line, end of the zone dotted)")
    fig.tight_layout()
    out_png.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out_png, dpi=110)
    plt.close(fig)
    return out_png

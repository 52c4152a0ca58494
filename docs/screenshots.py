"""Make the sumo-gui screenshots of docs/live_view.md (needs a display: run under xvfb-run).

    xvfb-run -s "-screen 0 1800x1000x24" python docs/screenshots.py [BAG]

One direct-mode run in sumo-gui (3400 veh/h, 70 % CAVs, seed 2): CAVs coloured by role, their
radar range drawn; the merge area saved at a few moments. With BAG (recorded with --markers),
also a top-down drawing of one /game_markers MarkerArray of it (what RViz/Foxglove are given).
"""

from __future__ import annotations

import math
import sys
import tempfile
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.patches import Rectangle  # noqa: E402

from rampgame_observers.bag import read_messages  # noqa: E402
from rampgame_run.direct import DirectAgents, run_direct  # noqa: E402
from rampgame_wire.protocol import TOPIC_MARKERS  # noqa: E402
from sumo_bridge.scenario_run import ScenarioRun, StepData  # noqa: E402
from sumo_bridge.scenario import ScenarioConfig  # noqa: E402

OUT = Path(__file__).resolve().parent / "img"
SHOTS = {700: "sumo_gui_merge_14s.png", 1000: "sumo_gui_merge_20s.png"}  # step -> file


def draw_markers(bag: Path, at_time: float, out: Path) -> Path:
    """Top-down drawing of the first /game_markers array at or after ``at_time`` s."""
    array = next(msg for _, _, msg in read_messages(bag, [TOPIC_MARKERS])
                 if msg.markers[-1].header.stamp.sec + msg.markers[-1].header.stamp.nanosec * 1e-9 >= at_time)
    fig, ax = plt.subplots(figsize=(14, 3.5))
    for m in array.markers:
        colour = (m.color.r, m.color.g, m.color.b)
        if m.ns == "vehicles":
            heading = 2 * math.atan2(m.pose.orientation.z, m.pose.orientation.w)
            corner = (m.pose.position.x - m.scale.x / 2, m.pose.position.y - m.scale.y / 2)
            ax.add_patch(Rectangle(corner, m.scale.x, m.scale.y, angle=math.degrees(heading), rotation_point="center",
                                   facecolor=colour, edgecolor="k", linewidth=0.5))
        elif m.ns == "labels":
            ax.text(m.pose.position.x, m.pose.position.y + 2.5, m.text, fontsize=7, ha="center", color="k",
                    clip_on=True)
        elif m.ns == "games":
            for a, b, c in zip(m.points[::2], m.points[1::2], m.colors[::2]):
                ax.plot([a.x, b.x], [a.y, b.y], color=(c.r, c.g, c.b), linewidth=1.5)
    ax.set_xlim(-150, 150)
    ax.set_ylim(-20, 15)
    ax.set_xlabel("x (m, frame map)")
    ax.set_title(f"/game_markers at t = {at_time:g} s (drawn from the bag; not to scale in y)")
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)
    return out


def main() -> int:
    scenario = ScenarioConfig().replace("demand", flow_veh_per_h=3400.0, duration=40.0, penetration=0.7,
                                        seed=2).replace("bridge", gui=True, end_time=36.0)
    with tempfile.TemporaryDirectory() as work:
        core = ScenarioRun(scenario, Path(work))

        def observe(data: StepData) -> None:
            if data.step in SHOTS:
                core.sim.screenshot(OUT / SHOTS[data.step], centre=(-10.0, -8.0), zoom=350.0, size=(1600, 600))

        try:
            run_direct(core, DirectAgents(core), observe)
        finally:
            core.close()
    print("\n".join(str(OUT / name) for name in SHOTS.values()))
    if len(sys.argv) > 1:
        print(draw_markers(Path(sys.argv[1]), 20.0, OUT / "game_markers_20s.png"))
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""Figures from a recorded bag: the run's time-space diagram with the merge events, and one merge.

``rampgame analyze BAG --time-space PNG`` and ``rampgame analyze BAG --merge VEHICLE_ID``: a
merge is the step a ramp vehicle's lane changes from the acceleration lane (-1) onto the
mainline. The merge plot shows the vehicle and its competitor (the vehicle of its last game
before the merge; else the one behind it in its new lane): both speeds, the gap between them,
and their roles over time.
"""

from __future__ import annotations

from collections import defaultdict
from dataclasses import dataclass, field
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from rampgame_observers.bag import read_messages  # noqa: E402
from rampgame_wire import protocol as p  # noqa: E402
from rampgame_wire.enums import LANE_RAMP, Role  # noqa: E402

TIME_SPACE_EVERY = 5  # steps between the samples of the time-space diagram (10 Hz)


@dataclass
class Track:
    """One vehicle's samples: step, time (s), s (m), lane, speed (m/s), length (m)."""

    origin: int = 0
    is_cav: bool = False
    rows: list[tuple[int, float, float, int, float, float]] = field(default_factory=list)

    def array(self, column: int) -> np.ndarray:
        """One column of the samples."""
        return np.array([r[column] for r in self.rows])


@dataclass(frozen=True)
class Merge:
    """A ramp vehicle's move onto the mainline."""

    vehicle_id: str
    step: int
    time: float
    s: float
    lane: int


def read_tracks(bag: Path, wanted=None, every: int = 1) -> dict[str, Track]:
    """Tracks of the vehicles for which ``wanted(id)`` holds (all by default), every ``every``-th step."""
    tracks: dict[str, Track] = defaultdict(Track)
    for topic, _, msg in read_messages(bag, [p.TOPIC_LEGACY_STATES, p.TOPIC_CAV_STATES]):
        if msg.step % every:
            continue
        t = msg.header.stamp.sec + msg.header.stamp.nanosec * 1e-9
        for i, vid in enumerate(msg.id):
            if wanted is None or wanted(vid):
                track = tracks[vid]
                track.origin, track.is_cav = msg.origin[i], topic == p.TOPIC_CAV_STATES
                track.rows.append((msg.step, t, msg.s[i], msg.lane[i], msg.speed[i], msg.length[i]))
    return dict(tracks)


def merges(tracks: dict[str, Track]) -> list[Merge]:
    """Every move from the acceleration lane onto the mainline, in time order."""
    events = []
    for vid, track in tracks.items():
        for before, after in zip(track.rows, track.rows[1:]):
            if before[3] == LANE_RAMP and after[3] > LANE_RAMP:
                events.append(Merge(vid, after[0], after[1], after[2], after[3]))
                break
    return sorted(events, key=lambda m: (m.time, m.vehicle_id))


def plot_time_space(bag: Path, out: Path) -> Path:
    """Every vehicle's s over time (ramp vehicles orange, CAVs solid, legacy dashed), merges marked."""
    tracks = read_tracks(bag, every=TIME_SPACE_EVERY)
    if not tracks:
        raise ValueError(f"{bag} holds no vehicle states")
    events = merges(tracks)
    fig, ax = plt.subplots(figsize=(11, 6))
    for track in tracks.values():
        ax.plot(track.array(1), track.array(2), color="tab:orange" if track.origin == 1 else "0.45",
                linestyle="-" if track.is_cav else "--", linewidth=0.6)
    ax.scatter([m.time for m in events], [m.s for m in events], marker="x", color="tab:red", s=25, zorder=3,
               label=f"merge ({len(events)})")
    ax.axhline(0.0, color="k", linewidth=0.5)
    ax.set_xlabel("time (s)")
    ax.set_ylabel("s (m), merge point at 0")
    ax.set_title(f"time-space diagram of {bag.name}: ramp vehicles orange, mainline grey; CAVs solid, legacy dashed")
    ax.legend(loc="upper left")
    return _save(fig, out)


def _competitor(bag: Path, vehicle: str, merge: Merge, tracks: dict[str, Track]) -> tuple[str | None, dict, float]:
    """The merging vehicle's competitor, each one's role per step in their game, the step length.

    The competitor is the vehicle of the last game the merging vehicle was in (as ego, or as the
    competitor of a CAV) up to the merge step; without games, the vehicle behind it in its new lane."""
    last_game: tuple[int, str] | None = None
    pair_roles: dict[tuple[str, str], dict[int, int]] = defaultdict(dict)  # (ego, other) -> step -> role
    step_length = 0.02
    for topic, _, msg in read_messages(bag, [p.TOPIC_DECISIONS, p.TOPIC_SCENARIO]):
        if topic == p.TOPIC_SCENARIO:
            step_length = msg.step_length
            continue
        for d in msg.decisions:
            if vehicle not in (d.ego, d.competitor):
                continue
            pair_roles[(d.ego, d.competitor)][msg.step] = d.role
            other = d.competitor if d.ego == vehicle else d.ego
            if msg.step <= merge.step and (last_game is None or msg.step >= last_game[0]):
                last_game = (msg.step, other)
    if last_game is not None:
        other = last_game[1]
        roles = {vehicle: pair_roles.get((vehicle, other), {}), other: pair_roles.get((other, vehicle), {})}
        return other, roles, step_length
    behind = [(merge.s - r[2], vid) for vid, t in tracks.items() if vid != vehicle
              for r in t.rows if r[0] == merge.step and r[3] == merge.lane and r[2] < merge.s]
    return (min(behind)[1] if behind else None), {}, step_length


def plot_merge(bag: Path, vehicle: str, out: Path) -> dict:
    """The plot of one merge; returns its summary (merge time and position, competitor, games)."""
    tracks = read_tracks(bag)
    if vehicle not in tracks:
        ramp = sorted(v for v, t in tracks.items() if t.origin == 1)[:5]
        raise ValueError(f"vehicle {vehicle!r} is not in {bag} (ramp vehicles there: {', '.join(ramp)}, ...)")
    merge = next((m for m in merges(tracks) if m.vehicle_id == vehicle), None)
    if merge is None:
        raise ValueError(f"{vehicle!r} never moved from the acceleration lane onto the mainline in {bag}")
    competitor, roles, step_length = _competitor(bag, vehicle, merge, tracks)
    fig, (speed_ax, gap_ax, role_ax) = plt.subplots(3, 1, figsize=(9, 8), sharex=True)
    shown = [v for v in (vehicle, competitor) if v is not None]
    for vid, colour in zip(shown, ("tab:orange", "tab:blue")):
        track = tracks[vid]
        speed_ax.plot(track.array(1), track.array(4), color=colour, label=vid)
        if roles.get(vid):
            steps = sorted(roles[vid])
            role_ax.step(np.array(steps) * step_length, [roles[vid][k] for k in steps], where="post",
                         color=colour, label=vid)
    if competitor is not None:
        a, b = tracks[vehicle], tracks[competitor]
        common = sorted(set(a.array(0).tolist()) & set(b.array(0).tolist()))
        by_step_a = {r[0]: r for r in a.rows}
        by_step_b = {r[0]: r for r in b.rows}
        times, gaps = [], []
        for k in common:
            ra, rb = by_step_a[k], by_step_b[k]
            front, back = (ra, rb) if ra[2] >= rb[2] else (rb, ra)
            times.append(ra[1])
            gaps.append(front[2] - front[5] - back[2])
        gap_ax.plot(times, gaps, color="k")
    for ax in (speed_ax, gap_ax, role_ax):
        ax.axvline(merge.time, color="tab:red", linestyle="--", linewidth=1)
    speed_ax.set_ylabel("speed (m/s)")
    speed_ax.legend(loc="lower left")
    gap_ax.set_ylabel("gap (m), bumper to bumper")
    role_ax.set_yticks([r.value for r in Role], [r.name.lower() for r in Role])
    role_ax.set_ylabel("role in their game")
    role_ax.set_xlabel("time (s); dashed: the merge")
    speed_ax.set_title(f"merge of {vehicle} at t = {merge.time:.2f} s, s = {merge.s:.1f} m; competitor {competitor}")
    _save(fig, out)
    return {"vehicle_id": vehicle, "merge_time_s": float(merge.time), "merge_s_m": float(merge.s),
            "competitor": competitor, "plot": str(out)}


def _save(fig, out: Path) -> Path:
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)
    return out

"""``rampgame view``: a run replayed in one self-contained HTML page (docs/live_view.md).

The page is made from the run's view record (``view.npz``, :mod:`sumo_bridge.view_record`), or from a recorded
bag, whose vehicle states and commands give the same record. Everything is inline (the script, the style and the
data: the record's columns quantized to centimetres, milliradians and cm/s, stored as differences, deflated
and base64-encoded, inflated by the browser's own ``DecompressionStream``), and the page's Content-Security-Policy
forbids any request: it works opened from disk with no network.
"""

from __future__ import annotations

import base64
import html
import json
import math
import zlib
from importlib.resources import files
from pathlib import Path
from types import SimpleNamespace

import numpy as np

from sumo_bridge.view_record import (QUANTUM, ROW_COLUMNS, VIEW_FILE, ViewRecorder, as_stored, read_view,
                                     view_every)

PAGE_TEMPLATE = files("rampgame_experiments") / "view_page" / "page.html"
VIEW_PAGE = "view.html"
FOCUS_MARGIN_M = (60.0, 15.0)  # the page opens on the merging zone and this much road along and across it
# column -> (integer type, scale, stored as differences): a value v is kept as round(v * scale)
_QUANTIZED = {"row_frame": ("int32", 1, True), **{name: ("int32", scale, True) for name, scale in QUANTUM.items()},
              "row_lane": ("int8", 1, False), "row_role": ("uint8", 1, False), "game_frame": ("int32", 1, True),
              "game_ego": ("int32", 1, False), "game_competitor": ("int32", 1, False), "game_type": ("uint8", 1, False)}
_METRICS = (("ramp speed (m/s)", ("ramp", "avg_speed_mps")), ("mainline speed (m/s)", ("mainline", "avg_speed_mps")),
            ("ramp fuel (g/mile)", ("ramp", "fuel_g_per_mile")),
            ("mainline fuel (g/mile)", ("mainline", "fuel_g_per_mile")),
            ("ramp vehicles", ("ramp", "vehicles")), ("mainline vehicles", ("mainline", "vehicles")),
            ("collisions", ("collisions",)), ("smallest TTC (s)", ("safety", "min_ttc_s")),
            ("CAV zone-end wait (s)", ("safety", "cav_max_zone_end_wait_s")), ("demand (veh/h)", ("demand_veh_per_h",)),
            ("CAV share", ("penetration",)), ("seed", ("seed",)), ("simulated time (s)", ("sim_time_s",)))


def view_of_run(run_dir: Path) -> dict[str, np.ndarray]:
    """The view record of a run folder; ValueError naming what is missing."""
    if not run_dir.is_dir():
        raise ValueError(f"{run_dir} is not a run folder")
    return read_view(run_dir / VIEW_FILE)


def view_of_bag(bag: Path, network_file: Path | None = None) -> dict[str, np.ndarray]:
    """The view record rebuilt from a bag recorded with ``rampgame run --bag``, as a run's file holds it: its
    vehicle states (both topics), its commands and its /scenario (the step length, the person's vehicle and the
    network, or ``network_file``); ValueError naming what the bag lacks."""
    from rampgame_observers.bag import read_messages
    from rampgame_wire import protocol as p
    from rampgame_wire.conversions import commands_from

    info = next((msg for _, _, msg in read_messages(bag, [p.TOPIC_SCENARIO])), None)
    if info is None:
        raise ValueError(f"{bag} has no {p.TOPIC_SCENARIO} message: not a recording of a rampgame run")
    every = view_every(info.step_length)
    states: dict[int, dict[str, object]] = {}
    applied: dict[int, dict[str, object]] = {}
    after: dict[int, tuple[set[str], set[str]]] = {}  # kept step k -> the CAVs at k + 1, and those a command drove
    topics = [p.TOPIC_LEGACY_STATES, p.TOPIC_CAV_STATES, p.TOPIC_COMMANDS]
    for topic, _, msg in read_messages(bag, topics):
        if topic == p.TOPIC_CAV_STATES and msg.step % every == 1 % every:
            after[msg.step - 1] = (set(msg.id), {v for v, c in zip(msg.id, msg.controlled) if c})
        if msg.step % every:
            continue
        if topic == p.TOPIC_COMMANDS:
            for command in commands_from(msg)[0]:
                applied.setdefault(msg.step, {}).setdefault(command.vehicle_id, command)  # the first, as the bridge
        else:
            states.setdefault(msg.step, {})[topic] = msg
    whole = [k for k in sorted(states) if len(states[k]) == 2]
    if not whole:
        raise ValueError(f"{bag} holds no step with both {p.TOPIC_LEGACY_STATES} and {p.TOPIC_CAV_STATES}: "
                         f"record with rampgame run --bag")
    net = Path(network_file or info.network_file)
    if not str(net) or not net.is_file():
        raise ValueError(f"the network of {bag} ({info.network_file or 'not recorded'}) is not on this machine: "
                         f"pass --network NET.xml")
    recorder = ViewRecorder(info.step_length, _road(net), info.human_vehicle)
    for k in whole:
        legacy, cavs = states[k][p.TOPIC_LEGACY_STATES], states[k][p.TOPIC_CAV_STATES]
        both = (legacy, cavs)
        data = SimpleNamespace(
            step=k, time=k * info.step_length, ids=(*legacy.id, *cavs.id),
            is_cav=np.r_[np.zeros(len(legacy.id), bool), np.ones(len(cavs.id), bool)],
            **{name: np.concatenate([np.asarray(m.__getattribute__(name), dtype=np.float64) for m in both])
               for name in ("s", "x", "y", "heading", "speed", "length")},
            lane=np.concatenate([np.asarray(m.lane, dtype=np.int8) for m in both]))
        # a command the bridge applied: it drove the CAV into step k + 1, or the CAV left the network then (a late
        # or foreign command is in the bag too, but SUMO drove the CAV: the record's fallback)
        commanded, (present, drove) = applied.get(k, {}), after.get(k, (set(), set()))
        recorder.observe(data, [commanded[v] for v in cavs.id if v in commanded and (v in drove or v not in present)])
    return as_stored(recorder.arrays())


def _road(net_file: Path) -> dict:
    """The road of a network file whose routes are the generated network's (or any with those edge names)."""
    from sumo_bridge.frame import build_frame, road_of
    from sumo_bridge.scenario import ScenarioConfig

    return road_of(net_file, build_frame(net_file, ScenarioConfig().network.routes()))


def canonical(view: dict[str, np.ndarray]) -> dict[tuple[int, str], tuple]:
    """Every kept (step, vehicle) of a view record with its values (s, lane, x, y, heading, speed, role, class),
    and every game as a key (step, ego, competitor, type): what two records must share to draw the same vehicles
    at the same times, whatever their order."""
    ids, steps = view["vehicle_id"], view["frame_step"]
    out: dict[tuple, tuple] = {}
    for r in range(len(view["row_frame"])):
        out[(int(steps[view["row_frame"][r]]), str(ids[view["row_vehicle"][r]]))] = tuple(
            float(view[name][r]) for name in ROW_COLUMNS[2:]) + (int(view["vehicle_class"][view["row_vehicle"][r]]),)
    for g in range(len(view["game_frame"])):
        out[(int(steps[view["game_frame"][g]]), str(ids[view["game_ego"][g]]), str(ids[view["game_competitor"][g]]),
             int(view["game_type"][g]))] = ()
    return out


def _payload(view: dict[str, np.ndarray]) -> tuple[list[dict], str, list[int], list[int]]:
    """The quantized columns (rows sorted by vehicle, then frame) as one deflated, base64 buffer, their layout,
    and each vehicle's first row and row count."""
    order = np.lexsort((view["row_frame"], view["row_vehicle"]))
    vehicles = len(view["vehicle_id"])
    counts = np.bincount(view["row_vehicle"], minlength=vehicles)
    first = np.concatenate([[0], np.cumsum(counts)[:-1]])
    chunks, layout, offset = [], [], 0
    for name, (dtype, scale, delta) in _QUANTIZED.items():
        values = view[name][order] if name.startswith("row_") else view[name]
        q = np.round(values.astype(np.float64) * scale).astype(np.int64)
        if delta:
            q = np.diff(q, prepend=0)
        limits = np.iinfo(dtype)
        if len(q) and (q.min() < limits.min or q.max() > limits.max):
            raise ValueError(f"{name} does not fit the page's {dtype} column")
        raw = q.astype(dtype).tobytes()
        pad = (-offset) % 4  # each typed array starts on a multiple of its size
        chunks.append(b"\0" * pad + raw)
        offset += pad
        layout.append({"name": name, "dtype": dtype, "scale": scale, "delta": delta, "offset": offset,
                       "length": len(q)})
        offset += len(raw)
    blob = zlib.compress(b"".join(chunks), 9)
    return layout, base64.b64encode(blob).decode("ascii"), first.tolist(), counts.tolist()


def _metric_rows(metrics: dict | None) -> list[tuple[str, str]]:
    rows = []
    for label, path in _METRICS if metrics else ():
        value: object = metrics
        for key in path:
            value = value.get(key) if isinstance(value, dict) else None
        if isinstance(value, float):
            value = f"{value:.2f}" if math.isfinite(value) else "n/a"
        if value is not None:
            rows.append((label, str(value)))
    return rows


def page(view: dict[str, np.ndarray], title: str, metrics: dict | None = None) -> str:
    """The self-contained HTML page of a view record."""
    steps = view["frame_step"]
    if len(steps) == 0:
        raise ValueError("the view record has no kept step")
    every = int(steps[1] - steps[0]) if len(steps) > 1 else 1
    if np.any(np.diff(steps) != every):
        raise ValueError("the view record's kept steps are not evenly spaced")
    road = json.loads(str(view["road"]))
    points = np.array([p for lane in road["lanes"] for p in lane["shape"]], dtype=np.float64).reshape(-1, 2)
    zone = np.array([p for lane in road["lanes"] if lane["kind"] == "zone" for p in lane["shape"]],
                    dtype=np.float64).reshape(-1, 2)
    zone = zone if len(zone) else points
    layout, payload, first, counts = _payload(view)
    meta = {"columns": layout, "payload": payload, "track_first": first, "track_count": counts,
            "vehicle_id": [str(v) for v in view["vehicle_id"]], "vehicle_class": view["vehicle_class"].tolist(),
            "vehicle_length": [round(float(x), 3) if math.isfinite(x) else 5.0 for x in view["vehicle_length"]],
            "frame_count": len(steps), "frame_time": [float(view["frame_time"][0])],
            "frame_dt": every * float(view["step_length"]), "road": road,
            "bounds": [*(points.min(axis=0) - 5).tolist(), *(points.max(axis=0) + 5).tolist()],
            "focus": [*(zone.min(axis=0) - FOCUS_MARGIN_M).tolist(), *(zone.max(axis=0) + FOCUS_MARGIN_M).tolist()],
            "metrics": _metric_rows(metrics)}
    data = json.dumps(meta, separators=(",", ":")).replace("</", "<\\/")
    template = PAGE_TEMPLATE.read_text(encoding="utf-8")
    return template.replace("__TITLE__", html.escape(title)).replace("__DATA__", data)


def write_page(out: Path, text: str) -> None:
    """Write the page whole or not at all; ValueError if ``out`` cannot be written."""
    tmp = out.with_name(out.name + ".tmp")
    try:
        tmp.write_text(text, encoding="utf-8")
        tmp.replace(out)
    except OSError as error:
        tmp.unlink(missing_ok=True)
        raise ValueError(f"cannot write {out}: {error.strerror or error}") from error


def view_page_of(source: Path, out: Path | None = None, network_file: Path | None = None) -> Path:
    """Write the page of a run folder or a bag (a folder with ``metadata.yaml``); returns its path."""
    if (source / "metadata.yaml").is_file():
        view, metrics = view_of_bag(source, network_file), None
        out = out or source.with_name(source.name + ".html")
    else:
        view = view_of_run(source)
        metrics_file = source / "metrics.json"
        metrics = json.loads(metrics_file.read_text()) if metrics_file.is_file() else None
        out = out or source / VIEW_PAGE
    write_page(out, page(view, _title(source, metrics), metrics))
    return out


def _title(source: Path, metrics: dict | None) -> str:
    """The page's title: the run's cell and strategy where its metrics say them, else the folder's name."""
    try:
        return (f"{source.name}: {metrics['demand_veh_per_h']:g} veh/h, {metrics['penetration']:.0%} CAVs, seed "
                f"{metrics['seed']}, {metrics['strategy']}")
    except (KeyError, TypeError, ValueError):
        return f"rampgame: {source.name}"

"""Nothing outside rampgame_wire copies a wire constant, and sumo-gui and the markers share one palette.

``rampgame_wire.enums`` is the one Python copy of the .msg constants (checked against them in
src/rampgame_wire/test/test_enums.py); the scan below finds a second copy written by hand.
"""

from __future__ import annotations

import re
from pathlib import Path

from rampgame_observers import markers
from rampgame_wire import enums
from sumo_bridge import scenario_run as core

SRC = Path(__file__).resolve().parents[1] / "src"


def test_one_palette_for_sumo_gui_and_the_markers():
    assert set(enums.ROLE_RGBA) == set(enums.Role)
    for role in enums.Role:  # sumo-gui (0-255) shows a role in the markers' colour (0-1)
        assert core.ROLE_COLORS[role] == tuple(round(c * 255) for c in enums.ROLE_RGBA[role])
    assert markers.ROLE_RGBA is enums.ROLE_RGBA and markers.FALLBACK_RGBA is enums.FALLBACK_RGBA


# outside rampgame_wire: a module-level name of a wire constant bound to a number, or a table of names or
# colours keyed by int literals (roles, origins, games)
_COPY = re.compile(r"^(LANE_RAMP|RAMP_LANE|NO_LANE_CHANGE|ORIGIN_\w+|SENSOR_\w+|ROLE_\w+|V2V_\w+|GAME_\w+)\s*=\s*-?\d|"
                   r"^\w+\s*=\s*\{\s*-?\d+\s*:\s*[(\"']", re.M)


def test_no_module_outside_the_wire_package_copies_a_wire_constant():
    copies = [f"{path.relative_to(SRC)}: {m.group(0)}" for path in SRC.rglob("*.py")
              if "rampgame_wire" not in path.parts for m in _COPY.finditer(path.read_text())]
    assert copies == []

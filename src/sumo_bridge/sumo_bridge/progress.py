"""How far a run is, as the bridge reports it while it runs (pure: read by the command that started the run)."""

from __future__ import annotations

from dataclasses import dataclass

PROGRESS_EVERY_S = 10.0  # s of wall time between two progress reports
PROGRESS_FILE = "progress.json"  # in the bridge's output_dir: its last report, with the wall time it had run


@dataclass(frozen=True)
class Progress:
    """How far a run is: simulated time, the demand window, vehicles inserted of those drawn, in the network."""

    time: float        # s, simulated
    duration: float    # s, the demand window (the run then clears the network)
    inserted: int
    drawn: int
    in_network: int

    def line(self, wall: float) -> str:
        """One progress line, ``wall`` s after the run started."""
        stage = f"of {self.duration:.0f} s of demand" if self.time < self.duration else "clearing the network"
        return (f"t = {self.time:.0f} s {stage}: {self.inserted} of {self.drawn} vehicles in, {self.in_network} in "
                f"the network; {self.time / wall if wall > 0 else 0.0:.1f}x real time, {wall:.0f} s so far")

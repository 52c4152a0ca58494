"""A training's state after each finished stage, so that a stopped training resumes with the same result.

A moves training (:mod:`rampgame_learning.moves_training`) runs for about an hour and a half on two cores: longer
than a machine may be kept. After the clone and after each CMA-ES generation it writes what it has finished to
one file beside the policy (``STEM.checkpoint.pkl``): the settings, the clone, the search (``cma``'s
``CMAEvolutionStrategy``, pickled as that package documents; the random state it draws its candidates from, numpy's
global ``RandomState``, goes with it, as the object its ``randn`` option is a method of) and the history so far.
A training started with a checkpoint present resumes after its last finished stage and ends with the same bits as
one run without a stop; one with more ``generations`` continues the search
(generation g's episodes depend on g only). A checkpoint made with other settings is refused by name, never
silently mixed. The file is a pickle: load only checkpoints you made (as with any pickle).
"""

from __future__ import annotations

import os
import pickle
from dataclasses import dataclass
from pathlib import Path
from typing import Any

RESUMABLE = ("generations",)  # settings a resumed training may change: more generations continue the search


@dataclass(frozen=True)
class Checkpoint:
    """The state file of one training, checked against that training's settings."""

    path: Path
    settings: dict

    def load(self) -> dict[str, Any] | None:
        """The saved state (None without a file); ``ValueError`` when it was saved with other settings."""
        if not self.path.exists():
            return None
        try:
            with open(self.path, "rb") as f:
                state = pickle.load(f)
            saved = state["settings"]
        except (OSError, pickle.UnpicklingError, EOFError, KeyError, TypeError, AttributeError) as error:
            raise ValueError(f"{self.path} is not a training checkpoint ({error}); remove it to start over") \
                from None
        differ = sorted(k for k in set(saved) | set(self.settings)
                        if k not in RESUMABLE and saved.get(k) != self.settings.get(k))
        if differ:
            raise ValueError(f"{self.path} was saved by a training with other settings ("
                             + "; ".join(f"{k}: {saved.get(k)!r} there, {self.settings.get(k)!r} here" for k in differ)
                             + "); use those settings to resume it, or remove it to start over")
        return state

    def save(self, **state: Any) -> None:
        """Replace the file with ``state`` and the settings, atomically (a stop while writing keeps the old one)."""
        self.path.parent.mkdir(parents=True, exist_ok=True)
        partial = self.path.with_name(self.path.name + ".partial")
        with open(partial, "wb") as f:
            pickle.dump({**state, "settings": self.settings}, f)
        os.replace(partial, self.path)

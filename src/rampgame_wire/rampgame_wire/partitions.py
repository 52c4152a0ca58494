"""Which fleet hosts which CAV: a stable hash of the vehicle id, the same in every process (pure Python)."""

from __future__ import annotations

import hashlib


def partition_of(vehicle_id: str, partitions: int) -> int:
    """Stable partition of a vehicle among ``partitions`` fleets (the same in every process): the fleet
    with ``partition_index`` i hosts the CAVs of partition i, and the bridge knows whose a new CAV is."""
    digest = hashlib.blake2b(vehicle_id.encode(), digest_size=8).digest()
    return int.from_bytes(digest, "big") % partitions

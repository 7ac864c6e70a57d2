"""Seeding of a campaign: run i's random streams depend only on the master seed and i."""

from __future__ import annotations

import numpy as np

__all__ = ["run_seed"]


def run_seed(seed: int, index: int) -> tuple[int, np.random.Generator]:
    """(simulation seed, dispersion generator) of run `index`: from SeedSequence(seed).spawn(n)[index].

    The child with spawn key (index,) is the same whatever n is, so a campaign can be extended later. Its
    first 64-bit word seeds the C++ closed loop (sensor and process noise), its second the dispersion draw.
    """
    child = np.random.SeedSequence(int(seed), spawn_key=(int(index),))
    words = child.generate_state(2, dtype=np.uint64)
    sim_seed = int(words[0]) & (2**63 - 1)  # fits a signed 64-bit integer wherever it is passed
    return sim_seed, np.random.default_rng(int(words[1]))

"""High-fidelity environment beyond the paper (issue 9): spherical harmonics of degree and order N, the exact
gravity of a homogeneous polyhedron (Werner & Scheeres 1997) and solar radiation pressure.

The gravity fields share the interface of the paper's fields (Eq. 15-16 corrected, docs/design.md section 4):
``potential(x)``, ``acceleration(x)``, ``hessian(x)``, ``inside(x)`` with x of shape (3,) or (..., 3) in the
small-body frame B, U > 0 and a = +grad U; the Hessian gives the gravity-gradient torque (Eq. 20 generalised).
The SRP models return the wrench u = [M; F] in the spacecraft frame S (Eq. 11's ordering) for R (S to N) and
the sun direction in N.

All arguments are validated in C++; errors are ValueError/TypeError naming the argument.
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from ._core.dynamics import (
    AU,
    P_SUN_1AU,
    Polyhedron,
    SphericalHarmonics,
    SrpCannonball,
    SrpPlates,
)

__all__ = [
    "AU",
    "P_SUN_1AU",
    "Polyhedron",
    "SphericalHarmonics",
    "SrpCannonball",
    "SrpPlates",
    "field_from_config",
]


def field_from_config(
    gravity: Mapping[str, Any], mu: float, base_dir: str | os.PathLike[str] | None = None
) -> SphericalHarmonics | Polyhedron:
    """The field of a scenario's ``[gravity]`` table for the file-based models (docs/design.md section 10).

    ``model = "spherical_harmonics"``: the coefficient file (its own mu and r_ref are used);
    ``model = "polyhedron"``: the OBJ/PLY mesh with the body's ``mu``. A relative ``file`` is taken relative
    to ``base_dir`` (the scenario file's folder). Other models are built by tse3gnc.gravity.
    """
    model = gravity.get("model")
    if model not in ("spherical_harmonics", "polyhedron"):
        raise ValueError(f"[gravity] model: expected 'spherical_harmonics' or 'polyhedron', got {model!r}")
    file = gravity.get("file")
    if not file:
        raise ValueError(f"[gravity] file: missing; the {model} model reads its data from a file")
    path = Path(file)
    if not path.is_absolute() and base_dir is not None:
        path = Path(base_dir) / path
    if model == "spherical_harmonics":
        return SphericalHarmonics.from_file(path)
    return Polyhedron.from_file(path, mu=mu)

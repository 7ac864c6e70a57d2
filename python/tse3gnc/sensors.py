"""Sensor models of optical navigation near a small body (issue 15), each usable on its own with numpy
arrays batched over leading dimensions (docs/design.md, sensors).

- ``Shape``: the body's triangle mesh in its body-fixed frame B with a bounding-volume hierarchy, from an
  OBJ/PLY file (the polyhedron gravity's reader and checks) or the tessellated ellipsoid.
- ``LandmarkMap``: surface landmarks (id, position, outward normal in B), generated evenly over the shape
  from a seed or read from a text file; ``perturbed`` gives a copy with a map error.
- ``Camera``: pinhole pixels of the landmarks seen (inside the image, emission and incidence limits,
  occlusion by a ray cast), the prediction and its Jacobian on TSE(3).
- ``Altimeter``: range along the boresight to the first surface hit, no return beyond ``max_range``.
- ``StarTracker``: attitude with noise larger about the boresight; ``Gyro``: rate with white noise and a
  random-walk bias.

Poses are (R, r): R maps S to N, r in N; the body frame is R_NB = ``rotation_NB(spin_rate, t)``. Noise is
given as standard-normal draws, so the caller's random generator stays in charge. Jacobians are with respect
to the filter error xi = [Theta, rho, d_omega, d_v] of the retraction (g exp(xi_g^), V + xi_V).
"""

from __future__ import annotations

import math
import os
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ._core.sensors import Altimeter, Camera, Gyro, LandmarkMap, Shape, StarTracker

__all__ = [
    "ARCSEC",
    "VISIBILITY",
    "Altimeter",
    "Camera",
    "Gyro",
    "LandmarkMap",
    "Shape",
    "StarTracker",
    "rotation_NB",
    "shape_from_config",
]

ARCSEC = math.pi / (180.0 * 3600.0)  # one arcsecond [rad]
# Camera.image(...)["visibility"] codes, in the order the tests are applied.
VISIBILITY = ("visible", "emission", "incidence", "behind", "outside_image", "occluded")


def rotation_NB(spin_rate: float, t: ArrayLike) -> NDArray[np.float64]:
    """R_NB(t) = exp(spin_rate t e_z^) (B to N): t of shape (...) -> (..., 3, 3)."""
    th = float(spin_rate) * np.asarray(t, dtype=float)
    c, s = np.cos(th), np.sin(th)
    out = np.zeros(th.shape + (3, 3))
    out[..., 0, 0], out[..., 0, 1], out[..., 1, 0], out[..., 1, 1], out[..., 2, 2] = c, -s, s, c, 1.0
    return out


def shape_from_config(
    gravity: Mapping[str, Any],
    semi_axes_m: ArrayLike,
    base_dir: str | os.PathLike[str] | None = None,
    level: int = 4,
) -> Shape:
    """The shape for visibility and altimetry of a scenario: its ``[gravity]`` mesh file (``model =
    "polyhedron"``, a path relative to ``base_dir``), or else the ellipsoid ``semi_axes_m`` as an icosphere
    of 20 * 4**level faces."""
    if gravity.get("model") == "polyhedron" and gravity.get("file"):
        path = Path(gravity["file"])
        if not path.is_absolute() and base_dir is not None:
            path = Path(base_dir) / path
        return Shape.from_file(path)
    a, b, c = (float(x) for x in np.asarray(semi_axes_m, dtype=float).reshape(3))
    return Shape.ellipsoid(a, b, c, level)

"""Gravity fields of the small body and the gravity wrench on the extended spacecraft
(docs/design.md section 4).

Fields are expressed in the small-body frame B (x the longest axis, z the shortest) with U > 0 and
a = +grad U. Each takes one point (3,) or a batch (N, 3) (any leading shape) and returns (), (N,), (N, 3) or
(N, 3, 3); a point where the model is not valid (inside the reference sphere of a Degree2 field, inside the
ellipsoid of an ExactEllipsoid) raises ValueError saying so; ``inside(x)`` reports it without raising.

- ``PointMass(mu)``: U = mu/r.
- ``Degree2(mu, c20, c22, r_ref)``: the paper's Eq. 15-16, corrected:
  U = mu/r + mu R^2/r^3 [C20 (3z^2/r^2 - 1)/2 + 3 C22 (x^2 - y^2)/r^2] with dimensionless C20, C22
  (the paper prints them divided by R^2 in km^2);
  ``Degree2.from_ellipsoid(mu, a, b, c)`` and ``ellipsoid_coefficients(a, b, c)`` for a homogeneous ellipsoid.
- ``ExactEllipsoid(mu, a, b, c)``: the exact exterior field of a homogeneous ellipsoid (Carlson's R_F, R_D).
- ``rigid_body_wrench(field, R, r, m, J) -> (M_S, F_S)``: the corrected Eq. 17-18 force and the Hessian-form
  torque (Eq. 20 for a point mass, plus the C20/C22 torque the paper omits), in the spacecraft frame S, for R
  mapping S to B and r in B; batched over the leading dimensions of R and r.
- ``point_acceleration(field, r, spin_rate=0, t=0)``: the acceleration of a point at r in N at time t.

The higher-fidelity fields (``tse3gnc.gravity_hifi``: SphericalHarmonics, Polyhedron) work with
``rigid_body_wrench``, ``point_acceleration`` and ``tse3gnc.dynamics.propagate`` too.
"""

from __future__ import annotations

from ._core.dynamics import (
    Degree2,
    ExactEllipsoid,
    PointMass,
    ellipsoid_coefficients,
    point_acceleration,
    rigid_body_wrench,
)

# Higher-fidelity fields (issue 9), implemented in gravity_hifi, served from here too.
from .gravity_hifi import Polyhedron, SphericalHarmonics, SrpCannonball, SrpPlates  # noqa: E402

__all__ = [
    "Polyhedron",
    "SphericalHarmonics",
    "SrpCannonball",
    "SrpPlates",
    "Degree2",
    "ExactEllipsoid",
    "PointMass",
    "ellipsoid_coefficients",
    "point_acceleration",
    "rigid_body_wrench",
]

"""High-fidelity environment beyond the paper (issue 9): spherical harmonics of degree and order N, the exact
gravity of a homogeneous polyhedron (Werner & Scheeres 1997) and solar radiation pressure.

The gravity fields share the interface of the paper's fields (Eq. 15-16 corrected, DESIGN.md section 4):
``potential(x)``, ``acceleration(x)``, ``hessian(x)``, ``inside(x)`` with x of shape (3,) or (..., 3) in the
small-body frame B, U > 0 and a = +grad U; the Hessian gives the gravity-gradient torque (Eq. 20 generalised).
The SRP models return the wrench u = [M; F] in the spacecraft frame S (Eq. 11's ordering) for R (S to N) and
the sun direction in N.

All arguments are validated in C++; errors are ValueError/TypeError naming the argument.
"""

from __future__ import annotations

from ._core.dynamics import (
    AU,
    P_SUN_1AU,
    Polyhedron,
    SphericalHarmonics,
    SrpCannonball,
    SrpPlates,
)

__all__ = ["AU", "P_SUN_1AU", "Polyhedron", "SphericalHarmonics", "SrpCannonball", "SrpPlates"]

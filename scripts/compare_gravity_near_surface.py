"""Compare Bennu's gravity models near the surface, where the degree-2 field of the paper is least accurate
(docs/design.md section 4): the polyhedron of the ellipsoid's shape (1280 faces,
scenarios/data/bennu_ellipsoid_1280.obj) against the degree-2 field, and the degree-4 harmonics, on spheres
of radius 400-1000 m (600 m: the hover radius) about the body.

    PYTHONPATH=python python scripts/compare_gravity_near_surface.py

Prints, per radius, the largest and RMS relative acceleration difference over 2000 directions, and the largest
gravity-gradient (Hessian) difference, which drives the torque (Eq. 20 generalised). Then propagates one
uncontrolled orbit started at 600 m (circular speed, inclined 30 deg, the body spinning about z) in each field
and prints how far apart the trajectories end.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from scipy.integrate import solve_ivp

from tse3gnc import gravity_hifi as gh

SPIN = 2 * np.pi / (4.296 * 3600)  # rad/s about z (docs/design.md section 9)
DATA = Path(__file__).resolve().parents[1] / "scenarios" / "data"
MU, A = 5.2, 282.5
C20, C22 = -0.0279809, 0.0051688  # docs/design.md section 9 (the ellipsoid's own degree-2 coefficients)


def main() -> None:
    poly = gh.Polyhedron.from_file(DATA / "bennu_ellipsoid_1280.obj", mu=MU)
    Cm = np.zeros((3, 3))
    Cm[0, 0], Cm[2, 0], Cm[2, 2] = 1.0, C20, C22
    deg2 = gh.SphericalHarmonics(MU, A, Cm, np.zeros((3, 3)))  # equals Degree2 to round-off
    deg4 = gh.SphericalHarmonics.from_file(DATA / "bennu_ellipsoid_sh4.txt")
    rng = np.random.default_rng(0)
    d = rng.normal(size=(2000, 3))
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    print("radius_m  |a|_m/s2    deg2_max  deg2_rms  deg4_max  deg4_rms  H_deg2_max(rel)")
    for r in (400.0, 500.0, 600.0, 800.0, 1000.0):
        x = r * d
        ap = poly.acceleration(x)
        n = np.linalg.norm(ap, axis=1)
        e2 = np.linalg.norm(deg2.acceleration(x) - ap, axis=1) / n
        e4 = np.linalg.norm(deg4.acceleration(x) - ap, axis=1) / n
        Hp = poly.hessian(x)
        eh = np.linalg.norm(deg2.hessian(x) - Hp, axis=(1, 2)) / np.linalg.norm(Hp, axis=(1, 2))
        print(
            f"{r:8.0f}  {n.mean():.3e}  {e2.max():.2e}  {np.sqrt((e2**2).mean()):.2e}  "
            f"{e4.max():.2e}  {np.sqrt((e4**2).mean()):.2e}  {eh.max():.2e}"
        )

    r0 = 600.0
    v0 = np.sqrt(MU / r0)
    inc = np.radians(30.0)
    y0 = np.array([r0, 0, 0, 0, v0 * np.cos(inc), v0 * np.sin(inc)])
    period = 2 * np.pi * np.sqrt(r0**3 / MU)
    ends = {}
    for name, field in (("polyhedron", poly), ("degree2", deg2), ("degree4", deg4)):

        def rhs(t: float, y: np.ndarray, field=field) -> np.ndarray:
            c, s = np.cos(SPIN * t), np.sin(SPIN * t)
            R = np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])  # B to N
            return np.concatenate([y[3:], R @ field.acceleration(R.T @ y[:3])])

        sol = solve_ivp(rhs, (0, period), y0, method="DOP853", rtol=1e-11, atol=1e-9)
        ends[name] = sol.y[:3, -1]
    for name in ("degree2", "degree4"):
        print(
            f"one orbit at 600 m ({period / 3600:.2f} h): |r_{name} - r_polyhedron| = "
            f"{np.linalg.norm(ends[name] - ends['polyhedron']):.2f} m"
        )


if __name__ == "__main__":
    main()

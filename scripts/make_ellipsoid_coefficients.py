"""Write the exact degree-4 spherical-harmonic coefficients of a homogeneous triaxial ellipsoid.

Closed forms (unnormalized, R the reference radius = a), from the volume moments of the ellipsoid:
C20 = (2c^2 - a^2 - b^2)/(10 R^2), C22 = (a^2 - b^2)/(20 R^2),
C40 = 3 (3a^4 + 3b^4 + 8c^4 + 2a^2b^2 - 8a^2c^2 - 8b^2c^2)/(280 R^4),
C42 = (a^2 - b^2)(2c^2 - a^2 - b^2)/(280 R^4), C44 = (a^2 - b^2)^2/(2240 R^4); odd terms and S vanish.
Written fully normalized (4 pi) in the "n m Cnm Snm" format read by tse3gnc (header r_ref, mu, normalized).

    python scripts/make_ellipsoid_coefficients.py --out scenarios/data/bennu_ellipsoid_sh4.txt
"""

from __future__ import annotations

import argparse
from math import factorial, sqrt
from pathlib import Path


def coefficients(a: float, b: float, c: float, R: float) -> dict[tuple[int, int], float]:
    a2, b2, c2, R2 = a * a, b * b, c * c, R * R
    return {
        (0, 0): 1.0,
        (2, 0): (2 * c2 - a2 - b2) / (10 * R2),
        (2, 2): (a2 - b2) / (20 * R2),
        (4, 0): 3
        * (3 * a2**2 + 3 * b2**2 + 8 * c2**2 + 2 * a2 * b2 - 8 * a2 * c2 - 8 * b2 * c2)
        / (280 * R2**2),
        (4, 2): (a2 - b2) * (2 * c2 - a2 - b2) / (280 * R2**2),
        (4, 4): (a2 - b2) ** 2 / (2240 * R2**2),
    }


def normalization(n: int, m: int) -> float:
    """N_nm with C_nm = N_nm * Cbar_nm."""
    return sqrt((1 if m == 0 else 2) * (2 * n + 1) * factorial(n - m) / factorial(n + m))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--axes", type=float, nargs=3, default=[282.5, 267.5, 254.0], metavar=("A", "B", "C"))
    ap.add_argument(
        "--mu", type=float, default=5.2, help="GM [m^3/s^2] (docs/design.md section 9: Bennu 5.2)"
    )
    ap.add_argument("--out", type=Path, default=Path("scenarios/data/bennu_ellipsoid_sh4.txt"))
    args = ap.parse_args()
    a, b, c = args.axes
    C = coefficients(a, b, c, a)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    with args.out.open("w") as fh:
        fh.write(
            f"# homogeneous ellipsoid {a} {b} {c} m, exact coefficients to degree 4 ({Path(__file__).name})\n"
        )
        fh.write(f"r_ref {a!r}\nmu {args.mu!r}\nnormalized 1\n")
        for n in range(5):
            for m in range(n + 1):
                fh.write(f"{n} {m} {C.get((n, m), 0.0) / normalization(n, m):.17g} 0\n")
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()

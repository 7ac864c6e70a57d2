"""Write an icosphere-based triangle mesh of a triaxial ellipsoid (OBJ), for the polyhedron gravity field.

The icosahedron is subdivided `--level` times (20 * 4**level faces; level 3 = 1280 faces), its vertices
projected on the unit sphere and scaled to the semi-axes, so every vertex lies on the ellipsoid and the faces
are counter-clockwise seen from outside (outward normals). Defaults: Bennu's semi-axes 282.5, 267.5, 254.0 m
(docs/design.md section 9).

    python scripts/make_ellipsoid_mesh.py --out scenarios/data/bennu_ellipsoid_1280.obj
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np


def icosphere(level: int) -> tuple[np.ndarray, np.ndarray]:
    p = (1.0 + 5.0**0.5) / 2.0
    v = [(-1, p, 0), (1, p, 0), (-1, -p, 0), (1, -p, 0), (0, -1, p), (0, 1, p),
         (0, -1, -p), (0, 1, -p), (p, 0, -1), (p, 0, 1), (-p, 0, -1), (-p, 0, 1)]  # fmt: skip
    verts = [np.array(x, float) / np.linalg.norm(x) for x in v]
    faces = [(0, 11, 5), (0, 5, 1), (0, 1, 7), (0, 7, 10), (0, 10, 11), (1, 5, 9), (5, 11, 4),
             (11, 10, 2), (10, 7, 6), (7, 1, 8), (3, 9, 4), (3, 4, 2), (3, 2, 6), (3, 6, 8), (3, 8, 9),
             (4, 9, 5), (2, 4, 11), (6, 2, 10), (8, 6, 7), (9, 8, 1)]  # fmt: skip
    for _ in range(level):
        mid: dict[tuple[int, int], int] = {}

        def midpoint(i: int, j: int, mid: dict[tuple[int, int], int] = mid) -> int:
            key = (min(i, j), max(i, j))
            if key not in mid:
                m = verts[i] + verts[j]
                verts.append(m / np.linalg.norm(m))
                mid[key] = len(verts) - 1
            return mid[key]

        new = []
        for a, b, c in faces:
            ab, bc, ca = midpoint(a, b), midpoint(b, c), midpoint(c, a)
            new += [(a, ab, ca), (b, bc, ab), (c, ca, bc), (ab, bc, ca)]
        faces = new
    return np.array(verts), np.array(faces, dtype=np.int64)


def ellipsoid_mesh(a: float, b: float, c: float, level: int) -> tuple[np.ndarray, np.ndarray]:
    v, f = icosphere(level)
    return v * np.array([a, b, c]), f


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--axes", type=float, nargs=3, default=[282.5, 267.5, 254.0], metavar=("A", "B", "C"))
    ap.add_argument("--level", type=int, default=3, help="subdivisions (faces = 20 * 4**level)")
    ap.add_argument("--out", type=Path, default=Path("scenarios/data/bennu_ellipsoid_1280.obj"))
    args = ap.parse_args()
    v, f = ellipsoid_mesh(*args.axes, args.level)
    vol = np.einsum("ij,ij->i", v[f[:, 0]], np.cross(v[f[:, 1]], v[f[:, 2]])).sum() / 6.0
    assert vol > 0, "faces must be oriented outward"
    args.out.parent.mkdir(parents=True, exist_ok=True)
    with args.out.open("w") as fh:
        fh.write(
            f"# ellipsoid {args.axes[0]} {args.axes[1]} {args.axes[2]} m, icosphere level {args.level}, "
        )
        fh.write(
            f"{len(f)} faces, {len(v)} vertices, volume {vol:.6f} m^3 (written by {Path(__file__).name})\n"
        )
        for x in v:
            fh.write(f"v {x[0]:.12g} {x[1]:.12g} {x[2]:.12g}\n")
        for t in f + 1:
            fh.write(f"f {t[0]} {t[1]} {t[2]}\n")
    print(f"wrote {args.out}: {len(f)} faces, {len(v)} vertices, volume {vol:.1f} m^3")


if __name__ == "__main__":
    main()

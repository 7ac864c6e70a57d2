"""tse3gnc.gravity_hifi: spherical harmonics, polyhedron and SRP through the bindings (batching, file
readers, cross-model consistency, argument errors)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from tse3gnc import gravity_hifi as gh

DATA = Path(__file__).resolve().parents[2] / "scenarios" / "data"
MU, A, B, C = 5.2, 282.5, 267.5, 254.0
C20, C22 = -0.0279809, 0.0051688


def degree2_potential(x: np.ndarray) -> np.ndarray:
    """docs/design.md section 4, written out independently."""
    r = np.linalg.norm(x, axis=-1)
    z2, x2, y2 = x[..., 2] ** 2, x[..., 0] ** 2, x[..., 1] ** 2
    return MU / r + MU * A**2 / r**3 * (C20 * (3 * z2 / r**2 - 1) / 2 + 3 * C22 * (x2 - y2) / r**2)


def points(n: int, rmin: float, rmax: float, seed: int = 0) -> np.ndarray:
    rng = np.random.default_rng(seed)
    d = rng.normal(size=(n, 3))
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    return d * rng.uniform(rmin, rmax, size=(n, 1))


def fd_gradient(f, x: np.ndarray, h: float) -> np.ndarray:
    cols = []
    for i in range(3):
        e = np.zeros(3)
        e[i] = h
        cols.append((f(x + e) - f(x - e)) / (2 * h))
    return np.stack(cols, axis=-1)


def degree2_field(normalized: bool = False) -> gh.SphericalHarmonics:
    Cm = np.zeros((3, 3))
    Cm[0, 0], Cm[2, 0], Cm[2, 2] = 1.0, C20, C22
    if normalized:
        Cm[2, 0] /= np.sqrt(5.0)
        Cm[2, 2] /= np.sqrt(5.0 / 12.0)
    return gh.SphericalHarmonics(MU, A, Cm, np.zeros((3, 3)), normalized=normalized)


def test_harmonics_degree2_and_batching():
    sh = degree2_field()
    x = points(50, 1.1 * A, 5 * A)
    U = sh.potential(x)
    assert U.shape == (50,)
    np.testing.assert_allclose(U, degree2_potential(x), rtol=1e-14)
    assert isinstance(sh.potential(x[0]), float)
    a = sh.acceleration(x)
    np.testing.assert_allclose(a, fd_gradient(degree2_potential, x, 1e-3), rtol=1e-7, atol=1e-12)
    H = sh.hessian(x.reshape(5, 10, 3))
    assert H.shape == (5, 10, 3, 3)
    np.testing.assert_allclose(np.trace(H, axis1=-2, axis2=-1), 0, atol=1e-14 * np.abs(H).max())
    np.testing.assert_allclose(degree2_field(normalized=True).potential(x), U, rtol=1e-14)
    assert sh.inside([[10.0, 0, 0], [300.0, 0, 0]]).tolist() == [True, False]
    assert sh.degree == 2 and sh.mu == MU and sh.r_ref == A


def test_harmonics_file_and_polyhedron_agree():
    sh = gh.SphericalHarmonics.from_file(DATA / "bennu_ellipsoid_sh4.txt")
    assert sh.degree == 4
    poly = gh.Polyhedron.from_file(DATA / "bennu_ellipsoid_1280.obj", mu=MU)
    assert poly.num_faces == 1280 and poly.num_vertices == 642 and poly.num_edges == 1920
    np.testing.assert_allclose(poly.mu, MU, rtol=1e-14)
    assert np.linalg.norm(poly.center_of_mass) < 1e-9 * A
    x = points(20, 2.5 * A, 4 * A, seed=1)
    # Two independent models of one body: degree-4 truncation and the 1280-face mesh error (~1e-4).
    np.testing.assert_allclose(poly.potential(x), sh.potential(x), rtol=3e-4)
    np.testing.assert_allclose(
        poly.acceleration(x), sh.acceleration(x), rtol=2e-3, atol=1e-3 * MU / (4 * A) ** 2
    )
    # Density form gives the same field when the density matches.
    rho = MU / (6.6743e-11 * poly.volume)
    by_rho = gh.Polyhedron.from_file(str(DATA / "bennu_ellipsoid_1280.obj"), density=rho)
    np.testing.assert_allclose(by_rho.potential(x), poly.potential(x), rtol=1e-13)


def test_polyhedron_inside_laplacian_derivatives(tmp_path):
    v = np.array([[i & 4 and 1 or -1, i & 2 and 1 or -1, i & 1 and 1 or -1] for i in range(8)], float) * 50.0
    quads = [[4, 6, 7, 5], [0, 1, 3, 2], [2, 3, 7, 6], [0, 4, 5, 1], [1, 5, 7, 3], [0, 2, 6, 4]]
    f = np.array([t for q in quads for t in ([q[0], q[1], q[2]], [q[0], q[2], q[3]])])
    p = gh.Polyhedron(v, f, density=2000.0)
    assert p.volume == pytest.approx(1e6, rel=1e-14)
    x = np.array([[10.0, -20, 5], [80.0, 10, -30], [0, 0, 0], [-49.0, 30, 20]])
    assert p.inside(x).tolist() == [True, False, True, True]
    four_pi_g_rho = 4 * np.pi * p.G_rho
    np.testing.assert_allclose(p.laplacian(x), -four_pi_g_rho * p.inside(x), atol=1e-12 * four_pi_g_rho)
    H = p.hessian(x)
    np.testing.assert_allclose(np.trace(H, axis1=1, axis2=2), p.laplacian(x), atol=1e-12 * four_pi_g_rho)
    np.testing.assert_allclose(
        p.acceleration(x), fd_gradient(p.potential, x, 1e-2), atol=1e-9 * four_pi_g_rho * 50
    )
    np.testing.assert_allclose(H, fd_gradient(p.acceleration, x, 1e-2), atol=1e-7 * four_pi_g_rho)
    # PLY round trip.
    ply = tmp_path / "cube.ply"
    header = "ply|format ascii 1.0|element vertex 8|property double x|property double y|property double z"
    header += "|element face 12|property list uchar int vertex_indices|end_header"
    lines = header.split("|")
    lines += [" ".join(map(str, r)) for r in v] + ["3 " + " ".join(map(str, t)) for t in f]
    ply.write_text("\n".join(lines) + "\n")
    np.testing.assert_allclose(
        gh.Polyhedron.from_file(ply, density=2000.0).potential(x), p.potential(x), rtol=1e-15
    )


def test_mesh_and_argument_errors(tmp_path):
    rows = [ln.split() for ln in (DATA / "bennu_ellipsoid_1280.obj").read_text().splitlines()]
    verts = np.array([r[1:] for r in rows if r and r[0] == "v"], float)
    faces = np.array([r[1:] for r in rows if r and r[0] == "f"], int) - 1
    with pytest.raises(ValueError, match="not closed"):
        gh.Polyhedron(verts, faces[:-1], mu=MU)
    flipped = faces.copy()
    flipped[5] = flipped[5][::-1]
    with pytest.raises(ValueError, match="orientation"):
        gh.Polyhedron(verts, flipped, mu=MU)
    with pytest.raises(ValueError, match="inward"):
        gh.Polyhedron(verts, faces[:, ::-1], mu=MU)
    bad = faces.copy()
    bad[0, 0] = 10_000
    with pytest.raises(ValueError, match="faces: face 0"):
        gh.Polyhedron(verts, bad, mu=MU)
    with pytest.raises(ValueError, match="integer"):
        gh.Polyhedron(verts, faces + 0.5, mu=MU)
    with pytest.raises(ValueError, match="'vertices'"):
        gh.Polyhedron(verts[:, :2], faces, mu=MU)
    with pytest.raises(ValueError, match="'mu'"):
        gh.Polyhedron(verts, faces, mu=-1.0)
    with pytest.raises(ValueError, match="'density'"):
        gh.Polyhedron(verts, faces, density=0.0)
    with pytest.raises(ValueError, match="exactly one"):
        gh.Polyhedron(verts, faces, mu=1.0, density=1.0)
    with pytest.raises(FileNotFoundError):
        gh.Polyhedron.from_file(tmp_path / "none.obj", mu=1.0)
    with pytest.raises(ValueError, match="extension"):
        (tmp_path / "m.stl").write_text("solid\n")
        gh.Polyhedron.from_file(tmp_path / "m.stl", mu=1.0)
    sh = degree2_field()
    with pytest.raises(ValueError, match="'x'"):
        sh.potential(np.zeros((4, 2)))
    with pytest.raises(ValueError, match="'C'"):
        gh.SphericalHarmonics(MU, A, np.zeros((3, 2)), np.zeros((3, 3)))
    with pytest.raises(ValueError, match="'S'"):
        gh.SphericalHarmonics(MU, A, np.eye(3), np.zeros((4, 4)))
    with pytest.raises(ValueError, match="C\\[0,0\\]"):
        gh.SphericalHarmonics(MU, A, np.zeros((3, 3)), np.zeros((3, 3)))
    with pytest.raises(ValueError, match="'mu'"):
        gh.SphericalHarmonics(-1.0, A, np.eye(3), np.zeros((3, 3)))
    bad_file = tmp_path / "c.txt"
    bad_file.write_text("mu 1\nnormalized 0\n2 0 0.1 0\n")
    with pytest.raises(ValueError, match="r_ref"):
        gh.SphericalHarmonics.from_file(bad_file)


def test_srp_hand_cases():
    P = 4.56e-6
    cb = gh.SrpCannonball(area=4.0, cr=1.3)
    np.testing.assert_allclose(cb.wrench(np.eye(3), [0, 0, 1]), [0, 0, 0, 0, 0, -P * 1.3 * 4], atol=1e-25)
    np.testing.assert_allclose(cb.wrench(np.eye(3), [0, 0, 1], distance=2 * gh.AU)[5], -P * 1.3, rtol=1e-14)
    c = np.sqrt(0.5)
    plate = gh.SrpPlates([2.0], [[c, c, 0]], [[0, 1, 0]], specular=0.5, diffuse=0.3)
    u = plate.wrench(np.eye(3), [1, 0, 0])
    k = 0.5 * c + 0.1
    F = -P * 2 * c * (0.5 * np.array([1, 0, 0]) + 2 * k * np.array([c, c, 0]))
    np.testing.assert_allclose(u[3:], F, rtol=1e-14)
    np.testing.assert_allclose(u[:3], np.cross([0, 1, 0], F), rtol=1e-14, atol=1e-25)
    # Batched attitudes (turning about z) with a per-sample sun direction; symmetric box: no torque.
    th = np.linspace(0, np.pi, 7)
    R = np.zeros((7, 3, 3))
    R[:, 0, 0], R[:, 0, 1], R[:, 1, 0], R[:, 1, 1], R[:, 2, 2] = (
        np.cos(th),
        -np.sin(th),
        np.sin(th),
        np.cos(th),
        1,
    )
    sun = np.stack([np.cos(th), np.sin(th), np.zeros(7)], axis=1)  # the sun turns with the body
    box = gh.SrpPlates.box(1.0, 2.0, 3.0, specular=0.2, diffuse=0.3)
    w = box.wrench(R, sun)
    assert w.shape == (7, 6)
    np.testing.assert_allclose(w[:, :3], 0, atol=1e-20)
    np.testing.assert_allclose(w[:, 3:], w[0, 3:] * np.ones((7, 1)), rtol=1e-12, atol=1e-20)
    np.testing.assert_allclose(w[0, 3:], [-P * 6 * (1 + 0.2 + 2 * 0.3 / 3), 0, 0], rtol=1e-14, atol=1e-20)
    with pytest.raises(ValueError, match="'R'"):
        box.wrench(2 * np.eye(3), [1, 0, 0])
    with pytest.raises(ValueError, match="'sun_dir'"):
        box.wrench(R, np.ones((3, 3)))
    with pytest.raises(ValueError, match="must be 1"):
        gh.SrpPlates([1.0], [[1, 0, 0]], [[0, 0, 0]], specular=0.6, diffuse=0.6, absorbed=0.0)
    with pytest.raises(ValueError, match="'normals'"):
        gh.SrpPlates([1.0, 2.0], [[1, 0, 0]], [[0, 0, 0]])
    with pytest.raises(ValueError, match="'area'"):
        gh.SrpCannonball(area=0.0)


def test_field_from_scenario_gravity_table():
    poly = gh.field_from_config(
        {"model": "polyhedron", "file": "data/bennu_ellipsoid_1280.obj"}, MU, DATA.parent
    )
    assert isinstance(poly, gh.Polyhedron) and poly.mu == pytest.approx(MU, rel=1e-14)
    sh = gh.field_from_config(
        {"model": "spherical_harmonics", "file": str(DATA / "bennu_ellipsoid_sh4.txt")}, MU
    )
    assert isinstance(sh, gh.SphericalHarmonics) and sh.degree == 4
    with pytest.raises(ValueError, match="file"):
        gh.field_from_config({"model": "polyhedron"}, MU)

"""tse3gnc.gravity: the paper's fields (Eq. 15-16 corrected), the exact ellipsoid and the gravity wrench on
the extended spacecraft (Eq. 17-20 corrected), through the bindings: shapes, independent numpy/scipy
references, finite differences and argument errors."""

from __future__ import annotations

import pickle

import numpy as np
import pytest
from scipy.optimize import brentq
from scipy.special import elliprd, elliprf

from tse3gnc import gravity as g
from tse3gnc import lie

MU, A, B, C = 5.2, 282.5, 267.5, 254.0
C20, C22, RREF = -0.0279809, 0.0051688, 282.5  # docs/design.md section 9
M, JDIAG = 60.0, np.array([4.97, 6.16, 8.37])


def degree2_potential(x: np.ndarray) -> np.ndarray:
    """docs/design.md section 4, written out independently."""
    r = np.linalg.norm(x, axis=-1)
    x2, y2, z2 = x[..., 0] ** 2, x[..., 1] ** 2, x[..., 2] ** 2
    return MU / r + MU * RREF**2 / r**3 * (C20 * (3 * z2 / r**2 - 1) / 2 + 3 * C22 * (x2 - y2) / r**2)


def degree2_acceleration(x: np.ndarray) -> np.ndarray:
    """grad U of docs/design.md section 4 by hand: U2 = mu R^2 P(x)/r^5,
    P = C20 (3z^2 - r^2)/2 + 3 C22 (x^2 - y^2)."""
    r = np.linalg.norm(x, axis=-1, keepdims=True)
    P = C20 * (3 * x[..., 2:3] ** 2 - r**2) / 2 + 3 * C22 * (x[..., 0:1] ** 2 - x[..., 1:2] ** 2)
    dP = np.concatenate(
        [(6 * C22 - C20) * x[..., 0:1], (-6 * C22 - C20) * x[..., 1:2], 2 * C20 * x[..., 2:3]], -1
    )
    return -MU * x / r**3 + MU * RREF**2 * (dP / r**5 - 5 * P * x / r**7)


def ellipsoid_reference(x: np.ndarray) -> tuple[float, np.ndarray]:
    """MacMillan's exterior potential with scipy's Carlson integrals, lambda by bracketing (independent)."""
    ax2 = np.array([A, B, C]) ** 2
    lam = brentq(lambda s: np.sum(x**2 / (ax2 + s)) - 1, 0.0, float(x @ x), xtol=1e-14, rtol=1e-15)
    Ai = ax2 + lam
    D = np.array([elliprd(Ai[1], Ai[2], Ai[0]), elliprd(Ai[0], Ai[2], Ai[1]), elliprd(Ai[0], Ai[1], Ai[2])])
    U = 1.5 * MU * (elliprf(*Ai) - np.sum(x**2 * D) / 3)
    return U, -MU * x * D


def points(n: int, rmin: float, rmax: float, seed: int = 0) -> np.ndarray:
    rng = np.random.default_rng(seed)
    d = rng.normal(size=(n, 3))
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    return d * rng.uniform(rmin, rmax, size=(n, 1))


def fd_jacobian(f, x: np.ndarray, h: float) -> np.ndarray:
    return np.stack([(f(x + h * e) - f(x - h * e)) / (2 * h) for e in np.eye(3)], axis=-1)


FIELDS = {
    "point_mass": lambda: g.PointMass(MU),
    "degree2": lambda: g.Degree2(MU, C20, C22, RREF),
    "exact": lambda: g.ExactEllipsoid(MU, A, B, C),
}


@pytest.mark.parametrize("name", FIELDS)
def test_shapes_and_batching(name: str) -> None:
    f = FIELDS[name]()
    x = points(5, 400, 3000)
    assert isinstance(f.potential(x[0]), float)
    assert f.potential(x).shape == (5,)
    assert f.acceleration(x).shape == (5, 3) and f.acceleration(x[0]).shape == (3,)
    assert f.hessian(x).shape == (5, 3, 3) and f.hessian(x[0]).shape == (3, 3)
    assert f.inside(x).shape == (5,) and f.inside(x).dtype == bool and f.inside(x[0]) is False
    assert f.potential(x.reshape(5, 1, 3)).shape == (5, 1)
    for i in range(5):  # a batch is the same as one call per point
        assert f.potential(x[i]) == f.potential(x)[i]
        np.testing.assert_array_equal(f.hessian(x[i]), f.hessian(x)[i])


@pytest.mark.parametrize("name", FIELDS)
def test_derivatives_by_finite_differences(name: str) -> None:
    f = FIELDS[name]()
    for x in points(6, 400, 3000, seed=1):
        h = 1e-4 * np.linalg.norm(x)
        a = f.acceleration(x)
        np.testing.assert_allclose(a, fd_jacobian(f.potential, x, h), rtol=0, atol=1e-7 * np.linalg.norm(a))
        H = f.hessian(x)
        np.testing.assert_allclose(
            H, fd_jacobian(f.acceleration, x, h), rtol=0, atol=1e-7 * np.linalg.norm(H)
        )
        np.testing.assert_allclose(H, H.T, atol=1e-15 * np.linalg.norm(H))
        assert abs(np.trace(H)) < 1e-12 * np.linalg.norm(H)  # harmonic outside the mass


def test_degree2_against_the_formula() -> None:
    f = g.Degree2(MU, C20, C22, RREF)
    assert (f.mu, f.c20, f.c22, f.r_ref) == (MU, C20, C22, RREF)
    x = points(50, 300, 5000, seed=2)
    np.testing.assert_allclose(f.potential(x), degree2_potential(x), rtol=1e-14)
    np.testing.assert_allclose(f.acceleration(x), degree2_acceleration(x), rtol=1e-12, atol=1e-20)


def test_ellipsoid_coefficients() -> None:
    c20, c22, r_ref = g.ellipsoid_coefficients(A, B, C)
    assert r_ref == A
    assert c20 == pytest.approx(C20, abs=5e-8) and c22 == pytest.approx(C22, abs=5e-8)
    f = g.Degree2.from_ellipsoid(MU, A, B, C)
    assert (f.c20, f.c22, f.r_ref, f.mu) == (c20, c22, r_ref, MU)
    # (2c^2 - a^2 - b^2)/10 and (a^2 - b^2)/20 in units of R^2 (docs/design.md section 4), for another body.
    c20, c22, r_ref = g.ellipsoid_coefficients(3.0, 2.0, 1.0)
    assert c20 == pytest.approx((2 - 9 - 4) / 90) and c22 == pytest.approx(5 / 180) and r_ref == 3.0


def test_exact_ellipsoid_against_scipy_carlson() -> None:
    f = g.ExactEllipsoid(MU, A, B, C)
    assert (f.a, f.b, f.c, f.mu) == (A, B, C, MU)
    for x in np.vstack([points(8, 300, 3000, seed=3), [[283.0, 0, 0], [0, 0, 254.5]]]):
        U, a = ellipsoid_reference(x)
        assert f.potential(x) == pytest.approx(U, rel=1e-13)
        np.testing.assert_allclose(f.acceleration(x), a, rtol=0, atol=1e-13 * np.linalg.norm(a))


def test_exact_ellipsoid_limits() -> None:
    f = g.ExactEllipsoid(MU, A, B, C)
    u = np.array([0.3, -0.5, 0.8]) / np.linalg.norm([0.3, -0.5, 0.8])
    for r in (1e4, 1e5, 1e6):  # U -> mu/r, the departure O((a/r)^2)
        assert abs(f.potential(r * u) * r / MU - 1) < 0.05 * (A / r) ** 2
    sphere = g.ExactEllipsoid(MU, 300.0, 300.0, 300.0)  # a homogeneous sphere is a point mass outside
    x = points(5, 310, 2000, seed=4)
    np.testing.assert_allclose(sphere.acceleration(x), g.PointMass(MU).acceleration(x), rtol=1e-13)


def test_degree2_vs_exact_falls_as_inverse_fourth_power() -> None:
    exact, d2 = g.ExactEllipsoid(MU, A, B, C), g.Degree2.from_ellipsoid(MU, A, B, C)
    u = points(20, 1.0, 1.0, seed=5)

    def rel(r: float) -> np.ndarray:
        ae = exact.acceleration(r * u)
        return np.linalg.norm(d2.acceleration(r * u) - ae, axis=1) / np.linalg.norm(ae, axis=1)

    assert rel(1000.0).max() <= 1e-4
    slope = np.log(rel(4000.0) / rel(2000.0)) / np.log(2.0)
    np.testing.assert_allclose(slope, -4.0, atol=0.1)


def test_inside_raises_and_reports() -> None:
    d2, ee, pm = g.Degree2(MU, C20, C22, RREF), g.ExactEllipsoid(MU, A, B, C), g.PointMass(MU)
    assert d2.inside([282.0, 0, 0]) and not d2.inside([283.0, 0, 0])
    assert ee.inside([0, 0, 253.9]) and not ee.inside([0, 0, 254.1])
    assert not pm.inside([1.0, 0, 0])
    np.testing.assert_array_equal(ee.inside([[0, 0, 100.0], [0, 0, 300.0]]), [True, False])
    with pytest.raises(ValueError, match="inside the reference sphere"):
        d2.potential([100.0, 0, 0])
    with pytest.raises(ValueError, match=r"x\[1\].*inside the reference sphere"):
        d2.acceleration([[1000.0, 0, 0], [100.0, 0, 0]])
    with pytest.raises(ValueError, match="inside the ellipsoid"):
        ee.hessian([0, 0, 200.0])
    # Between the ellipsoid and the Brillouin sphere: exact is fine, the series is not.
    x = [0, 0, 260.0]
    assert np.isfinite(ee.potential(x))
    with pytest.raises(ValueError, match="inside the reference sphere"):
        d2.potential(x)


def test_bad_arguments() -> None:
    for bad in (0.0, -1.0, np.nan, np.inf):
        with pytest.raises(ValueError, match="'mu'"):
            g.PointMass(bad)
        with pytest.raises(ValueError, match="'mu'"):
            g.Degree2(bad, C20, C22, RREF)
    with pytest.raises(ValueError, match="'r_ref'"):
        g.Degree2(MU, C20, C22, 0.0)
    with pytest.raises(ValueError, match="'c20'"):
        g.Degree2(MU, np.nan, C22, RREF)
    with pytest.raises(ValueError, match="'b'"):
        g.ExactEllipsoid(MU, A, -1.0, C)
    with pytest.raises(ValueError, match="a >= b >= c"):
        g.Degree2.from_ellipsoid(MU, B, A, C)
    with pytest.raises(ValueError, match="a >= b >= c"):
        g.ellipsoid_coefficients(1.0, 2.0, 3.0)
    f = g.PointMass(MU)
    with pytest.raises(ValueError, match="'x'"):
        f.potential([1.0, 2.0])
    with pytest.raises(ValueError, match="'x'"):
        f.acceleration([1.0, np.nan, 2.0])
    with pytest.raises(TypeError, match="'x'"):
        f.hessian(["a", "b", "c"])


def test_read_only_attributes_and_pickle() -> None:
    f = g.Degree2(MU, C20, C22, RREF)
    with pytest.raises(AttributeError):
        f.c20 = 0.0  # type: ignore[misc]
    for field in (f, g.PointMass(MU), g.ExactEllipsoid(MU, A, B, C)):
        copy = pickle.loads(pickle.dumps(field))
        assert repr(copy) == repr(field)
        x = np.array([1000.0, 200.0, -300.0])
        np.testing.assert_array_equal(copy.acceleration(x), field.acceleration(x))


# ---- the wrench -----------------------------------------------------------------------------------------
def six_point_wrench(field, R: np.ndarray, r: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Brute force: six masses m/6 at +-d_k e_k (S) with int rho_k^2 dm = tr(J)/2 - J_kk, the same m and J."""
    d = np.sqrt(3 * (JDIAG.sum() / 2 - JDIAG) / M)
    rho = np.vstack([np.diag(d), -np.diag(d)])  # (6, 3) in S
    dF = (M / 6) * field.acceleration(r + rho @ R.T)  # (6, 3) in B
    F_S = R.T @ dF.sum(axis=0)
    M_S = np.cross(rho, dF @ R).sum(axis=0)
    return M_S, F_S


@pytest.mark.parametrize("name", FIELDS)
def test_wrench_against_six_point_masses(name: str) -> None:
    # The six masses have no odd moments, so the second-order model differs by the fourth moments:
    # ~(d/r)^2 ~ 1e-7 relative in the torque and ~(d/r)^4 in the force at r >= 1 km.
    f = FIELDS[name]()
    R = lie.so3_exp(np.array([0.4, -0.9, 0.3]))
    for r in points(6, 1000, 3000, seed=6):
        M_S, F_S = g.rigid_body_wrench(f, R, r, M, JDIAG)
        M_bf, F_bf = six_point_wrench(f, R, r)
        assert np.linalg.norm(F_S - F_bf) <= 1e-8 * np.linalg.norm(F_bf)
        assert np.linalg.norm(M_S - M_bf) <= 1e-5 * np.linalg.norm(M_bf)


def test_wrench_point_mass_is_eq20_and_batches() -> None:
    f = g.PointMass(MU)
    R = lie.so3_exp(points(4, 0.1, 3.0, seed=7))  # (4, 3, 3)
    r = points(4, 1000, 3000, seed=8)
    M_S, F_S = g.rigid_body_wrench(f, R, r, M, np.diag(JDIAG))
    assert M_S.shape == F_S.shape == (4, 3)
    s = np.einsum("nji,nj->ni", R, r)  # R^T r
    rn = np.linalg.norm(r, axis=1, keepdims=True)
    M20 = 3 * MU / rn**5 * np.cross(s, s * JDIAG)
    np.testing.assert_allclose(M_S, M20, rtol=1e-12)
    for i in range(4):  # batch = loop; broadcast of a single R or r
        Mi, Fi = g.rigid_body_wrench(f, R[i], r[i], M, JDIAG)
        np.testing.assert_array_equal(Mi, M_S[i])
        np.testing.assert_array_equal(Fi, F_S[i])
    M1, _ = g.rigid_body_wrench(f, R[0], r, M, JDIAG)
    assert M1.shape == (4, 3)
    np.testing.assert_array_equal(M1[2], g.rigid_body_wrench(f, R[0], r[2], M, JDIAG)[0])
    M2, _ = g.rigid_body_wrench(f, R, r[1], M, JDIAG)
    assert M2.shape == (4, 3)


def test_wrench_bad_arguments() -> None:
    f = g.Degree2(MU, C20, C22, RREF)
    R, r = np.eye(3), np.array([1000.0, 0, 0])
    with pytest.raises(ValueError, match="'R'.*rotation"):
        g.rigid_body_wrench(f, 2 * np.eye(3), r, M, JDIAG)
    with pytest.raises(ValueError, match=r"'R'\[1\].*rotation"):
        g.rigid_body_wrench(f, np.stack([np.eye(3), -np.eye(3)]), r, M, JDIAG)
    with pytest.raises(ValueError, match="'r'.*inside the reference sphere"):
        g.rigid_body_wrench(f, R, [100.0, 0, 0], M, JDIAG)
    with pytest.raises(ValueError, match="'m'"):
        g.rigid_body_wrench(f, R, r, 0.0, JDIAG)
    with pytest.raises(ValueError, match="'J'.*triangle"):
        g.rigid_body_wrench(f, R, r, M, [1.0, 2.0, 3.5])
    with pytest.raises(ValueError, match="'J'.*positive definite"):
        g.rigid_body_wrench(f, R, r, M, [1.0, -2.0, 3.0])
    with pytest.raises(ValueError, match="'J'.*symmetric"):
        g.rigid_body_wrench(f, R, r, M, [[5.0, 1.0, 0], [0, 6.0, 0], [0, 0, 8.0]])
    with pytest.raises(ValueError, match="same leading shape"):
        g.rigid_body_wrench(f, np.stack([R, R]), np.stack([r, r, r]), M, JDIAG)
    with pytest.raises(TypeError, match="'field'"):
        g.rigid_body_wrench("bennu", R, r, M, JDIAG)


def test_point_acceleration_in_the_spinning_frame() -> None:
    f = g.Degree2(MU, C20, C22, RREF)
    spin, t = 2 * np.pi / (4.296 * 3600), 1234.5
    r = points(3, 1000, 2000, seed=9)
    R_NB = lie.so3_exp(np.array([0, 0, spin * t]))
    np.testing.assert_allclose(
        g.point_acceleration(f, r, spin, t), f.acceleration(r @ R_NB) @ R_NB.T, rtol=1e-14
    )
    np.testing.assert_array_equal(g.point_acceleration(f, r), f.acceleration(r))


def test_hifi_spherical_harmonics_agree_with_degree2() -> None:
    gh = pytest.importorskip("tse3gnc.gravity_hifi")
    Cnm, Snm = np.zeros((3, 3)), np.zeros((3, 3))
    Cnm[0, 0], Cnm[2, 0], Cnm[2, 2] = 1.0, C20, C22
    sh = gh.SphericalHarmonics(MU, RREF, Cnm, Snm, normalized=False)
    d2 = g.Degree2(MU, C20, C22, RREF)
    R, r = lie.so3_exp(np.array([0.2, 0.1, -0.4])), np.array([900.0, -400.0, 300.0])
    M1, F1 = g.rigid_body_wrench(sh, R, r, M, JDIAG)
    M2, F2 = g.rigid_body_wrench(d2, R, r, M, JDIAG)
    np.testing.assert_allclose(M1, M2, rtol=1e-10)
    # SphericalHarmonics provides no coupling_gradient, so its force lacks the -1/2 grad tr(H_nc J_B) term
    # (~4e-9 of the force at 1 km): the same field, otherwise.
    np.testing.assert_allclose(F1, F2, rtol=1e-8)
    assert np.linalg.norm(sh.acceleration(r) - d2.acceleration(r)) < 1e-14 * np.linalg.norm(
        d2.acceleration(r)
    )

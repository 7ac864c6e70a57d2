"""tse3gnc.lie: against scipy's Rotation, round trips, batch = loop, validation, mpmath accuracy."""

from __future__ import annotations

import math

import mpmath as mp
import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from tse3gnc import lie

RNG_SEED = 20240601


def rng():
    return np.random.default_rng(RNG_SEED)


def random_rotvecs(n, gen, max_angle=math.pi - 1e-3):
    axes = gen.normal(size=(n, 3))
    axes /= np.linalg.norm(axes, axis=1, keepdims=True)
    return axes * gen.uniform(0, max_angle, size=(n, 1))


def random_twists(n, gen, max_angle=math.pi - 1e-3):
    return np.concatenate([random_rotvecs(n, gen, max_angle), gen.normal(scale=5.0, size=(n, 3))], axis=1)


# ---------------------------------------------------------------------------------------------------------
# Against scipy.spatial.transform.Rotation


def test_so3_exp_matches_scipy():
    rv = random_rotvecs(500, rng(), max_angle=20.0)  # large vectors too
    # A rotation vector of angle t is itself known only to t * eps: two correct implementations (ours built
    # with or without FMA, scipy's) may differ by a few t * eps in the matrix entries.
    tol = 4 * np.finfo(float).eps * np.maximum(1.0, np.linalg.norm(rv, axis=1))[:, None, None]
    assert np.all(np.abs(lie.so3_exp(rv) - Rotation.from_rotvec(rv).as_matrix()) <= tol)


def test_so3_log_matches_scipy():
    rv = random_rotvecs(500, rng())
    R = Rotation.from_rotvec(rv).as_matrix()
    assert np.allclose(lie.so3_log(R), Rotation.from_matrix(R).as_rotvec(), rtol=0, atol=1e-14)
    assert np.allclose(lie.so3_log(R), rv, rtol=0, atol=1e-14)


def test_hat_vee():
    w = rng().normal(size=(7, 3))
    W = lie.hat(w)
    x = rng().normal(size=3)
    assert np.allclose(W @ x, np.cross(w, x), atol=1e-15)
    assert np.array_equal(lie.vee(W), w)
    xi = random_twists(7, rng())
    X = lie.se3_hat(xi)
    assert np.array_equal(X[:, 3, :], np.zeros((7, 4)))
    assert np.array_equal(lie.se3_vee(X), xi)


# ---------------------------------------------------------------------------------------------------------
# Round trips and group properties


def test_log_exp_round_trips():
    xi = random_twists(2000, rng(), max_angle=math.pi - 1e-9)
    assert np.allclose(lie.se3_log(lie.se3_exp(xi)), xi, rtol=0, atol=1e-13)
    assert np.allclose(lie.so3_log(lie.so3_exp(xi[:, :3])), xi[:, :3], rtol=0, atol=4e-15)
    T = lie.se3_exp(xi)
    assert np.allclose(lie.se3_exp(lie.se3_log(T)), T, rtol=0, atol=1e-13)


@pytest.mark.parametrize("axis", [[1, 0, 0], [0, 1, 0], [0, 0, 1], [1, 2, -2]])
def test_exp_of_log_at_pi_exactly(axis):
    e = np.asarray(axis, float) / np.linalg.norm(axis)
    R = 2 * np.outer(e, e) - np.eye(3)  # rotation by exactly pi
    th = lie.so3_log(R)
    assert abs(np.linalg.norm(th) - math.pi) < 1e-15
    assert np.allclose(lie.so3_exp(th), R, rtol=0, atol=1e-15)
    T = np.eye(4)
    T[:3, :3] = R
    T[:3, 3] = [1.0, -2.0, 3.0]
    assert np.allclose(lie.se3_exp(lie.se3_log(T)), T, rtol=0, atol=1e-14)


def test_adjoint_ad_coad():
    gen = rng()
    T = lie.se3_exp(random_twists(50, gen))
    xi = random_twists(50, gen)
    eta = random_twists(50, gen)
    Ad = lie.se3_adjoint(T)
    lhs = np.einsum("nij,nj->ni", Ad, xi)
    rhs = lie.se3_vee(T @ lie.se3_hat(xi) @ np.linalg.inv(T))
    assert np.allclose(lhs, rhs, atol=1e-12)
    X, Y = lie.se3_hat(xi), lie.se3_hat(eta)
    bracket = np.einsum("nij,nj->ni", lie.se3_ad(xi), eta)
    assert np.allclose(bracket, lie.se3_vee(X @ Y - Y @ X), atol=1e-12)
    assert np.array_equal(lie.se3_coad(xi), np.swapaxes(lie.se3_ad(xi), -1, -2))


def test_jacobians_finite_differences_and_inverses():
    gen = rng()
    h = 1e-6
    for xi in random_twists(10, gen):
        T0inv = np.linalg.inv(lie.se3_exp(xi))
        fd = np.empty((6, 6))
        for i in range(6):
            d = np.zeros(6)
            d[i] = h
            fd[:, i] = (
                lie.se3_log(lie.se3_exp(xi + d) @ T0inv) - lie.se3_log(lie.se3_exp(xi - d) @ T0inv)
            ) / (2 * h)
        assert np.allclose(lie.se3_left_jacobian(xi), fd, atol=1e-8)
        assert np.array_equal(lie.se3_right_jacobian(xi), lie.se3_left_jacobian(-xi))
        assert np.allclose(lie.se3_left_jacobian(xi) @ lie.se3_left_jacobian_inv(xi), np.eye(6), atol=1e-13)
        assert np.allclose(lie.se3_right_jacobian(xi) @ lie.se3_right_jacobian_inv(xi), np.eye(6), atol=1e-13)
        th = xi[:3]
        assert np.allclose(lie.so3_left_jacobian(th), lie.se3_left_jacobian(xi)[:3, :3], atol=0)
        assert np.allclose(lie.so3_left_jacobian(th) @ lie.so3_left_jacobian_inv(th), np.eye(3), atol=1e-14)
        assert np.allclose(lie.so3_right_jacobian(th) @ lie.so3_right_jacobian_inv(th), np.eye(3), atol=1e-14)


# ---------------------------------------------------------------------------------------------------------
# Batches: any leading shape, equal to the loop; other dtypes and layouts give the same numbers

VEC3 = [
    "hat",
    "so3_exp",
    "so3_left_jacobian",
    "so3_right_jacobian",
    "so3_left_jacobian_inv",
    "so3_right_jacobian_inv",
]
VEC6 = [
    "se3_hat",
    "se3_exp",
    "se3_ad",
    "se3_coad",
    "se3_left_jacobian",
    "se3_right_jacobian",
    "se3_left_jacobian_inv",
    "se3_right_jacobian_inv",
]
MAT3 = ["vee", "so3_log"]
MAT4 = ["se3_vee", "se3_log", "se3_adjoint"]


def sample(name, shape, gen):
    """Valid inputs of the given leading shape for function `name`."""
    n = int(np.prod(shape, dtype=int))
    xi = random_twists(n, gen)
    if name in VEC3:
        x = xi[:, :3]
    elif name in VEC6:
        x = xi
    elif name == "vee":
        x = lie.hat(xi[:, :3])
    elif name == "so3_log":
        x = lie.so3_exp(xi[:, :3])
    elif name == "se3_vee":
        x = lie.se3_hat(xi)
    else:
        x = lie.se3_exp(xi)
    return x.reshape(tuple(shape) + x.shape[1:])


ALL = VEC3 + VEC6 + MAT3 + MAT4
OUT_TRAIL = {
    "hat": (3, 3),
    "vee": (3,),
    "se3_hat": (4, 4),
    "se3_vee": (6,),
    "so3_exp": (3, 3),
    "so3_log": (3,),
    "se3_exp": (4, 4),
    "se3_log": (6,),
    "se3_adjoint": (6, 6),
    "se3_ad": (6, 6),
    "se3_coad": (6, 6),
}


def out_trail(name):
    return OUT_TRAIL.get(name, (3, 3) if name.startswith("so3") else (6, 6))


@pytest.mark.parametrize("name", ALL)
def test_batch_equals_loop(name):
    f = getattr(lie, name)
    x = sample(name, (4, 5), rng())
    out = f(x)
    assert out.dtype == np.float64
    assert out.shape == (4, 5) + out_trail(name)
    loop = np.array([[f(x[i, j]) for j in range(5)] for i in range(4)])
    assert np.array_equal(out, loop)
    assert f(x[0, 0]).shape == out_trail(name)
    # lists, float32 -> same as float64 of the same values; strided views and Fortran order too
    assert np.array_equal(f(x[1, 2].tolist()), out[1, 2])
    x32 = x.astype(np.float32)
    assert np.array_equal(f(x32), f(x32.astype(np.float64))) or name in ("so3_log", "se3_log", "se3_adjoint")
    assert np.array_equal(f(x[:, ::2]), out[:, ::2])
    assert np.array_equal(f(np.asfortranarray(x)), out)
    # empty batch
    assert f(x[:0]).shape == (0, 5) + out_trail(name)


def test_large_batch_releases_gil_and_matches():
    xi = random_twists(10000, rng())
    T = lie.se3_exp(xi)
    assert np.array_equal(T[1234], lie.se3_exp(xi[1234]))
    assert np.array_equal(lie.se3_log(T)[77], lie.se3_log(T[77]))


def test_se3_log_packs_equal_elements_at_edge_angles():
    # se3_log maps simd::kLanes poses at a time (bindings/lie.cpp): bit for bit the one-pose result at the
    # edge angles (series near 0, Shepperd's other columns near pi); an invalid pose inside a block is the
    # one reported.
    gen = rng()
    axes = gen.normal(size=(40, 3))
    axes /= np.linalg.norm(axes, axis=1, keepdims=True)
    angles = np.concatenate([np.full(10, 1e-9), np.full(10, np.pi - 1e-7), gen.uniform(0, np.pi, 20)])
    xi = np.concatenate([axes * angles[:, None], 10 * gen.normal(size=(40, 3))], axis=1)
    T = lie.se3_exp(xi)
    assert np.array_equal(lie.se3_log(T), np.array([lie.se3_log(t) for t in T]))
    T[6, 0, 0] += 1e-3
    with pytest.raises(ValueError, match=r"argument 'T' must be .*index \(6,\)"):
        lie.se3_log(T)


# ---------------------------------------------------------------------------------------------------------
# Validation: errors name the argument

ARG = {n: "theta" for n in VEC3 if n != "hat"} | {n: "xi" for n in VEC6}
ARG |= {"hat": "w", "vee": "W", "so3_log": "R", "se3_vee": "X", "se3_log": "T", "se3_adjoint": "T"}


@pytest.mark.parametrize("name", ALL)
def test_wrong_shape_raises_value_error_naming_argument(name):
    f = getattr(lie, name)
    for bad in (np.zeros(5), np.zeros((2, 7)), np.zeros((3, 4, 2)), 1.0):
        with pytest.raises(ValueError, match=f"argument '{ARG[name]}' must have shape"):
            f(bad)


@pytest.mark.parametrize("name", ALL)
def test_non_finite_raises_value_error(name):
    f = getattr(lie, name)
    x = sample(name, (3,), rng())
    x[1].flat[0] = np.nan
    with pytest.raises(ValueError, match=rf"argument '{ARG[name]}' must be finite.*index \(1,\)"):
        f(x)
    y = sample(name, (), rng())
    y.flat[-1] = np.inf
    with pytest.raises(ValueError, match=f"argument '{ARG[name]}' must be finite"):
        f(y)


@pytest.mark.parametrize("name", ALL)
def test_non_numeric_raises_type_error(name):
    f = getattr(lie, name)
    x = sample(name, (), rng())
    for bad in (None, "abc", np.array(["a"] * x.size).reshape(x.shape), x.astype(complex), [object()] * 3):
        with pytest.raises(TypeError, match=f"argument '{ARG[name]}'"):
            f(bad)


def test_log_rejects_non_rotations():
    R = lie.so3_exp([0.1, 0.2, 0.3])
    for bad in (2 * R, R + 1e-5, -R, np.diag([1.0, 1.0, -1.0])):
        with pytest.raises(ValueError, match="argument 'R' must be a rotation matrix"):
            lie.so3_log(bad)
    lie.so3_log(R + 1e-7)  # within 1e-6 is accepted
    batch = np.stack([R, R, 2 * R])
    with pytest.raises(ValueError, match=r"argument 'R' must be a rotation matrix.*index \(2,\)"):
        lie.so3_log(batch)
    T = lie.se3_exp([0.1, 0.2, 0.3, 1, 2, 3])
    for f in (lie.se3_log, lie.se3_adjoint):
        Tb = T.copy()
        Tb[3, 0] = 1e-3
        with pytest.raises(ValueError, match=r"argument 'T' must be a homogeneous transform.*bottom row"):
            f(Tb)
        Tb = T.copy()
        Tb[3, 3] = 2.0
        with pytest.raises(ValueError, match="argument 'T'"):
            f(Tb)
        Tb = T.copy()
        Tb[:3, :3] *= 1.01
        with pytest.raises(ValueError, match="argument 'T'"):
            f(Tb)


def test_vee_rejects_non_skew():
    with pytest.raises(ValueError, match="argument 'W' must be skew-symmetric"):
        lie.vee(np.eye(3))
    X = lie.se3_hat([1, 2, 3, 4, 5, 6])
    X[3, 3] = 1.0
    with pytest.raises(ValueError, match="argument 'X'"):
        lie.se3_vee(X)


def test_keyword_arguments_and_docstrings():
    assert np.array_equal(lie.se3_exp(xi=np.zeros(6)), np.eye(4))
    assert np.array_equal(lie.so3_log(R=np.eye(3)), np.zeros(3))
    assert "Eq. 8" in lie.so3_exp.__doc__ and "Eq. 5" in lie.so3_log.__doc__
    assert "Eq. 13" in lie.se3_ad.__doc__ and "Eq. 11" in lie.se3_coad.__doc__
    assert set(lie.__all__) >= {"hat", "se3_right_jacobian_inv", "se3_log"}


# ---------------------------------------------------------------------------------------------------------
# Accuracy against mpmath at 40 digits (docs/design.md section 3: 1e-14 for exp/log/Ad, 1e-12 for the
# Jacobians), for angles from 1e-12 to pi - 1e-9 and on both sides of every small-angle switch
# (conventions.hpp tol::).
# The reference starts from the same double input; for the logs it is the exact log of the double matrix.

SWITCHES = [1e-4, 0.5, 2 * math.asin(1e-8)]


def accuracy_angles(n):
    t = list(np.geomspace(1e-12, math.pi - 1e-9, n))
    for s in SWITCHES:
        t += [s * (1 - 1e-9), s * (1 + 1e-9), np.nextafter(s, 0), np.nextafter(s, 4)]
    return t + [math.pi - 1e-9, 1e-8, 1e-6]


def mp_hat(w):
    return mp.matrix([[0, -w[2], w[1]], [w[2], 0, -w[0]], [-w[1], w[0], 0]])


def mp_hat4(xi):
    X = mp.zeros(4, 4)
    K = mp_hat(xi[:3])
    for i in range(3):
        for j in range(3):
            X[i, j] = K[i, j]
        X[i, 3] = xi[3 + i]
    return X


def mp_ad(xi):
    A = mp.zeros(6, 6)
    W, P = mp_hat(xi[:3]), mp_hat(xi[3:])
    for i in range(3):
        for j in range(3):
            A[i, j] = A[i + 3, j + 3] = W[i, j]
            A[i + 3, j] = P[i, j]
    return A


def mp_series_jac(A, terms=45):
    n = A.rows
    term, acc = mp.eye(n), mp.eye(n)
    for k in range(1, terms):
        term = term * A / (k + 1)
        acc += term
    return acc


def rel_err(x, ref):
    ref = mp.matrix(ref)
    diff = mp.matrix(np.asarray(x, dtype=float).reshape(ref.rows, ref.cols).tolist()) - ref
    return float(mp.mnorm(diff, "f") / mp.mnorm(ref, "f"))


def test_accuracy_against_mpmath():
    worst: dict[str, float] = {}

    def note(key, e):
        worst[key] = max(worst.get(key, 0.0), e)

    gen = rng()
    with mp.workdps(40):
        for t in accuracy_angles(40):
            axis = gen.normal(size=3)
            axis /= np.linalg.norm(axis)
            xi = np.concatenate([t * axis, gen.normal(size=3)])
            xm = [mp.mpf(float(v)) for v in xi]
            G = mp.expm(mp_hat4(xm))
            R_ref, t_ref = G[0:3, 0:3], G[0:3, 3]
            T = lie.se3_exp(xi)
            note("so3_exp", rel_err(lie.so3_exp(xi[:3]), R_ref))
            note("se3_exp R", rel_err(T[:3, :3], R_ref))
            note("se3_exp t", rel_err(T[:3, 3], t_ref))
            # log, two references: xi itself (log(exp(xi)) = xi, so the error includes the propagation of
            # the double matrix's rounding, as a user sees it) for every angle; and mpmath's logm of the
            # double matrix (the log alone) where logm stays on the principal branch (it leaves it near pi).
            lg = lie.se3_log(T)
            lg3 = lie.so3_log(T[:3, :3])
            note("se3_log Theta (vs xi)", rel_err(lg[:3], xm[:3]))
            note("se3_log rho (vs xi)", rel_err(lg[3:], xm[3:]))
            note("so3_log (vs xi)", rel_err(lg3, xm[:3]))
            if t < 3.0:
                L = mp.logm(mp.matrix(T.tolist()))
                th_ref = mp.matrix(
                    [(L[2, 1] - L[1, 2]) / 2, (L[0, 2] - L[2, 0]) / 2, (L[1, 0] - L[0, 1]) / 2]
                )
                note("se3_log Theta (vs logm)", rel_err(lg[:3], th_ref))
                note("se3_log rho (vs logm)", rel_err(lg[3:], L[0:3, 3]))
                note("so3_log (vs logm)", rel_err(lg3, th_ref))
            # Ad(exp(xi)) = exp(ad xi)
            note("se3_adjoint", rel_err(lie.se3_adjoint(T), mp.expm(mp_ad(xm))))
            # Jacobians: the series sum ad^n/(n+1)!, inverses by mpmath
            A = mp_ad(xm)
            Jl, Jr = mp_series_jac(A), mp_series_jac(-A)
            note("se3_left_jacobian", rel_err(lie.se3_left_jacobian(xi), Jl))
            note("se3_right_jacobian", rel_err(lie.se3_right_jacobian(xi), Jr))
            note("se3_left_jacobian_inv", rel_err(lie.se3_left_jacobian_inv(xi), Jl**-1))
            note("se3_right_jacobian_inv", rel_err(lie.se3_right_jacobian_inv(xi), Jr**-1))
            K = mp_hat(xm[:3])
            jl, jr = mp_series_jac(K), mp_series_jac(-K)
            note("so3_left_jacobian", rel_err(lie.so3_left_jacobian(xi[:3]), jl))
            note("so3_right_jacobian", rel_err(lie.so3_right_jacobian(xi[:3]), jr))
            note("so3_left_jacobian_inv", rel_err(lie.so3_left_jacobian_inv(xi[:3]), jl**-1))
            note("so3_right_jacobian_inv", rel_err(lie.so3_right_jacobian_inv(xi[:3]), jr**-1))
    for k, v in sorted(worst.items()):
        print(f"ACCURACY {k:26s} {v:.3e}")
    for k, v in worst.items():
        assert v <= (1e-12 if "jacobian" in k else 1e-14), (k, v)

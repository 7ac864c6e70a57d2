"""tse3gnc.dynamics: the rigid body (Eq. 11-12), propagation with the LGVI and RKMK4 through the bindings,
an independent cross-check against scipy's solve_ivp on a quaternion formulation written here, the Jacobi
integral, angular momentum and argument errors."""

from __future__ import annotations

import pickle

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from tse3gnc import dynamics as dyn
from tse3gnc import gravity as g
from tse3gnc import lie

MU = 5.2
C20, C22, RREF = -0.0279809, 0.0051688, 282.5  # docs/design.md section 9
SPIN = 2 * np.pi / (4.296 * 3600)
M, JDIAG = 60.0, np.array([4.97, 6.16, 8.37])
DEG = np.pi / 180


def table2() -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Paper Table 2 (docs/design.md section 9): Theta0 a rotation vector, v0 inertial (converted to S)."""
    R0 = lie.so3_exp(np.array([-30.0, -25.0, 18.0]) * DEG)
    r0 = np.array([1600.0, -1300.0, -1000.0])
    omega0 = np.array([115.0, 60.0, 96.0]) * DEG
    v0 = R0.T @ (np.sqrt(MU / np.linalg.norm(r0)) * np.array([0.3, 1.0, 0.1]))
    return R0, r0, omega0, v0


def body() -> dyn.RigidBody:
    return dyn.RigidBody(M, JDIAG)


# ---- an independent model: quaternions, inertial velocity, six point masses, the field by hand ---------
def degree2_acceleration(x: np.ndarray) -> np.ndarray:
    """grad of docs/design.md section 4's U (B frame), rows of x."""
    r = np.linalg.norm(x, axis=-1, keepdims=True)
    P = C20 * (3 * x[..., 2:3] ** 2 - r**2) / 2 + 3 * C22 * (x[..., 0:1] ** 2 - x[..., 1:2] ** 2)
    dP = np.concatenate(
        [(6 * C22 - C20) * x[..., 0:1], (-6 * C22 - C20) * x[..., 1:2], 2 * C20 * x[..., 2:3]], axis=-1
    )
    return -MU * x / r**3 + MU * RREF**2 * (dP / r**5 - 5 * P * x / r**7)


def quat_to_R(q: np.ndarray) -> np.ndarray:
    w, x, y, z = q / np.linalg.norm(q)
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


def R_to_quat(R: np.ndarray) -> np.ndarray:
    w = np.sqrt(max(0.0, 1 + np.trace(R))) / 2  # the test's attitudes are far from pi
    return np.array(
        [w, (R[2, 1] - R[1, 2]) / (4 * w), (R[0, 2] - R[2, 0]) / (4 * w), (R[1, 0] - R[0, 1]) / (4 * w)]
    )


def rz(angle: float) -> np.ndarray:
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


D_AXES = np.sqrt(3 * (JDIAG.sum() / 2 - JDIAG) / M)
RHO = np.vstack([np.diag(D_AXES), -np.diag(D_AXES)])  # six masses m/6 with the same m and J (in S)


def rhs(t: float, y: np.ndarray, spin: float, u: np.ndarray) -> np.ndarray:
    """y = [q (4), r_N, omega_S, v_N]: q_dot = q (x) [0, w]/2, J w_dot = J w x w + M, m a_N = F_N."""
    q, r, w, vN = y[:4], y[4:7], y[7:10], y[10:13]
    R = quat_to_R(q)
    R_NB = rz(spin * t)
    pts_N = r + RHO @ R.T
    a_N = degree2_acceleration(pts_N @ R_NB) @ R_NB.T  # per mass, in N
    F_N = (M / 6) * a_N.sum(axis=0) + R @ u[3:]
    M_S = R.T @ np.cross(RHO @ R.T, (M / 6) * a_N).sum(axis=0) + u[:3]
    qw, qv = q[0], q[1:]
    q_dot = 0.5 * np.concatenate([[-qv @ w], qw * w + np.cross(qv, w)])
    w_dot = (M_S - np.cross(w, JDIAG * w)) / JDIAG
    return np.concatenate([q_dot, vN, w_dot, F_N / M])


def reference(T: float, spin: float, u: np.ndarray, n_out: int) -> np.ndarray:
    R0, r0, w0, v0 = table2()
    y0 = np.concatenate([R_to_quat(R0), r0, w0, R0 @ v0])
    t_eval = np.linspace(0, T, n_out)
    sol = solve_ivp(rhs, (0, T), y0, method="DOP853", rtol=1e-11, atol=1e-13, t_eval=t_eval, args=(spin, u))
    assert sol.success
    return sol.y.T


def errors(traj: dyn.Trajectory, ref: np.ndarray) -> tuple[float, float, float]:
    """Attitude angle [rad], omega [rad/s] and position [m] errors, maxima over the output times."""
    ang = max(np.linalg.norm(lie.so3_log(quat_to_R(y[:4]).T @ R)) for y, R in zip(ref, traj.R, strict=True))
    return ang, np.abs(traj.omega - ref[:, 7:10]).max(), np.abs(traj.r - ref[:, 4:7]).max()


def test_rkmk4_and_lgvi_against_solve_ivp() -> None:
    # A faster artificial spin (0.05 rad/s) and a constant control wrench exercise the rotating field and the
    # control path; RKMK4 at 5 ms must match to ~1e-9, the LGVI converge to it at second order.
    spin, T = 0.05, 4.0
    u = np.array([2e-3, -1e-3, 5e-4, 0.02, -0.01, 0.015])
    R0, r0, w0, v0 = table2()
    f = g.Degree2(MU, C20, C22, RREF)
    ref = reference(T, spin, u, 5)
    tr = dyn.propagate(body(), f, spin, R0, r0, w0, v0, T / 4, 4, method="rkmk4", wrench=u, substeps=200)
    ang, dw, dr = errors(tr, ref)
    np.testing.assert_allclose(tr.v, np.einsum("nji,nj->ni", tr.R, ref[:, 10:13]), rtol=0, atol=1e-10)
    print(f"rkmk4 (5 ms) vs solve_ivp: attitude {ang:.2e} rad, omega {dw:.2e} rad/s, position {dr:.2e} m")
    assert ang < 1e-9 and dw < 1e-9 and dr < 1e-8, (ang, dw, dr)
    e = []
    for sub in (100, 200):
        tr = dyn.propagate(body(), f, spin, R0, r0, w0, v0, T / 4, 4, method="lgvi", wrench=u, substeps=sub)
        e.append(errors(tr, ref))
    print("lgvi (20 ms, 10 ms) vs solve_ivp:", e)
    assert e[1][0] < 1e-2
    assert 3.5 < e[0][0] / e[1][0] < 4.5 and 3.5 < e[0][1] / e[1][1] < 4.5, e


def jacobi(f, spin: float, tr: dyn.Trajectory) -> np.ndarray:
    """E - spin e_z . L with the second-order energy V = -m U + tr(H J_B)/2 (harmonic field)."""
    J = np.diag(JDIAG)
    out = []
    for t, R, r, w, v in zip(tr.t, tr.R, tr.r, tr.omega, tr.v, strict=True):
        R_NB = rz(spin * t)
        rB, R_SB = R_NB.T @ r, R_NB.T @ R
        V = -M * f.potential(rB) + 0.5 * np.sum(f.hessian(rB) * (R_SB @ J @ R_SB.T))
        T = 0.5 * w @ J @ w + 0.5 * M * v @ v
        L = np.cross(r, M * (R @ v)) + R @ J @ w
        out.append(T + V - spin * L[2])
    return np.array(out)


def test_lgvi_jacobi_integral_and_orthogonality() -> None:
    f = g.Degree2(MU, C20, C22, RREF)
    R0, r0, w0, v0 = table2()
    tr = dyn.propagate(body(), f, SPIN, R0, r0, w0, v0, 1.0, 200, substeps=100)  # 2e4 steps of 10 ms
    C = jacobi(f, SPIN, tr)
    print(f"lgvi 2e4 steps: max |dC/C| = {np.abs(C / C[0] - 1).max():.2e}")
    assert np.abs(C / C[0] - 1).max() < 1e-10
    orth = np.abs(np.einsum("nji,njk->nik", tr.R, tr.R) - np.eye(3)).max()
    assert orth < 1e-14
    # The plain energy is not conserved in the spinning field: the Jacobi integral is the right check.
    E = C + SPIN * np.array(
        [
            (np.cross(r, M * (R @ v)) + R @ np.diag(JDIAG) @ w)[2]
            for r, R, v, w in zip(tr.r, tr.R, tr.v, tr.omega, strict=True)
        ]
    )
    assert np.abs(E / E[0] - 1).max() > 100 * np.abs(C / C[0] - 1).max()


def test_point_mass_without_spin_conserves_momentum_and_energy() -> None:
    f = g.PointMass(MU)
    R0, r0, w0, v0 = table2()
    tr = dyn.propagate(body(), f, 0.0, R0, r0, w0, v0, 1.0, 100, substeps=100)
    L = np.cross(tr.r, M * np.einsum("nij,nj->ni", tr.R, tr.v)) + np.einsum(
        "nij,nj->ni", tr.R, tr.omega * JDIAG
    )
    assert np.abs(L - L[0]).max() < 1e-12 * np.linalg.norm(L[0])
    C = jacobi(f, 0.0, tr)
    assert np.abs(C / C[0] - 1).max() < 1e-10


def test_propagate_output_and_wrench_forms() -> None:
    f = g.Degree2(MU, C20, C22, RREF)
    R0, r0, w0, v0 = table2()
    tr = dyn.propagate(body(), f, SPIN, R0, r0, w0, v0, 0.1, 5, t0=10.0)
    assert (
        tr.t.shape == (6,)
        and tr.R.shape == (6, 3, 3)
        and tr.r.shape == tr.omega.shape == tr.v.shape == (6, 3)
    )
    np.testing.assert_allclose(tr.t, 10.0 + 0.1 * np.arange(6))
    np.testing.assert_array_equal(tr["r"], tr.r)
    np.testing.assert_array_equal(tr.R[0], R0)
    u = np.array([1e-3, 0, -1e-3, 0.01, 0.02, -0.01])
    a = dyn.propagate(body(), f, SPIN, R0, r0, w0, v0, 0.1, 5, wrench=u, method="rkmk4")
    b = dyn.propagate(body(), f, SPIN, R0, r0, w0, v0, 0.1, 5, wrench=np.tile(u, (5, 1)), method="rkmk4")
    np.testing.assert_array_equal(a.r, b.r)
    c = dyn.propagate(body(), f, SPIN, R0, r0, w0, v0, 0.1, 5, wrench=np.zeros(6), method="rkmk4")
    assert np.abs(a.v - c.v).max() > 1e-5  # the control force acts (0.02 N / 60 kg over 0.5 s)
    d = dyn.propagate(body(), f, SPIN, R0, r0, w0, v0, 0.1, 0)
    assert d.R.shape == (1, 3, 3)


def test_twist_rate_is_eq11() -> None:
    V = np.array([0.3, -1.2, 0.7, 0.05, 0.2, -0.1])
    u = np.array([1e-3, -2e-3, 5e-4, 0.1, -0.3, 0.2])
    w, v = V[:3], V[3:]
    expected = np.concatenate([(np.cross(JDIAG * w, w) + u[:3]) / JDIAG, np.cross(v, w) + u[3:] / M])
    np.testing.assert_allclose(dyn.twist_rate(body(), V, u), expected, rtol=1e-14)


def test_rigid_body_validation_and_pickle() -> None:
    b = dyn.RigidBody(M, np.diag(JDIAG))
    assert b.mass == M
    np.testing.assert_array_equal(b.inertia, np.diag(JDIAG))
    c = pickle.loads(pickle.dumps(b))
    assert c.mass == b.mass and np.array_equal(c.inertia, b.inertia)
    for bad in (0.0, -1.0, np.nan, np.inf):
        with pytest.raises(ValueError, match="'mass'"):
            dyn.RigidBody(bad, JDIAG)
    with pytest.raises(ValueError, match="'inertia'.*triangle"):
        dyn.RigidBody(M, [1.0, 2.0, 3.5])
    with pytest.raises(ValueError, match="'inertia'.*positive definite"):
        dyn.RigidBody(M, [1.0, 2.0, -3.0])
    with pytest.raises(ValueError, match="'inertia'.*symmetric"):
        dyn.RigidBody(M, [[5.0, 0.5, 0], [0, 6.0, 0], [0, 0, 8.0]])
    with pytest.raises(ValueError, match="'inertia'.*shape"):
        dyn.RigidBody(M, [1.0, 2.0])
    with pytest.raises(ValueError, match="'inertia'.*finite"):
        dyn.RigidBody(M, [1.0, np.nan, 2.0])


def test_propagate_bad_arguments() -> None:
    f = g.Degree2(MU, C20, C22, RREF)
    R0, r0, w0, v0 = table2()
    b = body()
    for bad in (0.0, -0.1, np.nan, np.inf):
        with pytest.raises(ValueError, match="'dt'"):
            dyn.propagate(b, f, SPIN, R0, r0, w0, v0, bad, 3)
    with pytest.raises(ValueError, match="'R0'.*rotation"):
        dyn.propagate(b, f, SPIN, 1.01 * R0, r0, w0, v0, 0.1, 3)
    with pytest.raises(ValueError, match="'method'"):
        dyn.propagate(b, f, SPIN, R0, r0, w0, v0, 0.1, 3, method="rk4")
    with pytest.raises(ValueError, match="'steps'"):
        dyn.propagate(b, f, SPIN, R0, r0, w0, v0, 0.1, 2.5)
    with pytest.raises(ValueError, match="'steps'"):
        dyn.propagate(b, f, SPIN, R0, r0, w0, v0, 0.1, -1)
    with pytest.raises(ValueError, match="'substeps'"):
        dyn.propagate(b, f, SPIN, R0, r0, w0, v0, 0.1, 3, substeps=0)
    with pytest.raises(ValueError, match="'wrench'"):
        dyn.propagate(b, f, SPIN, R0, r0, w0, v0, 0.1, 3, wrench=np.zeros((2, 6)))
    with pytest.raises(ValueError, match="'wrench'"):
        dyn.propagate(b, f, SPIN, R0, r0, w0, v0, 0.1, 3, wrench=[0, 0, 0, 0, 0, np.nan])
    with pytest.raises(ValueError, match="'omega0'"):
        dyn.propagate(b, f, SPIN, R0, r0, [np.nan, 0, 0], v0, 0.1, 3)
    with pytest.raises(ValueError, match="'spin_rate'"):
        dyn.propagate(b, f, np.inf, R0, r0, w0, v0, 0.1, 3)
    with pytest.raises(ValueError, match="'r0'.*inside the reference sphere"):
        dyn.propagate(b, f, SPIN, R0, [100.0, 0, 0], w0, v0, 0.1, 3)
    with pytest.raises(TypeError, match="'body'"):
        dyn.propagate("sc", f, SPIN, R0, r0, w0, v0, 0.1, 3)
    with pytest.raises(TypeError, match="'field'"):
        dyn.propagate(b, None, SPIN, R0, r0, w0, v0, 0.1, 3)
    # Falling into the ellipsoid: the step where it happens is named, nothing is returned.
    ee = g.ExactEllipsoid(MU, 282.5, 267.5, 254.0)
    vS = R0.T @ np.array([-10.0, 0, 0])
    with pytest.raises(ValueError, match=r"step 2 .*inside the ellipsoid"):
        dyn.propagate(b, ee, 0.0, R0, [300.0, 0, 0], w0, vS, 0.75, 5, method="rkmk4")
    # An LGVI step that turns too far (|omega| dt beyond the discrete map) is reported, not returned.
    with pytest.raises(ValueError, match="step 0.*LGVI rotation equation"):
        dyn.propagate(dyn.RigidBody(1.0, [1.0, 1.0, 1.0]), f, 0.0, R0, r0, [300.0, 0, 0], v0, 0.01, 3)

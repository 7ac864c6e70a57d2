"""Python API of the tracking controller and the guidance (tse3gnc.control, tse3gnc.guidance)."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from tse3gnc import control, guidance

MASS = 60.0
J = np.diag([4.97, 6.16, 8.37])
GAINS = dict(k1=(0.2, 1.0), k2=(1.0, 0.1), kappa=0.001, a=(1.2, 1.1, 1.0))
rng = np.random.default_rng(5)


def hat(w):
    return np.array([[0, -w[2], w[1]], [w[2], 0, -w[0]], [-w[1], w[0], 0]])


def random_state():
    R = Rotation.random(random_state=rng).as_matrix()
    return (R, rng.normal(size=3) * 2000, rng.normal(size=3), rng.normal(size=3))


def random_ref():
    return guidance.Reference(
        R=Rotation.random(random_state=rng).as_matrix(), r=rng.normal(size=3) * 500, v=rng.normal(size=3)
    )


def morse_np(Q, a):
    s = sum(a[i] * np.cross(Q[i, :], np.eye(3)[i]) for i in range(3))
    s_dot_mat = np.trace(np.diag(a) @ Q) * np.eye(3) - Q.T @ np.diag(a)
    return s, s_dot_mat


def test_inertial_law_matches_numpy():
    ctl = control.TrackingController(MASS, J, **GAINS)
    k11, k12 = GAINS["k1"]
    k21, k22 = GAINS["k2"]
    kappa, a = GAINS["kappa"], np.array(GAINS["a"])
    for _ in range(10):
        R, r, w, v = random_state()
        ref = random_ref()
        Q = ref.R.T @ R
        s, S = morse_np(Q, a)
        w_err = w - Q.T @ ref.omega
        psi_w = w_err + k11 * s
        M = -J @ (k11 * S @ w_err) - np.cross(J @ w_err, w_err) - J @ (k21 * psi_w)
        e = r - ref.r
        e_dot = R @ v - ref.v
        psi_v = e_dot + k12 * e
        F = R.T @ (-MASS * k12 * e_dot - MASS * k22 * psi_v - MASS * kappa * e)
        u = ctl.wrench((R, r, w, v), ref)
        np.testing.assert_allclose(u, np.concatenate([M, F]), rtol=1e-10, atol=1e-9)


def test_literal_law_is_eq56():
    ctl = control.TrackingController(MASS, J, frame="literal", **GAINS)
    k11, k12 = GAINS["k1"]
    k21, k22 = GAINS["k2"]
    kappa, a = GAINS["kappa"], np.array(GAINS["a"])
    I6 = np.block([[J, np.zeros((3, 3))], [np.zeros((3, 3)), MASS * np.eye(3)]])
    K1 = np.diag([k11] * 3 + [k12] * 3)
    K2 = np.diag([k21] * 3 + [k22] * 3)
    R, r, w, v = random_state()
    ref = random_ref()
    Q = ref.R.T @ R
    s, S = morse_np(Q, a)
    eV = np.concatenate([w, v - R.T @ ref.v])
    ell = np.concatenate([s, r - ref.r])
    l_dot = np.concatenate([S @ eV[:3], eV[3:]])
    psi = eV + K1 @ ell
    ad = np.block([[hat(eV[:3]), np.zeros((3, 3))], [hat(eV[3:]), hat(eV[:3])]])
    u = (
        -I6 @ K1 @ l_dot
        - ad.T @ I6 @ eV
        - I6 @ K2 @ psi
        - I6 @ np.concatenate([np.zeros(3), kappa * Q.T @ (r - ref.r)])
    )
    np.testing.assert_allclose(ctl.wrench((R, r, w, v), ref), u, rtol=1e-10, atol=1e-9)
    err = ctl.errors((R, r, w, v), ref)
    np.testing.assert_allclose(err["psi"], psi, rtol=1e-12, atol=1e-9)
    assert err["attitude_error"] == pytest.approx(Rotation.from_matrix(Q).magnitude(), abs=1e-12)


def test_batched_wrench_equals_loop_and_reference_forms():
    ctl = control.TrackingController(MASS, J, **GAINS)
    states = [random_state() for _ in range(5)]
    batch = tuple(np.stack([s[i] for s in states]) for i in range(4))
    ref = random_ref()
    u = ctl.wrench(batch, ref)
    assert u.shape == (5, 6)
    for k, s in enumerate(states):
        np.testing.assert_allclose(u[k], ctl.wrench(s, ref), rtol=1e-14)
        # dict and tuple references are the same reference
        np.testing.assert_allclose(ctl.wrench(s, {"R": ref.R, "r": ref.r, "v": ref.v}), u[k], rtol=1e-14)
        np.testing.assert_allclose(ctl.wrench(s, (ref.R, ref.r, ref.v, ref.a, ref.omega)), u[k], rtol=1e-14)
    V = ctl.lyapunov(batch, ref)
    assert V.shape == (5,)
    assert V[0] == pytest.approx(ctl.errors(states[0], ref)["lyapunov"])
    assert ctl.errors(states[0], ref)["lyapunov_rate_design"] < 0


def test_gravity_compensation_and_limits():
    s = random_state()
    ref = random_ref()
    g = rng.normal(size=6)
    u0 = control.TrackingController(MASS, J, **GAINS).wrench(s, ref)
    u1 = control.TrackingController(MASS, J, gravity_compensation=True, **GAINS).wrench(s, ref, g)
    np.testing.assert_allclose(u1, u0 - g, rtol=1e-12, atol=1e-9)
    lim = control.TrackingController(MASS, J, max_force=5.0, max_torque=0.1, **GAINS).wrench(s, ref)
    assert np.linalg.norm(lim[3:]) == pytest.approx(5.0)
    assert np.linalg.norm(lim[:3]) == pytest.approx(0.1)
    pa = control.TrackingController(MASS, J, max_force=5.0, max_torque=0.1, saturation="per_axis", **GAINS)
    up = pa.wrench(s, ref)
    np.testing.assert_allclose(up[3:], np.clip(u0[3:], -5, 5))
    np.testing.assert_allclose(up[:3], np.clip(u0[:3], -0.1, 0.1))


def test_morse_gradient_fd():
    Q = Rotation.random(random_state=rng).as_matrix()
    phi, s = control.morse(Q)
    h = 1e-6
    for i in range(3):
        d = np.zeros(3)
        d[i] = h
        fp = control.morse(Q @ Rotation.from_rotvec(d).as_matrix())[0]
        fm = control.morse(Q @ Rotation.from_rotvec(-d).as_matrix())[0]
        assert (fp - fm) / (2 * h) == pytest.approx(s[i], abs=1e-8)
    assert phi > 0


def test_morse_weights_are_validated():
    # Found by the hypothesis suite: a = (-1e308, 5e-324, 1e16) returned Phi = -inf. Weights must be positive
    # (a Morse function with its minimum at I) and bounded so that Phi and s are finite.
    Q = Rotation.random(random_state=rng).as_matrix()
    for bad in ([-1e308, 5e-324, 1e16], [1.0, 0.0, 1.0], [1.0, 2e300, 1.0], [1.0, np.nan, 1.0]):
        with pytest.raises(ValueError, match="'a'"):
            control.morse(Q, bad)
    phi, s = control.morse(Q, [1e300, 5e-324, 1.0])
    assert np.isfinite(phi) and np.all(np.isfinite(s))


@pytest.mark.parametrize("seq", ["xyz", "zyx", "xzx", "XYZ", "ZYX", "ZXZ", "yzy"])
def test_euler_matches_scipy(seq):
    ang = rng.uniform(-3, 3, size=3)
    np.testing.assert_allclose(
        guidance.rotation_from_euler(ang, seq), Rotation.from_euler(seq, ang).as_matrix(), atol=1e-14
    )


def test_rotvec_matches_scipy():
    th = np.radians([30, 20, 10])
    np.testing.assert_allclose(
        guidance.rotation_from_rotvec(th), Rotation.from_rotvec(th).as_matrix(), atol=1e-15
    )


def test_hover_body_point():
    w = 2 * np.pi / (4.296 * 3600)
    h = guidance.Hover(
        [-1500, 1000, 500], frame="body", spin_rate=w, attitude_rotvec=np.radians([30, 20, 10])
    )
    t = np.array([0.0, 100.0, 1000.0])
    ref = h.reference(t)
    assert ref.r.shape == (3, 3) and ref.R.shape == (3, 3, 3)
    for k, tk in enumerate(t):
        np.testing.assert_allclose(ref.r[k], Rotation.from_rotvec([0, 0, w * tk]).apply([-1500, 1000, 500]))
        np.testing.assert_allclose(ref.v[k], np.cross([0, 0, w], ref.r[k]), atol=1e-14)
    np.testing.assert_allclose(ref.R[0], Rotation.from_rotvec(np.radians([30, 20, 10])).as_matrix())
    hi = guidance.Hover([1, 2, 3], frame="inertial", spin_rate=w).reference(50.0)
    np.testing.assert_array_equal(hi.r, [1, 2, 3])
    np.testing.assert_array_equal(hi.v, np.zeros(3))


def test_orbit_reference_modes():
    mu = 3.793e5
    kw = dict(mu=mu, a=70.7e3, e=1e-3, i=np.radians(25), raan=0, argp=0, m0=0)
    cont = guidance.Orbit(mode="continuous", attitude_rotvec=np.radians([12, 5, 9]), **kw)
    samp = guidance.Orbit(samples=360, **kw)
    r, v = cont.state_at_time(1234.0)
    ref = cont.reference(0.0, (np.eye(3), r, np.zeros(3), np.zeros(3)))
    np.testing.assert_allclose(ref.r, r, atol=1e-6)
    np.testing.assert_allclose(ref.v, v, atol=1e-10)
    np.testing.assert_allclose(ref.a, -mu * r / np.linalg.norm(r) ** 3, rtol=1e-12)
    # the sampled reference is one of the samples: within half a spacing of the point on the orbit
    rs = samp.reference(0.0, r).r
    assert np.linalg.norm(rs - r) <= 0.5 * 2 * np.pi * 70.7e3 / 360 * 1.01
    assert abs(np.linalg.norm(rs) - 70.7e3) < 100
    # batched distance; 500 m radially out is 500 m from the orbit
    d = cont.distance(np.stack([r, r * (1 + 500 / np.linalg.norm(r))]))
    np.testing.assert_allclose(d, [0, 500], atol=1e-3)
    assert cont.period == pytest.approx(2 * np.pi * np.sqrt(70.7e3**3 / mu))


@pytest.mark.parametrize(
    ("kwargs", "name"),
    [
        (dict(a=(1.1, 1.2, 1.0)), "'a'"),
        (dict(a=(1.2, 1.1, 0.5)), "'a'"),
        (dict(kappa=0.0), "kappa"),
        (dict(k1=(0.2, -1.0)), "k12"),
        (dict(k2=(0.0, 0.1)), "k21"),
        (dict(frame="mixed"), "frame"),
        (dict(saturation="box"), "saturation"),
        (dict(max_force=-1.0), "max_force"),
    ],
)
def test_controller_validation(kwargs, name):
    args = dict(GAINS)
    args.update(kwargs)
    with pytest.raises(ValueError, match=name):
        control.TrackingController(MASS, J, **args)


def test_validation_of_inputs():
    with pytest.raises(ValueError, match="mass"):
        control.TrackingController(-1.0, J, **GAINS)
    with pytest.raises(ValueError, match="inertia"):
        control.TrackingController(MASS, -J, **GAINS)
    ctl = control.TrackingController(MASS, J, **GAINS)
    R, r, w, v = random_state()
    with pytest.raises(ValueError, match="'R'"):
        ctl.wrench((2 * R, r, w, v), random_ref())
    with pytest.raises(ValueError, match="'r'"):
        ctl.wrench((R, r[:2], w, v), random_ref())
    with pytest.raises(ValueError, match="'e'"):
        guidance.Orbit(3.793e5, 70e3, 1.0, 0.1)
    with pytest.raises(ValueError, match="'a'"):
        guidance.Orbit(3.793e5, -70e3, 0.1, 0.1)
    with pytest.raises(ValueError, match="'mu'"):
        guidance.Orbit(0.0, 70e3, 0.1, 0.1)
    with pytest.raises(ValueError, match="mode"):
        guidance.Orbit(3.793e5, 70e3, 0.1, 0.1, mode="nearest")
    with pytest.raises(ValueError, match="sequence"):
        guidance.Hover([0, 0, 1000], attitude_euler=[0.1, 0.2, 0.3], euler_sequence="xxy")
    with pytest.raises(ValueError, match="frame"):
        guidance.Hover([0, 0, 1000], frame="B")

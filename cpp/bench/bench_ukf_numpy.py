"""The C++ UKF from Python against a vectorized numpy UKF-M of the same filter, timed in one run (issue 14).

The numpy filter is the C++ default configuration written out with numpy arrays batched over the sigma
points: the TSE(3) model (filter/tse3_model.hpp), Bennu's degree-2 field with the full extended-body wrench
(dynamics/wrench.hpp, gravity/degree2.hpp), one RKMK4 step per 0.1 s (dynamics/rkmk4.hpp), the sigma-point
weights and sums of filter/ukf.hpp (alpha = 1e-3) and the pose measurement (filter/measurement.hpp). It
propagates the 24 state sigma points and the mean in one batch, so every numpy call works on 25 states.
Both filters run on the same measurements; the script first checks that they give the same state and
covariance (so the comparison is between two implementations of one filter), then times predict + update.

    PYTHONPATH=python .venv/bin/python cpp/bench/bench_ukf_numpy.py [--steps 200]

Prints BENCH ukf_python_cpp / ukf_numpy (thread CPU us per predict + update, the median of interleaved
rounds) and ukf_numpy_over_cpp (the ratio).
"""

from __future__ import annotations

import argparse
import math
import time

import numpy as np
from scipy.spatial.transform import Rotation

from tse3gnc import dynamics, filter, gravity

MU, C20, C22, RREF = 5.2, -0.0279809, 0.0051688, 282.5
SPIN = 2 * np.pi / (4.296 * 3600)
MASS, JD = 60.0, np.array([4.97, 6.16, 8.37])
DT, N, ALPHA = 0.1, 12, 1e-3


def hat(w: np.ndarray) -> np.ndarray:
    K = np.zeros(w.shape[:-1] + (3, 3))
    K[..., 0, 1], K[..., 0, 2], K[..., 1, 2] = -w[..., 2], w[..., 1], -w[..., 0]
    K[..., 1, 0], K[..., 2, 0], K[..., 2, 1] = w[..., 2], -w[..., 1], w[..., 0]
    return K


def series(t2: np.ndarray, off: int, terms: int = 10) -> np.ndarray:
    """sum_k (-1)^k t2^k / (2k + off)!, the small-angle series of lie/series.hpp."""
    acc = np.zeros_like(t2)
    for k in reversed(range(terms)):
        acc = acc * t2 + (-1) ** k / math.factorial(2 * k + off)
    return acc


def se3_exp(xi: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(R, t) of exp(xi) for xi (..., 6) = [theta; rho], with the switch points of lie/series.hpp."""
    th, rho = xi[..., :3], xi[..., 3:]
    t2 = np.sum(th * th, axis=-1)
    small, mid = t2 < 1e-8, t2 < 0.25
    ts = np.sqrt(np.where(small, 1.0, t2))
    a = np.where(small, series(t2, 1), np.sin(ts) / ts)
    b = np.where(small, series(t2, 2), 2 * np.sin(ts / 2) ** 2 / ts**2)
    c = np.where(mid, series(t2, 3), (1 - a) / np.where(mid, 1.0, t2))
    K = hat(th)
    R = np.eye(3) + a[..., None, None] * K + b[..., None, None] * (K @ K)
    tr = np.cross(th, rho)
    return R, rho + b[..., None] * tr + c[..., None] * np.cross(th, tr)


DINV = np.array([1 / 12, 1 / 720, 1 / 30240, 1 / 1209600, 1 / 47900160, 691 / 2730 / math.factorial(12)])


def se3_log(R: np.ndarray, t: np.ndarray) -> np.ndarray:
    th = Rotation.from_matrix(R).as_rotvec()
    t2 = np.sum(th * th, axis=-1)
    mid = t2 < 0.25
    h = np.sqrt(np.where(mid, 1.0, t2)) / 2
    d = np.where(mid, np.polyval(DINV[::-1], t2), (1 - h / np.tan(h)) / np.where(mid, 1.0, t2))
    vt = np.cross(th, t)
    return np.concatenate([th, t - vt / 2 + d[..., None] * np.cross(th, vt)], axis=-1)


def wrench(c: float, s: float, R: np.ndarray, r: np.ndarray) -> np.ndarray:
    """Gravity wrench [M; F] in S (dynamics/wrench.hpp) for states (B, 3, 3), (B, 3) at the spin (c, s)."""
    rB = np.stack([c * r[:, 0] + s * r[:, 1], -s * r[:, 0] + c * r[:, 1], r[:, 2]], axis=-1)
    RSB = np.stack([c * R[:, 0] + s * R[:, 1], -s * R[:, 0] + c * R[:, 1], R[:, 2]], axis=1)
    q = RREF**2 * np.array([3 * C22 - C20 / 2, -3 * C22 - C20 / 2, C20])
    r2 = np.sum(rB * rB, axis=-1)
    ir2 = 1 / r2
    ir = np.sqrt(ir2)
    ir3, ir5 = ir * ir2, ir * ir2 * ir2
    Qx = q * rB
    qq = np.sum(rB * Qx, axis=-1)
    mq5 = MU * qq * ir5
    a = (2 * MU * ir5)[:, None] * Qx - (MU * ir3 + 5 * mq5 * ir2)[:, None] * rB
    m5, m7 = MU * ir5, MU * ir5 * ir2
    xx = rB[:, :, None] * rB[:, None, :]
    H = (3 * m5 + 35 * mq5 * ir2 * ir2)[:, None, None] * xx
    H -= (10 * m7)[:, None, None] * (Qx[:, :, None] * rB[:, None, :] + rB[:, :, None] * Qx[:, None, :])
    H += (2 * m5)[:, None, None] * np.diag(q) - (MU * ir3 + 5 * mq5 * ir2)[:, None, None] * np.eye(3)
    JB = RSB @ (JD[:, None] * np.swapaxes(RSB, 1, 2))
    Jx = np.einsum("bij,bj->bi", JB, rB)
    k = (3 * ir2 / MASS) * (JD.sum() - 5 * np.sum(rB * Jx, axis=-1) * ir2) / 2
    F = (-MASS * MU * ir3)[:, None] * ((1 + k)[:, None] * rB + (3 * ir2 / MASS)[:, None] * Jx)
    F += MASS * (a + (MU * ir3)[:, None] * rB)
    # The coupling gradient of the non-central part (gravity/degree2.hpp).
    ir7 = ir2**3 / np.sqrt(r2)
    ir9 = ir7 * ir2
    trJ, trQJ = JD.sum(), np.einsum("i,bii->b", q, JB)
    JQx = np.einsum("bij,bj->bi", JB, Qx)
    xJQx, xJx = np.sum(Jx * Qx, axis=-1), np.sum(rB * Jx, axis=-1)
    g = (-10 * trQJ * ir7 + 140 * xJQx * ir9 + 35 * qq * trJ * ir9 - 315 * qq * xJx * ir9 * ir2)[:, None] * rB
    g += (-20 * ir7)[:, None] * (q * Jx + JQx) + (-10 * trJ * ir7 + 70 * xJx * ir9)[:, None] * Qx
    g += (70 * qq * ir9)[:, None] * Jx
    F -= MU * g / 2
    ax = np.stack(
        [
            np.sum(JB[:, :, 2] * H[:, :, 1] - JB[:, :, 1] * H[:, :, 2], axis=-1),
            np.sum(JB[:, :, 0] * H[:, :, 2] - JB[:, :, 2] * H[:, :, 0], axis=-1),
            np.sum(JB[:, :, 1] * H[:, :, 0] - JB[:, :, 0] * H[:, :, 1], axis=-1),
        ],
        axis=-1,
    )
    RT = np.swapaxes(RSB, 1, 2)
    return np.concatenate([np.einsum("bij,bj->bi", RT, ax), np.einsum("bij,bj->bi", RT, F)], axis=-1)


def bracket(xi: np.ndarray, V: np.ndarray) -> np.ndarray:
    th, rho, w, v = xi[:, :3], xi[:, 3:], V[:, :3], V[:, 3:]
    return np.concatenate([np.cross(th, w), np.cross(rho, w) + np.cross(th, v)], axis=-1)


def rkmk4(R: np.ndarray, r: np.ndarray, V0: np.ndarray, t: float, h: float) -> tuple[np.ndarray, ...]:
    """One RKMK4 step (dynamics/rkmk4.hpp) of a batch of states."""
    ang = SPIN * np.array([t, t + h / 2, t + h])
    cs, ss = np.cos(ang), np.sin(ang)

    def accel(i: int, Rs: np.ndarray, rs: np.ndarray, Vs: np.ndarray) -> np.ndarray:
        w = wrench(cs[i], ss[i], Rs, rs)
        om, v = Vs[:, :3], Vs[:, 3:]
        return np.concatenate(
            [(np.cross(JD * om, om) + w[:, :3]) / JD, np.cross(v, om) + w[:, 3:] / MASS], -1
        )

    def pose_at(xi: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        E, et = se3_exp(xi)
        return R @ E, r + np.einsum("bij,bj->bi", R, et)

    def dexpinv(xi: np.ndarray, V: np.ndarray) -> np.ndarray:
        b1 = bracket(xi, V)
        return V + b1 / 2 + bracket(xi, b1) / 12

    L1 = accel(0, R, r, V0)
    K1 = V0
    xi, Vs = (h / 2) * K1, V0 + (h / 2) * L1
    K2 = dexpinv(xi, Vs)
    L2 = accel(1, *pose_at(xi), Vs)
    xi, Vs = (h / 2) * K2, V0 + (h / 2) * L2
    K3 = dexpinv(xi, Vs)
    L3 = accel(1, *pose_at(xi), Vs)
    xi, Vs = h * K3, V0 + h * L3
    K4 = dexpinv(xi, Vs)
    L4 = accel(2, *pose_at(xi), Vs)
    R1, r1 = pose_at((h / 6) * (K1 + 2 * K2 + 2 * K3 + K4))
    R1 = R1 @ (3 * np.eye(3) - np.swapaxes(R1, 1, 2) @ R1) / 2
    return R1, r1, V0 + (h / 6) * (L1 + 2 * L2 + 2 * L3 + L4)


class NumpyUkf:
    """UKF-M on TSE(3) (filter/ukf.hpp), numpy arrays batched over the sigma points."""

    def __init__(self, x0: tuple[np.ndarray, ...], P0: np.ndarray, Q: np.ndarray, R: np.ndarray) -> None:
        self.R, self.r = x0[0].copy(), x0[1].copy()
        self.V = np.concatenate([x0[2], x0[3]])
        self.P, self.Q, self.Rn, self.t = P0.copy(), Q, R, 0.0
        lam = (ALPHA**2 - 1) * N
        self.c, self.wj = np.sqrt(N + lam), 1 / (2 * (N + lam))
        self.mt = lam / (lam + N) + 3 - ALPHA**2 + 2 * N * self.wj - 2

    def _sigma(self, P: np.ndarray) -> tuple[np.ndarray, ...]:
        L = np.linalg.cholesky(P)
        xi = np.empty((2 * N, N))
        xi[0::2], xi[1::2] = -self.c * L.T, self.c * L.T
        E, et = se3_exp(xi[:, :6])
        return xi, self.R @ E, self.r + et @ self.R.T, self.V + xi[:, 6:]

    def predict(self, dt: float) -> None:
        xi, Rs, rs, Vs = self._sigma(self.P)
        R = np.concatenate([self.R[None], Rs])
        R1, r1, V1 = rkmk4(
            R, np.concatenate([self.r[None], rs]), np.concatenate([self.V[None], Vs]), self.t, dt
        )
        Rt = R1[0].T
        e = np.concatenate([se3_log(Rt @ R1[1:], (r1[1:] - r1[0]) @ Rt.T), V1[1:] - V1[0]], axis=-1)
        m = self.wj * e.sum(axis=0)
        P = self.wj * e.T @ e + self.mt * np.outer(m, m) + self.Q
        self.P = (P + P.T) / 2
        np.linalg.cholesky(self.P)  # the SPD check of the repair
        self.R, self.r, self.V, self.t = R1[0], r1[0], V1[0], self.t + dt

    def update(self, z: np.ndarray) -> None:
        xi, Rs, rs, Vs = self._sigma(self.P)
        R0 = self.R
        Rz = Rotation.from_rotvec(z[:3]).as_matrix()
        R0z = Rotation.from_rotvec(Rotation.from_matrix(R0).as_rotvec()).as_matrix()
        # y_j = h(phi(x, xi_j)) (-) h(x): the attitude through the group, the rest subtracted.
        Rj = Rotation.from_rotvec(Rotation.from_matrix(Rs).as_rotvec()).as_matrix()
        y = np.concatenate([Rotation.from_matrix(R0z.T @ Rj).as_rotvec(), rs - self.r, Vs - self.V], axis=-1)
        ybar = self.wj * y.sum(axis=0)
        Pzz = self.wj * y.T @ y + self.mt * np.outer(ybar, ybar) + self.Rn
        Pxz = self.wj * xi.T @ y
        rz = np.concatenate([Rotation.from_matrix(R0z.T @ Rz).as_rotvec(), z[3:6] - self.r, z[6:] - self.V])
        rz -= ybar
        Pzz = (Pzz + Pzz.T) / 2
        K = np.linalg.solve(Pzz, Pxz.T).T
        d = K @ rz
        E, et = se3_exp(d[:6])
        self.R, self.r, self.V = R0 @ E, self.r + R0 @ et, self.V + d[6:]
        P = self.P - K @ Pzz @ K.T
        self.P = (P + P.T) / 2
        np.linalg.cholesky(self.P)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=200)
    a = ap.parse_args()
    R0 = Rotation.from_rotvec(np.radians([-30.0, -25.0, 18.0])).as_matrix()
    r0 = np.array([1600.0, -1300.0, -1000.0])
    x0 = (
        R0,
        r0,
        np.radians([115.0, 60.0, 96.0]),
        R0.T @ (np.sqrt(MU / np.linalg.norm(r0)) * np.array([0.3, 1, 0.1])),
    )
    var = lambda a, b, c, d: np.repeat(np.array([a, b, c, d]) ** 2, 3)  # noqa: E731
    P0, Q, Rn = (
        np.diag(var(0.05, 20, 0.02, 0.1)),
        np.diag(var(1e-3, 0.1, 1e-3, 1e-2)),
        np.diag(var(0.02, 5, 0.01, 0.05)),
    )
    body = dynamics.RigidBody(MASS, JD)
    field = gravity.Degree2(MU, C20, C22, RREF)
    tr = dynamics.propagate(body, field, SPIN, *x0, DT, a.steps, method="rkmk4", substeps=1)
    zs = [filter.measure((tr.R[i], tr.r[i], tr.omega[i], tr.v[i]), "pose") for i in range(1, a.steps + 1)]
    zs = [z + 1e-3 * np.sin(np.arange(12) + i) for i, z in enumerate(zs)]  # off the truth: a real correction

    def make_cpp() -> filter.Ukf:
        if hasattr(filter, "Tse3Model"):
            return filter.Ukf(filter.Tse3Model(body, field, SPIN), x0, P0, Q, Rn)
        return filter.Ukf(body, field, SPIN, Q, Rn, x0, P0)  # the module of before the filter core

    # Sameness: both filters over the first 20 steps.
    fc, fn = make_cpp(), NumpyUkf(x0, P0, Q, Rn)
    dx = dP = 0.0
    for z in zs[:20]:
        fc.predict(np.zeros(6), DT)
        fc.update(z)
        fn.predict(DT)
        fn.update(z)
        dx = max(dx, np.abs(fc.state[1] - fn.r).max() / np.abs(fn.r).max(), np.abs(fc.state[0] - fn.R).max())
        dP = max(dP, np.abs(fc.P - fn.P).max() / np.abs(fn.P).max())
    print(f"numpy vs C++ UKF over 20 steps: state {dx:.2g}, P {dP:.2g} (relative)")
    if not (dx < 1e-8 and dP < 1e-6):
        raise SystemExit("the numpy UKF-M does not reproduce the C++ filter")

    def timed(step: object, fresh: object, reps: int) -> float:
        best = []
        for _ in range(reps):
            f = fresh()  # type: ignore[operator]
            t0 = time.thread_time()  # CPU time: the machine is shared, the wall clock counts waiting
            for z in zs:
                step(f, z)  # type: ignore[operator]
            best.append((time.thread_time() - t0) / len(zs))
        return float(np.median(best)) * 1e6

    def cpp_step(f: filter.Ukf, z: np.ndarray) -> None:
        f.predict(np.zeros(6), DT)
        f.update(z)

    def np_step(f: NumpyUkf, z: np.ndarray) -> None:
        f.predict(DT)
        f.update(z)

    # Interleaved, so that both see the same load.
    tc, tn = [], []
    for _ in range(5):
        tc.append(timed(cpp_step, make_cpp, 3))
        tn.append(timed(np_step, lambda: NumpyUkf(x0, P0, Q, Rn), 1))
    c, n = float(np.median(tc)), float(np.median(tn))
    print(f"BENCH ukf_python_cpp {c:.4g} us")
    print(f"BENCH ukf_numpy {n:.4g} us")
    print(f"BENCH ukf_numpy_over_cpp {n / c:.4g} x")


if __name__ == "__main__":
    main()

"""The filter tests' Bennu case (the paper's Table 2) and build(cls, **kw): a filter from the flat keyword
arguments the tests use: the model's (body, field, spin_rate, measurement, method, substeps, bias), the
options' (alpha for the UKF; gate) and the filter's (x0, P0, Q, R, t0), with the constructor
Filter(model, x0, P0, Q, R, options, t0)."""

from __future__ import annotations

from typing import Any

import numpy as np
from scipy.spatial.transform import Rotation

from tse3gnc import dynamics, filter, gravity

# The Bennu case of the paper's Table 2 shared by the filter tests (test_filter.py, test_filter_ekf.py).
MU = 5.2
SPIN = 2 * np.pi / (4.296 * 3600)


def bennu():
    return gravity.Degree2(MU, -0.0279809, 0.0051688, 282.5)


def body():
    return dynamics.RigidBody(60.0, np.array([4.97, 6.16, 8.37]))


def x0():
    R = Rotation.from_rotvec(np.radians([-30.0, -25.0, 18.0])).as_matrix()
    r = np.array([1600.0, -1300.0, -1000.0])
    v = R.T @ (np.sqrt(MU / np.linalg.norm(r)) * np.array([0.3, 1.0, 0.1]))
    w = np.radians([115.0, 60.0, 96.0])
    return (R, r, w, v)


def variances(s_th, s_r, s_w, s_v):
    return np.repeat(np.array([s_th, s_r, s_w, s_v]) ** 2, 3)


Q = variances(1e-3, 0.1, 1e-3, 1e-2)
RN = variances(0.02, 5.0, 0.01, 0.05)
P0 = variances(0.05, 20.0, 0.02, 0.1)


MODEL_KEYS = ("body", "field", "spin_rate", "measurement", "method", "substeps", "bias")


def build(cls: Any, **kw: Any) -> Any:
    model = filter.Tse3Model(**{k: kw.pop(k) for k in MODEL_KEYS if k in kw})
    opt = {k: kw.pop(k) for k in ("alpha", "gate") if k in kw}
    if opt:
        kw["options"] = filter.UkfOptions(**opt) if cls is filter.Ukf else filter.FilterOptions(**opt)
    return cls(model, kw.pop("x0"), kw.pop("P0"), kw.pop("Q"), kw.pop("R"), **kw)

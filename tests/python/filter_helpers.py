"""Build a filter from the flat keyword arguments the tests use: the model's (body, field, spin_rate,
measurement, method, substeps, bias), the options' (alpha for the UKF; gate) and the filter's (x0, P0, Q,
R, t0), with the constructor Filter(model, x0, P0, Q, R, options, t0)."""

from __future__ import annotations

from typing import Any

from tse3gnc import filter

MODEL_KEYS = ("body", "field", "spin_rate", "measurement", "method", "substeps", "bias")


def build(cls: Any, **kw: Any) -> Any:
    model = filter.Tse3Model(**{k: kw.pop(k) for k in MODEL_KEYS if k in kw})
    opt = {k: kw.pop(k) for k in ("alpha", "gate") if k in kw}
    if opt:
        kw["options"] = filter.UkfOptions(**opt) if cls is filter.Ukf else filter.FilterOptions(**opt)
    return cls(model, kw.pop("x0"), kw.pop("P0"), kw.pop("Q"), kw.pop("R"), **kw)

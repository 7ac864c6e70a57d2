"""Mergeable per-time-step statistics of a campaign: counts, sums, sums of squares, minima and maxima.

Each field is a series over the campaign's time grid (shape (K,) or (K, C)); a run adds its values (NaN
where it has none: a run that stopped early, a step without a measurement update). Sums and sums of
squares are kept in double-double arithmetic (hi + lo, about 106 bits; the squares formed exactly with
Dekker's product), so that the merged result does not depend on how the runs were split into batches or
in which order the batches were merged: 1 worker and 2 workers give the same numbers, and a resumed
campaign the same as an uninterrupted one. Means, variances (sum of squared deviations formed in
double-double, so no cancellation) and RMS follow; minima and maxima are exact.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

__all__ = ["Moments"]

_SPLIT = 134217729.0  # 2^27 + 1 (Dekker)
_PARTS = ("count", "sum_hi", "sum_lo", "sq_hi", "sq_lo", "min", "max")


def _two_sum(a: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    s = a + b
    bb = s - a
    return s, (a - (s - bb)) + (b - bb)


def _fast_two_sum(a: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    s = a + b
    return s, b - (s - a)


def _two_prod(a: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    p = a * b
    ca, cb = _SPLIT * a, _SPLIT * b
    ah, bh = ca - (ca - a), cb - (cb - b)
    al, bl = a - ah, b - bh
    return p, ((ah * bh - p) + ah * bl + al * bh) + al * bl


def _dd_add(h1: np.ndarray, l1: np.ndarray, h2: np.ndarray, l2: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    s, e = _two_sum(h1, h2)
    return _fast_two_sum(s, e + (l1 + l2))


def _dd_add_into(
    h1: np.ndarray,
    l1: np.ndarray,
    h2: np.ndarray,
    l2: np.ndarray | None,
    a: np.ndarray,
    b: np.ndarray,
    c: np.ndarray,
) -> None:
    """_dd_add(h1, l1, h2, l2 or 0) written into h1, l1 (a, b, c: scratch of their shape)."""
    np.add(h1, h2, out=a)  # s
    np.subtract(a, h1, out=b)  # bb
    np.subtract(a, b, out=c)
    np.subtract(h1, c, out=c)  # h1 - (s - bb)
    np.subtract(h2, b, out=b)  # h2 - bb
    np.add(c, b, out=c)  # e
    np.add(l1, 0.0 if l2 is None else l2, out=b)  # l1 + l2
    np.add(c, b, out=c)  # e + (l1 + l2)
    np.add(a, c, out=h1)  # hi
    np.subtract(h1, a, out=b)
    np.subtract(c, b, out=l1)  # lo


def _two_prod_into(
    z: np.ndarray, p: np.ndarray, e: np.ndarray, a: np.ndarray, b: np.ndarray, c: np.ndarray
) -> None:
    """_two_prod(z, z) written into p (the product) and e (its rounding error)."""
    np.multiply(z, z, out=p)
    np.multiply(z, _SPLIT, out=a)  # ca
    np.subtract(a, z, out=b)
    np.subtract(a, b, out=a)  # ah = ca - (ca - z)
    np.subtract(z, a, out=b)  # al
    np.multiply(a, a, out=c)
    np.subtract(c, p, out=c)  # ah * bh - p
    np.multiply(a, b, out=e)
    np.add(c, e, out=c)  # + ah * bl
    np.multiply(b, a, out=e)
    np.add(c, e, out=c)  # + al * bh
    np.multiply(b, b, out=e)
    np.add(c, e, out=e)  # + al * bl


class Moments:
    """Per-time-step sufficient statistics of named fields; ``add`` one run, ``merge`` another Moments.

    fields: name -> shape of one run's series ((K,) or (K, C)); extrema: names that keep min and max too.
    """

    def __init__(self, fields: Mapping[str, tuple[int, ...]], extrema: tuple[str, ...] = ()) -> None:
        self.parts: dict[str, dict[str, np.ndarray]] = {}
        self._work: dict[tuple[Any, ...], list[np.ndarray]] = {}  # add()'s scratch buffers, per shape
        for name, shape in fields.items():
            p = {
                "count": np.zeros(shape[:1], dtype=np.int64),  # a run's components are present together
                "sum_hi": np.zeros(shape),
                "sum_lo": np.zeros(shape),
                "sq_hi": np.zeros(shape),
                "sq_lo": np.zeros(shape),
            }
            if name in extrema:
                p["min"] = np.full(shape, np.inf)
                p["max"] = np.full(shape, -np.inf)
            self.parts[name] = p

    def add(self, name: str, x: np.ndarray) -> None:
        """Add one run's series (NaN: no value at that sample); shorter series are padded with NaN.

        The same operations, in the same order, as _dd_add and _two_prod, written into preallocated
        buffers (3x faster than allocating each temporary: a campaign adds every run's 10 fields)."""
        p = self.parts[name]
        shape = p["sum_hi"].shape
        if shape not in self._work:
            self._work[shape] = [np.empty(shape) for _ in range(5)]
        v, z, a, b, c = self._work[shape]
        x = np.asarray(x, dtype=float)
        v.fill(np.nan)
        v[: len(x)] = x[: len(v)]
        ok = np.isfinite(v) if v.ndim == 1 else np.isfinite(v).all(axis=1)
        okb = ok if v.ndim == 1 else ok[:, None]
        z.fill(0.0)
        np.copyto(z, v, where=okb)  # where(ok, v, 0)
        p["count"] += ok
        _dd_add_into(p["sum_hi"], p["sum_lo"], z, None, a, b, c)
        sq, err = v, self._square_err(shape)  # v is free now: z*z, and its rounding error (Dekker)
        _two_prod_into(z, sq, err, a, b, c)
        _dd_add_into(p["sq_hi"], p["sq_lo"], sq, err, a, b, c)
        if "min" in p:
            np.minimum(p["min"], z, out=p["min"], where=okb)
            np.maximum(p["max"], z, out=p["max"], where=okb)

    def _square_err(self, shape: tuple[int, ...]) -> np.ndarray:
        key = ("err", *shape)
        if key not in self._work:
            self._work[key] = [np.empty(shape)]
        return self._work[key][0]

    def merge(self, other: Moments) -> None:
        """Add another Moments of the same fields (the order of merges does not matter)."""
        for name, p in self.parts.items():
            q = other.parts[name]
            p["count"] = p["count"] + q["count"]
            p["sum_hi"], p["sum_lo"] = _dd_add(p["sum_hi"], p["sum_lo"], q["sum_hi"], q["sum_lo"])
            p["sq_hi"], p["sq_lo"] = _dd_add(p["sq_hi"], p["sq_lo"], q["sq_hi"], q["sq_lo"])
            if "min" in p:
                p["min"] = np.minimum(p["min"], q["min"])
                p["max"] = np.maximum(p["max"], q["max"])

    # ----------------------------------------------------------------------------------------------
    # Results

    def count(self, name: str) -> np.ndarray:
        return self.parts[name]["count"]

    def _n(self, name: str) -> np.ndarray:
        p = self.parts[name]
        n = p["count"].astype(float)
        return n if p["sum_hi"].ndim == 1 else n[:, None]

    def total(self, name: str) -> np.ndarray:
        """The sum over runs (correctly rounded from the double-double)."""
        p = self.parts[name]
        return p["sum_hi"] + p["sum_lo"]

    def mean(self, name: str) -> np.ndarray:
        n = self._n(name)
        with np.errstate(invalid="ignore", divide="ignore"):
            return np.where(n > 0, self.total(name) / np.maximum(n, 1), np.nan)

    def rms(self, name: str) -> np.ndarray:
        p, n = self.parts[name], self._n(name)
        with np.errstate(invalid="ignore", divide="ignore"):
            return np.where(n > 0, np.sqrt((p["sq_hi"] + p["sq_lo"]) / np.maximum(n, 1)), np.nan)

    def std(self, name: str) -> np.ndarray:
        """The sample standard deviation (ddof 1; NaN with fewer than 2 runs): sqrt((Q - S^2/n) / (n-1)),
        Q - S^2/n formed in double-double."""
        p, n = self.parts[name], self._n(name)
        nn = np.maximum(n, 1)
        s_hi, s_lo = p["sum_hi"], p["sum_lo"]
        m_hi = s_hi / nn  # the mean as a double-double: m_hi + (S - m_hi n) / n
        ph, pl = _two_prod(m_hi, nn)
        m_lo = ((s_hi - ph) - pl + s_lo) / nn
        a, b = _two_prod(s_hi, m_hi)  # S * m in double-double
        b = b + (s_hi * m_lo + s_lo * m_hi)
        d_hi, d_lo = _dd_add(p["sq_hi"], p["sq_lo"], -a, -b)
        with np.errstate(invalid="ignore", divide="ignore"):
            var = np.maximum(d_hi + d_lo, 0.0) / np.maximum(n - 1, 1)
            return np.where(n > 1, np.sqrt(var), np.nan)

    def minimum(self, name: str) -> np.ndarray:
        p = self.parts[name]
        return np.where(p["count"] > 0, p["min"], np.nan)

    def maximum(self, name: str) -> np.ndarray:
        p = self.parts[name]
        return np.where(p["count"] > 0, p["max"], np.nan)

    # ----------------------------------------------------------------------------------------------
    # Flat form (Dask transfer, the campaign store)

    def to_arrays(self) -> dict[str, np.ndarray]:
        """{"<field>/<part>": array}; from_arrays() inverts it."""
        return {f"{name}/{k}": v for name, p in self.parts.items() for k, v in p.items()}

    @classmethod
    def from_arrays(cls, arrays: Mapping[str, np.ndarray]) -> Moments:
        m = cls({})
        for key, v in arrays.items():
            name, part = key.split("/")
            if part not in _PARTS:
                raise ValueError(f"{key}: not a part of a Moments field ({', '.join(_PARTS)})")
            m.parts.setdefault(name, {})[part] = np.asarray(v)
        return m

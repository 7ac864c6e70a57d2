"""Property-based robustness of the Python API (issue 8, item 2), with hypothesis.

Over lie, gravity, dynamics, filter and control, random inputs (random shapes, NaN, Inf, huge and tiny values,
matrices that are not rotations, covariances that are not positive definite, wrong Python types) must give
either a finite result of the documented shape or a ValueError/TypeError whose message names the argument:
never a crash, a hang (a watchdog aborts the process) or a silent NaN/Inf.

Settings: derandomize=True (CI is reproducible), deadline=None, max_examples per test chosen so the whole
file generates >= 1e5 inputs; the total is counted and printed at the end (and asserted when the whole file
runs).
"""

from __future__ import annotations

import faulthandler
import functools
import math
import os
import re
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import tse3gnc.control as control
import tse3gnc.dynamics as dynamics
import tse3gnc.filter as tfilter
import tse3gnc.gravity as gravity
import tse3gnc.lie as lie

# ---------------------------------------------------------------------------------------------------------
# Example counter and watchdog

COUNT: dict[str, int] = {}  # checked calls per property (an example may make several)
EXAMPLES: dict[str, int] = {}  # generated examples per test
TARGET_TOTAL = 100_000
SCALE = float(os.environ.get("TSE3GNC_HYPOTHESIS_SCALE", "1"))  # e.g. 0.1 for a quick local run


def examples(n: int) -> Any:
    return settings(
        max_examples=max(1, int(n * SCALE)),
        deadline=None,
        derandomize=True,
        database=None,
        suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large, HealthCheck.filter_too_much],
    )


def count(name: str) -> None:
    COUNT[name] = COUNT.get(name, 0) + 1


def counted(fn: Callable[..., Any]) -> Callable[..., Any]:
    """Innermost decorator (under @given): counts the examples hypothesis actually runs."""

    @functools.wraps(fn)
    def run(*args: Any, **kwargs: Any) -> Any:
        EXAMPLES[fn.__qualname__] = EXAMPLES.get(fn.__qualname__, 0) + 1
        return fn(*args, **kwargs)

    return run


@pytest.fixture(scope="module", autouse=True)
def watchdog_and_report(request: pytest.FixtureRequest) -> Any:
    # A hang inside the C++ code cannot be interrupted from Python: dump the stacks and abort instead.
    faulthandler.dump_traceback_later(600, exit=True)
    yield
    faulthandler.cancel_dump_traceback_later()
    total = sum(EXAMPLES.values())
    rep = request.config.pluginmanager.get_plugin("terminalreporter")
    lines = [
        f"hypothesis robustness: {total} generated examples in {len(EXAMPLES)} tests, "
        f"{sum(COUNT.values())} checked calls in {len(COUNT)} properties"
    ]
    lines += [f"  {k}: {v} calls" for k, v in sorted(COUNT.items())]
    if rep is not None:
        rep.write_line("")
        for line in lines:
            rep.write_line(line)
    else:  # pragma: no cover
        print("\n".join(lines))


# ---------------------------------------------------------------------------------------------------------
# Input strategies: cheap to draw (a kind, a shape and a seed; the values come from numpy's generator).

KINDS = (
    "normal",
    "normal",
    "normal",
    "small",
    "huge",
    "tiny",
    "nan",
    "inf",
    "ninf",
    "mixed",
    "zeros",
    "int",
    "bool",
    "big_int",
)
ODD = ("none", "str", "list_str", "complex", "ragged", "dict", "object", "scalar")


def _values(kind: str, shape: tuple[int, ...], rng: np.random.Generator) -> Any:
    n = int(np.prod(shape)) if shape else 1
    if kind == "normal":
        a = rng.normal(size=n) * 10.0 ** rng.integers(-3, 4)
    elif kind == "small":
        a = rng.normal(size=n) * 1e-9
    elif kind == "huge":
        a = rng.choice([-1.0, 1.0], size=n) * 10.0 ** rng.uniform(150, 308, size=n)
    elif kind == "tiny":
        a = rng.choice([-1.0, 1.0], size=n) * 10.0 ** rng.uniform(-323, -150, size=n)
    elif kind in ("nan", "inf", "ninf"):
        a = rng.normal(size=n)
        if n:
            a[rng.integers(0, n)] = {"nan": np.nan, "inf": np.inf, "ninf": -np.inf}[kind]
    elif kind == "mixed":
        pool = np.array([0.0, -0.0, 1.0, -1.0, 1e308, -1e308, 5e-324, np.pi, 1e-16, 1e16, np.nan, np.inf])
        a = pool[rng.integers(0, len(pool), size=n)]
    elif kind == "zeros":
        a = np.zeros(n)
    elif kind == "int":
        return rng.integers(-5, 6, size=shape)
    elif kind == "bool":
        return rng.integers(0, 2, size=shape).astype(bool)
    elif kind == "big_int":
        return np.full(shape, 2**62, dtype=np.int64)
    else:  # pragma: no cover
        raise AssertionError(kind)
    return a.reshape(shape)


def _odd(kind: str, shape: tuple[int, ...], rng: np.random.Generator) -> Any:
    if kind == "none":
        return None
    if kind == "str":
        return "1.0"
    if kind == "list_str":
        return [["a"] * 3] * 3 if len(shape) > 1 else ["a", "b", "c"]
    if kind == "complex":
        return (rng.normal(size=shape) + 1j).astype(complex)
    if kind == "ragged":
        return [[1.0, 2.0, 3.0], [1.0]]
    if kind == "dict":
        return {"x": 1.0}
    if kind == "object":
        return np.array([object()] * 3, dtype=object)
    return float(rng.normal())


@st.composite
def arrays(draw: Any, shape: tuple[int, ...], batch: bool = True, odd: bool = True) -> Any:
    """Mostly arrays of the documented trailing shape (with or without batch dimensions), sometimes a random
    shape, sometimes a non-array Python object; values from KINDS."""
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    form = draw(st.integers(0, 19))
    if form < 11:
        s = shape
    elif form < 15 and batch:
        s = tuple(int(k) for k in rng.integers(0, 4, size=rng.integers(1, 3))) + shape
    elif form < 18:
        s = tuple(int(k) for k in rng.integers(0, 5, size=rng.integers(0, 4)))
    else:
        return _odd(ODD[rng.integers(0, len(ODD))] if odd else "scalar", shape, rng)
    kind = KINDS[draw(st.integers(0, len(KINDS) - 1))]
    return _values(kind, s, rng)


def _rotation(rng: np.random.Generator) -> np.ndarray:
    q = rng.normal(size=4)
    q /= np.linalg.norm(q)
    w, x, y, z = q
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


@st.composite
def rotations(draw: Any, batch: bool = True) -> Any:
    """Rotation-like 3x3 inputs: valid, nearly valid (1e-9 off), not rotations (random, reflection, scaled,
    singular), near the identity and at pi, or any of the generic inputs."""
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    kind = draw(st.integers(0, 11))
    R = _rotation(rng)
    if kind <= 2:
        out = R
    elif kind == 3:
        out = R + 1e-9 * rng.normal(size=(3, 3))
    elif kind == 4:
        out = rng.normal(size=(3, 3))
    elif kind == 5:
        out = -R  # det -1: a reflection
    elif kind == 6:
        out = 2.0 * R
    elif kind == 7:
        out = np.zeros((3, 3))
    elif kind == 8:
        ax = rng.normal(size=3)
        ax /= np.linalg.norm(ax)
        out = 2 * np.outer(ax, ax) - np.eye(3)  # angle exactly pi
    elif kind == 9:
        out = np.eye(3) + 1e-15 * rng.normal(size=(3, 3))
    elif kind == 10 and batch:
        out = np.stack([_rotation(rng) for _ in range(int(rng.integers(0, 4)))] or [R])
    else:
        return draw(arrays((3, 3), batch=batch))
    return out


@st.composite
def transforms(draw: Any) -> Any:
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    if draw(st.integers(0, 3)) == 0:
        return draw(arrays((4, 4)))
    R = draw(rotations(batch=False))
    if not isinstance(R, np.ndarray) or R.shape != (3, 3):
        return R
    T = np.eye(4)
    T[:3, :3] = R
    T[:3, 3] = _values(KINDS[rng.integers(0, len(KINDS) - 4)], (3,), rng)
    if rng.integers(0, 5) == 0:
        T[3] = rng.normal(size=4)  # not homogeneous
    return T


@st.composite
def covariances(draw: Any, n: int) -> Any:
    """SPD, semi-definite, indefinite, asymmetric, huge/tiny scaled, diagonal (n,) or generic inputs."""
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    kind = draw(st.integers(0, 9))
    A = rng.normal(size=(n, n))
    if kind <= 2:
        return A @ A.T + n * np.eye(n)
    if kind == 3:
        v = rng.normal(size=(n, 1))
        return v @ v.T  # rank one
    if kind == 4:
        return A + A.T  # indefinite
    if kind == 5:
        return A @ A.T + np.eye(n) + np.triu(np.ones((n, n)), 1)  # not symmetric
    if kind == 6:
        return (A @ A.T + np.eye(n)) * 10.0 ** rng.choice([-300, -200, 200, 300])
    if kind == 7:
        return np.abs(rng.normal(size=n)) * 10.0 ** rng.integers(-6, 7)
    if kind == 8:
        return rng.normal(size=n)  # some negative variances
    return draw(arrays((n, n), batch=False))


def floats() -> Any:
    return st.one_of(
        st.floats(allow_nan=True, allow_infinity=True),
        st.floats(min_value=-1e3, max_value=1e3),
        st.sampled_from([0.0, -0.0, 1e-300, 1e300, 5e-324, -1.0, math.nan, math.inf]),
        st.integers(-10, 10),
        st.sampled_from([None, "1.0", [1.0], True]),
    )


def pos_floats() -> Any:
    return st.one_of(st.floats(min_value=1e-3, max_value=1e4), floats())


# ---------------------------------------------------------------------------------------------------------
# The property


class Bad(AssertionError):
    pass


def _names_argument(msg: str, names: Sequence[str]) -> bool:
    low = msg.lower()
    return any(re.search(r"(?<![a-z0-9_])" + re.escape(n.lower()) + r"(?![a-z0-9_])", low) for n in names)


def _finite_tree(x: Any) -> bool:
    if isinstance(x, (tuple, list)):
        return all(_finite_tree(v) for v in x)
    if isinstance(x, dict):
        return all(_finite_tree(v) for v in x.values())
    if isinstance(x, (str, bool, type(None))):
        return True
    a = np.asarray(x)
    if a.dtype.kind in "biu":
        return True
    if a.dtype.kind not in "fc":
        return True
    return bool(np.all(np.isfinite(a)))


def check(
    prop: str,
    fn: Callable[..., Any],
    args: Sequence[Any],
    names: Sequence[str],
    shape: Callable[[Any], bool] | None = None,
    kwargs: dict[str, Any] | None = None,
    allow_inf_where: Callable[[], Any] | None = None,
) -> Any:
    """Call fn(*args); it must return a finite result (of a shape accepted by `shape`) or raise ValueError /
    TypeError naming one of `names`. Returns the result, or None if it raised."""
    count(prop)
    try:
        out = fn(*args, **(kwargs or {}))
    except (ValueError, TypeError) as exc:
        msg = str(exc)
        if not _names_argument(msg, names):
            raise Bad(f"{prop}: {type(exc).__name__} does not name any of {list(names)}: {msg!r}") from exc
        return None
    except Exception as exc:  # anything else is a bug: the API promises ValueError/TypeError
        raise Bad(f"{prop}: raised {type(exc).__name__} (not ValueError/TypeError): {exc}") from exc
    if allow_inf_where is not None and np.all(np.isfinite(out) | (np.isposinf(out) & allow_inf_where())):
        pass
    elif not _finite_tree(out):
        raise Bad(f"{prop}: returned a non-finite result for inputs {args!r}: {out!r}")
    if shape is not None and not shape(out):
        raise Bad(
            f"{prop}: result of unexpected shape {np.shape(out)} for inputs of shapes "
            f"{[np.shape(a) if isinstance(a, np.ndarray) else type(a).__name__ for a in args]}"
        )
    return out


def batched(x: Any, inner_in: tuple[int, ...], inner_out: tuple[int, ...]) -> Callable[[Any], bool]:
    """Output shape = batch + inner_out where the input was batch + inner_in."""
    try:
        s = np.shape(x)
    except ValueError:  # a ragged list: no shape, the call must raise
        return lambda out: False
    k = len(inner_in)
    batch = s[: len(s) - k] if k else s

    def ok(out: Any) -> bool:
        return tuple(np.shape(out)) == tuple(batch) + inner_out

    return ok


# ---------------------------------------------------------------------------------------------------------
# lie

LIE_VEC: list[tuple[str, int, tuple[int, ...], str]] = [
    ("hat", 3, (3, 3), "w"),
    ("so3_exp", 3, (3, 3), "theta"),
    ("so3_left_jacobian", 3, (3, 3), "theta"),
    ("so3_right_jacobian", 3, (3, 3), "theta"),
    ("so3_left_jacobian_inv", 3, (3, 3), "theta"),
    ("so3_right_jacobian_inv", 3, (3, 3), "theta"),
    ("se3_hat", 6, (4, 4), "xi"),
    ("se3_exp", 6, (4, 4), "xi"),
    ("se3_ad", 6, (6, 6), "xi"),
    ("se3_coad", 6, (6, 6), "xi"),
    ("se3_left_jacobian", 6, (6, 6), "xi"),
    ("se3_right_jacobian", 6, (6, 6), "xi"),
    ("se3_left_jacobian_inv", 6, (6, 6), "xi"),
    ("se3_right_jacobian_inv", 6, (6, 6), "xi"),
]


@pytest.mark.parametrize("fname, n, out, arg", LIE_VEC, ids=[c[0] for c in LIE_VEC])
def test_lie_vector_functions(fname: str, n: int, out: tuple[int, ...], arg: str) -> None:
    fn = getattr(lie, fname)

    @examples(3000)
    @given(x=arrays((n,)))
    @counted
    def prop(x: Any) -> None:
        check(f"lie.{fname}", fn, (x,), [arg], batched(x, (n,), out))

    prop()


@examples(4000)
@given(W=arrays((3, 3)))
@counted
def test_lie_vee(W: Any) -> None:
    check("lie.vee", lie.vee, (W,), ["W"], batched(W, (3, 3), (3,)))


@examples(4000)
@given(X=arrays((4, 4)))
@counted
def test_lie_se3_vee(X: Any) -> None:
    check("lie.se3_vee", lie.se3_vee, (X,), ["X"], batched(X, (4, 4), (6,)))


@examples(5000)
@given(R=rotations())
@counted
def test_lie_so3_log(R: Any) -> None:
    out = check("lie.so3_log", lie.so3_log, (R,), ["R"], batched(R, (3, 3), (3,)))
    if out is not None:
        assert np.all(np.linalg.norm(np.reshape(out, (-1, 3)), axis=1) <= math.pi * (1 + 1e-12))


@examples(4000)
@given(T=transforms())
@counted
def test_lie_se3_log(T: Any) -> None:
    check("lie.se3_log", lie.se3_log, (T,), ["T"], batched(T, (4, 4), (6,)))


@examples(4000)
@given(T=transforms())
@counted
def test_lie_se3_adjoint(T: Any) -> None:
    check("lie.se3_adjoint", lie.se3_adjoint, (T,), ["T"], batched(T, (4, 4), (6, 6)))


# ---------------------------------------------------------------------------------------------------------
# gravity

FIELD_NAMES = ["mu", "c20", "c22", "r_ref", "a", "b", "c", "x", "field"]


@st.composite
def fields(draw: Any) -> Any:
    """A valid field (most of the time) or the exception its construction raised (checked as a property)."""
    kind = draw(st.integers(0, 2))
    if kind == 0:
        return ("PointMass", (draw(pos_floats()),))
    if kind == 1:
        return ("Degree2", (draw(pos_floats()), draw(floats()), draw(floats()), draw(pos_floats())))
    return (
        "ExactEllipsoid",
        (draw(pos_floats()), draw(pos_floats()), draw(pos_floats()), draw(pos_floats())),
    )


def make_field(spec: Any, prop: str) -> Any:
    name, args = spec
    return check(prop, getattr(gravity, name), args, FIELD_NAMES)


GOOD_FIELDS = [
    gravity.PointMass(5.2),
    gravity.Degree2(5.2, -0.0279809, 0.0051688, 282.5),
    gravity.ExactEllipsoid(5.2, 282.5, 267.5, 254.0),
]


@examples(6000)
@given(spec=fields())
@counted
def test_gravity_constructors(spec: Any) -> None:
    make_field(spec, "gravity.constructor")


@st.composite
def positions(draw: Any) -> Any:
    """Positions: mostly outside a Bennu-sized body (300 m .. 1e7 m), some inside, on the surface, at the
    centre, or generic inputs."""
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    kind = draw(st.integers(0, 5))
    if kind <= 2:
        n = rng.normal(size=(int(rng.integers(1, 4)), 3)) if kind == 2 else rng.normal(size=3)
        return n / np.linalg.norm(n, axis=-1, keepdims=True) * 10 ** rng.uniform(2.45, 7)
    if kind == 3:
        return np.array([282.5, 0.0, 0.0]) * (1 + 1e-15 * rng.normal())
    return draw(arrays((3,)))


@pytest.mark.parametrize("method", ["potential", "acceleration", "hessian", "inside"])
def test_gravity_field_methods(method: str) -> None:
    inner = {"potential": (), "acceleration": (3,), "hessian": (3, 3), "inside": ()}[method]

    @examples(3000)
    @given(which=st.integers(0, 2), x=positions())
    @counted
    def prop(which: int, x: Any) -> None:
        f = GOOD_FIELDS[which]
        check(f"gravity.{method}", getattr(f, method), (x,), ["x"], batched(x, (3,), inner))

    prop()


@examples(4000)
@given(spec=fields(), x=positions())
@counted
def test_gravity_random_field_acceleration(spec: Any, x: Any) -> None:
    f = make_field(spec, "gravity.constructor+acceleration")
    if f is not None:
        check("gravity.random_field.acceleration", f.acceleration, (x,), ["x"], batched(x, (3,), (3,)))


@examples(5000)
@given(
    which=st.integers(0, 2),
    R=rotations(),
    r=positions(),
    m=pos_floats(),
    J=st.one_of(covariances(3), arrays((3,))),
)
@counted
def test_gravity_rigid_body_wrench(which: int, R: Any, r: Any, m: Any, J: Any) -> None:
    out = check(
        "gravity.rigid_body_wrench",
        gravity.rigid_body_wrench,
        (GOOD_FIELDS[which], R, r, m, J),
        ["R", "r", "m", "J", "field"],
    )
    if out is not None:
        M, F = out
        assert np.shape(M) == np.shape(F) and np.shape(M)[-1:] == (3,)


@examples(4000)
@given(which=st.integers(0, 2), r=positions(), w=floats(), t=floats())
@counted
def test_gravity_point_acceleration(which: int, r: Any, w: Any, t: Any) -> None:
    check(
        "gravity.point_acceleration",
        gravity.point_acceleration,
        (GOOD_FIELDS[which], r, w, t),
        ["r", "spin_rate", "t", "field"],
        batched(r, (3,), (3,)),
    )


@examples(3000)
@given(a=pos_floats(), b=pos_floats(), c=pos_floats())
@counted
def test_gravity_ellipsoid_coefficients(a: Any, b: Any, c: Any) -> None:
    check(
        "gravity.ellipsoid_coefficients",
        gravity.ellipsoid_coefficients,
        (a, b, c),
        ["a", "b", "c"],
        lambda out: len(out) == 3,
    )


# ---------------------------------------------------------------------------------------------------------
# dynamics

BODY = dynamics.RigidBody(60.0, [4.97, 6.16, 8.37])


@examples(5000)
@given(m=pos_floats(), J=st.one_of(covariances(3), arrays((3,)), st.just([1.0, 2.0, 8.0])))
@counted
def test_dynamics_rigid_body(m: Any, J: Any) -> None:
    b = check("dynamics.RigidBody", dynamics.RigidBody, (m, J), ["mass", "inertia"])
    if b is not None:
        assert b.mass > 0 and np.all(np.linalg.eigvalsh(b.inertia) > 0)


@examples(5000)
@given(V=arrays((6,), batch=False), u=arrays((6,), batch=False))
@counted
def test_dynamics_twist_rate(V: Any, u: Any) -> None:
    check("dynamics.twist_rate", dynamics.twist_rate, (BODY, V, u), ["V", "u"], lambda o: np.shape(o) == (6,))


@st.composite
def states(draw: Any) -> Any:
    """(R, r, omega, v): mostly sane (outside Bennu, rates up to 3 rad/s, 1 m/s), with any component bad."""
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    n = rng.normal(size=3)
    R, r = _rotation(rng), n / np.linalg.norm(n) * rng.uniform(400, 5000)
    w, v = rng.normal(size=3), rng.normal(size=3)
    parts = [R, r, w, v]
    bad = draw(st.integers(0, 7))
    if bad < 4:
        parts[bad] = draw(rotations(batch=False)) if bad == 0 else draw(arrays((3,), batch=False))
    if bad == 6:
        return draw(st.sampled_from([None, 1.0, "state", (R, r, w)]))
    return tuple(parts)


@examples(1500)
@given(
    x=states(),
    dt=floats(),
    steps=st.integers(-1, 3),
    method=st.sampled_from(["lgvi", "rkmk4", "euler"]),
    wrench=st.one_of(st.none(), arrays((6,), batch=False)),
)
@counted
def test_dynamics_propagate(x: Any, dt: Any, steps: int, method: str, wrench: Any) -> None:
    if not isinstance(x, tuple):
        x = (x, np.zeros(3), np.zeros(3), np.zeros(3))
    if isinstance(dt, float) and math.isfinite(dt) and abs(dt) > 10:
        dt = math.copysign(10.0, dt)  # keep runs short: a valid dt of 1e300 would just take a while
    out = check(
        "dynamics.propagate",
        dynamics.propagate,
        (BODY, GOOD_FIELDS[1], 4.06e-4, *x, dt, steps),
        # A trajectory leaving the domain raises "propagation failed at step k (t, r): ..."
        ["R0", "r0", "omega0", "v0", "dt", "steps", "method", "wrench", "body", "field", "propagation"],
        kwargs={"method": method, "wrench": wrench},
    )
    if out is not None:
        assert np.shape(out["R"]) == (steps + 1, 3, 3) and np.shape(out["r"]) == (steps + 1, 3)


# ---------------------------------------------------------------------------------------------------------
# filter

Q0 = np.repeat([1e-3, 1.0, 1e-2, 10.0], 3) ** 2
R0 = np.repeat([0.5, 100.0, 0.2, 200.0], 3) ** 2
X0 = (np.eye(3), np.array([1600.0, -1300.0, -1000.0]), np.array([2.0, 1.0, 1.7]), np.array([0.1, 0.0, 0.0]))


def _filter_from_parts(cls: Any) -> Callable[..., Any]:
    """cls(Tse3Model(body, field, spin_rate), x0, P0, Q, R, options) from the flat arguments the checks
    name (alpha only for the UKF; every error names the flat argument)."""

    def make(
        body: Any,
        field: Any,
        spin_rate: Any,
        Q: Any,
        R: Any,
        x0: Any,
        P0: Any,
        alpha: Any = 1e-3,
        gate: Any = None,
    ) -> Any:
        model = tfilter.Tse3Model(body, field, spin_rate)
        opt = tfilter.UkfOptions(alpha, gate) if cls is tfilter.Ukf else tfilter.FilterOptions(gate)
        return cls(model, x0, P0, Q, R, opt)

    return make


UKF_NAMES = [
    "Q",
    "R",
    "P0",
    "x0",
    "alpha",
    "gate",
    "bias",
    "spin_rate",
    "measurement",
    "method",
    "substeps",
    "t0",
    "body",
    "field",
]


def _filter_ok(f: Any) -> None:
    R, r, w, v = f.state
    P = f.P
    assert all(np.all(np.isfinite(a)) for a in (R, r, w, v, P)), "filter state not finite"
    assert np.allclose(P, P.T, rtol=0, atol=0), "P not symmetric"
    np.linalg.cholesky(P)  # P stays positive definite
    assert np.allclose(R.T @ R, np.eye(3), atol=1e-9)


@examples(2500)
@given(
    Q=covariances(12),
    R=covariances(12),
    P0=covariances(12),
    alpha=st.one_of(st.sampled_from([1e-3, 0.5, 1.0]), floats(), arrays((3,), batch=False)),
    gate=st.one_of(st.none(), floats()),
    x0=states(),
)
@counted
def test_filter_construction(Q: Any, R: Any, P0: Any, alpha: Any, gate: Any, x0: Any) -> None:
    f = check(
        "filter.Ukf",
        _filter_from_parts(tfilter.Ukf),
        (BODY, GOOD_FIELDS[1], 4.06e-4, Q, R, x0, P0),
        UKF_NAMES,
        kwargs={"alpha": alpha, "gate": gate},
    )
    if f is not None:
        _filter_ok(f)


@pytest.mark.parametrize("cls", ["Ukf", "Ekf", "Iekf"])
@examples(1500)
@given(
    P0=covariances(12),
    u=arrays((6,), batch=False),
    dt=floats(),
    z=arrays((12,), batch=False),
    noise=arrays((12,), batch=False),
)
@counted
def test_filter_steps(cls: str, P0: Any, u: Any, dt: Any, z: Any, noise: Any) -> None:
    # A valid filter (the UKF, the EKF or the invariant EKF) fed bad steps: every call returns a status or
    # raises naming the argument, and the filter state stays finite, symmetric and positive definite
    # whatever happened.
    make = _filter_from_parts(getattr(tfilter, cls))
    try:
        f = make(BODY, GOOD_FIELDS[1], 4.06e-4, Q0, R0, X0, P0, gate=42.6)
    except (ValueError, TypeError):
        f = make(BODY, GOOD_FIELDS[1], 4.06e-4, Q0, R0, X0, R0, gate=42.6)
    if isinstance(dt, float) and math.isfinite(dt) and abs(dt) > 10:
        dt = math.copysign(10.0, dt)
    st1 = check("filter.Ukf.predict", f.predict, (u, dt), ["u", "dt"])
    if st1 is not None:
        assert st1 in (
            "ok",
            "repaired",
            "rejected",
            "non_finite_input",
            "invalid_argument",
            "inside_body",
            "not_converged",
        )
    _filter_ok(f)
    zz = z
    if isinstance(noise, np.ndarray) and noise.shape == (12,) and noise.dtype.kind == "f":
        zm = check(
            "filter.measure",
            tfilter.measure,
            (f.state, "pose", noise),
            ["state", "noise", "measurement"],
            lambda o: np.shape(o) == (12,),
        )
        if zm is not None:
            zz = zm
    res = check("filter.Ukf.update", f.update, (zz,), ["z"])
    if res is not None:
        assert res.status in ("ok", "repaired", "gated", "rejected", "non_finite_input")
        if res.status in ("ok", "repaired"):
            assert math.isfinite(res.nis) and res.nis >= 0 and np.all(np.isfinite(res.residual))
        elif res.status == "gated":  # an absurd z may overflow the NIS to +inf: gated, never NaN
            assert res.nis >= 0 and not math.isnan(res.nis)
    _filter_ok(f)


@examples(4000)
@given(a=states(), b=states(), P=covariances(12))
@counted
def test_filter_nees(a: Any, b: Any, P: Any) -> None:
    out = check("filter.nees", tfilter.nees, (a, b, P), ["true_state", "est_state", "P"])
    if out is not None:
        assert out >= 0


@examples(4000)
@given(
    zm=arrays((12,), batch=False),
    zp=arrays((12,), batch=False),
    meas=st.sampled_from(["pose", "se3_log", "x"]),
)
@counted
def test_filter_residual(zm: Any, zp: Any, meas: str) -> None:
    check(
        "filter.residual",
        tfilter.residual,
        (zm, zp, meas),
        ["z_meas", "z_pred", "measurement"],
        lambda o: np.shape(o) == (12,),
    )


@examples(4000)
@given(p=arrays(()), dof=floats())
@counted
def test_filter_chi2(p: Any, dof: Any) -> None:
    q = check(
        "filter.chi2_quantile",
        tfilter.chi2_quantile,
        (p, dof),
        ["p", "dof"],
        lambda o: np.shape(o) == np.shape(p),
        allow_inf_where=lambda: np.asarray(p) == 1,  # the quantile at p = 1 is +inf, exactly
    )
    del q
    check("filter.chi2_cdf", tfilter.chi2_cdf, (p, dof), ["x", "dof"], lambda o: np.shape(o) == np.shape(p))


# ---------------------------------------------------------------------------------------------------------
# control

CTRL = control.TrackingController(60.0, [4.97, 6.16, 8.37], max_force=1e4, max_torque=20.0)
CTRL_NAMES = ["mass", "inertia", "k1", "k2", "kappa", "a", "frame", "max_force", "max_torque", "saturation"]


@examples(4000)
@given(
    m=pos_floats(),
    J=st.one_of(covariances(3), arrays((3,), batch=False)),
    k1=st.one_of(st.just((0.2, 1.0)), st.tuples(floats(), floats()), floats()),
    kappa=pos_floats(),
    a=st.one_of(st.just((1.2, 1.1, 1.0)), st.tuples(floats(), floats(), floats()), floats()),
    fmax=st.one_of(st.none(), floats()),
)
@counted
def test_control_constructor(m: Any, J: Any, k1: Any, kappa: Any, a: Any, fmax: Any) -> None:
    check(
        "control.TrackingController",
        control.TrackingController,
        (m, J),
        CTRL_NAMES,
        kwargs={"k1": k1, "kappa": kappa, "a": a, "max_force": fmax},
    )


@st.composite
def references(draw: Any) -> Any:
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    kind = draw(st.integers(0, 5))
    R, r = _rotation(rng), rng.normal(size=3) * 1e3
    if kind <= 2:
        return (R, r, rng.normal(size=3))
    if kind == 3:
        return {"R": draw(rotations(batch=False)), "r": draw(arrays((3,), batch=False))}
    if kind == 4:
        return (R, draw(arrays((3,), batch=False)))
    return draw(st.sampled_from([None, 3.0, "ref", (R,), {"r": r}]))


@examples(6000)
@given(x=states(), ref=references(), gw=st.one_of(st.none(), arrays((6,), batch=False)))
@counted
def test_control_wrench(x: Any, ref: Any, gw: Any) -> None:
    u = check(
        "control.wrench",
        CTRL.wrench,
        (x, ref, gw),
        [
            "state",
            "reference",
            "gravity_wrench",
            "R",
            "r",
            "omega",
            "v",
            "ref_R",
            "ref_r",
            "ref_v",
            "ref_a",
            "ref_omega",
            "ref_omega_dot",
        ],
        lambda o: np.shape(o)[-1:] == (6,),
    )
    if u is not None:
        assert np.all(np.linalg.norm(u[..., 3:], axis=-1) <= 1e4 * (1 + 1e-12))
        assert np.all(np.linalg.norm(u[..., :3], axis=-1) <= 20.0 * (1 + 1e-12))


@examples(4000)
@given(R=rotations(batch=False), a=st.one_of(st.just((1.2, 1.1, 1.0)), arrays((3,), batch=False)))
@counted
def test_control_morse(R: Any, a: Any) -> None:
    check("control.morse", control.morse, (R, a), ["eps_R", "a"])


def test_zz_total_examples(request: pytest.FixtureRequest) -> None:
    total = sum(EXAMPLES.values())
    ran_all = request.config.option.keyword == "" and not request.config.option.markexpr and SCALE == 1.0
    if (
        ran_all
        and len(request.session.items) > 0
        and all(i.module is request.module for i in request.session.items)
    ):
        assert total >= TARGET_TOTAL, f"only {total} generated inputs (target {TARGET_TOTAL})"
    print(f"total generated examples: {total}, checked calls: {sum(COUNT.values())}")

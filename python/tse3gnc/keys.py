"""One key of a scenario table (tse3gnc.schema): its canonical name, kind, shape, checks and C++ field."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

__all__ = ["Key"]


@dataclass(frozen=True)
class Key:
    """One key of a table: its canonical name (with unit suffix), kind, shape, checks and C++ field."""

    name: str
    kind: str  # "float", "int", "bool", "str", "vec"
    shape: tuple[int, ...] = ()
    required: bool = True
    default: Any = None
    choices: tuple[str, ...] = ()
    check: Callable[[Any], bool] | None = None
    expect: str = ""  # human description of the valid range
    field: str | None = None  # the ClosedLoopConfig field it sets as is (range-checked in C++)

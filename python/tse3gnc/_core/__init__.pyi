"""
tse3gnc compiled core (C++/Eigen). Use the tse3gnc package, not this module directly.
"""
from __future__ import annotations
from . import lie
from . import dynamics
from . import filter
from . import control
from . import sim
from . import sensors
__all__: list[str] = ['control', 'dynamics', 'filter', 'lie', 'sensors', 'sim']

"""tse3gnc: guidance, navigation and control of a rigid spacecraft on SE(3)/TSE(3) near small bodies.

Conventions (DESIGN.md section 2): SI units; rotation first in every tangent vector, twist and wrench
([Theta; rho], [omega; v], [M; F]); R maps spacecraft-frame components to the inertial frame N.
"""

from __future__ import annotations

import os as _os

# Developer builds: a CMake build tree can provide the compiled module (TSE3GNC_CORE_DIR=<build>/python/tse3gnc).
_dev = _os.environ.get("TSE3GNC_CORE_DIR")
if _dev:
    __path__.append(_dev)  # type: ignore[name-defined]  # noqa: F821

from . import _core  # noqa: E402

__version__ = "0.1.0"
__all__ = ["_core", "__version__"]

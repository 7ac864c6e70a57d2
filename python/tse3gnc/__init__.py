"""tse3gnc: guidance, navigation and control of a rigid spacecraft on SE(3)/TSE(3) near small bodies.

Conventions (docs/design.md section 2): SI units; rotation first in every tangent vector, twist and wrench
([Theta; rho], [omega; v], [M; F]); R maps spacecraft-frame components to the inertial frame N.

    from tse3gnc import Scenario, run
    result = run(Scenario.load("bennu"), seed=0)
"""

from __future__ import annotations

import os as _os
from typing import Any

# Developer builds: a CMake build tree can provide the module (TSE3GNC_CORE_DIR=<build>/python/tse3gnc).
_dev = _os.environ.get("TSE3GNC_CORE_DIR")
if _dev:
    __path__.append(_dev)  # type: ignore[name-defined]  # noqa: F821

from . import _core  # noqa: E402, F401
from .results import Result  # noqa: E402
from .run import run  # noqa: E402
from .scenario import Scenario, ScenarioError, list_scenarios  # noqa: E402

__version__ = "0.1.0"


def montecarlo(*args: Any, **kwargs: Any) -> dict[str, Any]:
    """A Monte Carlo campaign on Dask (see tse3gnc.campaign.montecarlo); imported on first use."""
    from .campaign import montecarlo as _mc

    return _mc(*args, **kwargs)


__all__ = ["Result", "Scenario", "ScenarioError", "list_scenarios", "montecarlo", "run", "__version__"]

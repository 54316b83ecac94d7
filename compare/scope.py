"""Which solvers run a sub-case: each solver's cheap scope check (its check_supported(subcase), beside
analyze), loaded by module name like analyze; nothing is computed."""

from __future__ import annotations

import importlib
from collections.abc import Mapping

from cases import SubCase, UnsupportedFeature

from .solvers import solver_modules


def refusals(subcase: SubCase, modules: Mapping[str, str] | None = None) -> dict[str, str | None]:
    """Solver name -> None if it runs the sub-case, else the features it refuses (a sub-case waiting for its
    airfoil tables is refused by every solver: there is nothing to run). ``modules`` defaults to every installed
    solver (compare.solvers)."""
    modules = solver_modules() if modules is None else modules
    out: dict[str, str | None] = {}
    for solver, module_name in modules.items():
        if subcase.status != "ready":
            out[solver] = subcase.status.replace("_", " ")
            continue
        check = getattr(importlib.import_module(module_name), "check_supported", None)
        try:
            if check is not None:
                check(subcase)
        except UnsupportedFeature as exc:
            out[solver] = exc.feature
        else:
            out[solver] = None
    return out


def runnable_by(subcases, modules: Mapping[str, str] | None = None) -> list[str]:
    """The solvers that run every one of the sub-cases."""
    modules = solver_modules() if modules is None else modules
    refused = [refusals(s, modules) for s in subcases]
    return [solver for solver in modules if all(r[solver] is None for r in refused)]

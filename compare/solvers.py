"""The solvers compare can run: found through the `whirlpair.solvers` entry-point group, or registered by a call.

An entry point's name is the solver's name (the `--solvers` value, the `solver` column of every table); its
value is a module with ``analyze(subcase) -> cases.results.Result``. The module may also say
``SOLVER_VERSION`` (default: its distribution's version), ``NUMERICS_SECTION`` (the case section holding its
numerics, default none) and ``DESCRIPTION`` (one line). solver_modal and solver_fem register themselves this way
in pyproject.toml, so compare names no solver module itself.
"""

from __future__ import annotations

import dataclasses
import importlib
from dataclasses import dataclass
from importlib import metadata

from cases.schema import Numerics

ENTRY_POINT_GROUP = "whirlpair.solvers"

REGISTERED: dict[str, str] = {}
"""Solvers registered by ``register_solver`` (name -> module), beside those of the entry points."""


class SolverNotFound(LookupError):
    """A solver name that is neither an entry point nor registered; the message lists the installed ones."""


@dataclass(frozen=True, kw_only=True)
class SolverInfo:
    """What `whirlpair solvers` lists about one installed solver."""

    name: str
    module: str
    version: str
    numerics_section: str | None
    description: str


def register_solver(name: str, module: str) -> None:
    """Make ``module`` (importable, with ``analyze``) the solver ``name`` in this process: the programmatic twin
    of an entry point, for a script or test that cannot install a distribution."""
    REGISTERED[name] = module


def solver_modules() -> dict[str, str]:
    """Every installed solver, name -> module: the entry points, then the registered ones (which win a name)."""
    found = {ep.name: ep.value.split(":")[0] for ep in metadata.entry_points(group=ENTRY_POINT_GROUP)}
    return {**found, **REGISTERED}


def module_of(name: str, modules: dict[str, str] | None = None) -> str:
    modules = solver_modules() if modules is None else modules
    if name not in modules:
        known = ", ".join(sorted(modules)) or "none"
        raise SolverNotFound(f"no solver named '{name}' is installed (installed: {known}; a solver is an entry "
                             f"point of the group '{ENTRY_POINT_GROUP}', see README 'Adding a solver')")
    return modules[name]


def solver_info(name: str, module: str) -> SolverInfo:
    """Import the solver's module and read what it says about itself."""
    loaded = importlib.import_module(module)
    version = getattr(loaded, "SOLVER_VERSION", None) or _distribution_version(module)
    doc = " ".join((loaded.__doc__ or "").strip().split("\n\n")[0].split())  # the docstring's first paragraph
    sections = {f.name for f in dataclasses.fields(Numerics)}
    section = getattr(loaded, "NUMERICS_SECTION", None) or (name if name in sections else None)
    return SolverInfo(name=name, module=module, version=version, numerics_section=section,
                      description=getattr(loaded, "DESCRIPTION", None) or doc)


def _distribution_version(module: str) -> str:
    top = module.split(".")[0]
    names = metadata.packages_distributions().get(top, [])
    try:
        return metadata.version(names[0]) if names else "unknown"
    except metadata.PackageNotFoundError:
        return "unknown"

"""compare: runs both solvers, tracks and labels modes, finds flutter speeds, diffs against tolerances,
reports; the CLI.

Public API (nothing but tests and the CLI imports this package, docs/design.md):

- running: ``plan``, ``run``, ``Task``, ``Outcome``, ``InlineExecutor``, ``ResultCache``;
- analysis: ``analyze_subcase`` (tracking, matching, labels, flutter per solver),
  ``compare_run`` (a run's tables -> ``Comparison`` with eigen, trim, flutter,
  differences and summary tables), ``Tolerances``;
- pieces: ``track_modes``, ``match_modes``, ``characterize``, ``flutter_speed``, ``mac``;
- output: ``outcome_tables``, ``write_run``, ``read_run``, ``write_outputs``, ``write_report``.
"""

import importlib

_EXPORTS = {
    "Comparison": "study",
    "FlutterResult": "flutter",
    "InlineExecutor": "runner",
    "ModeTracks": "tracking",
    "Outcome": "runner",
    "ResultCache": "cache",
    "RunTables": "store",
    "SubcaseAnalysis": "analysis",
    "Task": "runner",
    "Tolerances": "tolerances",
    "analyze_subcase": "analysis",
    "characterize": "labels",
    "compare_run": "study",
    "coordinate_scales": "coordinates",
    "flutter_speed": "flutter",
    "mac": "coordinates",
    "match_modes": "matching",
    "outcome_tables": "store",
    "plan": "runner",
    "read_run": "store",
    "run": "runner",
    "track_modes": "tracking",
    "write_outputs": "study",
    "write_report": "report",
    "write_run": "store",
}
__all__ = sorted(_EXPORTS)


def __getattr__(name: str):
    # imported on first use, so `whirlpair cases` does not pay for matplotlib and scipy.optimize
    if name not in _EXPORTS:
        raise AttributeError(f"module 'compare' has no attribute {name!r}")
    return getattr(importlib.import_module(f".{_EXPORTS[name]}", __name__), name)

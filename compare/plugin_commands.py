"""`whirlpair solvers` (the installed solvers) and `whirlpair import` (a table from elsewhere as one more solver)."""

from __future__ import annotations

import argparse
from pathlib import Path

from cases.results import write_table

from .command_support import UsageError, select
from .imported import TableImportError, import_table
from .solvers import ENTRY_POINT_GROUP, solver_info, solver_modules
from .tracking import GIVEN_MODE


def _solvers(args: argparse.Namespace) -> int:
    infos = [solver_info(name, module) for name, module in sorted(solver_modules().items())]
    print(f"{'name':<10} {'version':<10} {'numerics':<10} {'module':<22} description")
    for info in infos:
        description = info.description if len(info.description) <= 80 else info.description[:77] + "..."
        print(f"{info.name:<10} {info.version:<10} {info.numerics_section or '-':<10} {info.module:<22} "
              f"{description}")
    print(f"({len(infos)} solvers: entry points of '{ENTRY_POINT_GROUP}', or compare.solvers.register_solver)")
    return 0


def _import(args: argparse.Namespace) -> int:
    subcases = select(args.case, False)
    if args.solver in solver_modules():
        raise UsageError(f"--solver {args.solver}: an installed solver has that name; give the imported results "
                         "another (e.g. the code's name)")
    try:
        table = import_table(args.table, args.solver, subcases)
    except TableImportError as exc:
        raise UsageError(str(exc)) from None
    out = args.out.with_suffix("")
    write_table(table, out.parent, out.name, {"imported_from": str(args.table)})
    for subcase_id, rows in table.groupby("subcase_id", sort=False):
        speeds = rows["speed_kt"].nunique()
        if GIVEN_MODE in rows:
            modes = ", ".join(dict.fromkeys(rows[GIVEN_MODE]))
            print(f"{subcase_id}: {len(rows)} roots at {speeds} airspeeds, named modes: {modes}")
        else:
            print(f"{subcase_id}: {len(rows)} roots at {speeds} airspeeds, with shapes")
    print(f"wrote {out}.parquet and {out}.csv as solver '{args.solver}'; compare with "
          f"`whirlpair compare ... --imported {out}.parquet`")
    return 0


def add_plugin_commands(commands) -> None:
    """Add solvers and import to the `whirlpair` subparsers."""
    p = commands.add_parser("solvers", help="list the installed solvers (name, version, numerics section, module)")
    p.set_defaults(run=_solvers)
    p = commands.add_parser("import", help="turn an eigen table or named-mode frequency/damping curves from "
                            "elsewhere into results compare treats as one more solver")
    p.add_argument("table", type=Path, help="CSV (or Parquet): the eigen-table schema, or columns mode, speed_<unit>, "
                   "frequency_<unit>, damping_<unit> (see docs/compare.md 'Imported results')")
    p.add_argument("--case", nargs="+", required=True, help="the case or sub-cases the table is of")
    p.add_argument("--solver", required=True, help="the name the results go by in every table and plot")
    p.add_argument("--out", type=Path, required=True, help="the file to write (.parquet; a .csv is written beside)")
    p.set_defaults(run=_import)

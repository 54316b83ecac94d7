"""The `whirlpair` command line: list, show and validate cases; run the solvers, compare them, report,
reproduce the paper."""

from __future__ import annotations

import argparse
import dataclasses
import json
import signal
import sys
import warnings
from collections.abc import Sequence
from typing import Any, NoReturn

from cases import CaseError, load_case, paper_case_paths
from cases.catalog import case_path, resolve, verification_case_paths
from cases.loader import Case, SubCase
from cases.results import VERSION

from .command_support import UsageError
from .commands import add_engine_commands
from .nastran_command import add_nastran_command
from .plugin_commands import add_plugin_commands
from .runner import Interrupted
from .scope import refusals, runnable_by
from .sensitivity_command import add_sensitivity_command
from .solvers import solver_modules


def _case_row(path, kind: str) -> dict:
    case = load_case(path)
    modules = solver_modules()
    solvers = runnable_by(case.subcases, modules)       # "ready" only when every solver runs every sub-case
    status = case.status if case.status != "ready" or len(solvers) == len(modules) else (
        f"runs in {', '.join(solvers)} only" if solvers else "refused by every solver")
    return {
        "id": case.id, "kind": kind, "figure": case.info.figure, "title": case.info.title, "status": status,
        "solvers": solvers,
        "path": str(path), "extends": str(case.chain[-2]) if len(case.chain) > 1 else None,
        "followed_mode": case.reference.followed_mode if case.reference else None,
        "subcases": [{"id": s.id, "status": s.status, "speeds_kt": list(s.model.operating.speeds_kt),
                      "refused": {k: v for k, v in refusals(s, modules).items() if v}} for s in case.subcases],
    }


def _cases(args: argparse.Namespace) -> int:
    rows = [_case_row(p, "paper") for p in paper_case_paths()]
    rows += [_case_row(p, "verification") for p in verification_case_paths()]
    if args.json:
        json.dump(rows, sys.stdout, indent=2)
        sys.stdout.write("\n")
        return 0
    for i, row in enumerate(rows):
        if row["kind"] == "verification" and (i == 0 or rows[i - 1]["kind"] != "verification"):
            print("\nverification set-ups (not paper figures; run them by id):")
        flag = "" if row["status"] == "ready" else f"  [{row['status']}]"
        print(f"{row['id']:<36} {row['figure']:<12} {row['title']}{flag}")
        for sub in row["subcases"]:
            if sub["id"] != row["id"]:
                print(f"    {sub['id']}")
    return 0


def _format(value: Any) -> str:
    if isinstance(value, tuple) and value and dataclasses.is_dataclass(value[0]):
        return f"[{len(value)} tables]"
    return json.dumps(value, default=str) if not isinstance(value, float) else repr(value)


def _walk(obj: Any, prefix: str):
    for f in dataclasses.fields(obj):
        value = getattr(obj, f.name)
        key = f"{prefix}.{f.name}"
        nested = dataclasses.is_dataclass(value) and type(value).__name__ != "Distribution"
        if nested:
            yield from _walk(value, key)
        else:
            yield key, value, f.metadata


def _origin(case: Case, sub: SubCase, key: str, meta: dict) -> str:
    sweep_keys = {s.key: s for s in case.sweeps}
    if key in sweep_keys and sub.sweep_parameter == sweep_keys[key].name:
        return f"{case.path.name} (sweep {sub.member})"
    if key in case.provenance:
        return case.provenance[key].name
    inner = [p for k, p in case.provenance.items() if k.startswith(key + ".") or k.startswith(key + "[")]
    if inner:
        return inner[-1].name
    return f"default ({meta.get('source') or 'schema'})"


def _show(args: argparse.Namespace) -> int:
    subcases = resolve(args.case)
    case = load_case(subcases[0].path)
    sub = subcases[0]
    print(f"# {case.id}: {case.info.title} ({case.info.figure})")
    print(f"# file: {case.path}")
    print("# extends chain: " + " -> ".join(p.name for p in case.chain))
    if case.sweeps:
        for s in case.sweeps:
            kind = "scale" if s.scale else "values"
            print(f"# sweep {s.name}: {s.key} {kind} {list(s.values)}")
        print(f"# showing sub-case {sub.id} ({len(case.subcases)} sub-cases in all)")
    print(f"# status: {sub.status}")
    for section in ("operating", "rotor", "aero", "airframe"):
        for key, value, meta in _walk(getattr(sub.model, section), section):
            unit = meta.get("unit", "-")
            unit_text = f" [{unit}]" if unit not in ("-", None) else ""
            print(f"{key} = {_format(value)}{unit_text}    <- {_origin(case, sub, key, meta)}")
    for solver in ("modal", "fem"):
        for key, value, meta in _walk(getattr(sub.numerics, solver), f"numerics.{solver}"):
            print(f"{key} = {_format(value)}    <- {_origin(case, sub, key, meta)}")
    if case.reference:
        print(f"reference.followed_mode = {case.reference.followed_mode!r}")
        for ref in case.reference.flutter:
            value = ref.speed_kt if ref.kind == "absolute" else ref.delta_speed_kt
            about = " (about)" if ref.approximate else ""
            print(f"reference.flutter: {ref.member or case.id}: {ref.kind} {'' if value is None else value}{about}"
                  f"    <- {ref.source}")
    return 0


def _validate(args: argparse.Namespace) -> int:
    failed = 0
    for name in args.files:
        try:
            case = load_case(case_path(name))
        except CaseError as exc:
            print(f"invalid: {exc}", file=sys.stderr)
            failed += 1
            continue
        note = "" if case.status == "ready" else f" ({case.status})"
        print(f"ok: {case.path} ({len(case.subcases)} sub-cases){note}")
    return 1 if failed else 0


LISTING_COMMANDS = ("cases", "show", "validate", "solvers")
"""Commands that only print: a closed pipe ends them silently (SIGPIPE's default). The engine commands keep
Python's handling, since a worker pool's pipes break by design when Ctrl-C terminates its workers."""


class OneLineParser(argparse.ArgumentParser):
    """An ArgumentParser whose usage errors are one line (naming the option and what was expected), exit 2."""

    def error(self, message: str) -> NoReturn:
        self.exit(2, f"error: {self.prog}: {message} (see {self.prog} --help)\n")


def build_parser() -> argparse.ArgumentParser:
    parser = OneLineParser(prog="whirlpair", description=__doc__.splitlines()[0])
    parser.add_argument("--version", action="version", version=f"%(prog)s {VERSION}")
    commands = parser.add_subparsers(dest="command", required=True)
    p = commands.add_parser("cases", help="list every paper case with its sub-cases")
    p.add_argument("--json", action="store_true", help="machine-readable listing")
    p.set_defaults(run=_cases)
    p = commands.add_parser("show", help="print a resolved case and which file set each value")
    p.add_argument("case", help="case id (e.g. fig16_delta3), sub-case id CASE[param=value], or .toml path")
    p.set_defaults(run=_show)
    p = commands.add_parser("validate", help="check case files; non-zero exit on the first kind of bad input")
    p.add_argument("files", nargs="+", type=str)
    p.set_defaults(run=_validate)
    add_engine_commands(commands)
    add_nastran_command(commands)
    add_plugin_commands(commands)
    add_sensitivity_command(commands)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    if hasattr(signal, "SIGPIPE") and args.command in LISTING_COMMANDS:  # `whirlpair cases | head` ends quietly
        signal.signal(signal.SIGPIPE, signal.SIG_DFL)
    try:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always", RuntimeWarning)
            status = args.run(args)
        numeric = [w for w in caught if issubclass(w.category, RuntimeWarning)]
        if numeric:  # counted, not dumped: the solvers' own warnings are in runs.csv
            print(f"note: {len(numeric)} numerical warnings while comparing, first: {numeric[0].message}",
                  file=sys.stderr)
        for w in caught:
            if not issubclass(w.category, RuntimeWarning):
                warnings.showwarning(w.message, w.category, w.filename, w.lineno)
        return status
    except (CaseError, UsageError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    except Interrupted as exc:
        print(f"interrupted: {exc.finished} of {exc.total} runs had finished (they are cached); pending runs "
              "cancelled, nothing written to the output directory", file=sys.stderr)
        return 130
    except KeyboardInterrupt:
        print("interrupted: nothing written to the output directory", file=sys.stderr)
        return 130
    except OSError as exc:  # a disk filling up, a directory removed under the run: one line, not a traceback
        print(f"error: {exc}", file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())

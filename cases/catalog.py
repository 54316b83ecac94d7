"""Find cases: the paper's build-up (cases/data/paper) and the verification set-ups (cases/data/verification),
by id or by path, and sub-cases by id."""

from __future__ import annotations

import re
from pathlib import Path

from .errors import CaseError
from .loader import Case, SubCase, load_case

DATA_DIR = Path(__file__).resolve().parent / "data"
PAPER_DIR = DATA_DIR / "paper"
VERIFICATION_DIR = DATA_DIR / "verification"
"""Shared set-ups that are not paper figures (fan diagrams, limit checks); never part of `reproduce`."""

_SUBCASE_ID = re.compile(r"^(?P<case>[^\[\]]+)(\[(?P<member>[^\[\]]+=[^\[\]]+)\])?$")


def paper_case_paths() -> list[Path]:
    """Every paper case file, in figure order."""
    return sorted(PAPER_DIR.glob("fig*.toml"))


def verification_case_paths() -> list[Path]:
    """Every verification case file, by name."""
    return sorted(VERIFICATION_DIR.glob("*.toml"))


def paper_cases() -> list[Case]:
    return [load_case(p) for p in paper_case_paths()]


def case_path(name: str | Path) -> Path:
    """A case file from a path, or from a paper or verification case id such as 'fig03_single_load_path'."""
    path = Path(name)
    if path.suffix == ".toml" or path.exists():
        if not path.is_file():
            raise CaseError(path, None, "case file not found")
        return path
    for directory in (PAPER_DIR, VERIFICATION_DIR):
        candidate = directory / f"{name}.toml"
        if candidate.is_file():
            return candidate
    known = ", ".join(p.stem for p in paper_case_paths() + verification_case_paths())
    raise CaseError(None, None, f"no case '{name}': give a .toml path or one of the case ids: {known}")


def resolve(name: str) -> list[SubCase]:
    """The sub-cases a name selects: `CASE` (all its members) or `CASE[param=value]` (one)."""
    match = _SUBCASE_ID.match(name.strip())
    if not match:
        raise CaseError(None, None, f"'{name}' is not a case id; expected CASE or CASE[param=value]")
    case = load_case(case_path(match["case"]))
    member = match["member"]
    if member is None:
        return list(case.subcases)
    chosen = [s for s in case.subcases if s.member == member]
    if not chosen:
        members = ", ".join(s.member for s in case.subcases)
        raise CaseError(case.path, "sweep", f"no sub-case '{member}'; the members are: {members}")
    return chosen

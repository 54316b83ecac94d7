"""Read C81 airfoil tables (lift, drag, moment vs angle of attack and Mach) into validated arrays.

This module only parses. Interpolating a table in angle of attack and Mach and
turning coefficients into section loads is solver physics and lives in each
solver (see docs/design.md, "cases holds data and its meaning, never physics").

Layouts
-------
``layout="fixed"`` is the standard fixed-column C81 layout used by CAMRAD,
RCAS and other comprehensive codes (docs/reference-data.md, C81 layout):

* header line: the airfoil name in columns 1-30, then six 2-column integer
  counts in columns 31-42: NML, NAL (lift: Mach values, angles), NMD, NAD
  (drag), NMM, NAM (moment);
* then, for lift, drag and moment in that order, one block each:

  - the Mach line: columns 1-7 blank, then up to nine 7-column fields; a list
    of more than nine Mach numbers continues on following lines in the same
    columns (columns 1-7 blank again);
  - one row per angle of attack: the angle (deg) in columns 1-7, then the
    coefficient at each Mach number in 7-column fields; with more than nine
    Mach numbers the row continues on following lines, columns 1-7 blank.

  Fields are read by column, never by whitespace, so run-together numbers
  such as ``-1.161-1.161`` are read correctly. A blank field where a number is
  expected is an error (Fortran would silently read it as zero). Any
  non-blank text after the last expected field of a line is an error, since it
  almost always means the counts in the header are wrong. Tabs are refused in
  this layout because they make column positions ambiguous.

``layout="whitespace"`` is the same structure with numbers separated by
whitespace: the header is the name followed by six integers (the last six
tokens of the first line are the counts, everything before them is the
name); each Mach list and each angle row may be spread over several lines,
and a line may not carry numbers past the end of the list or row it belongs
to.

``layout="auto"`` (the default) reads the file as fixed-column and, only if
that fails, as whitespace-separated. A whitespace file whose numbers happen to
sit in 7-column fields reads the same either way. If both readings fail, the
error reports the fixed-column failure first and the whitespace failure after
it.

Blank lines after the moment block are allowed; anything else there is an
error. Lines may end with LF or CRLF.
"""

from __future__ import annotations

import math
import os
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Literal

import numpy as np

from .errors import CaseError

__all__ = [
    "AirfoilTable",
    "C81FormatError",
    "CoefficientTable",
    "parse_c81",
    "read_c81",
]

Layout = Literal["auto", "fixed", "whitespace"]

_NAME_WIDTH = 30
_COUNT_WIDTH = 2
_FIELD_WIDTH = 7
_FIELDS_PER_LINE = 9
_BLOCKS = ("lift", "drag", "moment")
_COUNT_NAMES = ("NML", "NAL", "NMD", "NAD", "NMM", "NAM")
# Fortran-style double-precision exponents (1.0D-02) appear in some old tables.
_FORTRAN_EXPONENT = re.compile(r"[dD]")
# Plain decimal numbers only: Python's float() would also take "nan", "inf"
# and "1_0", none of which belongs in a C81 table.
_DECIMAL = re.compile(r"[+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?")


class C81FormatError(CaseError):
    """A C81 file does not follow the layout it is read with.

    A ``CaseError`` (hence a ``ValueError``), like every other bad input a case
    refers to. The message names the file, the 1-based line number (when the
    problem is on one line), what was found there and what was expected, e.g.
    ``r1.c81: line 12: bad number in columns 15-21 of the lift row 4 of 81 ...;
    found ' 0.0.0 '; expected a finite decimal number``. The same facts are kept
    as attributes (``source``, ``line``, ``problem``, ``found``, ``expected``).
    """

    def __init__(
        self,
        source: str,
        line: int | None,
        problem: str,
        found: str | None = None,
        expected: str | None = None,
    ) -> None:
        message = f"line {line}: {problem}" if line is not None else problem
        if found is not None:
            message += f"; found {found}"
        if expected is not None:
            message += f"; expected {expected}"
        super().__init__(source, None, message)
        self.source = source
        self.line = line
        self.problem = problem
        self.found = found
        self.expected = expected


@dataclass(frozen=True, eq=False)
class CoefficientTable:
    """One coefficient (lift, drag or moment) tabulated over angle of attack and Mach.

    ``values[i, j]`` is the coefficient at ``alpha_deg[i]`` and ``mach[j]``.
    Arrays are float64 and read-only. Construction validates: one-dimensional
    axes, strictly increasing Mach (non-negative) and angle of attack, a value
    array of shape (n_alpha, n_mach), all finite.
    """

    coefficient: str
    mach: np.ndarray
    alpha_deg: np.ndarray
    values: np.ndarray

    def __post_init__(self) -> None:
        mach = _frozen_float_array(self.mach)
        alpha = _frozen_float_array(self.alpha_deg)
        values = _frozen_float_array(self.values)
        label = f"{self.coefficient} table"
        if mach.ndim != 1 or mach.size == 0:
            raise ValueError(f"{label}: mach must be a non-empty 1-D array, got shape {mach.shape}")
        if alpha.ndim != 1 or alpha.size == 0:
            raise ValueError(
                f"{label}: alpha_deg must be a non-empty 1-D array, got shape {alpha.shape}"
            )
        if values.shape != (alpha.size, mach.size):
            raise ValueError(
                f"{label}: values must have shape (n_alpha, n_mach) = "
                f"({alpha.size}, {mach.size}), got {values.shape}"
            )
        for axis_name, axis in (("mach", mach), ("alpha_deg", alpha)):
            if not np.all(np.isfinite(axis)):
                raise ValueError(f"{label}: {axis_name} has non-finite entries: {axis.tolist()}")
            step = np.diff(axis)
            if np.any(step <= 0.0):
                k = int(np.argmax(step <= 0.0))
                raise ValueError(
                    f"{label}: {axis_name} must be strictly increasing; "
                    f"entry {k + 1} is {float(axis[k + 1]):g} after {float(axis[k]):g}"
                )
        if mach[0] < 0.0:
            raise ValueError(f"{label}: Mach numbers must be >= 0, got {float(mach[0]):g}")
        if not np.all(np.isfinite(values)):
            i, j = np.argwhere(~np.isfinite(values))[0]
            raise ValueError(
                f"{label}: non-finite value {float(values[i, j])} at alpha "
                f"{float(alpha[i]):g} deg, Mach {float(mach[j]):g}"
            )
        object.__setattr__(self, "mach", mach)
        object.__setattr__(self, "alpha_deg", alpha)
        object.__setattr__(self, "values", values)


@dataclass(frozen=True, eq=False)
class AirfoilTable:
    """A C81 airfoil: its name and its lift, drag and moment coefficient tables.

    The moment coefficient is whatever the file tabulates (by C81 convention
    about the quarter chord, positive nose up); this reader does not change it.
    """

    name: str
    lift: CoefficientTable
    drag: CoefficientTable
    moment: CoefficientTable

    def tables(self) -> tuple[CoefficientTable, CoefficientTable, CoefficientTable]:
        """The lift, drag and moment tables, in file order."""
        return (self.lift, self.drag, self.moment)


def read_c81(path: str | os.PathLike[str], *, layout: Layout = "auto") -> AirfoilTable:
    """Read the C81 file at ``path``.

    ``layout`` is ``"fixed"`` (standard fixed-column), ``"whitespace"`` or
    ``"auto"`` (fixed first, whitespace if that fails); see the module
    docstring. Raises ``C81FormatError`` for a malformed file and
    ``FileNotFoundError`` for a missing one.
    """
    file_path = Path(path)
    text = file_path.read_text(encoding="utf-8", errors="strict")
    return parse_c81(text, source=str(file_path), layout=layout)


def parse_c81(text: str, *, source: str = "<string>", layout: Layout = "auto") -> AirfoilTable:
    """Parse C81 text; ``source`` names it in error messages. See ``read_c81``."""
    lines = text.splitlines()
    if layout == "fixed":
        return _Parser(lines, source, fixed=True).parse()
    if layout == "whitespace":
        return _Parser(lines, source, fixed=False).parse()
    if layout != "auto":
        raise ValueError(f"layout must be 'auto', 'fixed' or 'whitespace', got {layout!r}")
    try:
        return _Parser(lines, source, fixed=True).parse()
    except C81FormatError as fixed_error:
        try:
            return _Parser(lines, source, fixed=False).parse()
        except C81FormatError as whitespace_error:
            raise C81FormatError(
                source,
                fixed_error.line,
                f"{fixed_error.problem} (fixed-column layout)",
                fixed_error.found,
                (fixed_error.expected or "a valid fixed-column C81 file")
                + " (the file is not readable as whitespace-separated either: line "
                + f"{whitespace_error.line}: {whitespace_error.problem})",
            ) from fixed_error


def _frozen_float_array(values: object) -> np.ndarray:
    array = np.array(values, dtype=np.float64, copy=True)
    array.setflags(write=False)
    return array


class _Parser:
    """Line-by-line reader for one layout; keeps the line number for errors."""

    def __init__(self, lines: list[str], source: str, *, fixed: bool) -> None:
        self.lines = lines
        self.source = source
        self.fixed = fixed
        self.index = 0  # 0-based index of the next line to read

    # -- errors ---------------------------------------------------------------

    def error(
        self, line: int | None, problem: str, found: str | None = None, expected: str | None = None
    ) -> C81FormatError:
        return C81FormatError(self.source, line, problem, found, expected)

    # -- top level ------------------------------------------------------------

    def parse(self) -> AirfoilTable:
        if not self.lines:
            raise self.error(None, "empty file", expected="a C81 header line")
        name, counts = self.header()
        tables = []
        for block, (n_mach, n_alpha) in zip(_BLOCKS, (counts[0:2], counts[2:4], counts[4:6])):
            tables.append(self.block(block, n_mach, n_alpha))
        for k in range(self.index, len(self.lines)):
            if self.lines[k].strip():
                raise self.error(
                    k + 1,
                    "unexpected text after the moment block",
                    repr(self.lines[k]),
                    "end of file (check the angle counts in the header)",
                )
        return AirfoilTable(name=name, lift=tables[0], drag=tables[1], moment=tables[2])

    def header(self) -> tuple[str, list[int]]:
        raw = self.next_line("header", "a C81 header line")
        lineno = self.index
        if self.fixed:
            self.refuse_tabs(raw, lineno)
            name = raw[:_NAME_WIDTH].strip()
            end = _NAME_WIDTH + _COUNT_WIDTH * len(_COUNT_NAMES)
            if len(raw.rstrip()) < end - 1:  # the last count may be one digit in col 41
                raise self.error(
                    lineno,
                    "header too short",
                    f"{len(raw.rstrip())} columns",
                    f"name in columns 1-30 and six 2-column counts "
                    f"{', '.join(_COUNT_NAMES)} in columns 31-42",
                )
            counts = []
            for k, count_name in enumerate(_COUNT_NAMES):
                start = _NAME_WIDTH + _COUNT_WIDTH * k
                field = raw[start : start + _COUNT_WIDTH]
                counts.append(self.count(field, count_name, lineno, f"columns {start + 1}-{start + 2}"))
            if raw[end:].strip():
                raise self.error(
                    lineno,
                    "text after the six counts in the header",
                    repr(raw[end:].strip()),
                    "nothing after column 42",
                )
        else:
            tokens = raw.split()
            if len(tokens) < len(_COUNT_NAMES):
                raise self.error(
                    lineno,
                    "header has too few tokens",
                    f"{len(tokens)} tokens in {raw!r}",
                    f"a name followed by six integer counts {', '.join(_COUNT_NAMES)}",
                )
            count_tokens = tokens[-len(_COUNT_NAMES) :]
            counts = [
                self.count(tok, cname, lineno, f"token {len(tokens) - len(_COUNT_NAMES) + k + 1}")
                for k, (tok, cname) in enumerate(zip(count_tokens, _COUNT_NAMES))
            ]
            name = " ".join(tokens[: -len(_COUNT_NAMES)])
        return name, counts

    def count(self, field: str, count_name: str, lineno: int, where: str) -> int:
        text = field.strip()
        if not (text.isascii() and text.isdigit()):
            raise self.error(
                lineno, f"count {count_name} ({where}) is not a positive integer", repr(field),
                "a positive integer",
            )
        value = int(text)
        if value < 1:
            raise self.error(lineno, f"count {count_name} ({where}) is zero", repr(field), "at least 1")
        return value

    def block(self, block: str, n_mach: int, n_alpha: int) -> CoefficientTable:
        mach_lineno = self.index + 1
        mach = self.numbers(n_mach, label=None, what=f"{block} Mach list ({n_mach} values)")
        self.check_increasing(mach, self.value_lines, f"{block} Mach numbers")
        alpha = np.empty(n_alpha)
        values = np.empty((n_alpha, n_mach))
        row_lines = []
        for i in range(n_alpha):
            row_lines.append(self.index + 1)
            numbers = self.numbers(
                n_mach,
                label="angle",
                what=f"{block} row {i + 1} of {n_alpha} (angle and {n_mach} coefficients)",
            )
            alpha[i] = numbers[0]
            values[i, :] = numbers[1:]
        self.check_increasing(alpha, row_lines, f"{block} angles of attack")
        if mach[0] < 0.0:
            raise self.error(
                mach_lineno, f"negative {block} Mach number", f"{float(mach[0]):g}", "Mach >= 0"
            )
        return CoefficientTable(coefficient=block, mach=mach, alpha_deg=alpha, values=values)

    def check_increasing(self, axis: np.ndarray, linenos: list[int], what: str) -> None:
        for k in range(1, axis.size):
            if not axis[k] > axis[k - 1]:
                raise self.error(
                    linenos[k],
                    f"{what} not strictly increasing",
                        f"{float(axis[k]):g} after {float(axis[k - 1]):g}",
                    f"a value greater than {float(axis[k - 1]):g}",
                )

    # -- lines and fields ------------------------------------------------------

    def next_line(self, what: str, expected: str) -> str:
        if self.index >= len(self.lines):
            raise self.error(
                len(self.lines),
                f"file ends before the {what}",
                "end of file",
                expected + " (check the counts in the header)",
            )
        line = self.lines[self.index]
        self.index += 1
        return line

    def refuse_tabs(self, raw: str, lineno: int) -> None:
        if "\t" in raw:
            raise self.error(
                lineno,
                "tab character in a fixed-column file",
                repr(raw),
                "spaces only (or read with layout='whitespace')",
            )

    def numbers(self, n_values: int, *, label: str | None, what: str) -> np.ndarray:
        """Read one Mach list (label None) or one angle row (label 'angle').

        A row holds the angle followed by ``n_values`` coefficients; a Mach
        list holds ``n_values`` Mach numbers. Both may span several lines.
        """
        has_label = label is not None
        total = n_values + (1 if has_label else 0)
        out: list[float] = []
        self.value_lines: list[int] = []  # line number of each value read, for error messages
        while len(out) < total:
            first_line = not out
            raw = self.next_line(what, what)
            lineno = self.index
            if self.fixed:
                line_has_label = has_label and first_line
                # Fields after columns 1-7 on this line: up to nine of those still due.
                due = total - len(out) - (1 if line_has_label else 0)
                out.extend(
                    self.fixed_fields(raw, lineno, line_has_label, min(_FIELDS_PER_LINE, due), what)
                )
            else:
                out.extend(self.whitespace_fields(raw, lineno, total - len(out), what))
            self.value_lines.extend([lineno] * (len(out) - len(self.value_lines)))
        return np.array(out, dtype=np.float64)

    def whitespace_fields(self, raw: str, lineno: int, remaining: int, what: str) -> list[float]:
        tokens = raw.split()
        if not tokens:
            raise self.error(lineno, f"blank line inside the {what}", repr(raw), "numbers")
        if len(tokens) > remaining:
            raise self.error(
                lineno,
                f"too many numbers on a line of the {what}",
                f"{len(tokens)} numbers",
                f"at most {remaining} (check the counts in the header)",
            )
        return [self.number(tok, lineno, f"token {k + 1}", what) for k, tok in enumerate(tokens)]

    def fixed_fields(
        self, raw: str, lineno: int, has_label: bool, n_fields: int, what: str
    ) -> list[float]:
        self.refuse_tabs(raw, lineno)
        out = []
        label = raw[:_FIELD_WIDTH]
        if has_label:
            if not label.strip():
                raise self.error(
                    lineno, f"missing angle in columns 1-7 of the {what}", repr(raw),
                    "an angle of attack in columns 1-7 (check the counts in the header)",
                )
            out.append(self.number(label, lineno, "columns 1-7", what))
        elif label.strip():
            raise self.error(
                lineno,
                f"columns 1-7 not blank on a Mach or continuation line of the {what}",
                repr(label),
                "blank columns 1-7 (check the counts in the header)",
            )
        for k in range(n_fields):
            start = _FIELD_WIDTH * (k + 1)
            field = raw[start : start + _FIELD_WIDTH]
            cols = f"columns {start + 1}-{start + _FIELD_WIDTH}"
            if not field.strip():
                n_found = len(out) - (1 if has_label else 0)
                raise self.error(
                    lineno,
                    f"short line in the {what}: {cols} blank",
                    f"{n_found} number(s) on this line",
                    f"{n_fields} numbers in 7-column fields after columns 1-7",
                )
            out.append(self.number(field, lineno, cols, what))
        end = _FIELD_WIDTH * (n_fields + 1)
        if raw[end:].strip():
            raise self.error(
                lineno,
                f"text after the last expected field of the {what}",
                f"{raw[end:].strip()!r} after column {end}",
                f"{n_fields} fields ending at column {end} (check the counts in the header)",
            )
        return out

    def number(self, field: str, lineno: int, where: str, what: str) -> float:
        text = _FORTRAN_EXPONENT.sub("E", field.strip())
        value = float(text) if _DECIMAL.fullmatch(text) else math.nan
        if not math.isfinite(value):
            raise self.error(
                lineno, f"bad number in {where} of the {what}", repr(field), "a finite decimal number"
            )
        return value

"""Write airfoil tables in the standard fixed-column C81 layout (the layout cases.c81 reads).

Layout (docs/reference-data.md, C81 layout): name in columns 1-30, six
2-column counts; for lift, drag and moment a Mach line (columns 1-7 blank,
then up to nine 7-column fields, continuing on further lines) and one row per
angle (angle in columns 1-7, coefficients in 7-column fields, continuing on
further lines with columns 1-7 blank).

Each number is written with as many decimals as fit in 6 columns, so that a
blank separates it from its neighbour, and in all 7 columns when 6 are not
enough (then fields run together, which the column-based layout allows).
Trailing zeros are dropped, and so is the leading zero of a magnitude below
one (" .00432", "-.0432"), to keep one more digit; Fortran formatted input
and cases.c81.read_c81 read both as usual.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from cases.c81 import AirfoilTable, CoefficientTable

FIELD_WIDTH = 7
FIELDS_PER_LINE = 9
NAME_WIDTH = 30
MAX_COUNT = 99  # two-column counts in the header
MAX_DECIMALS = 6  # more than fit in 7 columns for any |value| >= 1e-6


def _fixed(value: float, decimals: int) -> str:
    rounded = round(value, decimals)
    if rounded == 0.0:
        return "0.0"  # never write "-0"
    text = f"{rounded:.{decimals}f}"
    if "." in text:
        text = text.rstrip("0")
        if text.endswith("."):
            text += "0"
    if text.startswith("0."):
        text = text[1:]
    elif text.startswith("-0."):
        text = "-" + text[2:]
    return text


def format_field(value: float) -> str:
    """The 7-column text of ``value``: the most decimals that fit, a blank in front if possible."""
    value = float(value)
    if not np.isfinite(value):
        raise ValueError(f"cannot write non-finite value {value!r} to a C81 table")
    for width in (FIELD_WIDTH - 1, FIELD_WIDTH):  # a leading blank keeps fields readable
        for decimals in range(MAX_DECIMALS, -1, -1):
            text = _fixed(value, decimals)
            if len(text) <= width:
                return text.rjust(FIELD_WIDTH)
    raise ValueError(f"{value!r} does not fit in a {FIELD_WIDTH}-column C81 field")


def quantize(value: float) -> float:
    """The float that ``format_field(value)`` reads back as."""
    return float(format_field(value))


def _lines(label: str, numbers: np.ndarray) -> list[str]:
    """One logical record: the label field then the numbers, 9 per line."""
    out = []
    for start in range(0, max(len(numbers), 1), FIELDS_PER_LINE):
        head = label if start == 0 else " " * FIELD_WIDTH
        fields = "".join(format_field(v) for v in numbers[start : start + FIELDS_PER_LINE])
        out.append((head + fields).rstrip())
    return out


def _block(table: CoefficientTable) -> list[str]:
    lines = _lines(" " * FIELD_WIDTH, table.mach)
    for alpha, row in zip(table.alpha_deg, table.values):
        lines.extend(_lines(format_field(alpha), row))
    return lines


def c81_text(airfoil: AirfoilTable) -> str:
    """The whole C81 file as text (LF line endings, final newline)."""
    name = airfoil.name
    if len(name) > NAME_WIDTH:
        raise ValueError(f"airfoil name {name!r} is longer than {NAME_WIDTH} characters")
    counts = []
    for table in airfoil.tables():
        for n in (table.mach.size, table.alpha_deg.size):
            if n > MAX_COUNT:
                raise ValueError(
                    f"{table.coefficient} table has {n} entries; C81 counts allow at most {MAX_COUNT}"
                )
            counts.append(n)
    header = name.ljust(NAME_WIDTH) + "".join(f"{n:2d}" for n in counts)
    lines = [header]
    for table in airfoil.tables():
        lines.extend(_block(table))
    return "\n".join(lines) + "\n"


def write_c81(airfoil: AirfoilTable, path: str | Path) -> Path:
    """Write ``airfoil`` to ``path`` in fixed-column C81; returns the path."""
    path = Path(path)
    path.write_text(c81_text(airfoil), encoding="ascii", newline="\n")
    return path

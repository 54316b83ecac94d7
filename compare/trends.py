"""The paper's stated effects (cases/data/paper/trends.toml) beside both solvers' values: a verdict on the sign
and on the size of each, computed from the flutter and eigen tables of a run.

A trend compares a member sub-case with a baseline sub-case (possibly of another case) in one quantity:

- ``flutter_speed``: the followed mode's stability boundary (the flutter table). Categorical results order
  with the speeds: unstable throughout (or at the start) lies below every crossing, stable throughout above
  every one, so "the 80 % member is unstable throughout" is a decrease from a baseline crossing;
- ``damping`` / ``frequency``: a mode's damping (% critical) or frequency (Hz) at one airspeed (the labelled
  eigen table); ``relative`` makes a change percent of the baseline value;
- ``peak_damping``: the mode's largest damping over the sweep.

Sign verdict: our change has the paper's direction (``paper_sign``, or the sign of its numbers); ``not_stated``
when the paper gives a size only. Size verdict ``beyond_range`` when our member lies beyond the range and the
paper's band reaches past that end. Size verdict: our change within the band of the paper's (a number), our
member's status equal to the paper's (a categorical member), our member at least the paper's bound ('more
than'), or, for 'did not change much', our change within the floor; ``not_stated`` when the paper gives a
direction only. A solver that has not run a sub-case, or has no value there, gets that as its verdict, never a
pass.

The loader lives here, not in ``cases``: these are statements about results (like compare.paper's), and the
case language holds models; a module in ``cases`` would also re-key every cached solver result.
"""

from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from cases.catalog import PAPER_DIR

from .flutter import CROSSING, STABLE_THROUGHOUT, UNSTABLE_AT_START, UNSTABLE_THROUGHOUT
from .tolerances import FAIL, PASS

TRENDS_FILE = PAPER_DIR / "trends.toml"
QUANTITIES = ("flutter_speed", "damping", "peak_damping", "frequency")
MEMBER_STATUSES = (STABLE_THROUGHOUT, UNSTABLE_THROUGHOUT, "unstable_in_range")
NOT_STATED, NOT_RUN, NO_VALUE, BEYOND_RANGE = "not_stated", "not_run", "no_value", "beyond_range"
"""Verdicts that are not a comparison: the paper states no sign (or no size); a solver did not run a sub-case
(skipped, failed, or not asked for); it ran but has no value there (no such mode, no root at that speed); our
member is stable (unstable) over the whole range and the paper's number lies beyond that range's end, where
ours may be too (e.g. the paper's 183 kt against ours stable to 200 kt from a 188.5 kt baseline: our change is
at least 11.5 kt, the band 2-12 kt)."""

SIZE_FRACTION = 0.5
"""Our change passes on size within this fraction of the paper's change (or the floor, whichever is larger).
Our model rests on documented readings and substitutes where the paper is silent (ASSUMPTIONS.md, the
substitute XV-15 tables), which shift a study's members alike: an effect is asked to have the paper's size
within a factor of about two, not its exact number."""

SIZE_FLOOR = {"flutter_speed": 5.0, "damping": 0.5, "peak_damping": 0.5, "frequency": 0.02,
              "frequency_relative": 1.0}
"""The resolution of the paper's own numbers, below which a size cannot be read: flutter speeds (kt) are
interpolated from 10-kt sweeps, half a step; damping (% critical) is stated to the percent ('about 4 %'), half
of one; frequencies (Hz) to 0.01 Hz, so the code-to-code floor of 0.02 Hz (compare.tolerances); relative
frequency changes (%) to the percent."""

UNITS = {"flutter_speed": "kt", "damping": "% crit.", "peak_damping": "% crit.", "frequency": "Hz",
         "frequency_relative": "%"}


class TrendError(ValueError):
    """A malformed trends file: the message names the trend and the field."""


@dataclass(frozen=True, kw_only=True)
class Trend:
    """One effect the paper states (see trends.toml for the fields)."""

    id: str
    figure: str
    baseline: str
    members: tuple[str, ...]
    quantity: str
    mode: str = ""
    speed_kt: float | None = None
    paper_baseline: float | None = None
    paper_member: float | None = None
    paper_change: float | None = None
    paper_member_status: str = ""
    paper_member_at_least: float | None = None
    paper_sign: str = ""
    sign_stated: bool = True
    relative: bool = False
    approximate: bool = False
    band: float | None = None
    band_reason: str = ""
    quote: str = ""
    location: str = ""

    @property
    def subcases(self) -> tuple[str, ...]:
        return (self.baseline, *self.members)

    @property
    def change(self) -> float | None:
        """The paper's change, from its two numbers or as stated."""
        if self.paper_change is not None:
            return self.paper_change
        if self.paper_baseline is not None and self.paper_member is not None:
            return self.paper_member - self.paper_baseline
        return None

    @property
    def sign(self) -> str:
        """The paper's direction: '+', '-', '0', or '' when it states none."""
        if not self.sign_stated:
            return ""
        if self.paper_sign:
            return self.paper_sign
        if self.change is not None:
            return "+" if self.change > 0 else "-" if self.change < 0 else "0"
        if self.paper_member_status == STABLE_THROUGHOUT:
            return "+"
        if self.paper_member_status == UNSTABLE_THROUGHOUT:
            return "-"
        return ""

    @property
    def unit_key(self) -> str:
        return "frequency_relative" if self.relative else self.quantity

    @property
    def size_band(self) -> float:
        if self.band is not None:
            return self.band
        change = self.change
        return max(SIZE_FRACTION * abs(change), SIZE_FLOOR[self.unit_key]) if change is not None \
            else SIZE_FLOOR[self.unit_key]

    def paper_text(self) -> str:
        unit = UNITS[self.unit_key]
        about = "about " if self.approximate else ""
        if self.paper_member_status:
            start = f"{self.paper_baseline:g} {unit} → " if self.paper_baseline is not None else ""
            return start + self.paper_member_status.replace("_", " ")
        if self.paper_member_at_least is not None:
            return f"{self.sign or ''} to more than {self.paper_member_at_least:g} {unit}".strip()
        if self.paper_baseline is not None and self.paper_member is not None:
            return f"{about}{self.paper_baseline:g} → {self.paper_member:g} {unit} ({self.change:+g})"
        if self.change is not None:
            size = f"{self.change:+g}" if self.sign_stated else f"±{abs(self.change):g}"
            return f"{about}{size} {unit}"
        return {"+": "increases", "-": "decreases", "0": "hardly changes"}.get(self.sign, "")


_FIELDS = {f for f in Trend.__dataclass_fields__} | {"member"}
_REQUIRED = ("id", "figure", "baseline", "member", "quantity", "quote", "location")


def load_trends(path: Path = TRENDS_FILE, known_subcases: set[str] | None = None) -> list[Trend]:
    """The trends of a file, checked: known fields, a quantity, a statement to compare with, and (when
    known_subcases is given) sub-case ids that exist."""
    with open(path, "rb") as handle:
        raw = tomllib.load(handle).get("trend", [])
    trends, seen = [], set()
    for i, entry in enumerate(raw):
        name = entry.get("id", f"#{i + 1}")
        unknown = set(entry) - _FIELDS
        if unknown:
            raise TrendError(f"{path.name}: trend {name}: unknown field(s) {', '.join(sorted(unknown))}")
        missing = [f for f in _REQUIRED if f not in entry]
        if missing:
            raise TrendError(f"{path.name}: trend {name}: missing {', '.join(missing)}")
        if name in seen:
            raise TrendError(f"{path.name}: trend {name}: id used twice")
        seen.add(name)
        fields = dict(entry)
        member = fields.pop("member")
        fields["members"] = tuple(member) if isinstance(member, list) else (member,)
        trend = Trend(**fields)
        if trend.quantity not in QUANTITIES:
            raise TrendError(f"{path.name}: trend {name}: quantity {trend.quantity!r} is not one of "
                             f"{', '.join(QUANTITIES)}")
        if trend.quantity in ("damping", "frequency") and trend.speed_kt is None:
            raise TrendError(f"{path.name}: trend {name}: a {trend.quantity} reading needs speed_kt")
        if trend.paper_member_status and trend.paper_member_status not in MEMBER_STATUSES:
            raise TrendError(f"{path.name}: trend {name}: paper_member_status must be one of "
                             f"{', '.join(MEMBER_STATUSES)}")
        if trend.paper_sign not in ("", "+", "-", "0"):
            raise TrendError(f"{path.name}: trend {name}: paper_sign must be '+', '-' or '0'")
        if not (trend.sign or trend.change is not None or trend.paper_member_status
                or trend.paper_member_at_least is not None):
            raise TrendError(f"{path.name}: trend {name}: states neither a sign nor a size")
        if trend.band is not None and not trend.band_reason:
            raise TrendError(f"{path.name}: trend {name}: a band needs its band_reason")
        if known_subcases is not None:
            unknown_ids = [s for s in trend.subcases if s not in known_subcases]
            if unknown_ids:
                raise TrendError(f"{path.name}: trend {name}: no sub-case {', '.join(unknown_ids)}")
        trends.append(trend)
    return trends


# --- values ------------------------------------------------------------------------------------


@dataclass(frozen=True, kw_only=True)
class Value:
    """One solver's value of a trend's quantity on one sub-case: a number with its bound ('=' exact, '<'
    below the range, '>' above it) and the flutter status; or missing, with the reason (state)."""

    number: float = math.nan
    """The value; for a bound, the end of the range it lies beyond (NaN if unknown)."""
    bound: str = "="
    status: str = ""
    state: str = ""
    """'' when there is a value; else NOT_RUN or NO_VALUE."""
    note: str = ""

    @property
    def ordinal(self) -> float:
        return {"<": -math.inf, ">": math.inf}.get(self.bound, self.number)

    def text(self, unit: str) -> str:
        if self.state:
            return self.note or self.state
        if self.bound == "=":
            return f"{self.number:.3g} {unit}" if unit == "Hz" else f"{self.number:.1f} {unit}"
        return self.status.replace("_", " ")


def _run_state(runs: pd.DataFrame, subcase_id: str, solver: str) -> Value | None:
    """A NOT_RUN value when the solver has no results for the sub-case (and why), else None."""
    row = runs[(runs["subcase_id"] == subcase_id) & (runs["solver"] == solver)] if not runs.empty else runs
    if row.empty:
        return Value(state=NOT_RUN, note="not run")
    status = row.iloc[0]["status"]
    if status in ("ok", "partial"):
        return None
    return Value(state=NOT_RUN, note=str(status))   # the reason is the run's (runs table, report summary)


def _followed_label(flutter: pd.DataFrame, subcase_id: str) -> str:
    rows = flutter[(flutter["subcase_id"] == subcase_id) & flutter["followed"].astype(bool)] \
        if not flutter.empty else flutter
    return str(rows.iloc[0]["mode_label"]) if not rows.empty else ""


def mode_label(trend: Trend, flutter: pd.DataFrame) -> str:
    """The mode a trend reads: its own, else the followed mode of its sub-cases (the first that has one)."""
    return trend.mode or next((l for l in map(lambda s: _followed_label(flutter, s), trend.subcases) if l), "")


def value(trend: Trend, subcase_id: str, solver: str, flutter: pd.DataFrame, eigen: pd.DataFrame,
          runs: pd.DataFrame) -> Value:
    """One solver's value of the trend's quantity on one sub-case."""
    missing = _run_state(runs, subcase_id, solver)
    if missing is not None:
        return missing
    label = trend.mode or _followed_label(flutter, subcase_id) or mode_label(trend, flutter)
    if trend.quantity == "flutter_speed":
        rows = flutter[(flutter["subcase_id"] == subcase_id) & (flutter["solver"] == solver)
                       & (flutter["mode_label"] == label)] if not flutter.empty else flutter
        if rows.empty or rows.iloc[0]["status"] in ("not_found", "no_data"):
            return Value(state=NO_VALUE, note=f"no {label or 'followed'} mode")
        status, speed = str(rows.iloc[0]["status"]), float(rows.iloc[0]["flutter_speed_kt"])
        if status == CROSSING:
            return Value(number=speed, status=status)
        mine = eigen[(eigen["subcase_id"] == subcase_id) & (eigen["solver"] == solver)
                     & (eigen["mode_label"] == label)] if not eigen.empty else eigen
        speeds = mine["speed_kt"].astype(float) if not mine.empty else pd.Series([math.nan])
        if status in (UNSTABLE_THROUGHOUT, UNSTABLE_AT_START):
            return Value(number=float(speeds.min()), bound="<", status=status)
        return Value(number=float(speeds.max()), bound=">", status=status)
    rows = eigen[(eigen["subcase_id"] == subcase_id) & (eigen["solver"] == solver)
                 & (eigen["mode_label"] == label)] if not eigen.empty else eigen
    if rows.empty:
        return Value(state=NO_VALUE, note=f"no {label} mode")
    if trend.quantity == "peak_damping":
        return Value(number=float(100 * rows["damping_ratio"].max()))
    at = rows[np.isclose(rows["speed_kt"].astype(float), float(trend.speed_kt))]
    if at.empty:
        return Value(state=NO_VALUE, note=f"no {label} root at {trend.speed_kt:g} kt")
    column, scale = ("damping_ratio", 100.0) if trend.quantity == "damping" else ("frequency_hz", 1.0)
    return Value(number=float(scale * at.iloc[0][column]))


# --- verdicts ----------------------------------------------------------------------------------


def _change(trend: Trend, base: Value, member: Value) -> tuple[float, str, tuple[float, float]]:
    """Our change (NaN unless both exact), its sign ('+', '-', '0', '?' when both lie beyond one end) and the
    interval it lies in (a point when both are exact; open-ended when one lies beyond the range)."""
    if base.bound == "=" and member.bound == "=":
        change = member.number - base.number
        if trend.relative:
            change = 100.0 * change / base.number if base.number else math.nan
        return change, "+" if change > 0 else "-" if change < 0 else "0", (change, change)
    low, high = base.ordinal, member.ordinal
    if low == high:
        return math.nan, "?", (-math.inf, math.inf)
    sign = "+" if high > low else "-"
    interval = (-math.inf, math.inf)
    if base.bound == "=" and member.bound == "<":
        interval = (-math.inf, member.number - base.number)
    elif base.bound == "=" and member.bound == ">":
        interval = (member.number - base.number, math.inf)
    elif member.bound == "=" and base.bound == "<":
        interval = (member.number - base.number, math.inf)
    elif member.bound == "=" and base.bound == ">":
        interval = (-math.inf, member.number - base.number)
    if any(math.isnan(v) for v in interval):  # the range's end is unknown: anywhere
        interval = (-math.inf, math.inf)
    return math.nan, sign, interval


def _sign_verdict(trend: Trend, change: float, sign: str) -> str:
    if trend.sign in ("", "0"):
        return NOT_STATED  # no direction stated ('0' is a size: 'did not change much', judged on size)
    if sign == "?":
        return FAIL
    return PASS if sign == trend.sign else FAIL


def _size_verdict(trend: Trend, change: float, member: Value, interval: tuple[float, float] = (0.0, 0.0)) -> str:
    if trend.paper_member_status:
        if trend.paper_member_status == "unstable_in_range":
            ok = member.status in (CROSSING, UNSTABLE_THROUGHOUT, UNSTABLE_AT_START)
        else:
            ok = member.status == trend.paper_member_status
        return PASS if ok else FAIL
    if trend.paper_member_at_least is not None:
        return PASS if member.bound == "=" and member.number >= trend.paper_member_at_least else FAIL
    paper = trend.change
    if trend.sign == "0" and paper is None:
        paper = 0.0
    if paper is None:
        return NOT_STATED
    if not np.isfinite(change):
        # the paper gives a number, ours lies beyond the range: undecided if the band reaches past that end
        low, high = interval
        disjoint = high < paper - trend.size_band or low > paper + trend.size_band
        return FAIL if disjoint else BEYOND_RANGE
    ours = change if trend.sign_stated else abs(change)
    return PASS if abs(ours - paper) <= trend.size_band else FAIL


def evaluate(trend: Trend, solver: str, flutter: pd.DataFrame, eigen: pd.DataFrame, runs: pd.DataFrame) -> dict:
    """One solver's columns of a trend row: baseline and member values, change, sign and size verdicts."""
    base = value(trend, trend.baseline, solver, flutter, eigen, runs)
    unit = UNITS[trend.quantity]
    candidates = []
    for member_id in trend.members:
        member = value(trend, member_id, solver, flutter, eigen, runs)
        change, sign, interval = _change(trend, base, member) if not (base.state or member.state) \
            else (math.nan, "", (-math.inf, math.inf))
        candidates.append((member_id, member, change, sign, interval))
    ready = [c for c in candidates if not c[1].state]
    if len(trend.members) > 1 and ready and not base.state:
        # "the largest change over the members": the member whose change is largest in size
        member_id, member, change, sign, interval = max(ready, key=lambda c: abs(np.nan_to_num(c[2], nan=np.inf)))
    else:
        member_id, member, change, sign, interval = (candidates[0] if not ready else ready[0])
    missing = base if base.state else member if member.state else None
    if missing is not None:
        state = NOT_RUN if NOT_RUN in (base.state, member.state) else NO_VALUE
        where = "baseline" if base.state else "member"
        return {f"{solver}_baseline": base.text(unit), f"{solver}_member": member.text(unit),
                f"{solver}_change": math.nan, f"{solver}_sign": state, f"{solver}_size": state,
                f"{solver}_note": f"{where}: {missing.note}"}
    note = member_id.split("[")[-1].rstrip("]") if len(trend.members) > 1 else ""
    return {f"{solver}_baseline": base.text(unit), f"{solver}_member": member.text(unit),
            f"{solver}_change": change, f"{solver}_sign": _sign_verdict(trend, change, sign),
            f"{solver}_size": _size_verdict(trend, change, member, interval), f"{solver}_note": note}


def size_rule(trend: Trend) -> str:
    """What the size verdict asks, in words, for the table."""
    unit = UNITS[trend.unit_key]
    if trend.paper_member_status:
        return f"member {trend.paper_member_status.replace('_', ' ')}"
    if trend.paper_member_at_least is not None:
        return f"member >= {trend.paper_member_at_least:g} {unit}"
    if trend.change is None and trend.sign != "0":
        return "direction only"
    paper = trend.change if trend.change is not None else 0.0
    why = trend.band_reason or ("half the paper's change" if SIZE_FRACTION * abs(paper) >= SIZE_FLOOR[trend.unit_key]
                                else "the paper's resolution")
    if not trend.sign_stated:
        return f"|change| within ±{trend.size_band:g} {unit} of {abs(paper):g} ({why})"
    return f"change within ±{trend.size_band:g} {unit} of {paper:+g} ({why})"


TREND_COLUMNS = ("id", "figure", "quantity", "mode", "speed_kt", "baseline", "member", "paper", "size_rule")
SOLVER_TREND_COLUMNS = ("baseline", "member", "change", "sign", "size", "note")
"""Per solver, <solver>_<column> after TREND_COLUMNS; then unit, quote and location."""


def trend_table(trends: list[Trend], flutter: pd.DataFrame, eigen: pd.DataFrame, runs: pd.DataFrame,
                solvers: tuple[str, ...] = ("modal", "fem")) -> pd.DataFrame:
    """One row per trend that has at least one of its sub-cases in the run (runs' subcase_id)."""
    in_run = set(runs["subcase_id"]) if not runs.empty else set()
    rows = []
    for trend in trends:
        if not in_run.intersection(trend.subcases):
            continue
        row = {"id": trend.id, "figure": trend.figure, "quantity": trend.quantity,
               "mode": mode_label(trend, flutter),
               "speed_kt": np.nan if trend.speed_kt is None else float(trend.speed_kt),
               "baseline": trend.baseline, "member": " | ".join(trend.members), "paper": trend.paper_text(),
               "size_rule": size_rule(trend), "unit": UNITS[trend.unit_key], "quote": trend.quote,
               "location": trend.location}
        for solver in solvers:
            row.update(evaluate(trend, solver, flutter, eigen, runs))
        rows.append(row)
    per_solver = [f"{solver}_{c}" for solver in solvers for c in SOLVER_TREND_COLUMNS]
    return pd.DataFrame(rows, columns=[*TREND_COLUMNS, *per_solver, "unit", "quote", "location"])

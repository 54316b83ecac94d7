"""Generate the substitute XV-15 C81 airfoil tables and their provenance notes.

    python -m tools.airfoils.generate --out cases/data/airfoils \
        --validation-out tools/airfoils/validation

needs the ``airfoils`` extra (``pip install -e .[airfoils]``). It writes, for
each of the paper's four radial regions, ``<key>.c81`` (standard fixed-column
C81) and ``<key>.md`` (provenance), an index ``README.md``, and the NACA 64-208
validation table at the wind-tunnel Reynolds number. ``--date`` fixes the date
written into the notes so a rerun reproduces committed files byte for byte.
"""

from __future__ import annotations

import argparse
import datetime as dt
import hashlib
import math
import platform
import sys
from importlib import metadata
from pathlib import Path

import numpy as np

from cases.c81 import AirfoilTable, CoefficientTable

from .c81_writer import c81_text, quantize
from .polars import MODEL_SIZE, N_CRIT, section_polars
from .sections import (
    PAPER_REGIONS,
    XV15_STATIONS,
    SectionSpec,
    substitute_sections,
    validation_section,
)

# -- the operating point that sets the Reynolds number ---------------------------
# Table 1 of the paper: 742 RPM, R = 48 in, chord 6 in. Sea-level standard air
# (paper, Fig. 18 baseline: rho = 0.002377 slug/ft^3) with mu = 3.737e-7 slug/(ft s).
ROTOR_SPEED_RPM = 742.0
RADIUS_FT = 48.0 / 12.0
CHORD_FT = 6.0 / 12.0
DENSITY_SLUG_PER_FT3 = 0.002377
VISCOSITY_SLUG_PER_FT_S = 3.737e-7
REFERENCE_STATION_R = 0.75
REFERENCE_SPEED_KT = 175.0  # middle of the paper's flutter speeds with airfoil tables (169-196 kt)
FT_PER_S_PER_KT = 1.687810


def reference_reynolds() -> float:
    """Re at 0.75 R, 175 kt, sea level: sqrt((Omega r)^2 + V^2) c / nu."""
    omega = ROTOR_SPEED_RPM * 2.0 * math.pi / 60.0
    speed = math.hypot(omega * REFERENCE_STATION_R * RADIUS_FT, REFERENCE_SPEED_KT * FT_PER_S_PER_KT)
    return speed * CHORD_FT * DENSITY_SLUG_PER_FT3 / VISCOSITY_SLUG_PER_FT_S


REYNOLDS = 1.2e6  # reference_reynolds() = 1.197e6, rounded to two figures
VALIDATION_REYNOLDS = 9.0e6  # Reynolds number of the NACA 64-208 wind-tunnel characteristics

# -- grids ----------------------------------------------------------------------------
# Mach: tip helical Mach in Figs. 10-19 reaches about 0.65 (a = 700 ft/s, Fig. 18)
# and 0.56 (742 RPM + 20 %, 300 kt, a = 1116.5 ft/s); the grid runs to 0.80 for margin.
MACH = np.array([0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.55, 0.6, 0.65, 0.7, 0.75, 0.8])
# Angle of attack: every degree through the attached-flow and stall range,
# 2 deg through the blend to separated flow, 10 deg beyond (81 angles <= 99).
ALPHA_DEG = np.concatenate(
    [
        np.arange(-180.0, -29.0, 10.0),
        np.arange(-28.0, -21.0, 2.0),
        np.arange(-20.0, 21.0, 1.0),
        np.arange(22.0, 29.0, 2.0),
        np.arange(30.0, 181.0, 10.0),
    ]
)

PACKAGES = ("neuralfoil", "aerosandbox", "casadi", "numpy", "scipy")
COMMAND = (
    "python -m tools.airfoils.generate --out cases/data/airfoils "
    "--validation-out tools/airfoils/validation"
)


def versions() -> dict[str, str]:
    out = {"python": platform.python_version()}
    for name in PACKAGES:
        out[name] = metadata.version(name)
    return out


def build_table(spec: SectionSpec, reynolds: float) -> AirfoilTable:
    """The section's C81 table, values quantized to what the file holds."""
    polars = section_polars(spec, ALPHA_DEG, MACH, reynolds)
    q = np.vectorize(quantize)

    def table(coefficient: str, values: np.ndarray) -> CoefficientTable:
        return CoefficientTable(
            coefficient=coefficient, mach=q(MACH), alpha_deg=q(ALPHA_DEG), values=q(values)
        )

    return AirfoilTable(
        name=spec.title,
        lift=table("lift", polars.lift),
        drag=table("drag", polars.drag),
        moment=table("moment", polars.moment),
    )


def _fmt_list(values: np.ndarray) -> str:
    return ", ".join(f"{v:g}" for v in values)


def provenance_note(spec: SectionSpec, text: str, reynolds: float, date: str, purpose: str) -> str:
    sha = hashlib.sha256(text.encode("ascii")).hexdigest()
    v = versions()
    stations = "\n".join(
        f"| {r:.2f} | {name} | {cli:.2f} | {100 * tc:.0f}% |" for r, name, cli, tc in XV15_STATIONS
    )
    lines = [
        f"# {spec.key}.c81 — provenance",
        "",
        "**SUBSTITUTE TABLE, NOT THE PAPER'S DATA.** The paper's XV-15 tables (Acree, Peyran",
        "and Johnson, NASA/TP-2004-212262, Appendix A) are not available to this project.",
        "This file was computed by NeuralFoil, a neural-network emulation of XFoil, for a",
        "NACA 64-series section built to stand in for them. Results obtained with it are",
        "not a reproduction of the paper's airfoil-table cases; see docs/airfoils.md.",
        "",
        f"- Purpose: {purpose}",
        f"- C81 header name: `{spec.title}`",
        f"- Section: {spec.designation}",
        f"- Region: r/R = {spec.region_r_over_R[0]:g} to {spec.region_r_over_R[1]:g}; "
        f"section evaluated at the lift-weighted centroid r/R = {spec.centroid_r_over_R:g}",
        "- Coordinates: tools/airfoils/geometry.py (64-series thickness form scaled from the",
        "  published 64-012 / 64_2-015 ordinates, NACA a = 1.0 mean line)",
        f"- Reynolds number: {reynolds:.3g} (single value for the whole table)",
        f"- Mach numbers ({MACH.size}): {_fmt_list(MACH)}",
        f"- Angles of attack ({ALPHA_DEG.size}, deg): {_fmt_list(ALPHA_DEG)}",
        f"- NeuralFoil model size `{MODEL_SIZE}`, n_crit = {N_CRIT:g}, free transition",
        "- Compressibility: AeroSandbox's model (Prandtl-Glauert on lift and moment, critical",
        "  Mach from the minimum pressure, wave drag, buffet lift loss, Mach tuck); meant",
        "  for M <= 0.8, low fidelity above the section's critical Mach number",
        "- Post-stall, -180 to 180 deg: AeroSandbox's blend (centred at +/-20 deg) to",
        "  Truong's 360-degree model; the Mach dependence is faded out linearly between",
        "  |alpha| = 20 and 30 deg (Mach 0 values beyond 30 deg)",
        "- Moment about the quarter chord, positive nose up",
        f"- Generator: `{COMMAND}` (tools/airfoils/generate.py)",
        "- Versions: " + ", ".join(f"{k} {val}" for k, val in v.items()),
        f"- Generated: {date}",
        f"- SHA-256 of the .c81 file: `{sha}`",
        "",
        "XV-15 section schedule used for the interpolation (r/R, section, design cl, t/c):",
        "",
        "| r/R | section | design cl | t/c |",
        "|---|---|---|---|",
        stations,
        "",
    ]
    return "\n".join(lines)


def index_note(specs: list[SectionSpec], date: str) -> str:
    rows = "\n".join(
        f"| {k} | {s.region_r_over_R[0]:g}-{s.region_r_over_R[1]:g} | {s.centroid_r_over_R:g} | "
        f"{s.design_lift_coefficient:.2f} | {100 * s.thickness_ratio:.1f}% | `{s.key}.c81` |"
        for k, s in enumerate(specs, start=1)
    )
    return "\n".join(
        [
            "# Airfoil tables",
            "",
            "**These are SUBSTITUTE tables for the paper's four XV-15 airfoils (Figs. 10-19), not",
            "the tables the paper used (NASA/TP-2004-212262 Appendix A, unavailable here).** How",
            "they were made, what they are good for and how they compare with wind-tunnel data:",
            "docs/airfoils.md. Each table has its provenance note beside it (`<name>.md`).",
            "",
            "| region | r/R | centroid r/R | design cl | t/c | file |",
            "|---|---|---|---|---|---|",
            rows,
            "",
            f"Reynolds number {REYNOLDS:.3g}; Mach {MACH[0]:g}-{MACH[-1]:g}; alpha -180 to 180 deg.",
            f"Regenerate: `{COMMAND}` (extra `airfoils`). Generated {date}.",
            "",
        ]
    )


def write_section(spec: SectionSpec, out: Path, reynolds: float, date: str, purpose: str) -> Path:
    table = build_table(spec, reynolds)
    text = c81_text(table)
    path = out / f"{spec.key}.c81"
    path.write_text(text, encoding="ascii", newline="\n")
    (out / f"{spec.key}.md").write_text(
        provenance_note(spec, text, reynolds, date, purpose), encoding="utf-8", newline="\n"
    )
    return path


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, required=True, help="directory for the four region tables")
    parser.add_argument(
        "--validation-out", type=Path, default=None, help="directory for the NACA 64-208 validation table"
    )
    parser.add_argument(
        "--date", default=dt.datetime.now(dt.UTC).date().isoformat(),
        help="date written into the provenance notes (default: today, UTC)",
    )
    args = parser.parse_args(argv)
    args.out.mkdir(parents=True, exist_ok=True)
    specs = substitute_sections()
    assert len(specs) == len(PAPER_REGIONS)
    for spec in specs:
        path = write_section(
            spec, args.out, REYNOLDS, args.date,
            "substitute for the paper's airfoil table of this radial region",
        )
        print(f"wrote {path}", file=sys.stderr)
    (args.out / "README.md").write_text(index_note(specs, args.date), encoding="utf-8", newline="\n")
    if args.validation_out is not None:
        args.validation_out.mkdir(parents=True, exist_ok=True)
        path = write_section(
            validation_section(), args.validation_out, VALIDATION_REYNOLDS, args.date,
            "validation of the method against NACA 64-208 wind-tunnel characteristics "
            "(not used by any case)",
        )
        print(f"wrote {path}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

"""`whirlpair airframe-from-nastran`: write the airframe modal table of a NASTRAN SOL 103 OP2 result."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from cases import CaseError
from cases.nastran import airframe_from_nastran, model_units, parse_axes
from cases.nastran.units import FORCE_LB, LENGTH_IN, MASS_LB_S2_PER_IN


def mode_numbers(text: str) -> list[int]:
    """'1-4,7' -> [1, 2, 3, 4, 7]."""
    numbers = []
    try:
        for part in text.split(","):
            first, _, last = part.partition("-")
            numbers += list(range(int(first), int(last or first) + 1))
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected mode numbers like '1-4,7', found {text!r}") from None
    return numbers


def _run(args: argparse.Namespace) -> int:
    names = None if args.names is None else [n.strip() for n in args.names.split(",")]
    try:
        units = model_units(args.length, mass=args.mass, force=args.force)
        modes = airframe_from_nastran(args.result, args.grid, args.out, units=units, axes=parse_axes(args.axes),
                                      keep=args.modes, names=names)
    except ImportError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 1
    except CaseError as exc:  # its key is the option of the same name
        where = ([str(exc.path)] if exc.path else []) + ([f"option --{exc.key}"] if exc.key else [])
        print(f"error: {', '.join(where)}: {exc.problem}", file=sys.stderr)
        return 2
    print(f"{'mode':<16}{'Hz':>10}{'x_in':>10}{'y_in':>10}{'z_in':>10}{'theta_x':>10}{'theta_y':>10}{'theta_z':>10}")
    for m in modes:
        shape = (m.x_in, m.y_in, m.z_in, m.theta_x_rad, m.theta_y_rad, m.theta_z_rad)
        print(f"{m.name:<16}{m.frequency_hz:>10.2f}" + "".join(f"{v:>10.4f}" for v in shape))
    print(f"wrote {args.out}: {len(modes)} modes at unit generalized mass in in-lb-s (model units: "
          f"{units.describe()})")
    return 0


def add_nastran_command(commands) -> None:
    """Add airframe-from-nastran to the `whirlpair` subparsers."""
    p = commands.add_parser("airframe-from-nastran", help="write the airframe modal table (Table 3 layout) of a "
                            "NASTRAN SOL 103 OP2 result at the hub grid (needs the nastran extra)")
    p.add_argument("result", type=Path, help="the SOL 103 result (.op2) with eigenvalues and eigenvectors")
    p.add_argument("--grid", type=int, required=True, help="the hub grid id")
    p.add_argument("--out", type=Path, required=True, help="the table to write (.toml)")
    p.add_argument("--axes", default="x,y,z", help="rotor X (aft), Y (outboard), Z (up) as signed axes of the hub "
                   "grid's system, e.g. --axes=-y,x,z (default: %(default)s, the model already in the rotor frame)")
    p.add_argument("--length", choices=tuple(LENGTH_IN), default="in", help="the model's length unit (default in)")
    unit = p.add_mutually_exclusive_group()
    unit.add_argument("--mass", choices=tuple(MASS_LB_S2_PER_IN), help="the model's mass unit")
    unit.add_argument("--force", choices=tuple(FORCE_LB), help="the model's force unit (mass = force-s^2/length; "
                      "an inch model without --mass defaults to lbf)")
    p.add_argument("--modes", type=mode_numbers, default=None, help="mode numbers to keep, e.g. 1-4,7 (default all)")
    p.add_argument("--names", default=None, help="comma-separated mode names, one per kept mode "
                   "(default mode_<number>)")
    p.set_defaults(run=_run)


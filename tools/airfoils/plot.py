"""Plot C81 tables: lift, drag and moment against angle of attack, one curve per Mach number.

    python -m tools.airfoils.plot --tables cases/data/airfoils --out docs/img/airfoils

writes ``<name>.png`` (full -180..180 deg range) and ``<name>_zoom.png``
(-20..20 deg) for every ``*.c81`` in the table directory. Needs matplotlib
(the ``airfoils`` extra).
"""

from __future__ import annotations

import argparse
from pathlib import Path

from cases.c81 import AirfoilTable, read_c81


def plot_table(airfoil: AirfoilTable, path: Path, alpha_range: tuple[float, float]) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 3, figsize=(15, 4.6), constrained_layout=True)
    cmap = plt.get_cmap("viridis")
    labels = ("lift coefficient $c_l$", "drag coefficient $c_d$", "moment coefficient $c_{m,c/4}$")
    for ax, table, label in zip(axes, airfoil.tables(), labels):
        keep = (table.alpha_deg >= alpha_range[0]) & (table.alpha_deg <= alpha_range[1])
        for j, mach in enumerate(table.mach):
            colour = cmap(j / max(table.mach.size - 1, 1))
            ax.plot(table.alpha_deg[keep], table.values[keep, j], ".-", ms=3, lw=1,
                    color=colour, label=f"M = {mach:g}")
        ax.set_xlabel("angle of attack (deg)")
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
        ax.set_xlim(*alpha_range)
    axes[0].legend(fontsize=7, ncol=2)
    fig.suptitle(f"{airfoil.name} (SUBSTITUTE table: NeuralFoil + AeroSandbox models, see docs/airfoils.md)",
                 fontsize=10)
    fig.savefig(path, dpi=72)
    plt.close(fig)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--tables", type=Path, required=True)
    parser.add_argument("--out", type=Path, required=True)
    args = parser.parse_args(argv)
    args.out.mkdir(parents=True, exist_ok=True)
    for c81 in sorted(args.tables.glob("*.c81")):
        airfoil = read_c81(c81)
        plot_table(airfoil, args.out / f"{c81.stem}.png", (-180.0, 180.0))
        plot_table(airfoil, args.out / f"{c81.stem}_zoom.png", (-20.0, 20.0))
        print(f"plotted {c81.name}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

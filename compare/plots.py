"""Paper-style figures as embeddable PNG: frequency and damping vs airspeed (modal solid, FE dashed), and
trim collective."""

from __future__ import annotations

import base64
import io

import matplotlib

matplotlib.use("Agg")  # reports are made headless, in workers and CI alike
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402

from .analysis import SubcaseAnalysis  # noqa: E402


class StyleByFirstUse(dict):
    """solver -> line style or marker: the built-in pair's preset, any other solver the next unused spare on its
    first use, so each solver of a report keeps one style throughout (spares repeat past their number)."""

    def __init__(self, preset: dict, spares: list):
        super().__init__(preset)
        self.preset, self.spares = dict(preset), spares

    def restart(self, solvers) -> None:
        """Forget earlier reports' solvers and give these theirs in order, so a report's styles follow only
        its own --solvers."""
        self.clear()
        self.update(self.preset)
        for solver in solvers:
            self[solver]

    def __missing__(self, solver: str):
        free = [s for s in self.spares if s not in self.values()] or self.spares
        self[solver] = free[0]
        return free[0]


class NameOrItself(dict):
    def __missing__(self, solver: str) -> str:
        return solver


LINESTYLE = StyleByFirstUse({"modal": "-", "fem": "--"}, [":", "-.", (0, (5, 1, 1, 1, 1, 1)), (0, (1, 4))])
MARKER = StyleByFirstUse({"modal": "o", "fem": "x"}, ["^", "s", "v", "D"])
SOLVER_NAME = NameOrItself({"modal": "solver_modal (CAMRAD II style)", "fem": "solver_fem (RCAS style)"})
LINESTYLE_WORDS = {"-": "solid", "--": "dashed", ":": "dotted", "-.": "dash-dotted"}


def assign_styles(solvers) -> None:
    """Line styles and markers for one report's solvers, in their order."""
    LINESTYLE.restart(solvers)
    MARKER.restart(solvers)


def solver_title(solver: str) -> str:
    return SOLVER_NAME[solver]


def style_note(solvers) -> str:
    """'Lines: modal solid (o), fem dashed (x), mine dotted (^)': the legend of every plot in words."""
    words = [f"{s} {LINESTYLE_WORDS.get(LINESTYLE[s], 'dashed in its own pattern')} ({MARKER[s]})" for s in solvers]
    return "Lines: " + ", ".join(words)
DAMPING_LIMITS_PERCENT = (-10.0, 20.0)
"""The damping axis shows at most this window: heavily damped rotor roots (30 % and more) would flatten the
whirl-flutter modes, which live within a few percent of zero."""


MODE_COLOURS = (*plt.get_cmap("tab10").colors, *plt.get_cmap("tab20").colors[1::2])
"""Twenty colours, the ten strong ones first: most sub-cases have fewer matched modes than that."""


def to_png(figure) -> str:
    """The figure as a base64 PNG data URI, and the figure closed."""
    buffer = io.BytesIO()
    figure.savefig(buffer, format="png", dpi=80, bbox_inches="tight")
    plt.close(figure)
    return "data:image/png;base64," + base64.b64encode(buffer.getvalue()).decode()


def _damping_axis(ax, values_percent: list[np.ndarray]) -> None:
    data = np.concatenate([v[np.isfinite(v)] for v in values_percent]) if values_percent else np.array([0.0])
    data = data if data.size else np.array([0.0])
    low = max(min(data.min(), -1.0), DAMPING_LIMITS_PERCENT[0])
    high = min(max(data.max(), 1.0), DAMPING_LIMITS_PERCENT[1])
    pad = 0.05 * (high - low)
    ax.set_ylim(low - pad, high + pad)
    ax.axhline(0.0, color="black", linewidth=0.8)
    ax.set_ylabel("damping (% critical)")


def _solver_legend(solvers) -> list[Line2D]:
    return [Line2D([], [], color="black", linestyle=LINESTYLE[s], marker=MARKER[s], label=SOLVER_NAME[s])
            for s in solvers]


def _mark_paper(ax_damping, speed_kt: float | None, color="black", label="paper flutter speed") -> None:
    if speed_kt is not None and np.isfinite(speed_kt):
        ax_damping.axvline(speed_kt, color=color, linestyle=":", linewidth=1.2)
        ax_damping.plot([speed_kt], [0.0], marker="D", color=color, markersize=6, label=label, linestyle="none")


def _mean_frequency_hz(analysis: SubcaseAnalysis, mode) -> float:
    return float(np.mean([np.mean(analysis.series(mode, s)[1]) for s in mode.track]))


def mode_plots(analysis: SubcaseAnalysis, paper_speed_kt: float | None = None, max_legend: int = 16,
               max_frequency_per_rev: float = 3.0) -> str:
    """Frequency and damping vs airspeed of the modes below max_frequency_per_rev, as the paper's figures show.

    One colour per mode both solvers have; modes only one solver has in grey. Higher modes (blade
    feathering near 10/rev) would flatten the whirl modes on the same axis, so they are left to the
    tables, except that one going unstable in range still gets its damping curve.
    """
    figure, (ax_f, ax_d) = plt.subplots(1, 2, figsize=(12, 4.2))
    damping, handles = [], []
    ceiling_hz = max_frequency_per_rev * analysis.subcase.model.operating.rotor_speed_rpm / 60.0
    low = [m for m in analysis.modes if _mean_frequency_hz(analysis, m) <= ceiling_hz]
    unstable_high = [m for m in analysis.modes if m not in low
                     and any(analysis.flutter[(m.label, s)].unstable_in_range for s in m.track)]
    shown = low + unstable_high
    paired = [m for m in shown if len(m.track) >= min(2, len(analysis.solvers))]
    for mode in shown:
        coloured = mode in paired[:max_legend]
        colour = MODE_COLOURS[paired.index(mode) % len(MODE_COLOURS)] if coloured else "0.75"
        for solver in mode.track:
            v, f, d = analysis.series(mode, solver)
            kwargs = dict(color=colour, linestyle=LINESTYLE[solver], marker=MARKER[solver], markersize=3,
                          linewidth=1.4 if coloured else 0.7)
            if mode in low:
                ax_f.plot(v, f, **kwargs)
            ax_d.plot(v, 100 * d, **kwargs)
            damping.append(100 * d)
        if coloured:
            suffix = " (damping only)" if mode in unstable_high else ""
            handles.append(Line2D([], [], color=colour, linewidth=2, label=mode.label + suffix))
    _damping_axis(ax_d, damping)
    _mark_paper(ax_d, paper_speed_kt)
    ax_f.set_ylabel("frequency (Hz)")
    for ax in (ax_f, ax_d):
        ax.set_xlabel("airspeed (kt)")
        ax.grid(alpha=0.3)
    elastic = analysis.subcase.model.rotor.blade_model == "elastic"
    ax_f.set_title("(a) frequency: rotor and wing modes (the paper's Fig. 8)" if elastic else "(a) frequency")
    ax_d.set_title("(b) damping")
    figure.legend(handles=handles + _solver_legend(analysis.solvers), loc="center left", bbox_to_anchor=(1.0, 0.5),
                  fontsize=8, frameon=False)
    hidden = len(analysis.modes) - len(low)
    note = f"; {hidden} modes above {max_frequency_per_rev:g}/rev not in (a)" if hidden else ""
    figure.suptitle(analysis.subcase.id + note, fontsize=10)
    return to_png(figure)


def followed_mode_plots(analyses: list[SubcaseAnalysis], label: str, paper_kt: dict[str, float]) -> str:
    """The paper's figure: the followed mode of every sweep member, one colour per member, paper speeds marked."""
    figure, (ax_f, ax_d) = plt.subplots(1, 2, figsize=(12, 4.2))
    colours = plt.get_cmap("tab10").colors
    damping, handles, solvers = [], [], set()
    for i, analysis in enumerate(analyses):
        colour = colours[i % len(colours)]
        member = analysis.subcase.member or analysis.subcase.id
        mode = analysis.mode(label)
        if mode is not None:
            for solver in mode.track:
                v, f, d = analysis.series(mode, solver)
                kwargs = dict(color=colour, linestyle=LINESTYLE[solver], marker=MARKER[solver], markersize=3)
                ax_f.plot(v, f, **kwargs)
                ax_d.plot(v, 100 * d, **kwargs)
                damping.append(100 * d)
                solvers.add(solver)
        _mark_paper(ax_d, paper_kt.get(analysis.subcase.member), colour, label=None)
        handles.append(Line2D([], [], color=colour, linewidth=2,
                              label=member + ("" if mode is not None else " (mode not found)")))
    _damping_axis(ax_d, damping)
    ax_f.set_ylabel("frequency (Hz)")
    for ax in (ax_f, ax_d):
        ax.set_xlabel("airspeed (kt)")
        ax.grid(alpha=0.3)
    ax_f.set_title(f"(a) {label} frequency")
    ax_d.set_title(f"(b) {label} damping; diamonds: paper flutter speeds")
    ordered = [s for s in LINESTYLE if s in solvers]
    figure.legend(handles=handles + _solver_legend(ordered), loc="center left", bbox_to_anchor=(1.0, 0.5),
                  fontsize=8, frameon=False)
    return to_png(figure)


def trim_plot(trim: pd.DataFrame, members: list[tuple[str, str]]) -> str:
    """Commanded collective vs airspeed for each sweep member (subcase id, legend name), both solvers."""
    figure, ax = plt.subplots(figsize=(6.5, 4.0))
    colours = plt.get_cmap("tab10").colors
    handles, solvers = [], set()
    for i, (subcase_id, name) in enumerate(members):
        colour = colours[i % len(colours)]
        rows = trim[trim["subcase_id"] == subcase_id] if not trim.empty else trim
        for solver, group in rows.groupby("solver") if not rows.empty else []:
            group = group.sort_values("speed_kt")
            converged = group["status"] == "converged"
            ax.plot(group["speed_kt"][converged], group["commanded_collective_deg"][converged], color=colour,
                    linestyle=LINESTYLE[solver], marker=MARKER[solver], markersize=3)
            ax.plot(group["speed_kt"][~converged], group["commanded_collective_deg"][~converged], color=colour,
                    linestyle="none", marker="s", markerfacecolor="none", markersize=6)
            solvers.add(solver)
        handles.append(Line2D([], [], color=colour, linewidth=2, label=name))
    ax.set_xlabel("airspeed (kt)")
    ax.set_ylabel("commanded collective (deg)")
    ax.set_title("zero-torque trim (open squares: not converged)")
    ax.grid(alpha=0.3)
    ordered = [s for s in LINESTYLE if s in solvers]
    ax.legend(handles=handles + _solver_legend(ordered), fontsize=7, frameon=False)
    return to_png(figure)


def is_fan(analyses: list[SubcaseAnalysis]) -> bool:
    """A fan (Campbell) diagram: vacuum sub-cases that differ in rotor speed (docs/design.md verification set-ups)."""
    models = [a.subcase.model for a in analyses]
    return (len(models) > 1 and all(m.aero.loads == "none" for m in models)
            and len({m.operating.rotor_speed_rpm for m in models}) == len(models))


def fan_rows(analyses: list[SubcaseAnalysis]) -> pd.DataFrame:
    """The collective (u_0) modes of every sub-case: the blade's rotating-frame frequencies with the hub held."""
    rows = []
    for analysis in analyses:
        rpm = analysis.subcase.model.operating.rotor_speed_rpm
        for mode in analysis.modes:
            if not mode.character.family.endswith("_collective"):
                continue
            for solver in mode.track:
                _, frequency, damping = analysis.series(mode, solver)
                if frequency.size:
                    rows.append(dict(rotor_speed_rpm=rpm, mode_label=mode.label, solver=solver,
                                     frequency_hz=float(frequency[0]), damping_ratio=float(damping[0])))
    return pd.DataFrame(rows)


def fan_plot(analyses: list[SubcaseAnalysis], max_per_rev: float = 10.0) -> str:
    """Fan diagram: collective-mode frequency against rotor speed, one colour per mode, modal solid and FE dashed,
    with the 1/rev ... rays; modes above max_per_rev at the top rotor speed are left to the table."""
    rows = fan_rows(analyses)
    figure, ax = plt.subplots(figsize=(7.5, 5.0))
    top_rpm = max(a.subcase.model.operating.rotor_speed_rpm for a in analyses)
    ceiling = max_per_rev * top_rpm / 60.0
    handles, solvers = [], []
    labels = [] if rows.empty else list(rows.groupby("mode_label")["frequency_hz"].mean().sort_values().index)
    for i, label in enumerate(labels):
        colour = MODE_COLOURS[i % len(MODE_COLOURS)]
        mode_rows = rows[rows["mode_label"] == label]
        if mode_rows["frequency_hz"].min() > ceiling:
            continue
        for solver, group in mode_rows.groupby("solver"):
            group = group.sort_values("rotor_speed_rpm")
            ax.plot(group["rotor_speed_rpm"], group["frequency_hz"], color=colour, linestyle=LINESTYLE[solver],
                    marker=MARKER[solver], markersize=4)
            solvers.append(solver)
        handles.append(Line2D([], [], color=colour, linewidth=2, label=label))
    rpm = np.array([0.0, top_rpm * 1.05])
    for n in range(1, int(max_per_rev) + 1):
        ax.plot(rpm, n * rpm / 60.0, color="0.6", linewidth=0.7, linestyle=":")
        ax.annotate(f"{n}/rev", (rpm[-1], n * rpm[-1] / 60.0), fontsize=7, color="0.4")
    ax.set_xlim(0.0, top_rpm * 1.12)
    ax.set_ylim(0.0, ceiling * 1.1)
    ax.set_xlabel("rotor speed (rpm)")
    ax.set_ylabel("rotating-frame frequency (Hz)")
    ax.set_title("fan diagram: collective modes, hub held, in vacuum")
    ax.grid(alpha=0.3)
    ordered = [s for s in LINESTYLE if s in solvers]
    ax.legend(handles=handles + _solver_legend(ordered), fontsize=7, frameon=False, loc="upper left")
    return to_png(figure)


# --- the paper's Figs. 8 and 14, and span-wise mode shapes --------------------------------------------


def rotor_wing_frequency_figure(analysis: SubcaseAnalysis, max_per_rev: float = 3.0, title: str = ""):
    """The paper's Fig. 8: frequencies of the rotor modes beside the wing/pylon modes vs airspeed, both solvers.

    Every mode below max_per_rev that both solvers have (or the one present): airframe modes thick, rotor modes
    thin; each named at the right end of its line; the 1/rev and 2/rev lines dotted, since the rotor modes'
    fixed-frame frequencies sit at nu +/- n/rev. Each line's label is '<mode> <solver>'."""
    figure, ax = plt.subplots(figsize=(9.5, 5.5))
    rpm = analysis.subcase.model.operating.rotor_speed_rpm
    ceiling = max_per_rev * rpm / 60.0
    shown = [m for m in analysis.modes if len(m.track) >= min(2, len(analysis.solvers))
             and 0.0 < _mean_frequency_hz(analysis, m) <= ceiling]   # real roots (0 Hz) are not modes of the figure
    ends = []
    for i, mode in enumerate(shown):
        colour = MODE_COLOURS[i % len(MODE_COLOURS)]
        width = 2.2 if mode.character.airframe else 1.1
        for solver in mode.track:
            v, f, _ = analysis.series(mode, solver)
            ax.plot(v, f, color=colour, linestyle=LINESTYLE[solver], linewidth=width, marker=MARKER[solver],
                    markersize=2.5, label=f"{mode.label} {solver}")
        v, f, _ = analysis.series(mode, next(iter(mode.track)))
        if v.size:
            ends.append([float(f[-1]), float(v[-1]), mode.label, colour])
    gap = 0.03 * ceiling * 1.05   # names at the lines' ends, pushed apart to one text line (7 pt in 5.5 in)
    ends.sort()
    for k in range(1, len(ends)):
        ends[k][0] = max(ends[k][0], ends[k - 1][0] + gap)
    for y, x, label, colour in ends:
        ax.annotate(label, (x, y), xytext=(4, 0), textcoords="offset points", fontsize=7, color=colour, va="center")
    speeds = np.asarray(analysis.subcase.model.operating.speeds_kt, float)
    for n in (1, 2):
        ax.axhline(n * rpm / 60.0, color="0.5", linestyle=":", linewidth=0.8)
        ax.annotate(f"{n}/rev", (speeds.min(), n * rpm / 60.0), xytext=(0, 2), textcoords="offset points",
                    fontsize=7, color="0.4")
    ax.set_xlim(speeds.min() - 5, speeds.max() + 0.22 * (speeds.max() - speeds.min()))
    ax.set_ylim(0.0, ceiling * 1.05)
    ax.set_xlabel("airspeed (kt)")
    ax.set_ylabel("frequency (Hz)")
    ax.set_title(title or f"{analysis.subcase.id}: rotor and wing modes; wing/pylon modes thick")
    ax.grid(alpha=0.3)
    ax.legend(handles=_solver_legend(analysis.solvers), fontsize=8, frameon=False, loc="upper left")
    return figure


def rotor_wing_frequency_plot(analysis: SubcaseAnalysis, max_per_rev: float = 3.0, title: str = "") -> str:
    return to_png(rotor_wing_frequency_figure(analysis, max_per_rev, title))


def wing_and_lag_figure(analyses: list[SubcaseAnalysis], labels: tuple[str, str] = ("wing_beam", "lag_regressive"),
                        title: str = ""):
    """The paper's Fig. 14 (there RCAS only; here both solvers): the wing beam mode and the regressive lag mode
    of every sweep member, (a) frequency and (b) damping vs airspeed. One colour per member; the first mode thick
    with round markers, the second thin with triangles; modal solid, FE dashed. Each line's label is
    '<member> <mode> <solver>'."""
    figure, (ax_f, ax_d) = plt.subplots(1, 2, figsize=(12.5, 4.6))
    colours = plt.get_cmap("tab10").colors
    damping, handles, solvers = [], [], set()
    style = {labels[0]: dict(linewidth=2.0, marker="o"), labels[1]: dict(linewidth=1.0, marker="^")}
    for i, analysis in enumerate(analyses):
        colour = colours[i % len(colours)]
        member = analysis.subcase.member or analysis.subcase.id
        found = []
        for label in labels:
            mode = analysis.mode(label)
            if mode is None:
                continue
            found.append(label)
            for solver in mode.track:
                v, f, d = analysis.series(mode, solver)
                kwargs = dict(color=colour, linestyle=LINESTYLE[solver], markersize=3,
                              label=f"{member} {label} {solver}", **style[label])
                ax_f.plot(v, f, **kwargs)
                ax_d.plot(v, 100 * d, **kwargs)
                damping.append(100 * d)
                solvers.add(solver)
        missing = [l for l in labels if l not in found]
        handles.append(Line2D([], [], color=colour, linewidth=2,
                              label=member + (f" (no {', '.join(missing)})" if missing else "")))
    _damping_axis(ax_d, damping)
    for ax in (ax_f, ax_d):
        ax.set_xlabel("airspeed (kt)")
        ax.grid(alpha=0.3)
    ax_f.set_ylabel("frequency (Hz)")
    ax_f.set_title(f"(a) frequency: {labels[0]} (thick, o) and {labels[1]} (thin, ^)")
    ax_d.set_title("(b) damping")
    mode_handles = [Line2D([], [], color="black", label=l, **style[l]) for l in labels]
    ordered = [s for s in LINESTYLE if s in solvers]
    figure.legend(handles=handles + mode_handles + _solver_legend(ordered), loc="center left",
                  bbox_to_anchor=(1.0, 0.5), fontsize=8, frameon=False)
    if title:
        figure.suptitle(title, fontsize=10)
    return figure


def wing_and_lag_plot(analyses: list[SubcaseAnalysis], title: str = "") -> str:
    return to_png(wing_and_lag_figure(analyses, title=title))


SHAPE_PANELS = (("flap", "flap (out of plane)"), ("lag", "lag (in plane)"), ("feathering", "feathering / twist"))


def mode_shape_figure(analysis: SubcaseAnalysis, modes, speeds_kt: list[float]):
    """Span-wise shapes (compare.mode_shapes): one row per mode, columns flap, lag and feathering against r/R;
    one colour per airspeed, modal solid, FE dashed. Each line's label is '<mode> <quantity> <solver> <speed>'."""
    from .mode_shapes import span_shape

    rows = max(len(modes), 1)
    height = 1.7 * rows + 0.9
    figure, axes = plt.subplots(rows, 3, figsize=(11.5, height), squeeze=False, sharex=True)
    figure.subplots_adjust(top=1.0 - 0.75 / height, hspace=0.25)
    colours = plt.get_cmap("Dark2").colors
    for r, mode in enumerate(modes):
        notes = []
        for s, speed in enumerate(speeds_kt):
            for solver in mode.track:
                shape = span_shape(analysis, mode, solver, speed)
                if shape is None:
                    continue
                for c, (key, _) in enumerate(SHAPE_PANELS):
                    axes[r, c].plot(shape.stations[key], shape.values[key], color=colours[s % len(colours)],
                                    linestyle=LINESTYLE[solver], marker=MARKER[solver], markersize=4,
                                    label=f"{mode.label} {key} {solver} {shape.speed_kt:g}")
                if solver == "modal" or len(mode.track) == 1:
                    notes.append(f"{shape.speed_kt:g} kt: {shape.frequency_hz:.2f} Hz, "
                                 f"{100 * shape.damping_ratio:.1f} %, rotor {100 * shape.blade_share:.0f} %")
        axes[r, 0].set_ylabel(mode.label, fontsize=8)
        axes[r, 2].annotate("\n".join(notes), (1.03, 0.5), xycoords="axes fraction", fontsize=7, va="center")
        reach = max([1.0] + [float(np.nanmax(np.abs(l.get_ydata()))) for ax in axes[r] for l in ax.get_lines()])
        for ax in axes[r]:
            ax.axhline(0.0, color="black", linewidth=0.6)
            ax.set_ylim(-1.05 * reach, 1.05 * reach)
            ax.grid(alpha=0.3)
    for c, (_, title) in enumerate(SHAPE_PANELS):
        axes[0, c].set_title(title, fontsize=9)
        axes[-1, c].set_xlabel("r / R")
    handles = [Line2D([], [], color=colours[s % len(colours)], linewidth=2, label=f"{v:g} kt")
               for s, v in enumerate(speeds_kt)]
    figure.legend(handles=handles + _solver_legend(analysis.solvers), loc="upper center", ncol=6, fontsize=8,
                  frameon=False, bbox_to_anchor=(0.5, 1.0 - 0.3 / height))
    figure.suptitle(f"{analysis.subcase.id}: blade shapes, one blade at the azimuth of its largest motion; flap "
                    "relative to the shaft (gimbal tilt included); energy-weighted, the mode's largest coordinate = 1",
                    fontsize=9, y=1.0 - 0.05 / height)
    return figure


def mode_shape_plot(analysis: SubcaseAnalysis, modes, speeds_kt: list[float]) -> str:
    return to_png(mode_shape_figure(analysis, modes, speeds_kt))

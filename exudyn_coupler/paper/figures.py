"""Figs 12-20 of Yadav & Vyas (2023) from the results of the eight reproduction cases.

Takes :class:`~exudyn_coupler.results.result.Result` objects only; matplotlib is
imported inside the functions (Agg canvas, no display needed).  A result that
did not complete is drawn as what it is: its partial series, dashed, with
"FAILED at t = ..." in its legend entry and in the panel.  Panels are
laid out as in the paper: (a) passenger, (b) freight, except Fig. 19
(passenger only: (a) 5 Hz, (b) 0.5 Hz).

The paper's annotations (:mod:`exudyn_coupler.figures.marks`): the buff periods of the
excitation shaded (buff while F < 0), lines at +-F0 where forces are shown, the dead band
of the conventional gear on the draft gear plots (Figs 19-20), the step-resolved peak of
each curve marked with its value (the 1 ms value compared with the paper beside it, as in
table.md), and "quick run: N cycles" on the figures of a quick reproduction.

Each figure has a builder ``build(results) -> (Figure, stem)`` in :data:`BUILDERS`;
:data:`FIGURES` holds the functions that also save it (PNG and PDF unless told: :mod:`..figures.saving`).
"""

from __future__ import annotations

import logging
import os
from concurrent.futures.process import BrokenProcessPool
from pathlib import Path
from typing import Mapping

from .comparison import case_key
from .figure_processes import Processes, run_in_processes
from ..figures import marks
from ..figures.lines import extremes_only
from ..figures.saving import check_formats, save_figure, tight_layout

__all__ = ["case_key", "draw_paper_figures", "FIGURES", "BUILDERS", "LAST_DRAW"]

log = logging.getLogger(__name__)

_C = {"detailed": "#1f4e9c", "conventional": "#d2691e", "contact": "#7a7a7a"}


def _figure(ncols: int = 2, height: float = 3.6):
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(6.2 * ncols, height))
    FigureCanvasAgg(fig)
    axes = fig.subplots(1, ncols, squeeze=False)[0]
    return fig, axes


def _save(fig, out: Path, stem: str, quick: bool = False, formats: tuple = ("png", "pdf")) -> list[Path]:
    if quick:
        marks.quick_note(fig, getattr(fig, "_results_drawn", []))
    tight_layout(fig)
    return save_figure(fig, out, stem, formats)


def _get(results, coupling, model, f, fig=None):
    """The result of a case (None if absent); remembered on ``fig`` for the quick-run note."""
    r = results.get(case_key(coupling, model, f))
    if r is not None and fig is not None:
        fig._results_drawn = getattr(fig, "_results_drawn", []) + [r]
    return r


def _failed(r) -> str:
    """'' for a completed result, else 'FAILED at t = ... s' (also for interrupted ones)."""
    if r is None or r.completed:
        return ""
    t = r.meta.get("time_reached_s")
    word = "INTERRUPTED" if r.meta.get("status") == "interrupted" else "FAILED"
    return f"{word} at t = {t:.4g} s" if isinstance(t, (int, float)) else word


def _draw(ax, r, x, y, label: str | None = None, **kw):
    """Plot a series (its extremes per bin: :func:`extremes_only`); a result that did not complete is dashed,
    named FAILED in the legend and the panel."""
    bad = _failed(r)
    if bad:
        kw["ls"] = "--"
        label = f"{label}: {bad} (partial)" if label else f"{bad} (partial)"
        ax.text(0.02, 0.96, f"{r.case}: {bad}, partial data", transform=ax.transAxes, va="top", fontsize=8,
                color="#c0392b")
    ax.plot(*extremes_only(x, y), label=label, **kw)


def _label(ax, letter: str, title: str):
    ax.set_title(f"({letter}) {title}", fontsize=10)
    ax.grid(True, lw=0.3)


def _legend(ax, loc="lower right"):
    if ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize=6.5, loc=loc)


def _time_fig(results, channel, metric, f, ylabel, title, stem, parts=()):
    """Figs 12, 13, 15, 16: one detailed-model force on the left coupler, passenger (a) and freight (b)."""
    fig, axes = _figure()
    for ax, coupling, letter in zip(axes, ("passenger", "freight"), "ab"):
        r = _get(results, coupling, "detailed", f, fig)
        if r is None:
            ax.text(0.5, 0.5, "not computed", ha="center", transform=ax.transAxes)
        else:
            marks.shade_buff_draft(ax, r)
            marks.force_lines(ax, r)
            for ch, label, color in parts:          # the lateral split by source, where the result has it
                if ch in r:
                    _draw(ax, r, r.time_s, r[ch] * 1e-3, label, lw=0.4, color=color, alpha=0.7)
            _draw(ax, r, r.time_s, r[channel] * 1e-3, "total", lw=0.6, color=_C["detailed"])
            marks.mark_peak(ax, r, metric, r[channel], color=_C["detailed"])
            _legend(ax)
        _label(ax, letter, f"{coupling} car coupling, {f:g} Hz")
        ax.set_xlabel("time [s]")
        ax.set_ylabel(ylabel)
    fig.suptitle(title, fontsize=11)
    return fig, stem


_LONG = ("contact_force_left_coupler_x_N", "max_longitudinal_contact_force_N")
_LAT = ("contact_force_left_coupler_y_N", "max_lateral_contact_force_N")
_LAT_PARTS = (("contact_force_left_coupler_y_own_knuckle_N", "own knuckle (CF1)", "#27ae60"),
              ("contact_force_left_coupler_y_coupler_to_coupler_N", "coupler to coupler (CF4 + CF6)", "#c0392b"))


def build_fig12(results):
    return _time_fig(results, *_LONG, 5.0, "longitudinal contact force [kN] (+ draft)",
                     "Fig. 12: longitudinal contact force on the left coupler, 5 Hz",
                     "fig12_longitudinal_contact_force_5Hz")


def build_fig13(results):
    return _time_fig(results, *_LONG, 0.5, "longitudinal contact force [kN] (+ draft)",
                     "Fig. 13: longitudinal contact force on the left coupler, 0.5 Hz",
                     "fig13_longitudinal_contact_force_0.5Hz")


def build_fig15(results):
    return _time_fig(results, *_LAT, 5.0, "lateral contact force [kN]",
                     "Fig. 15: lateral contact force on the left coupler, 5 Hz", "fig15_lateral_contact_force_5Hz",
                     _LAT_PARTS)


def build_fig16(results):
    return _time_fig(results, *_LAT, 0.5, "lateral contact force [kN]",
                     "Fig. 16: lateral contact force on the left coupler, 0.5 Hz",
                     "fig16_lateral_contact_force_0.5Hz", _LAT_PARTS)


def build_fig14(results):
    fig, axes = _figure()
    for ax, coupling, letter in zip(axes, ("passenger", "freight"), "ab"):
        shaded = False
        for f, color in ((5.0, "#1f4e9c"), (0.5, "#c0392b")):
            r = _get(results, coupling, "detailed", f, fig)
            if r is None:
                continue
            if not shaded:   # buff and draft halves are the same fractions of a cycle at both frequencies
                shaded = bool(marks.shade_buff_draft(ax, r, r.time_s * f)) or True
            # plot against the fraction of the excitation period so both frequencies share an axis
            y = r["relative_velocity_x_m_s"]
            _draw(ax, r, r.time_s * f, y, f"{f:g} Hz", lw=0.5, color=color)
            marks.mark_peak(ax, r, "max_relative_impact_velocity_m_s", y, r.time_s * f, scale=1.0, unit="m/s",
                            color=color, fmt="{:.2f}")
        _label(ax, letter, f"{coupling} car coupling")
        ax.set_xlabel("time x frequency [cycles]")
        ax.set_ylabel("relative velocity, right - left head [m/s]")
        _legend(ax)
    fig.suptitle("Fig. 14: longitudinal relative (impact) velocity between the couplers", fontsize=11)
    return fig, "fig14_relative_velocity"


def _reaction_fig(results, f, stem, title):
    fig, axes = _figure()
    for ax, coupling, letter in zip(axes, ("passenger", "freight"), "ab"):
        rd = _get(results, coupling, "detailed", f, fig)
        rc = _get(results, coupling, "conventional", f, fig)
        if rd is not None or rc is not None:
            marks.shade_buff_draft(ax, rd or rc)
            marks.force_lines(ax, rd or rc)
        if rd is not None:
            _draw(ax, rd, rd.time_s, rd[_LONG[0]] / 1e3, "contact force (detailed)", lw=0.4, color=_C["contact"],
                  alpha=0.8)
            _draw(ax, rd, rd.time_s, rd["reaction_fixed_housing_N"] / 1e3, "reaction, detailed", lw=0.8,
                  color=_C["detailed"])
            marks.mark_peak(ax, rd, _LONG[1], rd[_LONG[0]], color=_C["contact"])
            marks.mark_peak(ax, rd, "max_draft_gear_reaction_N", rd["reaction_fixed_housing_N"],
                            color=_C["detailed"])
        if rc is not None:
            _draw(ax, rc, rc.time_s, rc["reaction_fixed_housing_N"] / 1e3, "reaction, conventional", lw=0.8,
                  color=_C["conventional"], ls="--")
            marks.mark_peak(ax, rc, "max_draft_gear_reaction_N", rc["reaction_fixed_housing_N"],
                            color=_C["conventional"])
        _label(ax, letter, f"{coupling} car coupling, {f:g} Hz")
        ax.set_xlabel("time [s]")
        ax.set_ylabel("longitudinal force [kN] (+ draft)")
        _legend(ax)
    fig.suptitle(title, fontsize=11)
    return fig, stem


def build_fig17(results):
    return _reaction_fig(results, 5.0, "fig17_reaction_5Hz",
                         "Fig. 17: longitudinal reaction on the fixed draft gear housing, 5 Hz")


def build_fig18(results):
    return _reaction_fig(results, 0.5, "fig18_reaction_0.5Hz",
                         "Fig. 18: longitudinal reaction on the fixed draft gear housing, 0.5 Hz")


def build_fig19(results):
    fig, axes = _figure()
    for ax, f, letter in zip(axes, (5.0, 0.5), "ab"):
        r = _get(results, "passenger", "detailed", f, fig)
        _label(ax, letter, f"passenger car coupling, {f:g} Hz")
        ax.set_xlabel("time [s]")
        if r is None:
            continue
        marks.shade_buff_draft(ax, r)
        marks.shade_dead_band(ax, r)
        x = r["draft_gear_deflection_left_m"]
        _draw(ax, r, r.time_s, x * 1e3, "deflection", lw=0.8, color="#1f4e9c")
        marks.mark_peak(ax, r, "max_draft_gear_deflection_m", x, scale=1e3, unit="mm", color="#1f4e9c",
                        fmt="{:.1f}")
        ax.set_ylabel("deflection [mm] (+ draft)", color="#1f4e9c")
        ax2 = ax.twinx()
        v = r["draft_gear_velocity_left_m_s"]
        ax2.plot(r.time_s, v, lw=0.5, color="#c0392b", ls="--" if _failed(r) else "-")
        marks.mark_peak(ax2, r, "max_draft_gear_velocity_m_s", v, scale=1.0, unit="m/s", color="#c0392b",
                        fmt="{:.2f}")
        ax2.set_ylabel("velocity [m/s]", color="#c0392b")
        _legend(ax, "lower left")
    fig.suptitle("Fig. 19: deflection and velocity of the left draft gear (left yoke)", fontsize=11)
    return fig, "fig19_draft_gear_states"


def _envelope(name: str):
    """Outermost drop-hammer loop per mode (largest impact velocity) of the reference curves."""
    from ..fitting.reference import load_reference_curves

    ref = load_reference_curves(name)
    v = max(ref.impact_velocities)
    return [(mode, ref.loop(mode, v)) for mode in ref.modes], v


def _fig20_panel(ax, results, fig, coupling, ref_name):
    try:
        loops, v0 = _envelope(ref_name)
        for i, (mode, (x, _, F)) in enumerate(loops):
            ax.plot(x * 1e3, F / 1e3, color="k", lw=1.0, ls=":",
                    label=f"drop-hammer reference, {v0:g} m/s" if i == 0 else None)
    except (OSError, ValueError, KeyError):  # pragma: no cover - reference data missing
        pass
    banded = False
    for f, color in ((5.0, "#1f4e9c"), (0.5, "#c0392b")):
        r = _get(results, coupling, "detailed", f, fig)
        if r is None:
            continue
        if not banded:
            marks.force_lines(ax, r)
            banded = marks.shade_dead_band(ax, r, vertical=True) is not None
        x, F = r["draft_gear_deflection_left_m"], r["draft_gear_force_left_N"]
        _draw(ax, r, x * 1e3, F / 1e3, f"detailed, {f:g} Hz", lw=0.6, color=color)
        # the largest deflection, marked at its force: x is the abscissa here
        value = marks.mark_peak(ax, r, "max_draft_gear_deflection_m", x, x=x * 1e3, scale=1e3, unit="mm",
                                color=color, fmt="{:.1f}", at_y=F * 1e-3)
        if value is not None:
            ax.text(0.02, 0.02, "draft: x > 0, F > 0\nbuff: x < 0, F < 0", transform=ax.transAxes, fontsize=6.5,
                    color="#555555", va="bottom")


def build_fig20(results):
    fig, axes = _figure()
    for ax, coupling, letter, ref_name in zip(axes, ("passenger", "freight"), "ab", ("polymer", "friction")):
        _fig20_panel(ax, results, fig, coupling, ref_name)
        _label(ax, letter, f"{coupling} car coupling")
        ax.set_xlabel("deflection of the left draft gear [mm] (+ draft)")
        ax.set_ylabel("left draft gear force [kN]")
        _legend(ax, "upper left")
    fig.suptitle("Fig. 20: left draft gear force vs yoke deflection, with the drop-hammer envelope "
                 "(passenger: equal to the reaction on the fixed housing)", fontsize=10)
    return fig, "fig20_force_deflection"


#: figure name -> builder ``(results) -> (Figure, file stem)``
BUILDERS = {"fig12": build_fig12, "fig13": build_fig13, "fig14": build_fig14, "fig15": build_fig15,
            "fig16": build_fig16, "fig17": build_fig17, "fig18": build_fig18, "fig19": build_fig19,
            "fig20": build_fig20}


def _saver(build):
    def draw(results, out, quick: bool = False, formats: tuple = ("png", "pdf")) -> list[Path]:
        fig, stem = build(results)
        return _save(fig, Path(out), stem, quick, formats)

    draw.__name__ = build.__name__.replace("build_", "")
    draw.__doc__ = (f"Draw and save {draw.__name__} into ``out`` (one file per format of ``formats``, and no older "
                    "file of it in another format); ``quick`` marks a quick run.")
    return draw


#: figure name -> ``(results, out_dir, quick=False, formats=("png", "pdf")) -> [paths]``
FIGURES = {name: _saver(build) for name, build in BUILDERS.items()}


#: processes that draw the figures at most (each holds the results it draws from)
FIGURE_PROCESSES = 3


def draw_paper_figures(results: Mapping[str, object], out_dir: str | Path, quick: bool = False,
                       workers: int = 1, folders: Mapping[str, str | Path] | None = None,
                       formats: tuple = ("png", "pdf"), verified: bool = False,
                       processes: Processes | None = None) -> list[Path]:
    """Draw Figs 12-20 (each in ``formats``) from results keyed by :func:`case_key`.

    Parameters
    ----------
    results : mapping of str to Result
        Results by case key (failed ones too: drawn dashed and marked FAILED).
    out_dir : path
        Folder of the figures (created).
    quick : bool
        The results are of a quick reproduction: every figure says "quick run: N cycles".
    workers : int
        Processes drawing the figures side by side (1: in this process; at most :data:`FIGURE_PROCESSES`).
        Needs ``folders``: each process loads the results from there once rather than receiving them (a full
        run's series are large).  Processes that cannot start (a script without a ``__main__`` guard) leave
        the figures to this process, with a warning.
    folders : mapping of str to path, optional
        The result folder of each key of ``results``.
    formats : tuple of str
        Some of ``png``, ``pdf``, ``svg``; a figure's file in another format, left by an earlier run, is removed.
    verified : bool
        The caller has just checked the results in ``folders`` against their manifests and holds their folder (a
        reproduction): the drawing processes do not hash them again.
    processes : Processes, optional
        Drawing processes the caller started earlier (:func:`start_drawing`; their number replaces ``workers``).

    The same files in the same order either way; :data:`LAST_DRAW` says how many processes drew them.
    """
    out = Path(out_dir)
    formats = check_formats(formats)
    names = list(FIGURES)
    n = processes.n if processes is not None else drawing_processes(workers)
    if n > 1 and folders is not None and set(folders) == set(results):
        # the slowest first (the force-deflection and dead-zone figures), so that the processes end together
        order = sorted(names, key=lambda name: name not in ("fig20", "fig17", "fig18"))
        paths = {k: str(v) for k, v in folders.items()}
        try:
            tasks = [(name, paths, str(out), quick, formats, not verified) for name in order]
            drawn = dict(zip(order, processes.run(_draw_one, tasks) if processes is not None
                             else run_in_processes(_draw_one, tasks, n)))
            LAST_DRAW.update(processes=len({pid for _, pid in drawn.values()}))
            return [Path(p) for name in names for p in drawn[name][0]]
        except BrokenProcessPool as exc:
            log.warning("figures: the drawing processes did not run (%s); drawing them here", exc)
    here: list[Path] = []
    for name in names:
        here += FIGURES[name](results, out, quick, formats)
    LAST_DRAW.update(processes=1)
    return here


def drawing_processes(workers: int) -> int:
    """How many processes :func:`draw_paper_figures` draws in for ``workers``."""
    return min(workers, FIGURE_PROCESSES, len(FIGURES))


def start_drawing(workers: int) -> Processes | None:
    """Drawing processes started now, their imports done while the caller works on (None for one process)."""
    n = drawing_processes(workers)
    return Processes(n, warm=(__name__, "matplotlib.backends.backend_agg")) if n > 1 else None


#: how the last :func:`draw_paper_figures` drew: ``processes`` (1: in the calling process)
LAST_DRAW: dict = {"processes": 0}


#: results loaded by a drawing process, by their folders (one load for all the figures it draws)
_LOADED: dict = {}


def _draw_one(name: str, folders: Mapping[str, str], out_dir: str, quick: bool, formats: tuple,
              verify: bool) -> tuple[list[str], int]:
    """One figure in a drawing process, from the results in ``folders`` (checked against their manifests if
    ``verify``): (its paths, the process id)."""
    from ..results.result import Result

    key = tuple(sorted(folders.items()))
    if key not in _LOADED:
        _LOADED.clear()
        _LOADED[key] = {k: Result.load(Path(p), verify=verify) for k, p in folders.items()}
    return [str(p) for p in FIGURES[name](_LOADED[key], Path(out_dir), quick, formats)], os.getpid()

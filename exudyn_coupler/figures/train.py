"""Train figures: coupling force heat map, tension/compression envelope, chosen connections, and the LTD
benchmark's figures (lead speed against location, forces at the reporting positions).

Take :class:`~exudyn_coupler.results.result.Result` objects of train runs only; matplotlib is imported lazily.
Forces in kN, tension positive and compression negative on every axis; connections are numbered
from 1 (connection n behind vehicle n) as engineers count them.
"""

from __future__ import annotations

from pathlib import Path
from typing import Sequence

import numpy as np

from ..results.result import Result
from .saving import tight_layout

__all__ = ["envelope_points", "coupling_positions", "coupling_forces", "plot_force_heatmap", "plot_envelope", "plot_couplings",
           "plot_lumped_vs_detailed", "plot_speed_location", "plot_report_forces", "save_train_figures"]

_FORCE_LABEL = "force [kN] (tension > 0, compression < 0)"
#: a long series is drawn as the minimum and maximum of this many bins (its peaks stay visible)
_MAX_BINS = 4000


def envelope_points(x: np.ndarray, y: np.ndarray, bins: int = _MAX_BINS) -> tuple[np.ndarray, np.ndarray]:
    """A long series for drawing: per bin of samples its minimum and maximum (in time order), so that every
    peak survives; short series unchanged."""
    x, y = np.asarray(x, float), np.asarray(y, float)
    if len(x) <= 2 * bins:
        return x, y
    k = len(x) // bins
    m = k * bins
    xb, yb = x[:m].reshape(bins, k), y[:m].reshape(bins, k)
    i_lo, i_hi = yb.argmin(axis=1), yb.argmax(axis=1)
    first = np.minimum(i_lo, i_hi)
    second = np.maximum(i_lo, i_hi)
    rows = np.arange(bins)
    xs = np.stack([xb[rows, first], xb[rows, second]], axis=1).ravel()
    ys = np.stack([yb[rows, first], yb[rows, second]], axis=1).ravel()
    return np.concatenate([xs, x[m:]]), np.concatenate([ys, y[m:]])


def coupling_positions(r: Result) -> list[int]:
    """The connection numbers n of a train result (channels ``C{n}.force_N``), in order."""
    return sorted(int(k[1:].split(".")[0]) for k in r.channels if k.startswith("C") and k.endswith(".force_N"))


def coupling_forces(r: Result) -> np.ndarray:
    """(connections, samples) array of the connection forces [N], from the front (row k: connection k + 1)."""
    return np.array([r[f"C{n}.force_N"] for n in coupling_positions(r)])


def _axes(ax, size):
    import matplotlib.pyplot as plt

    return ax or plt.subplots(figsize=size)[1]


def plot_force_heatmap(r: Result, ax=None):
    """Connection force [kN] over time (x) and connection number (y, 1 = behind the front vehicle)."""
    pos = coupling_positions(r)
    f = coupling_forces(r) / 1e3
    ax = _axes(ax, (8, 4))
    lim = float(np.max(np.abs(f))) or 1.0
    im = ax.imshow(f, aspect="auto", origin="lower", cmap="RdBu_r", vmin=-lim, vmax=lim,
                   extent=[r.time_s[0], r.time_s[-1], pos[0] - 0.5, pos[-1] + 0.5])
    ax.figure.colorbar(im, ax=ax, label=_FORCE_LABEL)
    ax.set(xlabel="time [s]", ylabel="connection n (behind vehicle n)", title=f"{r.case}: connection forces")
    return ax


def plot_envelope(r: Result, ax=None, extremes: Sequence[dict] | None = None):
    """Largest tension (drawn up) and largest compression (drawn down) of every connection [kN].

    ``extremes``: the summary's ``couplings`` entries (step-resolved peaks); default: from the samples.
    """
    if extremes is None:
        f = coupling_forces(r) / 1e3
        pos = coupling_positions(r)
        ten, comp = np.maximum(f.max(axis=1), 0.0), np.maximum(-f.min(axis=1), 0.0)
    else:
        pos = [c["position"] for c in extremes]
        ten = np.array([c["max_tension_N"] for c in extremes]) / 1e3
        comp = np.array([c["max_compression_N"] for c in extremes]) / 1e3
    ax = _axes(ax, (7, 3.5))
    ax.plot(pos, ten, "r.-", label="largest tension")
    ax.plot(pos, -comp, "b.-", label="largest compression (drawn negative)")
    ax.axhline(0.0, color="k", lw=0.5)
    ax.set(xlabel="connection n (behind vehicle n)", ylabel=_FORCE_LABEL, title=f"{r.case}: force envelope")
    ax.legend()
    return ax


def plot_couplings(r: Result, positions: Sequence[int] | None = None, ax=None):
    """Force [kN] over time of chosen connections n (default: first, middle, last)."""
    allpos = coupling_positions(r)
    if positions is None:
        positions = sorted({allpos[0], allpos[len(allpos) // 2], allpos[-1]})
    ax = _axes(ax, (7, 3.5))
    for n in positions:
        ax.plot(r.time_s, r[f"C{n}.force_N"] / 1e3, label=f"connection {n}")
    ax.set(xlabel="time [s]", ylabel=_FORCE_LABEL, title=f"{r.case}: chosen connections")
    ax.legend()
    return ax


def plot_lumped_vs_detailed(lumped: Result, detailed: Result, position: int = 1, ax=None):
    """One connection n in two runs of a scenario: all lumped, and with that connection detailed.

    Draws the lumped coupling force, the detailed coupling's force (mean of its two
    draft gear forces) and its coupler force (all contact forces on the rear
    vehicle's coupler along x: the paper's longitudinal contact force), in kN,
    tension positive.
    """
    ax = _axes(ax, (7, 3.5))
    n = position
    ax.plot(lumped.time_s, lumped[f"C{n}.force_N"] / 1e3, "k-", lw=1.5, label=f"lumped connection {n}")
    ax.plot(detailed.time_s, detailed[f"C{n}.force_N"] / 1e3, "C0--", lw=1.2, label="detailed: draft gears (mean)")
    coupler = f"C{n}.contact_force_left_coupler_x_N"
    if coupler in detailed.channels:
        ax.plot(detailed.time_s, detailed[coupler] / 1e3, "C3-", lw=0.8, label="detailed: coupler contact force")
    ax.set(xlabel="time [s]", ylabel=_FORCE_LABEL, title=f"{detailed.case}: connection {n}, lumped against detailed")
    ax.legend()
    return ax


def plot_speed_location(report: Result, ax=None, section_m: Sequence[float] | None = None, reference=None):
    """The lead vehicle's speed [km/h] against its front's location [km] (the results paper's Fig. 2).

    ``reference``: optional (location_km, speed_kmh, label) drawn beside it.
    """
    ax = _axes(ax, (8, 3.5))
    x, v = report["lead.front_m"] / 1e3, report["lead.speed_m_s"] * 3.6
    if section_m is not None:
        keep = (report["lead.front_m"] >= section_m[0]) & (report["lead.front_m"] <= section_m[1])
        x, v = x[keep], v[keep]
    ax.plot(*envelope_points(x, v), "k-", lw=1.0, label="this model")
    if reference is not None:
        ax.plot(reference[0], reference[1], "C1--", lw=0.8, label=reference[2])
        ax.legend()
    ax.set(xlabel="location of the lead vehicle's front [km]", ylabel="speed [km/h]",
           title=f"{report.case}: lead vehicle speed")
    ax.grid(alpha=0.3)
    return ax


def plot_report_forces(report: Result, against: str = "time", ax=None):
    """Force [kN] at every reporting position against time [s] or the lead's location [km]."""
    ax = _axes(ax, (9, 4))
    names = [k for k in report.channels if k.startswith("C") and k.endswith(".force_N")]
    x = report.time_s if against == "time" else report["lead.front_m"] / 1e3
    for k in names:
        ax.plot(*envelope_points(x, report[k] / 1e3), lw=0.6, label=f"connection {k[1:].split('.')[0]}")
    ax.set(xlabel="time [s]" if against == "time" else "location of the lead vehicle's front [km]",
           ylabel=_FORCE_LABEL, title=f"{report.case}: forces at the reporting positions")
    ax.legend(fontsize=6, ncol=4, loc="upper right")
    return ax


def save_train_figures(r: Result, out_dir: str | Path, positions: Sequence[int] | None = None,
                       report: Result | None = None) -> list[Path]:
    """Write the figures as PNG files into ``out_dir``; returns their paths.

    Always the heat map, the envelope (step-resolved peaks where the summary has them) and chosen
    connections; with a reporting series (``report``) also the speed against location and the forces
    at the reporting positions.
    """
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    figs = [("train_force_heatmap", lambda: plot_force_heatmap(r)),
            ("train_force_envelope", lambda: plot_envelope(r, extremes=r.meta.get("couplings"))),
            ("train_couplings", lambda: plot_couplings(r, positions))]
    if report is not None:
        sec = r.meta.get("ltd", {}).get("section_m")
        figs += [("train_speed_location", lambda: plot_speed_location(report, section_m=sec)),
                 ("train_report_forces", lambda: plot_report_forces(report))]
    paths = []
    for name, fn in figs:
        ax = fn()
        p = out / f"{name}.png"
        tight_layout(ax.figure)
        ax.figure.savefig(p, dpi=120)
        plt.close(ax.figure)
        paths.append(p)
    return paths

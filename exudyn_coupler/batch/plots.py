"""Plots of a study: a metric against a parameter, as curves or a heat map (matplotlib, Agg canvas).

matplotlib is imported inside the functions; nothing here needs a display.
"""

from __future__ import annotations

import difflib
import math
from pathlib import Path
from typing import Any, Mapping, Sequence

from ..documents.arguments import check_argument
from ..documents.provenance import parse_set_option
from ..results.folders import prepare_output_file
from .expand import format_value
from .entries import StudyError, is_number
from .table import StudyResult, load_study

__all__ = ["plot_study", "save_study_plot", "display_unit"]

#: column suffix -> (factor, display unit); checked in order
_UNITS = (("_N_s_per_m", 1e-3, "kN s/m"), ("_N_per_m", 1e-6, "MN/m"), ("_m_s", 1.0, "m/s"), ("_Nm", 1e-3, "kN m"),
          ("_N", 1e-3, "kN"), ("_kg_m2", 1.0, "kg m²"), ("_kg", 1.0, "kg"), ("_m", 1e3, "mm"), ("_hz", 1.0, "Hz"),
          ("_rad_s", 1.0, "rad/s"), ("_rad", 1.0, "rad"), ("_s", 1.0, "s"), (".scale", 1.0, "× base"))


def display_unit(column: str) -> tuple[float, str]:
    """Factor and unit a column is plotted in (``..._N`` in kN, ``..._m`` in mm, ...)."""
    for suffix, f, u in _UNITS:
        if column.endswith(suffix):
            return f, u
    return 1.0, ""


def _axis_label(column: str) -> str:
    f, u = display_unit(column)
    return f"{column} [{u}]" if u else column


def _check_arguments(x, y, hue, kind) -> None:
    """TypeError naming the argument of :func:`plot_study` that is not what it must be."""
    check_argument("x", x, (str,), "a column of the study table (str), e.g. a varied key path")
    check_argument("y", y, (str,), "a column of the study table (str), e.g. max_draft_gear_reaction_N")
    check_argument("hue", hue, (str, type(None)), "None or a column of the study table (str)")
    check_argument("kind", kind, (str,), "'auto', 'lines' or 'heatmap'")


def _resolve_column(table, key: str, what: str) -> str:
    cols = list(table.columns)
    if key in cols:
        return key
    tails = [c for c in cols if c.endswith("." + key)]
    if len(tails) == 1:
        return tails[0]
    close = difflib.get_close_matches(key, cols, n=4, cutoff=0.4)
    raise StudyError(f"{what} '{key}' is not a column of the study table" +
                     (f" (ambiguous: {tails})" if len(tails) > 1 else "") +
                     (f"; did you mean {close}?" if close else "") + f" columns: {cols}")


def _as_table(data):
    import pandas as pd

    if isinstance(data, StudyResult):
        return data.table, data.varied, data.name
    if isinstance(data, pd.DataFrame):
        return data, [c for c in data.columns if "." in c and not c.endswith((".scale", ".offset"))], ""
    res = load_study(data)
    return res.table, res.varied, res.name


def _numeric(series) -> bool:
    import pandas as pd

    return bool(pd.api.types.is_numeric_dtype(series)) and not pd.api.types.is_bool_dtype(series)


def plot_study(data: "StudyResult | Any | str | Path", x: str, y: str, hue: str | None = None, kind: str = "auto",
               where: Mapping[str, Any] | Sequence[str] | None = None, ax=None):
    """Draw a metric against a parameter: curves (one per ``hue`` value) or a heat map.

    Parameters
    ----------
    data : StudyResult, DataFrame or study folder
    x : str
        Column on the x axis: a varied key path (or its unique last part, ``d_lc_m``).
    y : str
        Column to draw, usually a metric (``max_draft_gear_reaction_N``).
    hue : str, optional
        Column that separates curves (or the heat map's rows).  Without it, one curve per
        combination of the other varied parameters.
    kind : {"auto", "lines", "heatmap"}
        ``auto``: a heat map when ``hue`` is given, ``x`` and ``hue`` are numeric with at least 3
        values each, and every (x, hue) pair is exactly one case; curves otherwise.
    where : mapping or list of ``key=value``, optional
        Keep only rows with these values (e.g. ``{"model": "detailed"}``).
    ax : matplotlib Axes, optional
        Draw here; otherwise a new figure (Agg canvas) is made, reachable as ``ax.figure``.

    Returns
    -------
    matplotlib.axes.Axes

    Notes
    -----
    Only completed cases are drawn; columns ending in ``_N`` are shown in kN, ``_m`` in mm.
    """
    _check_arguments(x, y, hue, kind)
    table, varied, name = _as_table(data)
    x = _resolve_column(table, x, "x")
    y = _resolve_column(table, y, "y")
    hue = _resolve_column(table, hue, "hue") if hue else None
    df = _filtered(table, where)
    not_done = df[df["status"] != "completed"]
    df = df[df["status"] == "completed"]
    kind = _plot_kind(df, kind, x, hue, varied)
    if ax is None:
        from matplotlib.backends.backend_agg import FigureCanvasAgg
        from matplotlib.figure import Figure

        fig = Figure(figsize=(6.4, 4.4))
        FigureCanvasAgg(fig)
        ax = fig.add_subplot()
    if kind == "heatmap":
        _draw_heatmap(ax, df, x, y, hue)
    else:
        _draw_lines(ax, df, x, y, hue, varied, not_done)
    ax.set_xlabel(_axis_label(x))
    title = f"{name}: {y}" if name else y
    if len(not_done):
        counts = not_done["status"].value_counts().to_dict()
        title += (f" ({len(not_done)} case(s) not completed, omitted: "
                  + ", ".join(f"{v} {k}" for k, v in sorted(counts.items())) + ")")
    ax.set_title(title, fontsize=10)
    return ax


def _filtered(df, where):
    """The rows matching ``where`` (a mapping or ``key=value`` strings; numbers compared to 1e-12)."""
    if not where:
        return df
    items = where.items() if isinstance(where, Mapping) else [parse_set_option(w) for w in where]
    for k, v in items:
        col = _resolve_column(df, k, "where")
        vals = df[col]
        mask = vals == v
        if _numeric(vals) and is_number(v):
            mask = (vals - v).abs() <= 1e-12 * max(1.0, abs(v))
        df = df[mask]
    if df.empty:
        raise StudyError(f"no case matches {dict(items)}")
    return df


def _plot_kind(df, kind: str, x: str, hue: str | None, varied) -> str:
    """``lines`` or ``heatmap`` (``auto``: a heat map for a full numeric grid of at least 3 x 3)."""
    if kind not in ("auto", "lines", "heatmap"):
        raise StudyError(f"plot kind '{kind}' is not one of auto, lines, heatmap")
    grid_ok = False
    if hue is not None and _numeric(df[x]) and _numeric(df[hue]) and not df.empty:
        counts = df.groupby([x, hue]).size()
        grid_ok = (counts.max() == 1 and len(counts) == df[x].nunique() * df[hue].nunique())
    if kind == "auto":
        kind = "heatmap" if (grid_ok and df[x].nunique() >= 3 and df[hue].nunique() >= 3) else "lines"
    if kind == "heatmap" and not grid_ok:
        others = [c for c in varied if c not in (x, hue) and c in df and df[c].astype(str).nunique() > 1]
        raise StudyError(f"a heat map needs numeric x and hue where every (x, hue) pair is one completed case; "
                         f"other parameters that vary: {others} (filter with where / --where KEY=VALUE)")
    return kind


def _draw_heatmap(ax, df, x: str, y: str, hue: str) -> None:
    fx, _ = display_unit(x)
    fy, _ = display_unit(y)
    fh, _ = display_unit(hue)
    piv = df.pivot(index=hue, columns=x, values=y).sort_index().sort_index(axis=1)
    im = ax.imshow(piv.to_numpy(float) * fy, origin="lower", aspect="auto", cmap="viridis")
    ax.set_xticks(range(piv.shape[1]), [f"{v * fx:g}" for v in piv.columns])
    ax.set_yticks(range(piv.shape[0]), [f"{v * fh:g}" for v in piv.index])
    ax.set_ylabel(_axis_label(hue))
    ax.figure.colorbar(im, ax=ax, label=_axis_label(y))
    if piv.size > 80:
        return
    vals = piv.to_numpy(float) * fy
    lo, hi = float(min(vals.flat, default=0)), float(max(vals.flat, default=1))
    for i in range(piv.shape[0]):
        for j in range(piv.shape[1]):
            v = vals[i, j]
            if math.isfinite(v):
                light = (v - lo) / (hi - lo) > 0.6 if hi > lo else False
                ax.text(j, i, f"{v:.3g}", ha="center", va="center", fontsize=8, color="black" if light else "white")


def _curve_groups(df, x: str, hue: str | None, varied) -> list:
    """Columns that separate the curves: ``hue``, or the other parameters that vary independently of x."""
    if hue is not None:
        return [hue]
    group_cols: list = []
    for c in varied:
        if c == x or c not in df or df[c].astype(str).nunique() < 2:
            continue
        keyed = df.assign(_c=df[c].astype(str))
        if any(keyed.groupby(k)["_c"].nunique().max() == 1 for k in [x] + group_cols):
            continue        # a zip partner of x or of a column already taken
        group_cols.append(c)
    return group_cols


def _draw_lines(ax, df, x: str, y: str, hue: str | None, varied, not_done) -> None:
    fx, _ = display_unit(x)
    fy, _ = display_unit(y)
    group_cols = _curve_groups(df, x, hue, varied)
    groups = [((), df)] if not group_cols else list(df.groupby(group_cols, sort=True, dropna=False))
    for key, g in groups:
        g = g.sort_values(x) if _numeric(g[x]) else g
        xs = g[x] * fx if _numeric(g[x]) else g[x].astype(str)
        key = key if isinstance(key, tuple) else (key,)
        lab = ", ".join(f"{c.rsplit('.', 1)[-1]}={format_value(v)}" for c, v in zip(group_cols, key)) or None
        ax.plot(xs, g[y].astype(float) * fy, marker="o", label=lab)
    _mark_failed(ax, not_done, x, fx)
    if any(lab for lab in ax.get_legend_handles_labels()[1]):
        ax.legend(fontsize=8)
    ax.set_ylabel(_axis_label(y))
    ax.grid(True, alpha=0.3)


def _mark_failed(ax, not_done, x: str, fx: float) -> None:
    """Failed cases as red crosses on the x axis (their partial peaks are not drawn)."""
    failed = not_done[not_done["status"] == "failed"]
    if failed.empty or not _numeric(failed[x]):
        return
    ax.scatter(failed[x] * fx, [0.02] * len(failed), marker="x", color="#c0392b", clip_on=False, zorder=5,
               transform=ax.get_xaxis_transform(), label=f"failed ({len(failed)})")


def save_study_plot(data, out: str | Path, x: str, y: str, hue: str | None = None, kind: str = "auto",
                    where=None) -> Path:
    """:func:`plot_study` into a PNG file; returns its path (an :class:`~exudyn_coupler.errors.OutputError` if
    ``out`` is a folder or its folder cannot be written, before anything is drawn)."""
    out = prepare_output_file(out, "plot")
    ax = plot_study(data, x, y, hue, kind, where)
    ax.figure.tight_layout()
    ax.figure.savefig(out, dpi=150)
    return out

"""Figs 12-20 and the table on small synthetic Results: annotations, peak markers, the statistic column.

No simulation: every Result is built here, so each expected value follows from the numbers given.
"""

from __future__ import annotations

import numpy as np
import pytest

from exudyn_coupler.paper import comparison
from exudyn_coupler.paper.table import table_csv, table_markdown
from exudyn_coupler.paper.comparison import case_key
from exudyn_coupler.figures import marks
from exudyn_coupler.paper import figures as paper
from exudyn_coupler.results.result import Result

F0 = 400e3
CONFIG = {"slacks": {"d_lk_m": 1.5e-3, "d_rk_m": 1.5e-3, "d_lc_m": 0.0, "d_rc_m": 0.0},
          "conventional": {"dead_zone_fraction_of_slack": 0.5}}


def _result(coupling="passenger", model="detailed", f=5.0, status="completed", burst_N=0.0) -> Result:
    """One cycle sampled at 1e-4 s: a contact force of 2 F0 sin plus a burst the step-resolved peak saw."""
    t = np.arange(0.0, 1.0 / f + 1e-12, 1e-4)
    key = case_key(coupling, model, f)
    exc = -F0 * np.sin(2 * np.pi * f * t)
    ch = {"excitation_force_N": exc, "contact_force_left_coupler_x_N": 2.0 * exc,
          "contact_force_left_coupler_y_N": 0.3 * exc,
          "contact_force_left_coupler_y_own_knuckle_N": 0.2 * exc,
          "contact_force_left_coupler_y_coupler_to_coupler_N": 0.1 * exc,
          "relative_velocity_x_m_s": 0.5 * np.cos(2 * np.pi * f * t), "reaction_fixed_housing_N": -exc,
          "draft_gear_deflection_left_m": -0.04 * np.sin(2 * np.pi * f * t),
          "draft_gear_velocity_left_m_s": -0.04 * 2 * np.pi * f * np.cos(2 * np.pi * f * t)}
    ch["draft_gear_force_left_N"] = ch["reaction_fixed_housing_N"]
    r = Result(key, t, ch, {k: "" for k in ch}, config=CONFIG,
               meta={"status": status, "case": key, "frequency_hz": f, "amplitude_N": F0, "end_time_s": 1.0 / f,
                     "time_reached_s": t[-1]})
    r.metrics = {k: float(np.max(np.abs(v))) for k, v in
                 (("max_longitudinal_contact_force_N", ch["contact_force_left_coupler_x_N"]),
                  ("max_lateral_contact_force_N", ch["contact_force_left_coupler_y_N"]),
                  ("max_draft_gear_reaction_N", ch["reaction_fixed_housing_N"]),
                  ("max_draft_gear_deflection_m", ch["draft_gear_deflection_left_m"]),
                  ("max_draft_gear_velocity_m_s", ch["draft_gear_velocity_left_m_s"]),
                  ("max_relative_impact_velocity_m_s", ch["relative_velocity_x_m_s"]))}
    # the solver steps saw a compressive burst beyond the samples (buff: negative)
    peak = 2.0 * F0 + burst_N
    r.metrics["max_longitudinal_contact_force_N"] = peak
    r.metrics["step_resolved_peaks"] = {"contact_x": [-peak, 2.0 * F0]}
    r.statistics = {"metrics_1ms": {k: 0.9 * v for k, v in r.metrics.items() if k.startswith("max_")},
                    "metrics_1ms_range": {k: [0.8 * v, 0.95 * v] for k, v in r.metrics.items()
                                          if k.startswith("max_")},
                    "metrics_p995": {k: 0.7 * v for k, v in r.metrics.items() if k.startswith("max_")}}
    return r


def _all(**kw):
    return {case_key(c, m, f): _result(c, m, f, **kw) for c in ("passenger", "freight")
            for m in ("detailed", "conventional") for f in (5.0, 0.5)}


def _marker(fig, case, metric):
    gid = marks.PEAK_GID.format(case=case, metric=metric)
    found = [ln for ax in fig.axes for ln in ax.lines if ln.get_gid() == gid]
    assert len(found) == 1, f"{gid}: {len(found)} markers"
    return found[0]


def test_the_peak_marker_shows_the_step_resolved_metric_with_its_sign():
    res = _all(burst_N=150e3)
    fig, stem = paper.build_fig12(res)
    assert stem == "fig12_longitudinal_contact_force_5Hz"
    r = res[case_key("passenger", "detailed", 5.0)]
    line = _marker(fig, r.case, "max_longitudinal_contact_force_N")
    # 950 kN step-resolved, in buff (the tracked minimum is the larger magnitude): -950 kN, above the curve's -800
    assert line.get_ydata()[0] == pytest.approx(-950.0)
    assert np.min(r["contact_force_left_coupler_x_N"]) / 1e3 == pytest.approx(-800.0)
    # at the sample of the stored minimum (t = 1/4 period: the excitation is -F0 there)
    assert line.get_xdata()[0] == pytest.approx(0.05, abs=1e-4)
    label = line.get_label()
    assert "step-resolved peak -950 kN" in label and "1 ms magnitude 855 (760-902)" in label
    texts = [t.get_text() for t in fig.axes[0].texts]
    assert "-950" in texts


def test_mark_peak_returns_none_for_a_failed_result_and_for_a_missing_metric():
    from matplotlib.figure import Figure

    ax = Figure().subplots()
    bad = _result(status="failed")
    assert marks.mark_peak(ax, bad, "max_longitudinal_contact_force_N", bad["contact_force_left_coupler_x_N"]) is None
    ok = _result()
    assert marks.mark_peak(ax, ok, "max_no_such_metric_N", ok["contact_force_left_coupler_x_N"]) is None
    assert not [ln for ln in ax.lines if ln.get_gid()]


def test_buff_periods_follow_the_sign_of_the_excitation():
    from matplotlib.figure import Figure

    ax = Figure().subplots()
    r = _result(f=5.0)
    t = np.arange(0.0, 0.4 + 1e-12, 1e-4)           # two cycles: buff in the first half of each
    r = Result(r.case, t, {"excitation_force_N": -F0 * np.sin(2 * np.pi * 5.0 * t)}, {}, meta=r.meta)
    assert marks.shade_buff_draft(ax, r) == 2
    spans = [p for p in ax.patches]
    starts = sorted(p.get_x() for p in spans)
    assert starts == pytest.approx([0.0, 0.2], abs=1e-9)   # t = 0 and the reversal belong to the buff half
    assert [p.get_width() for p in spans] == pytest.approx([0.1, 0.1], abs=2e-4)
    assert [t.get_text() for t in ax.texts] == ["buff", "draft"]


def test_force_lines_dead_band_and_quick_note_from_the_results():
    from matplotlib.figure import Figure

    fig = Figure()
    ax = fig.subplots()
    r = _result()
    assert marks.force_lines(ax, r) == F0
    assert sorted(ln.get_ydata()[0] for ln in ax.lines) == [-400.0, 400.0]
    # w = 0.5 x (1.5 + 1.5 + 0) mm = 1.5 mm: the band is +-0.75 mm
    assert marks.dead_band_m(r) == pytest.approx(1.5e-3)
    marks.shade_dead_band(ax, r)
    assert "±0.75 mm" in ax.patches[-1].get_label()
    text = marks.quick_note(fig, [_result(f=5.0), _result(f=0.5)])
    assert text.startswith("quick run: 1 cycle at 5 Hz, 1 cycle at 0.5 Hz")
    assert marks.dead_band_m(Result("x", np.zeros(1), {}, {})) is None


def test_every_figure_draws_and_writes_its_files(tmp_path):
    res = _all()
    key = case_key("freight", "detailed", 0.5)
    res[key] = _result("freight", "detailed", 0.5, status="failed")
    paths = paper.draw_paper_figures(res, tmp_path, quick=True)
    assert len(paths) == 2 * len(paper.FIGURES)
    assert all(p.is_file() and p.stat().st_size > 1000 for p in paths)
    fig, _ = paper.build_fig13(res)
    assert any("FAILED" in t.get_text() for ax in fig.axes for t in ax.texts)     # failed cases stay marked
    gid = marks.PEAK_GID.format(case=key, metric="max_longitudinal_contact_force_N")
    assert not [ln for ax in fig.axes for ln in ax.lines if ln.get_gid() == gid]  # and get no peak marker


def test_figure_formats_are_checked_and_a_format_not_drawn_leaves_no_stale_file(tmp_path):
    from exudyn_coupler.figures.saving import check_formats
    from exudyn_coupler.paper.figures import _figure, _save

    assert check_formats("png, PDF,.svg,png") == ("png", "pdf", "svg")
    assert check_formats(["pdf"]) == ("pdf",) and check_formats("png,,pdf,") == ("png", "pdf")
    for bad, pattern in (("jpg", r"unknown figure format\(s\) \['jpg'\]"), ([], "non-empty list"), (" , ", "non-empty list"),
                         ([3], "non-empty list"), (None, "non-empty list")):
        with pytest.raises(ValueError, match=pattern):
            check_formats(bad)
    fig, _ = _figure(ncols=1)
    (tmp_path / "figX.pdf").write_bytes(b"an older run's figure")
    (tmp_path / "figY.pdf").write_bytes(b"another figure's file")
    paths = _save(fig, tmp_path, "figX", formats=("png",))
    assert [p.name for p in paths] == ["figX.png"] and paths[0].stat().st_size > 1000
    assert not (tmp_path / "figX.pdf").exists() and (tmp_path / "figY.pdf").exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["figX.png", "figY.pdf"]     # no partial file left
    assert [p.name for p in _save(fig, tmp_path, "figZ", formats=("PNG",))] == ["figZ.png"]   # formats checked


def test_a_figure_that_fails_to_save_leaves_no_partial_file(tmp_path, monkeypatch):
    from exudyn_coupler.figures.saving import save_figure
    from exudyn_coupler.paper.figures import _figure

    fig, _ = _figure(ncols=1)
    (tmp_path / "fig.png").write_bytes(b"the figure of an earlier run")
    (tmp_path / ".old.png.part").write_bytes(b"what a killed run left")

    def half_written(path, **kw):
        open(path, "wb").write(b"half a figure")
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(fig, "savefig", half_written)
    with pytest.raises(OSError, match="No space left"):
        save_figure(fig, tmp_path, "fig", ("png",))
    assert sorted(p.name for p in tmp_path.iterdir()) == [".old.png.part"]     # nor the earlier run's figure
    monkeypatch.undo()
    save_figure(fig, tmp_path, "old", ("png",))
    assert not (tmp_path / ".old.png.part").exists()                            # a killed run's part: removed


def test_fig20_marks_the_largest_deflection_on_the_abscissa():
    res = _all()
    fig, _ = paper.build_fig20(res)
    r = res[case_key("passenger", "detailed", 5.0)]
    line = _marker(fig, r.case, "max_draft_gear_deflection_m")
    assert line.get_xdata()[0] == pytest.approx(-r.metrics["max_draft_gear_deflection_m"] * 1e3)


def test_the_table_row_against_the_paper_uses_metrics_1ms_and_names_it():
    res = _all(burst_N=150e3)
    rows = comparison.compare(res)
    md = table_markdown(rows)
    header = next(ln for ln in md.splitlines() if ln.startswith("| quantity"))
    assert [c.strip() for c in header.strip("|").split("|")][:2] == ["quantity", "statistic"]
    (row,) = [x for x in rows if x.key == "results.passenger_detailed.f5.0.max_longitudinal_contact_force_N"]
    r = res[case_key("passenger", "detailed", 5.0)]
    assert row.ours == r.statistics["metrics_1ms"]["max_longitudinal_contact_force_N"] == pytest.approx(855e3)
    assert row.step_resolved == pytest.approx(950e3) and row.p995 == pytest.approx(665e3)
    line = next(ln for ln in md.splitlines() if ln.startswith("| passenger detailed 5 Hz: max_longitudinal"))
    assert "| 1 ms samples (paper's output) | 1000 kN | 855 (760-902) kN | 0.85 | 950 kN | 665 kN |" in line
    # the figure marks the step-resolved value of the same row
    fig, _ = paper.build_fig12(res)
    marker = _marker(fig, r.case, "max_longitudinal_contact_force_N")
    assert abs(marker.get_ydata()[0]) * 1e3 == pytest.approx(row.step_resolved)
    csv_head = table_csv(rows).splitlines()[0].split(",")
    assert csv_head[:3] == ["key", "quantity", "statistic"]


def test_a_drawn_line_keeps_every_extreme_in_time_order():
    from exudyn_coupler.figures.lines import MAX_POINTS, extremes_only

    t = np.linspace(0.0, 10.0, 100_001)
    y = np.sin(40 * t) + 0.1 * np.random.default_rng(1).standard_normal(t.size)
    x2, y2 = extremes_only(t, y)
    assert len(x2) <= MAX_POINTS + 2 and np.all(np.diff(x2) > 0)
    assert y2.max() == y.max() and y2.min() == y.min() and x2[0] == t[0] and x2[-1] == t[-1]
    xs, ys = extremes_only(np.cos(t), y)                 # a curve in x, y (force against deflection)
    assert xs.max() == np.cos(t).max() and xs.min() == np.cos(t).min() and ys.max() == y.max()
    short = np.arange(10.0)
    assert np.array_equal(extremes_only(short, short)[1], short)


def test_a_saved_figure_is_drawn_once_per_format_with_the_pixels_of_its_tight_layout(tmp_path, monkeypatch):
    """No layout engine is left on a saved figure (savefig would draw it once more before rendering)."""
    import matplotlib.figure

    res = _all()
    fig, stem = paper.build_fig17(res)
    fig.tight_layout()
    fig.savefig(tmp_path / "engine.png", dpi=150)                # as matplotlib leaves it: a placeholder engine
    draws = []
    original = matplotlib.figure.Figure.draw
    monkeypatch.setattr(matplotlib.figure.Figure, "draw", lambda self, r: (draws.append(1), original(self, r))[1])
    fig, stem = paper.build_fig17(res)
    (path,) = paper._save(fig, tmp_path, stem, formats=("png",))
    assert len(draws) == 1 and fig.get_layout_engine() is None
    assert path.read_bytes() == (tmp_path / "engine.png").read_bytes()

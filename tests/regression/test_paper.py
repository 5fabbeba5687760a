"""Regression against the numbers and findings of Yadav & Vyas (2023) (paper_targets.yaml).

Two forms share the checks:

* quick (default suite): ``exudyn-coupler reproduce --quick`` once per session, 1 cycle at 5 Hz and 0.35 of
  a cycle at 0.5 Hz; the checks that need all five cycles or the draft half at 0.5 Hz are not asked of it;
* full (``-m full``): the five-cycle reproduction. Set ``EXUDYN_COUPLER_FULL_RESULTS`` to the output directory
  of an existing ``exudyn-coupler reproduce`` run to check it without recomputing (about 30 minutes on 2 cores).

Every bound says where it comes from. A bound our model does not meet is not widened: it is an expected
failure with the reason, and the reason is in docs/validation.md.
"""

from __future__ import annotations

import json
import os
from pathlib import Path

import numpy as np
import pytest

from exudyn_coupler.paper.comparison import case_key, load_findings, load_targets, metric_value
from exudyn_coupler.paper.reproduce import PAPER_MODEL_SUFFIX, load_reproduction, reproduce

F0 = 400e3
TOL = 0.25          # peak contact forces within +-25 % of the paper, ratio ranges widened by 25 %
TARGETS = load_targets()["results"]
BUFF_DRAFT_MAX_RATIO = next(f["max_ratio"] for f in load_findings()["findings"] if f["check"] == "passenger_buff_below_draft")


@pytest.fixture(scope="session")
def full_results(tmp_path_factory):
    given = os.environ.get("EXUDYN_COUPLER_FULL_RESULTS")
    if given:
        res = load_reproduction(given)
        assert len(res) == 8, f"{given} holds {len(res)} of the 8 cases"
        return res
    out = tmp_path_factory.mktemp("reproduce_full")
    res = reproduce(out, quick=False, figures=True)
    assert res.completed, res.status
    return res.results


def _m(results, coupling, model, f, metric):
    # like for like: the paper's curves are ADAMS output at 1 ms, so the checks read our 1 ms statistic (as the
    # table does); results made before it existed fall back to the step-resolved peaks
    return metric_value(results[case_key(coupling, model, f)], metric)[0]


# --- the checks (shared) -------------------------------------------------------------------------------------------
def check_contact_peak(results, coupling, f):
    # paper Figs 12-13: peak longitudinal contact force on the left coupler; +-25 %
    paper = TARGETS[f"{coupling}_detailed"][f"f{f:g}" if f != 5.0 else "f5.0"]["max_longitudinal_contact_force_N"]
    ours = _m(results, coupling, "detailed", f, "max_longitudinal_contact_force_N")
    assert ours == pytest.approx(paper, rel=TOL), f"{ours / 1e3:.0f} kN vs paper {paper / 1e3:.0f} kN"


def check_ratio_range(results, key, coupling, metric):
    # paper 4.1: ratios to F0 of the largest contact force at either frequency; range widened by 25 %
    tgt = TARGETS["ratios_to_F0"][key]
    lo, hi = (tgt, tgt) if not isinstance(tgt, list) else tgt
    ours = max(_m(results, coupling, "detailed", f, metric) for f in (5.0, 0.5)) / F0
    assert lo * (1 - TOL) <= ours <= hi * (1 + TOL), f"{ours:.2f} vs paper {tgt}"


def check_overshoot_5hz(results, coupling):
    # paper 4.2 / Fig 17: at 5 Hz the detailed reaction overshoots the conventional one (200-600 kN in the
    # passenger case); the check asks for at least 150 kN in both couplings
    d = _m(results, coupling, "detailed", 5.0, "max_draft_gear_reaction_N")
    c = _m(results, coupling, "conventional", 5.0, "max_draft_gear_reaction_N")
    assert d - c >= 150e3, f"overshoot {(d - c) / 1e3:.0f} kN"


def check_quasi_static_05hz(results, coupling):
    # paper Fig 18: at 0.5 Hz detailed and conventional reactions "follow almost same pattern"; within 15 %
    d = _m(results, coupling, "detailed", 0.5, "max_draft_gear_reaction_N")
    c = _m(results, coupling, "conventional", 0.5, "max_draft_gear_reaction_N")
    assert abs(d - c) / c < 0.15, f"{d / 1e3:.0f} vs {c / 1e3:.0f} kN"


def check_freight_above_passenger(results, f):
    # paper 4.1: "larger relative velocities ... larger slack" -> freight contact forces exceed passenger ones
    assert _m(results, "freight", "detailed", f, "max_longitudinal_contact_force_N") > \
        _m(results, "passenger", "detailed", f, "max_longitudinal_contact_force_N")


def check_lateral(results):
    # paper Figs 15-16: lateral contact forces of 0.62 F0 (passenger) and 1.25 F0 (freight); the check asks for
    # > 0.2 F0 in both and freight > passenger
    p = max(_m(results, "passenger", "detailed", f, "max_lateral_contact_force_N") for f in (5.0, 0.5))
    q = max(_m(results, "freight", "detailed", f, "max_lateral_contact_force_N") for f in (5.0, 0.5))
    assert p > 0.2 * F0 and q > 0.2 * F0, (p, q)
    assert q > p


def check_passenger_buff_below_draft(results):
    # paper Fig 17a / 20a: softer buff characteristic -> smaller overshoot in buff than in draft
    def over(mode):
        return (_m(results, "passenger", "detailed", 5.0, f"max_draft_gear_reaction_{mode}_N")
                - _m(results, "passenger", "conventional", 5.0, f"max_draft_gear_reaction_{mode}_N"))
    # as strict as the paper's numbers (200 against 600 kN): at most two thirds (data/paper_findings.yaml)
    assert over("buff") <= BUFF_DRAFT_MAX_RATIO * over("draft"), (over("buff"), over("draft"))


def check_conventional_harmonic(results, coupling, f):
    # paper 4.2: the conventional reaction "follows almost harmonic pattern with its magnitude about 400 kN";
    # within 10 % of the excitation away from the dead band (|F| > 0.25 F0)
    r = results[case_key(coupling, "conventional", f)]
    F, R = r["excitation_force_N"], r["reaction_fixed_housing_N"]
    sel = np.abs(F) > 0.25 * F0
    assert np.max(np.abs(R[sel] - F[sel])) < 0.10 * F0
    assert _m(results, coupling, "conventional", f, "max_draft_gear_reaction_N") == pytest.approx(F0, rel=0.10)


CHECKS = [
    ("contact_peak_passenger_5Hz", check_contact_peak, ("passenger", 5.0)),
    ("contact_peak_passenger_0.5Hz", check_contact_peak, ("passenger", 0.5)),
    ("contact_peak_freight_5Hz", check_contact_peak, ("freight", 5.0)),
    ("contact_peak_freight_0.5Hz", check_contact_peak, ("freight", 0.5)),
    ("ratio_passenger_longitudinal", check_ratio_range, ("passenger_longitudinal_contact", "passenger",
                                                          "max_longitudinal_contact_force_N")),
    ("ratio_freight_longitudinal", check_ratio_range, ("freight_longitudinal_contact", "freight",
                                                        "max_longitudinal_contact_force_N")),
    ("ratio_passenger_lateral", check_ratio_range, ("passenger_lateral_contact", "passenger",
                                                     "max_lateral_contact_force_N")),
    ("ratio_freight_lateral", check_ratio_range, ("freight_lateral_contact", "freight", "max_lateral_contact_force_N")),
    ("overshoot_5Hz_passenger", check_overshoot_5hz, ("passenger",)),
    ("overshoot_5Hz_freight", check_overshoot_5hz, ("freight",)),
    ("quasi_static_0.5Hz_passenger", check_quasi_static_05hz, ("passenger",)),
    ("quasi_static_0.5Hz_freight", check_quasi_static_05hz, ("freight",)),
    ("freight_above_passenger_5Hz", check_freight_above_passenger, (5.0,)),
    ("freight_above_passenger_0.5Hz", check_freight_above_passenger, (0.5,)),
    ("lateral_forces", check_lateral, ()),
    ("passenger_buff_overshoot_below_draft", check_passenger_buff_below_draft, ()),
    ("conventional_harmonic_passenger_5Hz", check_conventional_harmonic, ("passenger", 5.0)),
    ("conventional_harmonic_passenger_0.5Hz", check_conventional_harmonic, ("passenger", 0.5)),
    ("conventional_harmonic_freight_5Hz", check_conventional_harmonic, ("freight", 5.0)),
    ("conventional_harmonic_freight_0.5Hz", check_conventional_harmonic, ("freight", 0.5)),
]

#: checks our model does not meet, with the reason (docs/validation.md, "Where we differ"); strict, so an
#: unexpected pass is reported too
EXPECTED_FAILURES_FULL: dict = {
    # 2026-12-22: the checks read the 1 ms statistic (like the paper's ADAMS curves); the step-resolved peaks
    # are in table.md beside them. Full run of 16:05 that day (compiled contact realization at its converged
    # steps, the detailed cases' Newton at 1e-5 and 2) and the spreads of the studies convergence_5hz and
    # newton_ensemble in docs/validation.md.
    "contact_peak_passenger_5Hz":
        "0.53 of the paper's 1000 kN at 1 ms (0.76 step-resolved): our stiffness is 2e9 N/m per contact pair and "
        "load path, where ADAMS gives 2e9 N/m to every contact incidence; with 2e9 N/m per touching face the 1 ms "
        "phase range reaches 1040 kN (validation.md, sensitivity)",
    "contact_peak_passenger_0.5Hz":
        "0.50 of the paper's 800 kN: at 0.5 Hz our couplers cross the 3 mm slack slowly and the contact force stays "
        "near the transmitted 400 kN; the paper's value needs impacts as violent as at 5 Hz (validation.md, Fig 13)",
    "contact_peak_freight_0.5Hz":
        "0.45 of the paper's 1200 kN at 1 ms (phase range 453-926 kN, 961 kN step-resolved): one impact burst at "
        "the slow slack crossing, which most 1 ms phases read between impacts (validation.md)",
    "ratio_passenger_longitudinal": "follows from the passenger contact peak at 5 Hz (1.32 F0 against 2-2.5 F0)",
    "ratio_passenger_lateral":
        "0.35 F0 against 0.62 F0 at 1 ms (0.55 F0 step-resolved): the shipped contact faces are parallel to the "
        "axes, so lateral force comes from friction spikes, lateral faces and lever arms only; gently curved "
        "contours do not close the gap either, so its cause is open (validation.md, Figs 15-16 and Curved contours)",
    "ratio_freight_lateral":
        "0.70 F0 at 1 ms against 1.25 F0 (0.50-1.05 over the sampling phases, 1.11 step-resolved): a few friction "
        "spikes per cycle, which the samples of one 1 ms phase meet or miss; averaged over the ten phases the peak "
        "is 0.82 F0 over 15 start positions with either Newton setting, below the check's 0.94 (study "
        "newton_ensemble); the former default's pass at 1.03 F0 was a phase that met a spike (validation.md)",
    "passenger_buff_overshoot_below_draft":
        "buff overshoot 0.92 of the draft one (paper 0.33): in our model both come from taking up the same 3 mm "
        "slack, and the gear's buff/draft asymmetry shows in the deflection more than in the peak (validation.md, "
        "Fig 17a)",
    "conventional_harmonic_freight_5Hz":
        "peak 403 kN (within 1 %), but 57 kN above the excitation at the first buff loading: the 35 kg conventional "
        "mass crosses the 7.5 mm dead zone and strikes the gear's locked branch; the check's 40 kN band starts at "
        "100 kN, just below that impact (validation.md, Fig 17b)",
}
#: the quick run covers 1 cycle at 5 Hz and 0.35 of a cycle at 0.5 Hz: checks that need the later cycles (the
#: largest peaks come from the second cycle on) or the draft half at 0.5 Hz are not asked of it
NOT_IN_QUICK = {
    "contact_peak_passenger_5Hz": "the largest passenger impacts come in cycles 2-5 (Fig 12a)",
    "contact_peak_passenger_0.5Hz": "needs the draft half of the 0.5 Hz cycle",
    "contact_peak_freight_5Hz": "needs cycles 2-5",
    "contact_peak_freight_0.5Hz": "needs the draft half of the 0.5 Hz cycle",
    "ratio_passenger_longitudinal": "needs cycles 2-5",
    "ratio_freight_longitudinal": "needs cycles 2-5",
    "ratio_passenger_lateral": "needs cycles 2-5",
    "ratio_freight_lateral": "needs cycles 2-5",
}
EXPECTED_FAILURES_QUICK: dict = {
    "conventional_harmonic_freight_5Hz": EXPECTED_FAILURES_FULL["conventional_harmonic_freight_5Hz"],
    "passenger_buff_overshoot_below_draft": EXPECTED_FAILURES_FULL["passenger_buff_overshoot_below_draft"],
    "lateral_forces":
        "in the first cycle the passenger lateral peak read at 1 ms is 56 kN (0.14 F0) at 5 Hz and 37 kN at 0.5 Hz, "
        "below the check's 0.2 F0; over five cycles it reaches 140 kN and the check passes, inside a spread of "
        "66-162 kN over the start positions (study newton_ensemble)",
}


def _params(expected, skipped):
    out = []
    for name, fn, args in CHECKS:
        marks = []
        if name in skipped:
            marks.append(pytest.mark.skip(reason=skipped[name]))
        elif name in expected:
            marks.append(pytest.mark.xfail(reason=expected[name], strict=True))
        out.append(pytest.param(fn, args, id=name, marks=marks))
    return out


@pytest.mark.parametrize("check,args", _params(EXPECTED_FAILURES_QUICK, NOT_IN_QUICK))
def test_paper_quick(quick_results, check, args):
    check(quick_results, *args)


@pytest.mark.full
@pytest.mark.parametrize("check,args", _params(EXPECTED_FAILURES_FULL, {}))
def test_paper_full(full_results, check, args):
    check(full_results, *args)


# --- the reproduction as a study: resume, failures marked, older results named (cheap conventional cases) --------
TINY = ["excitation.cycles=0.2", "solver.step_s=1e-4", "solver.user_functions=symbolic"]
#: makes the conventional freight model fail within ~0.01 s (the draft gear law jumps at zero velocity)
BREAK = ["limits.max_gear_deflection_m=1e-4"]      # a bound below the first millisecond's gear travel


def test_figures_drawn_in_two_processes_are_those_drawn_in_one(quick_reproduction, tmp_path):
    from exudyn_coupler.paper.figures import draw_paper_figures
    from exudyn_coupler.paper.reproduce import split_paper_model

    record = json.loads((quick_reproduction.out_dir / "reproduction.json").read_text())
    assert record["figure_processes"] == 2 and record["figure_formats"] == ["png"]     # a quick run: PNG only
    shipped, _ = split_paper_model(quick_reproduction.results)
    one = draw_paper_figures(shipped, tmp_path, quick=True, formats=("png",))  # in this process
    two = [p for p in quick_reproduction.figures]                               # the reproduction's two processes
    assert [p.name for p in one] == [p.name for p in two] and len(one) == 9
    assert not list((quick_reproduction.out_dir / "figures").glob("*.pdf"))
    for a, b in zip(one, two):
        assert a.read_bytes() == b.read_bytes(), a.name


def test_a_figure_that_fails_leaves_the_table_behind(tmp_path, monkeypatch):
    from exudyn_coupler.paper import figures

    def broken(results, out, quick=False, formats=()):
        raise RuntimeError("fig12 broke")

    monkeypatch.setitem(figures.FIGURES, "fig12", broken)        # drawn in this process: workers=1
    out = tmp_path / "repro"
    with pytest.raises(RuntimeError, match="fig12 broke"):
        reproduce(out, quick=True, extra=TINY, cases=[("passenger", "conventional", 5.0)], workers=1)
    assert "passenger conventional 5 Hz: peak reaction" in (out / "table.md").read_text()
    assert (out / "table.csv").is_file()


def test_a_reproduction_holds_its_folder_until_its_figures_are_drawn(tmp_path, monkeypatch):
    from exudyn_coupler.batch.entries import StudyError
    from exudyn_coupler.batch.lock import FolderLock
    from exudyn_coupler.paper import figures

    monkeypatch.chdir(tmp_path)
    out = Path("repro")                                         # relative: the lock and the study run agree on it
    seen = []

    def fig12(results, folder, quick=False, formats=()):
        with pytest.raises(StudyError, match="reproduction folder .* is in use by process"):
            FolderLock(out, "reproduction").acquire()                # a second reproduction would be refused here
        seen.append(folder)
        return []

    monkeypatch.setitem(figures.FIGURES, "fig12", fig12)        # drawn in this process: workers=1
    reproduce(out, quick=True, extra=TINY, cases=[("passenger", "conventional", 5.0)], workers=1)
    assert seen == [out / "figures"]
    with FolderLock(out, "reproduction"):                       # and released at the end
        pass


def test_a_reproduction_stopped_while_drawing_records_where(tmp_path, monkeypatch):
    from exudyn_coupler.errors import Interrupted
    from exudyn_coupler.paper import figures

    def fig12(results, folder, quick=False, formats=()):
        raise Interrupted(15)                                    # SIGTERM, as the CLI's handler raises it

    monkeypatch.setitem(figures.FIGURES, "fig12", fig12)        # drawn in this process: workers=1
    out = tmp_path / "repro"
    with pytest.raises(Interrupted):
        reproduce(out, quick=True, extra=TINY, cases=[("passenger", "conventional", 5.0)], workers=1)
    rec = json.loads((out / "reproduction.json").read_text())
    assert rec["status"] == "interrupted" and rec["signal"] == 15 and rec["phase"] == "the table and the figures"
    assert {c["status"] for c in rec["cases"].values()} == {"completed"}
    assert "passenger conventional 5 Hz: peak reaction" in (out / "table.md").read_text()   # the table came first


def test_execute_refuses_a_lock_that_is_not_held_on_its_folder(tmp_path):
    from exudyn_coupler.batch.lock import FolderLock
    from exudyn_coupler.batch.runner import execute

    with FolderLock(tmp_path / "other") as other:
        with pytest.raises(ValueError, match=r"the lock given is not held on .*study: it is held on .*other"):
            execute(None, [], tmp_path / "study", lock=other)
    with pytest.raises(ValueError, match="the lock given is not held on .*other: it is on .*other and not held"):
        execute(None, [], tmp_path / "other", lock=other)        # released


def test_reproduce_resumes_marks_failed_cases_and_names_older_results(tmp_path, capsys):
    from exudyn_coupler.cli import main as cli

    out = tmp_path / "repro"
    pc, fc = ("passenger", "conventional", 5.0), ("freight", "conventional", 5.0)
    first = reproduce(out, quick=True, extra=TINY, cases=[pc, fc], figures=False)
    assert first.completed and set(first.status) == {case_key(*pc), case_key(*fc)}
    stamp = {k: (out / k / "summary.json").stat().st_mtime_ns for k in first.status}
    again = reproduce(out, quick=True, extra=TINY, cases=[pc, fc], figures=False)
    assert again.completed
    assert {k: (out / k / "summary.json").stat().st_mtime_ns for k in first.status} == stamp   # not recomputed
    # the freight case alone, broken: it fails; the passenger result of the first run is named as older
    rc = cli.main(["reproduce", "--out", str(out), "--quick", "--case", case_key(*fc)]
                  + [a for s in TINY + BREAK for a in ("--set", s)])
    err = capsys.readouterr().err
    assert rc == 3 and f"FAILED {case_key(*fc)}" in err
    assert "queued" not in err and f"{case_key(*fc)} failed" in err                 # progress says what happened
    md = (out / "table.md").read_text()
    assert f"**{case_key(*fc)} FAILED** at t = " in md
    assert f"Also included, from earlier runs in this folder: {case_key(*pc)} (made " in md
    row = next(ln for ln in md.splitlines() if ln.startswith("| freight conventional 5 Hz: peak reaction"))
    assert "| FAILED |" in row and f"not compared: {case_key(*fc)} failed at t = " in row
    row = next(ln for ln in md.splitlines() if ln.startswith("| passenger conventional 5 Hz: peak reaction"))
    assert "FAILED" not in row and " kN | " in row
    assert (out / "figures" / "fig17_reaction_5Hz.png").is_file()
    rec = load_reproduction(out)
    assert not rec[case_key(*fc)].completed and rec[case_key(*pc)].completed


def test_a_detailed_case_runs_again_with_the_papers_contact_model_and_the_table_shows_both(tmp_path):
    import json

    out = tmp_path / "repro"
    pd = ("passenger", "detailed", 5.0)
    res = reproduce(out, quick=True, extra=["excitation.cycles=0.15"], cases=[pd], figures=False)
    key, twin = case_key(*pd), case_key(*pd) + PAPER_MODEL_SUFFIX
    assert res.completed and set(res.status) == {key, twin}
    cfg = {k: json.loads((out / k / "config.resolved.json").read_text()) for k in (key, twin)}
    assert cfg[key]["contacts"]["paper_model"] is False and cfg[twin]["contacts"]["paper_model"] is True
    assert set(load_reproduction(out)) == {key} and set(load_reproduction(out, paper_model=True)) == {key, twin}
    ours = metric_value(res.results[key], "max_longitudinal_contact_force_N")[0]
    theirs = metric_value(res.results[twin], "max_longitudinal_contact_force_N")[0]
    md = (out / "table.md").read_text().splitlines()
    assert "paper's contact model" in next(ln for ln in md if ln.startswith("| quantity |"))
    row = next(ln for ln in md if ln.startswith("| passenger detailed 5 Hz: max_longitudinal_contact"))
    cells = [c.strip() for c in row.strip("|").split("|")]
    assert cells[3].startswith(f"{ours / 1e3:.0f}")
    assert cells[5] == "same" if f"{ours / 1e3:.0f}" == f"{theirs / 1e3:.0f}" else cells[5].startswith(f"{theirs / 1e3:.0f}")
    assert json.loads((out / "reproduction.json").read_text())["paper_contact_law"] is True
    # without the paper's law only the case itself runs, and the table has no such column
    alone = reproduce(tmp_path / "alone", quick=True, extra=["excitation.cycles=0.15"], cases=[pd], figures=False,
                      paper_contact_law=False)
    assert set(alone.status) == {key} and "paper's contact model" not in (tmp_path / "alone" / "table.md").read_text()


def test_sigterm_stops_a_reproduction_cleanly(tmp_path):
    import json
    import signal
    import subprocess
    import sys
    import time

    out = tmp_path / "repro"
    slow = ["solver.step_s=1e-5", "solver.user_functions=python", "excitation.cycles=1"]   # seconds per case
    cmd = [sys.executable, "-m", "exudyn_coupler", "reproduce", "--out", str(out), "--workers", "1",
           "--case", "freight_conventional_f5", "--case", "passenger_conventional_f5"]
    proc = subprocess.Popen(cmd + [a for s in slow for a in ("--set", s)], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline and not list(out.glob("*/.running")):
        assert proc.poll() is None, proc.stderr.read()
        time.sleep(0.05)
    time.sleep(0.3)
    proc.send_signal(signal.SIGTERM)
    _, err = proc.communicate(timeout=30)
    assert proc.returncode == 143, err
    assert "stopped by SIGTERM" in err
    rec = json.loads((out / "reproduction.json").read_text())
    assert rec["status"] == "interrupted" and rec["signal"] == signal.SIGTERM
    assert "interrupted" in {c["status"] for c in rec["cases"].values()}
    assert not list(out.glob("*/.running"))

"""Unit tests of the reference curves, the fits and the shipped draft gear configs."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import yaml

from exudyn_coupler import fitting
from exudyn_coupler.fitting.fitters import FITTERS, fit_law, register_fitter
from exudyn_coupler.fitting.reference import FRICTION_WEDGE_ANGLE_RAD, REFERENCE_FILES, SAMPLE_RATE_HZ
from exudyn_coupler.fitting.truth import FRICTION_TRUTH, POLYMER_TRUTH, simulate_drop_test
from exudyn_coupler.fitting.writers import DOCS_BEGIN, DOCS_END, SHIPPED_CONFIGS, fitted_tables_markdown
from exudyn_coupler.laws.draftgear.friction import FrictionWedgeLaw, LockedFrictionWedgeLaw
from exudyn_coupler.laws.draftgear.polymer import PolymerLaw
from exudyn_coupler.laws.draftgear.registry import create_law
from exudyn_coupler.fitting.reference import HAMMER_MASS_KG, IMPACT_VELOCITIES_M_S, ReferenceCurves, load_reference_curves, read_reference_csv
from exudyn_coupler.fitting.report import FitReport
from exudyn_coupler.fitting.writers import fit_all
from exudyn_coupler.fitting.truth import generate_reference_curves

REPO = Path(__file__).resolve().parents[2]
CONFIGS = {"polymer": REPO / "configs" / "draftgear" / "polymer_passenger.yaml",
           "friction": REPO / "configs" / "draftgear" / "friction_freight.yaml",
           "friction_stateless": REPO / "configs" / "draftgear" / "friction_freight_stateless.yaml"}

# Fit residual bounds (relative rms = rms residual / peak reference force), by law name. The truth
# models behind the reference curves are outside the fitted families (internal states, other
# functional forms), so a fit cannot be exact. The achieved values are 0.65 % (polymer), 3.5 %
# (stateless friction wedge; dominated by the few samples inside the reference's reversal
# transition, which the stateless Eqs 5-7 model as a jump) and 1.23 % (friction wedge with the
# sticking state, whose locked branch follows that transition). The bounds, about 1.5x those values,
# catch a broken or degraded fit while tolerating optimizer noise across platforms.
RELATIVE_RMS_BOUND = {"polymer": 0.01, "friction_wedge": 0.05, "friction_wedge_locked": 0.02}
# Loop energy per impact: the brief's 10 % (energy absorption governs the overshoots of Figs 17-20).
LOOP_ENERGY_TOLERANCE = 0.10
# Shipped parameters vs a fresh fit: both are rounded to 6 significant digits, so on one platform
# they are equal; 1e-4 leaves room for a last-digit flip from a different BLAS/scipy build.
CONFIG_RTOL = 1e-4


@pytest.fixture(scope="module")
def fresh_fits():
    return fit_all(write_configs=False)


@pytest.fixture(scope="module")
def stateless_friction():
    return fit_law("friction_wedge")


@pytest.fixture(scope="module")
def references():
    return {name: load_reference_curves(name) for name in ("polymer", "friction")}


def shipped_law(name):
    doc = yaml.safe_load(CONFIGS[name].read_text())
    entry = doc["draft_gears"]["left"]
    return create_law(entry["model"], entry["parameters"]), doc


# --------------------------------------------------------------------------------------
# reference curves
# --------------------------------------------------------------------------------------
def test_reference_curves_load(references):
    for name, ref in references.items():
        assert isinstance(ref, ReferenceCurves)
        assert ref.modes == ("draft", "buff")
        assert ref.impact_velocities == IMPACT_VELOCITIES_M_S
        assert 300 <= len(ref) <= 1200
        assert set(np.unique(ref.phase)) == {"loading", "unloading"}
        # sign convention: buff negative, force with the sign of the deflection
        assert np.all(ref.x_m[ref.mode == "buff"] <= 0.0)
        assert np.all(ref.F_N * ref.x_m >= 0.0)
        loading = ref.phase == "loading"
        assert np.all(ref.x_m[loading] * ref.xdot_m_s[loading] >= 0.0)
        assert np.all(ref.x_m[~loading] * ref.xdot_m_s[~loading] < 0.0)


def test_reference_files_regenerate_identically(tmp_path, references):
    """The packaged CSVs are what generate_reference_curves() writes (no drift from provenance)."""
    paths = generate_reference_curves(tmp_path)
    assert [p.name for p in paths] == list(REFERENCE_FILES.values())
    for name, path in zip(REFERENCE_FILES, paths):
        fresh = read_reference_csv(path, name)
        shipped = references[name]
        assert len(fresh) == len(shipped)
        assert np.array_equal(fresh.mode, shipped.mode) and np.array_equal(fresh.phase, shipped.phase)
        for col in ("t_s", "x_m", "xdot_m_s", "F_N"):
            np.testing.assert_allclose(getattr(fresh, col), getattr(shipped, col), rtol=1e-7,
                                       atol=1e-9 * np.max(np.abs(getattr(shipped, col))))


def _loading_force_at(ref, mode, x_abs):
    v0 = max(ref.impact_velocities)
    x, _, f = ref.curve(mode, v0, "loading")
    return float(np.interp(x_abs, np.abs(x), np.abs(f)))


def test_reference_curves_meet_paper_targets(references):
    """Paper Fig 20: ~1000 kN draft / ~600 kN buff (polymer), ~900 kN both (friction) at ~50 mm."""
    poly, fric = references["polymer"], references["friction"]
    assert _loading_force_at(poly, "draft", 0.05) == pytest.approx(1000e3, rel=0.10)
    assert _loading_force_at(poly, "buff", 0.05) == pytest.approx(600e3, rel=0.10)
    for mode in ("draft", "buff"):
        assert _loading_force_at(fric, mode, 0.05) == pytest.approx(900e3, rel=0.10)
    # top impact: about 50 mm stroke in draft
    for ref in (poly, fric):
        x, _, _ = ref.loop("draft", max(ref.impact_velocities))
        assert 0.045 <= np.max(x) <= 0.060
    # friction gear: same characteristic in both modes; stronger hysteresis than the polymer
    np.testing.assert_array_equal(fric.x_m[fric.mode == "buff"], -fric.x_m[fric.mode == "draft"])
    for v0 in IMPACT_VELOCITIES_M_S:
        e_in = 0.5 * HAMMER_MASS_KG * v0 ** 2
        assert 0.3 < poly.loop_energy_J("draft", v0) / e_in < 0.55
        assert fric.loop_energy_J("draft", v0) / e_in > 0.55


def test_reference_loop_energy_matches_hammer_energy_loss():
    """The sampled loop area equals the exact energy lost by the hammer (sampling is fine enough)."""
    for name, truth in (("polymer", POLYMER_TRUTH["draft"]), ("friction", FRICTION_TRUTH)):
        ref = load_reference_curves(name)
        v0 = max(IMPACT_VELOCITIES_M_S)
        test = simulate_drop_test(truth, v0, SAMPLE_RATE_HZ[name])
        assert ref.loop_energy_J("draft", v0) == pytest.approx(test.absorbed_energy_J, rel=0.01)


def test_load_unknown_reference():
    with pytest.raises(KeyError, match="unknown reference curves 'rubber'"):
        load_reference_curves("rubber")


# --------------------------------------------------------------------------------------
# fits
# --------------------------------------------------------------------------------------
def test_fit_types_and_report(fresh_fits):
    poly, poly_rep = fresh_fits["polymer"]
    fric, fric_rep = fresh_fits["friction"]
    assert isinstance(poly, PolymerLaw) and isinstance(fric, LockedFrictionWedgeLaw)
    for rep in (poly_rep, fric_rep):
        assert isinstance(rep, FitReport)
        assert sum(c.n_points for c in rep.curves) == rep.n_points
        assert rep.relative_rms == pytest.approx(rep.rms_residual_N / rep.peak_force_N)
        assert len(rep.loop_energies) == 2 * len(IMPACT_VELOCITIES_M_S)
        assert rep.summary_lines()[0].startswith("fit residuals")


@pytest.mark.parametrize("name", ["polymer", "friction"])
def test_fit_residuals_bounded(fresh_fits, name):
    law, rep = fresh_fits[name]
    assert rep.relative_rms < RELATIVE_RMS_BOUND[law.name]


def test_stateless_friction_fit_residuals_bounded(stateless_friction):
    law, rep = stateless_friction
    assert isinstance(law, FrictionWedgeLaw)
    assert rep.relative_rms < RELATIVE_RMS_BOUND[law.name]


def test_polymer_fit_properties(fresh_fits):
    law, _ = fresh_fits["polymer"]
    for mode in ("draft", "buff"):
        s = {k: law.p[f"{mode}.static.{k}"] for k in ("F0_N", "F1_N", "F2_N")}
        assert s["F0_N"] + s["F1_N"] + s["F2_N"] == pytest.approx(0.0, abs=1e-6)   # Fs(0) = 0
        assert law.p[f"{mode}.loading.F3_N"] == 0.0 and law.p[f"{mode}.unloading.F3_N"] == 0.0
    # continuous through x = 0, draft harder than buff
    assert abs(law.scalar(1e-6, 0.5)) < 50.0 and abs(law.scalar(-1e-6, -0.5)) < 50.0
    assert law.scalar(0.05, 1.0) > 1.4 * -law.scalar(-0.05, -1.0)
    # rate dependence: faster loading, larger force
    assert law.scalar(0.04, 2.0) > law.scalar(0.04, 1.0) > law.scalar(0.04, 0.0) > law.scalar(0.04, -1.0)


def test_friction_fit_properties(stateless_friction):
    law, _ = stateless_friction
    assert law.p["theta_rad"] == pytest.approx(FRICTION_WEDGE_ANGLE_RAD, rel=1e-6)
    assert law.p["mu_s"] >= law.p["mu_k"] > 0.0
    assert law.p["xdot_blend_m_s"] == 0.0
    # steep force change near zero velocity, symmetric modes
    assert law.scalar(0.04, 1e-4) > 2.0 * law.scalar(0.04, -1e-4)
    assert law.scalar(-0.04, -0.5) == -law.scalar(0.04, 0.5)


def test_locked_friction_fit_properties(fresh_fits, stateless_friction):
    """The stateful gear keeps the Eqs 5-7 springs; its mu lies within Eq 6's range; k_lock is stiff."""
    law, rep = fresh_fits["friction"]
    stateless, stateless_rep = stateless_friction
    assert law.to_dict()["spring"] == stateless.to_dict()["spring"]
    assert law.p["theta_rad"] == stateless.p["theta_rad"]
    assert 0.9 * stateless.p["mu_k"] <= law.p["mu"] <= stateless.p["mu_s"]
    # stiffer than the gear's spring stages by far, inside the search range of the fit
    assert 100 * law.p["spring.loading.k4_N_per_m"] < law.p["locking_stiffness_N_per_m"] < 1e11
    # the locked branch follows the reference's reversal: smaller residuals than the jump of Eq 5
    assert rep.max_abs_residual_N < 0.5 * stateless_rep.max_abs_residual_N
    assert rep.max_loop_energy_error < stateless_rep.max_loop_energy_error + 0.01


def test_fits_are_deterministic(fresh_fits):
    again = fit_all(write_configs=False)
    for name in ("polymer", "friction"):
        assert again[name][0].p == fresh_fits[name][0].p


# --------------------------------------------------------------------------------------
# fitted laws against the reference: energy per cycle
# --------------------------------------------------------------------------------------
@pytest.mark.parametrize("name", sorted(CONFIGS))
def test_loop_energy_within_tolerance(references, name):
    """Shipped law integrated along each reference path (with its state): within 10 % of the reference loop."""
    law, _ = shipped_law(name)
    ref = references[FITTERS[law.name].reference]
    for mode in ref.modes:
        for v0 in ref.impact_velocities:
            e_ref = ref.loop_energy_J(mode, v0)
            e_model = ref.loop_energy_J(mode, v0, law)
            assert e_model > 0.0
            assert e_model == pytest.approx(e_ref, rel=LOOP_ENERGY_TOLERANCE), (mode, v0)


# --------------------------------------------------------------------------------------
# shipped configs
# --------------------------------------------------------------------------------------
@pytest.mark.parametrize("name, model", [("polymer", "polymer"), ("friction", "friction_wedge_locked"),
                                         ("friction_stateless", "friction_wedge")])
def test_shipped_config_structure(name, model):
    text = CONFIGS[name].read_text()
    comments = " ".join(line[2:] for line in text.splitlines() if line.startswith("# "))
    assert "GENERATED by exudyn_coupler.fitting.writers.fit_all()" in comments
    assert "SYNTHETIC drop-hammer stand-in curves" in comments and "fit residuals" in comments
    assert "PROVENANCE.md" in comments
    doc = yaml.safe_load(text)
    assert list(doc) == ["draft_gears"]
    assert list(doc["draft_gears"]) == ["left", "right"]
    for side in ("left", "right"):
        entry = doc["draft_gears"][side]
        assert set(entry) == {"model", "parameters"}
        assert entry["model"] == model
    assert doc["draft_gears"]["left"]["parameters"] == doc["draft_gears"]["right"]["parameters"]


def _flat(d, prefix=""):
    out = {}
    for k, v in d.items():
        if isinstance(v, dict):
            out.update(_flat(v, f"{prefix}{k}."))
        else:
            out[f"{prefix}{k}"] = v
    return out


@pytest.mark.parametrize("name", sorted(CONFIGS))
def test_shipped_config_equals_fresh_fit(fresh_fits, name):
    """configs/draftgear/*.yaml cannot drift from their provenance (a fresh fit of the packaged data)."""
    law, doc = shipped_law(name)
    fresh = _flat(fresh_fits[name][0].to_dict())
    shipped = _flat(doc["draft_gears"]["left"]["parameters"])
    assert set(shipped) == set(fresh)
    for key, value in fresh.items():
        assert shipped[key] == pytest.approx(value, rel=CONFIG_RTOL, abs=1e-12), key


def test_config_text_round_trips(fresh_fits, tmp_path):
    fit_all(write_configs=True, config_dir=tmp_path)
    assert set(CONFIGS) == set(SHIPPED_CONFIGS)
    for name, shipped in SHIPPED_CONFIGS.items():
        doc = yaml.safe_load((tmp_path / shipped.filename).read_text())
        entry = doc["draft_gears"]["right"]
        assert create_law(entry["model"], entry["parameters"]).p == fresh_fits[name][0].p


# --------------------------------------------------------------------------------------
# fitter registry and the fit-draftgear command
# --------------------------------------------------------------------------------------
def test_fitter_registry_keyed_by_law_name(fresh_fits):
    for name, shipped in SHIPPED_CONFIGS.items():
        fitter = FITTERS[shipped.law]
        assert fitter.law == shipped.law == fresh_fits[name][0].name
        assert fitter.reference in REFERENCE_FILES
    assert FITTERS["polymer"].function_name == "fit_polymer"
    with pytest.raises(KeyError, match="no fitter registered for draft gear law 'rubber'; laws with a fitter: "
                                       ".*friction_wedge.*polymer"):
        fit_law("rubber")
    with pytest.raises(ValueError, match="unknown reference curves 'nope'"):
        register_fitter("x", "nope")


def test_fit_draftgear_writes_into_the_current_directory_by_default(tmp_path, monkeypatch, fresh_fits):
    from exudyn_coupler.cli import main as cli

    package = Path(fitting.__file__).parents[1]
    before = {p: p.read_bytes() for p in CONFIGS.values()}
    package_files = sorted(package.rglob("*"))
    monkeypatch.chdir(tmp_path)
    assert cli.main(["fit-draftgear"]) == 0
    for name, shipped in SHIPPED_CONFIGS.items():
        doc = yaml.safe_load((tmp_path / shipped.filename).read_text())
        entry = doc["draft_gears"]["left"]
        assert entry["model"] == shipped.law
        assert create_law(entry["model"], entry["parameters"]).p == fresh_fits[name][0].p
    assert {p: p.read_bytes() for p in CONFIGS.values()} == before      # source tree untouched
    assert sorted(package.rglob("*")) == package_files                 # nothing new in the package


def test_fit_draftgear_out_and_dry_run(tmp_path, capsys):
    from exudyn_coupler.cli import main as cli

    target = tmp_path / "new" / "dir"
    assert cli.main(["fit-draftgear", "--out", str(target), "--dry-run"]) == 0
    assert not target.exists()
    assert "not written (dry run)" in capsys.readouterr().out


# --------------------------------------------------------------------------------------
# Fig 11
# --------------------------------------------------------------------------------------
def test_draw_fig11(tmp_path, fresh_fits, references):
    from exudyn_coupler.figures.draftgear import draw_fig11

    laws = {name: fresh_fits[name][0] for name in ("polymer", "friction")}
    paths = draw_fig11(laws, references, tmp_path)
    assert [p.name for p in paths] == ["fig11a_polymer_fit.png", "fig11b_friction_fit.png",
                                       "fig11c_polymer_surface.png", "fig11d_friction_surface.png"]
    for p in paths:
        assert p.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and p.stat().st_size > 10_000
    subset = draw_fig11({"friction": laws["friction"]}, {}, tmp_path / "sub")
    assert [p.name for p in subset] == ["fig11d_friction_surface.png"]


def test_docs_tables_match_fresh_fit(fresh_fits):
    """docs/draftgears.md carries the tables of a fresh fit (regenerate with write_docs_tables)."""
    text = (REPO / "docs" / "draftgears.md").read_text()
    block = text[text.index(DOCS_BEGIN) + len(DOCS_BEGIN): text.index(DOCS_END)]
    assert block.strip() == fitted_tables_markdown(fresh_fits).strip()


def test_reading_the_reference_curves_does_not_import_scipy_optimize():
    """The reproduction's main process and each of its drawing processes read the reference curves and fit
    nothing: scipy's optimizer (over half a second to import) is loaded by the first fit only."""
    import subprocess
    import sys

    code = ("import sys, exudyn_coupler.fitting, exudyn_coupler.paper.figures, exudyn_coupler.paper.findings\n"
            "from exudyn_coupler.fitting.reference import load_reference_curves\n"
            "load_reference_curves('polymer'), load_reference_curves('friction')\n"
            "print('scipy.optimize' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert out.stdout.strip() == "False", out.stderr

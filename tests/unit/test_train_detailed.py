"""Detailed couplings in train files: cases, the mating check, bad input, and their plan (no Exudyn run)."""

from __future__ import annotations

import pytest

from exudyn_coupler.config.schema import CaseConfig
from exudyn_coupler.errors import ConfigError
from exudyn_coupler.train.schema import TrainConfig
from exudyn_coupler.train.plan import plan_train
from exudyn_coupler.train.detailed import SLACK_POSITION, mated_pair, pair_slacks


def _freight(overrides):
    base = {"consist": [{"type": "loco"}, {"type": "wagon", "count": 2}], "couplings.count": 2}
    base.update(overrides)
    return TrainConfig.load("freight_start_detailed", base)


def _with_type(ct: dict, **more):
    return _freight({"coupling_types.det": ct, "couplings.positions": {1: "det"}, **more})


def test_shipped_detailed_scenario_plans_at_its_couplings_case_step():
    plan = plan_train(_freight({}))
    assert [c.kind for c in plan.couplings] == ["detailed", "lumped"]
    d = plan.detailed[0].law
    assert d.cases == ("freight_detailed", "freight_detailed")
    # the train steps at its detailed coupling's case step, not at its own 0.02 s: the freight case's 2.5e-5 s
    # (configs/base/freight.yaml), which the train file sets to 1e-4 s in the coupling's case_overrides
    assert plan.config.solver.step_s == 0.02 and plan.step_s == 1.0e-4
    no_override = _with_type({"kind": "detailed", "case": "freight_detailed"})
    assert plan_train(no_override).step_s == 2.5e-5
    # bunched slack: the pair at its first buff contact, e0 = -free play / 2 = -(1.5 + 1.5 + 12) mm / 2
    assert d.slack_position == SLACK_POSITION["bunched"] == 1.0
    assert d.free_play_m == pytest.approx(0.015)
    assert plan.detailed[0].e0_m == pytest.approx(-0.0075)
    # the train's gear (stateless friction wedge, 5 mm/s blend) replaced the case's sticking-state gear
    for gear in (d.front_case.draft_gears.right, d.rear_case.draft_gears.left):
        assert gear.model == "friction_wedge" and gear.parameters["xdot_blend_m_s"] == 0.005


def test_a_detailed_coupling_without_gear_keeps_its_cases_gears():
    plan = plan_train(_with_type({"kind": "detailed", "case": "freight_detailed"}))
    d = plan.detailed[0].law
    assert d.front_case.draft_gears.right.model == CaseConfig.load("freight_detailed").draft_gears.right.model


def test_heads_that_do_not_mate_name_file_key_and_value():
    # an H-type (tight-lock, horn and wing pocket) head against an E-type head
    with pytest.raises(ConfigError) as info:
        _with_type({"kind": "detailed", "case": ["passenger_detailed", "freight_detailed"]})
    text = str(info.value)
    assert "freight_start_detailed.yaml" in text
    assert "coupling_types.det.case: the two heads do not mate" in text
    assert "'h_type.yaml'" in text and "'e_type.yaml'" in text
    assert "(got ['passenger_detailed', 'freight_detailed'])" in text


def test_unknown_and_conventional_cases_are_refused():
    with pytest.raises(ConfigError, match=r"coupling_types\.det\.case\[1\]: the case file does not load: "
                                          r"case 'freight_detale' is neither.*closest shipped cases"):
        _with_type({"kind": "detailed", "case": ["freight_detailed", "freight_detale"]})
    with pytest.raises(ConfigError, match=r"coupling_types\.det\.case: case 'freight_conventional' .* has model "
                                          r"'conventional'; a detailed coupling needs a case with model: detailed"):
        _with_type({"kind": "detailed", "case": "freight_conventional"})
    with pytest.raises(ConfigError, match=r"coupling_types\.det\.case: a detailed coupling needs the case file"):
        _with_type({"kind": "detailed"})


def test_case_overrides_errors_come_from_the_case():
    with pytest.raises(ConfigError, match=r"coupling_types\.det\.case: the case file does not load "
                                          r"\(.*freight_detailed\.yaml\): slacks\.d_lk_m: Input should be greater "
                                          r"than or equal to 0 \[set in coupling_types\.det\.case_overrides of --set\] "
                                          r"\(got -1\.0\)"):
        _with_type({"kind": "detailed", "case": "freight_detailed", "case_overrides": {"slacks.d_lk_m": -1.0}})


def test_lumped_only_keys_on_a_detailed_coupling_and_the_reverse():
    with pytest.raises(ConfigError, match=r"coupling_types\.det\.slack_m: a detailed coupling takes its slack"):
        _with_type({"kind": "detailed", "case": "freight_detailed", "slack_m": 0.015})
    with pytest.raises(ConfigError, match=r"coupling_types\.aar_e\.case: only detailed couplings take a case "
                                          r"file.*\(got 'freight_detailed'\)"):
        _freight({"coupling_types.aar_e.case": "freight_detailed"})
    with pytest.raises(ConfigError, match=r"coupling_types\.lump\.gear: a lumped coupling needs its gear"):
        _freight({"coupling_types.lump": {"kind": "lumped", "slack_m": 0.01}})


def test_output_sampling_is_checked_against_the_detailed_step():
    with pytest.raises(ConfigError, match=r"solver\.output_sample_s: must be >= solver\.step_s \(or the detailed "
                                          r"couplings' step 0\.0001 s\) \(got 1e-06\)"):
        _freight({"solver.output_sample_s": 1e-6})


def test_per_unit_cases_give_each_unit_its_slacks():
    front = CaseConfig.load("freight_detailed", ["slacks.d_rk_m=0.002", "slacks.d_lk_m=0.0015"])
    rear = CaseConfig.load("freight_detailed", ["slacks.d_lk_m=0.001", "slacks.d_rk_m=0.0015"])
    sl = pair_slacks(front, rear)
    # the front vehicle's unit is the pair's right unit (d_rk), the rear vehicle's its left unit (d_lk)
    assert sl["d_rk_m"] == 0.002 and sl["d_lk_m"] == 0.001
    plan = plan_train(_freight({}))
    mated = mated_pair(plan.detailed[0].law)
    assert mated.free_play_m == pytest.approx(0.015)
    # bunched: the couplers sit at the first buff contact, u = d_lk + d_rk - free play (geometry.placement)
    assert mated.u_m == pytest.approx(0.003 - 0.015)


def test_train_key_paths_for_studies():
    from exudyn_coupler.documents.validation import key_path_problem
    from exudyn_coupler.train.schema import TrainConfig

    def problem(key):
        return key_path_problem(TrainConfig, key)

    # what a study over a train file varies: the detailed position, the slack, the brake timing
    for ok in ("couplings.positions", "coupling_types.aar_e.slack_m", "initial.slack", "air_brake.schedule",
               "coupling_types.aar_e_detailed.case_overrides", "vehicle_types.wagon.davis.A_N"):
        assert problem(ok) is None, ok
    assert problem("solver.step").startswith("unknown key path; did you mean ['solver.step_s']? valid keys under "
                                             "solver:")
    assert problem("solver.step_s.x") == "'solver.step_s' is a value, not a section"
    assert "valid keys under vehicle_types.wagon.davis: ['A_N'" in problem("vehicle_types.wagon.davis.X")
    assert problem("") == "empty key path or empty component"


def test_case_overrides_as_key_paths_or_nested_mean_the_same():
    dotted = _with_type({"kind": "detailed", "case": "freight_detailed",
                         "case_overrides": {"solver.step_s": 5.0e-5, "contacts.friction.parameters.mu_d": 0.25}})
    nested = _with_type({"kind": "detailed", "case": "freight_detailed",
                         "case_overrides": {"solver": {"step_s": 5.0e-5}, "contacts": {"friction": {"parameters":
                                                                                                  {"mu_d": 0.25}}}}})
    for cfg in (dotted, nested):
        assert cfg.coupling_types["det"].case_overrides == {"solver.step_s": 5.0e-5,
                                                            "contacts.friction.parameters.mu_d": 0.25}
        assert plan_train(cfg).step_s == 5.0e-5


def test_a_study_sets_a_detailed_couplings_case_overrides():
    # a study merges mapping values key by key, so its overrides reach the train nested: they must still be
    # the case's key paths, not a 'solver' mapping that replaces the case's whole solver section
    from exudyn_coupler.batch.spec import study_from_dict

    study = study_from_dict({"kind": "train", "base": "freight_start_detailed", "overrides": {
        "coupling_types.aar_e_detailed.case_overrides": {"solver.step_s": 5.0e-5, "solver.jacobian": "analytic"}},
        "cases": [{"name": "a"}]})
    (case,) = study.expand()
    # the study's keys replace the file's entry of the same path and add the new one; the file's others stay
    assert case.config.coupling_types["aar_e_detailed"].case_overrides == {
        "contacts.friction.parameters.stiction_velocity_m_s": 1e-3, "solver.step_s": 5.0e-5,
        "solver.jacobian": "analytic"}
    assert plan_train(case.config).step_s == 5.0e-5


def test_a_key_path_into_case_overrides_sets_that_entry():
    # --set coupling_types.X.case_overrides.solver.step_s=...: the rest of the path is one key of the mapping
    cfg = TrainConfig.load("freight_start_detailed", ["coupling_types.aar_e_detailed.case_overrides.solver.step_s=5e-5"])
    assert cfg.coupling_types["aar_e_detailed"].case_overrides == {
        "contacts.friction.parameters.stiction_velocity_m_s": 1e-3, "solver.step_s": 5.0e-5}
    assert plan_train(cfg).step_s == 5.0e-5


def test_case_overrides_keep_a_key_paths_mapping_whole_and_refuse_one_path_given_twice():
    from exudyn_coupler.train.schema import CouplingType

    gear = {"model": "polymer", "parameters": {"a": 1.0}}
    # a key path's mapping replaces what is there (as --set does), it is not merged key by key
    assert CouplingType._key_paths({"draft_gears.right": gear}) == {"draft_gears.right": gear}
    assert CouplingType._key_paths({"draft_gears": {"right": gear}}) == {"draft_gears.right.model": "polymer",
                                                                         "draft_gears.right.parameters.a": 1.0}
    for twice in ({"solver.step_s": 1e-4, "solver": {"step_s": 5e-5}}, {"solver": {"step_s": 5e-5}, "solver.step_s": 1e-4}):
        with pytest.raises(ValueError, match=r"'solver\.step_s' is given twice"):
            CouplingType._key_paths(twice)
    with pytest.raises(ValueError, match="keys are key paths"):
        CouplingType._key_paths({1: 2.0})
    with pytest.raises(ConfigError, match=r"coupling_types\.det\.case_overrides.*given twice"):
        _with_type({"kind": "detailed", "case": "freight_detailed",
                    "case_overrides": {"solver.step_s": 1e-4, "solver": {"step_s": 5e-5}}})

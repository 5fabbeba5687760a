"""The solver settings of a case or train file reach Exudyn's simulation settings."""

from __future__ import annotations

import exudyn as exu
import pytest

from exudyn_coupler.config.schema import CaseConfig
from exudyn_coupler.errors import ConfigError
from exudyn_coupler.model.coupling_parts import case_solver_plan
from exudyn_coupler.model.solvers import simulation_settings
from exudyn_coupler.model.train import build_train
from exudyn_coupler.train.schema import TrainConfig


def _newton(plan):
    return simulation_settings(plan).timeIntegration.newton


def test_modified_newton_iterations_default_is_exudyns_own():
    exudyn_default = exu.SimulationSettings().timeIntegration.newton.maxModifiedNewtonIterations
    for name in ("passenger_conventional", "freight_conventional"):
        assert _newton(case_solver_plan(CaseConfig.load(name))).maxModifiedNewtonIterations == exudyn_default


@pytest.mark.parametrize("name,tolerance,iterations", [("passenger_detailed", 1e-5, 2), ("freight_detailed", 1e-5, 2),
                                                        ("passenger_conventional", 1e-6, 8),
                                                        ("freight_conventional", 1e-6, 8)])
def test_the_shipped_cases_newton_settings_reach_exudyn(name, tolerance, iterations):
    """The detailed cases' own Newton settings (study newton_ensemble); the conventional ones keep the common ones."""
    newton = _newton(case_solver_plan(CaseConfig.load(name)))
    assert (newton.relativeTolerance, newton.maxModifiedNewtonIterations) == (tolerance, iterations)


@pytest.mark.parametrize("name", ["freight_detailed", "passenger_conventional"])
def test_modified_newton_iterations_of_a_case_reach_exudyn(name):
    newton = _newton(case_solver_plan(CaseConfig.load(name, ["solver.modified_newton_iterations=3"])))
    assert newton.maxModifiedNewtonIterations == 3            # the default of neither case
    assert newton.useModifiedNewton


def test_modified_newton_iterations_of_a_train_reach_exudyn():
    cfg = TrainConfig.load("freight_start_detailed", ["solver.modified_newton_iterations=3",
                                                      "solver.end_time_s=0.01"])
    assert _newton(build_train(cfg).solver_plan()).maxModifiedNewtonIterations == 3


@pytest.mark.parametrize("value", ["0", "-1", "101", "1.5", "true", "many"])
def test_bad_modified_newton_iterations_name_the_key(value):
    with pytest.raises(ConfigError, match=r"solver\.modified_newton_iterations"):
        CaseConfig.load("passenger_detailed", [f"solver.modified_newton_iterations={value}"])
    with pytest.raises(ConfigError, match=r"solver\.modified_newton_iterations"):
        TrainConfig.load("freight_start_detailed", [f"solver.modified_newton_iterations={value}"])

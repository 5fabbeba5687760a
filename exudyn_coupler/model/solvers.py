"""Exudyn's simulation settings of a run, from a :class:`SolverPlan` that every assembly states the same way.

The table of methods is :data:`exudyn_coupler.config.solvers.SOLVERS` (pure data, shared with the
schemas); here a plan becomes ``exu.SimulationSettings`` (current API names only) and the
``DynamicSolverType`` to run.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import exudyn as exu

from ..config.solvers import MODIFIED_NEWTON_ITERATIONS, SOLVERS, SolverEntry

__all__ = ["SolverPlan", "simulation_settings", "solver_type"]


@dataclass(frozen=True)
class SolverPlan:
    """What a run asks of the solver.

    Attributes
    ----------
    method : str
        A key of :data:`~exudyn_coupler.config.solvers.SOLVERS`.
    step_s, end_time_s, output_sample_s : float
        The (largest) step, the end time and the sensor sample period [s].
    spectral_radius : float
        Generalized-alpha's numerical damping rho_inf (implicit).
    newton_relative_tolerance, newton_absolute_tolerance : float
        Newton's tolerances (implicit).
    modified_newton : bool
        Keep the Jacobian while Newton converges (implicit).
    modified_newton_iterations : int
        Modified Newton's iterations on one Jacobian before it is updated (implicit).
    numerical_jacobian : bool
        Differentiate the whole system numerically (implicit).
    min_step_s : float
        The smallest step: of the implicit solver's step reduction where Newton fails, and of the explicit
        step-size control [s].
    relative_tolerance, absolute_tolerance : float
        Explicit step-size control (ode23, dopri5).
    threads : int
        Exudyn solver threads.
    tune : tuple of callables
        ``fn(settings)`` applied last (what contact realizations need of the solver).
    """

    method: str
    step_s: float
    end_time_s: float
    output_sample_s: float
    spectral_radius: float
    newton_relative_tolerance: float
    newton_absolute_tolerance: float = 1.0e-10
    modified_newton: bool = True
    modified_newton_iterations: int = MODIFIED_NEWTON_ITERATIONS
    numerical_jacobian: bool = False
    min_step_s: float = 1.0e-9
    relative_tolerance: float = 1.0e-6
    absolute_tolerance: float = 1.0e-8
    threads: int = 1
    tune: tuple[Callable, ...] = ()

    @property
    def entry(self) -> SolverEntry:
        return SOLVERS[self.method]

    def steps(self) -> int:
        """The number of steps of a fixed step (at least 1)."""
        return max(1, int(round(self.end_time_s / self.step_s)))


def solver_type(method: str):
    """Exudyn's ``DynamicSolverType`` of a configured method."""
    return getattr(exu.DynamicSolverType, SOLVERS[method].solver_type)


def simulation_settings(plan: SolverPlan) -> exu.SimulationSettings:
    """Exudyn simulation settings of a :class:`SolverPlan`."""
    entry = plan.entry
    ss = exu.SimulationSettings()
    ti = ss.timeIntegration
    ti.endTime = plan.end_time_s
    ti.numberOfSteps = plan.steps()
    ti.verboseMode = 0
    ti.automaticStepSize = entry.adaptive
    if entry.adaptive:
        ti.relativeTolerance = plan.relative_tolerance
        ti.absoluteTolerance = plan.absolute_tolerance
        ti.minimumStepSize = plan.min_step_s
        ti.initialStepSize = min(plan.step_s, 1e-5)
    if entry.family == "implicit":
        ti.generalizedAlpha.spectralRadius = plan.spectral_radius
        ti.generalizedAlpha.useNewmark = entry.newmark
        ti.newton.relativeTolerance = plan.newton_relative_tolerance
        ti.newton.absoluteTolerance = plan.newton_absolute_tolerance
        ti.newton.useModifiedNewton = plan.modified_newton
        ti.newton.maxModifiedNewtonIterations = plan.modified_newton_iterations
        ti.newton.numericalDifferentiation.doSystemWideDifferentiation = plan.numerical_jacobian
        ti.adaptiveStep = True      # reduce the step where Newton fails (impacts), grow back afterwards
        ti.minimumStepSize = plan.min_step_s
    else:
        ti.explicit.computeEndOfStepAccelerations = False
        ti.explicit.eliminateConstraints = True
    ss.solution.file.write = False
    ss.solution.sensors.writePeriod = plan.output_sample_s
    ss.parallel.numberOfThreads = plan.threads
    ss.show.globalTimers = False
    for fn in plan.tune:
        fn(ss)
    return ss

"""The solver table: every ``solver.method`` of a case or train file and the Exudyn solver it maps onto.

Pure data, read by the schemas (which methods exist, which family each belongs to) and by the model
layer (which Exudyn ``DynamicSolverType`` to run, with what settings).
"""
from __future__ import annotations

from dataclasses import dataclass

__all__ = ["SolverEntry", "SOLVERS", "EXPLICIT_METHODS", "IMPLICIT_METHODS", "MODIFIED_NEWTON_ITERATIONS",
           "MODIFIED_NEWTON_ITERATIONS_HELP"]


@dataclass(frozen=True)
class SolverEntry:
    """How a configured solver method maps onto Exudyn."""

    solver_type: str          # name of the exudyn.DynamicSolverType
    family: str               # 'implicit' or 'explicit'
    adaptive: bool = False    # step-size control
    newmark: bool = False     # generalized-alpha in its Newmark form


#: method name of the config -> Exudyn solver (registry, no if/elif chains)
SOLVERS = {
    "generalized_alpha": SolverEntry("GeneralizedAlpha", "implicit"),
    "trapezoidal_index2": SolverEntry("TrapezoidalIndex2", "implicit"),
    "newmark": SolverEntry("GeneralizedAlpha", "implicit", newmark=True),
    "rk44": SolverEntry("RK44", "explicit"),
    "rk33": SolverEntry("RK33", "explicit"),
    "rk67": SolverEntry("RK67", "explicit"),
    "explicit_euler": SolverEntry("ExplicitEuler", "explicit"),
    "explicit_midpoint": SolverEntry("ExplicitMidpoint", "explicit"),
    "ode23": SolverEntry("ODE23", "explicit", adaptive=True),
    "dopri5": SolverEntry("DOPRI5", "explicit", adaptive=True),
}

EXPLICIT_METHODS = tuple(m for m, e in SOLVERS.items() if e.family == "explicit")
IMPLICIT_METHODS = tuple(m for m, e in SOLVERS.items() if e.family == "implicit")

#: modified Newton: iterations on one Jacobian before Exudyn updates it (Exudyn's ``maxModifiedNewtonIterations``;
#: its own default, the schema's).  Fewer cost less per step where the Jacobians are cheap (compiled contacts: 2
#: gives 2.7 instead of 4.75 Newton iterations per freight 5 Hz step), and the detailed case files set 2 (with a
#: tolerance of 1e-5; study ``newton_ensemble``, docs/validation.md "Newton's settings of the detailed cases");
#: the conventional cases keep 8, with which their sticking gears do not chatter (study ``newton_iterations``).
MODIFIED_NEWTON_ITERATIONS = 8
#: its description in the case and the train schemas
MODIFIED_NEWTON_ITERATIONS_HELP = ("implicit, modified Newton: iterations on one Jacobian before it is updated (Exudyn's "
                                   "maxModifiedNewtonIterations, whose default is 8; the detailed case files set 2, "
                                   "docs/validation.md \"Newton's settings of the detailed cases\")")

"""Solver choice and settings, the run, and the collection of the components' channels into a Result.

Solvers are a registry (config ``solver.method`` -> Exudyn solver type and
settings).  A run that fails keeps what it computed.
"""

from __future__ import annotations

import contextlib
import logging
import math
import platform
import signal
import threading
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Callable

import numpy as np

import exudyn as exu

from .. import __version__
from ..config import CaseConfig, load_config
from ..errors import Interrupted, OutputError, SolverError
from ..metrics import all_statistics, compute_metrics
from ..results import Result, prepare_output_dir
from .component import Readout
from .rig import BuiltModel, build_rig
from .contact import REALIZATIONS

log = logging.getLogger(__name__)

__all__ = ["SOLVERS", "simulation_settings", "run", "run_model", "collect", "build_model"]

#: the default assembly of a case
build_model = build_rig


@dataclass(frozen=True)
class SolverEntry:
    """How a configured solver method maps onto Exudyn."""

    solver_type: str
    family: str
    adaptive: bool = False
    newmark: bool = False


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


def _realization_settings(cfg: CaseConfig, ss) -> None:
    """Let the contact realization of a detailed case set what its Exudyn items need (``tune_solver(settings, ss)``).

    A realization without that class method (general_contact) leaves the settings as they are.
    """
    if cfg.model != "detailed":
        return
    cls = REALIZATIONS.get(cfg.contacts.realization)
    tune = getattr(cls, "tune_solver", None)
    if tune is not None:
        tune(cfg.contacts.realization_settings(), ss)


def resolved_jacobian(cfg: CaseConfig) -> str:
    """'analytic' or 'numerical': ``solver.jacobian``, with 'auto' resolved by the case's contact realization.

    A detailed case takes its realization's ``jacobian`` (feature: the items' own, general_contact: the
    system-wide numerical one, since GeneralContact's item Jacobians miss the friction); the other models
    keep the system-wide numerical Jacobian (user-function gears).
    """
    choice = cfg.solver.jacobian
    if choice != "auto":
        return choice
    if cfg.model == "detailed":
        return REALIZATIONS[cfg.contacts.realization].jacobian
    return "numerical"


def simulation_settings(cfg: CaseConfig) -> exu.SimulationSettings:
    """Exudyn simulation settings of a case (current API names only)."""
    sol = cfg.solver
    entry = SOLVERS[sol.method]
    ss = exu.SimulationSettings()
    T = cfg.end_time_s()
    ti = ss.timeIntegration
    ti.endTime = T
    ti.numberOfSteps = max(1, int(round(T / sol.step_s)))
    ti.verboseMode = 0
    ti.automaticStepSize = entry.adaptive
    if entry.adaptive:
        ti.relativeTolerance = sol.relative_tolerance
        ti.absoluteTolerance = sol.absolute_tolerance
        ti.minimumStepSize = sol.min_step_s
        ti.initialStepSize = min(sol.step_s, 1e-5)
    if entry.family == "implicit":
        ti.generalizedAlpha.spectralRadius = sol.spectral_radius
        ti.generalizedAlpha.useNewmark = entry.newmark
        ti.newton.relativeTolerance = sol.newton_relative_tolerance
        ti.newton.absoluteTolerance = sol.newton_absolute_tolerance
        ti.newton.useModifiedNewton = sol.modified_newton
        ti.newton.numericalDifferentiation.doSystemWideDifferentiation = resolved_jacobian(cfg) == "numerical"
        ti.adaptiveStep = True
        ti.minimumStepSize = sol.min_step_s
    else:
        ti.explicit.computeEndOfStepAccelerations = False
        ti.explicit.eliminateConstraints = True
    ss.solution.file.write = False
    ss.solution.sensors.writePeriod = sol.output_sample_s
    ss.parallel.numberOfThreads = sol.threads
    ss.show.globalTimers = False
    _realization_settings(cfg, ss)
    return ss


def _stored(mbs, sensor) -> np.ndarray:
    try:
        d = mbs.GetSensorStoredData(sensor)
    except (exu.ExudynError, RuntimeError, ValueError):  # pragma: no cover - no data yet
        return np.zeros((0, 2))
    return np.atleast_2d(np.asarray(d, float))


#: tracked step-resolved peak -> metric it refines
_PEAK_METRICS = (("contact_x", "max_longitudinal_contact_force_N"), ("contact_y", "max_lateral_contact_force_N"),
                 ("relative_velocity", "max_relative_impact_velocity_m_s"))


def collect(model: BuiltModel) -> Result:
    """Read the channels of every component of a (possibly interrupted) run into a :class:`Result`."""
    cfg, mbs, S = model.config, model.mbs, model.sensors
    data = {k: _stored(mbs, s) for k, s in S.items()}
    n = min(len(d) for d in data.values()) if data else 0
    if n == 0 or any(d.shape[1] < 2 for d in data.values()):
        # nothing stored yet (failure at the first step)
        n = 0
        data = {k: np.zeros((0, max(2, d.shape[1]))) for k, d in data.items()}
    # sensors are written at the same instants; truncate to the common length (interrupted runs)
    r = Readout(model.system, data, n)
    ch, un, de = {}, {}, {}
    keep_states = cfg.outputs.node_states
    for c in model.assembly.channels():
        if not keep_states and c.name.startswith("pose_"):
            continue
        ch[c.name] = np.asarray(c.read(r), float)[:n] if n else np.zeros(0)
        un[c.name], de[c.name] = c.unit, c.description
    res = Result(cfg.case, r.time_s, ch, un, de)
    has_contacts = bool(model.contacts)
    res.metrics = compute_metrics(res, has_contacts)
    peaks: dict = {}
    for comp in model.assembly.components:
        peaks.update(getattr(comp, "peaks", {}) if getattr(comp, "pairs", None) else {})
    for key, metric in _PEAK_METRICS:
        if key in peaks and res.metrics.get(metric) is not None:
            # impacts last a few samples: the extremes tracked at every step are the peaks
            res.metrics[metric] = max(res.metrics[metric], abs(peaks[key][0]), abs(peaks[key][1]))
    if peaks:
        res.metrics["step_resolved_peaks"] = {k: list(v) for k, v in peaks.items()}
    res.statistics = all_statistics(res, has_contacts)
    if has_contacts:
        mp = model.monitor.max_penetration_m
        res.metrics["max_penetration_m"] = None if not math.isfinite(mp) else float(mp)
        res.metrics["max_penetration_pair"] = model.monitor.max_penetration_pair
    return res


def _meta(cfg: CaseConfig, model: BuiltModel) -> dict:
    return {
        "case": cfg.case, "coupling": cfg.coupling, "model": cfg.model,
        "frequency_hz": cfg.excitation.frequency_hz if cfg.excitation.form == "sine" else None,
        "amplitude_N": cfg.excitation.amplitude_N, "excitation_form": cfg.excitation.form,
        "solver": f"{cfg.solver.family}/{cfg.solver.method}", "solver_family": cfg.solver.family,
        "solver_method": cfg.solver.method, "joints": model.realization, "user_functions": cfg.solver.user_functions,
        "step_s": cfg.solver.step_s, "output_sample_s": cfg.solver.output_sample_s, "end_time_s": cfg.end_time_s(),
        "exudyn_coupler_version": __version__, "exudyn_version": exu.__version__,
        "python_version": platform.python_version(), "config_sha256": cfg.sha256(), "config_file": cfg.source_file,
        "items": model.counts(),
    }


def _steps(mbs, cfg: CaseConfig) -> int | None:
    solver = mbs.sys.get("dynamicSolver") if hasattr(mbs, "sys") else None
    try:
        return int(solver.it.currentStepIndex)
    except AttributeError:
        entry = SOLVERS[cfg.solver.method]
        return None if entry.adaptive else int(round(cfg.end_time_s() / cfg.solver.step_s))


@contextlib.contextmanager
def _stop_on_signals(monitor):
    """While inside: SIGINT and SIGTERM ask the monitor to stop the solver at its next sample (main thread only).

    The solver then ends like a failure would, keeps what it computed, and the run is
    recorded as interrupted.  Outside the main thread signals cannot be caught; a
    KeyboardInterrupt there is handled the same way by :func:`run_model`.
    """
    if threading.current_thread() is not threading.main_thread():
        yield
        return

    def ask(signum, frame):
        if monitor.stop_signal is None:
            monitor.stop_signal = signum
        else:                                  # a second signal: stop now
            raise Interrupted(signum)

    old = {sig: signal.signal(sig, ask) for sig in (signal.SIGINT, signal.SIGTERM)}
    try:
        yield
    finally:
        for sig, handler in old.items():
            signal.signal(sig, handler)


def _solve(model: BuiltModel) -> str | None:
    """Run Exudyn's solver; the error text if it stopped early (None when it reached the end)."""
    cfg, mbs = model.config, model.mbs
    ss = simulation_settings(cfg)
    stype = getattr(exu.DynamicSolverType, SOLVERS[cfg.solver.method].solver_type)
    try:
        with _stop_on_signals(model.monitor):
            ok = mbs.SolveDynamic(ss, solverType=stype, storeSolver=True, showHints=False)
        return "Exudyn's dynamic solver did not converge" if ok is False else None
    except KeyboardInterrupt as exc:
        model.monitor.stop_signal = getattr(exc, "signum", signal.SIGINT)
        return "interrupted"
    except (exu.ExudynError, RuntimeError, ValueError, FloatingPointError, ArithmeticError) as exc:
        return str(exc).strip().splitlines()[0] if str(exc).strip() else type(exc).__name__


def _save(r: Result, out_dir, fmt: str) -> str | None:
    """Save a partial result; where it went (the staging folder if the save itself failed part way)."""
    if out_dir is None:
        return None
    try:
        return str(r.save(out_dir, fmt))
    except OutputError as exc:
        log.error("%s", exc)
        return exc.partial_dir


def run_model(model: BuiltModel, out_dir: str | Path | None = None, raise_on_failure: bool = True) -> Result:
    """Solve a built model and collect its channels.

    A run that fails (solver error, NaN, penetration or a plausibility bound beyond
    its limit) keeps what it computed: the partial result is saved (if ``out_dir`` is
    given) with ``status: failed``, then :class:`~exudyn_coupler.errors.SolverError`
    names the case, the time reached, the item and a hint.  SIGINT or SIGTERM during
    the solve stop it the same way with ``status: interrupted`` and raise
    :class:`~exudyn_coupler.errors.Interrupted` (its ``signum`` gives the exit code).
    """
    cfg, mbs = model.config, model.mbs
    t0 = time.perf_counter()
    error = _solve(model)
    wall = time.perf_counter() - t0
    r = collect(model)
    r.meta = _meta(cfg, model)
    r.meta["wall_time_s"] = wall
    r.meta["steps"] = _steps(mbs, cfg)
    r.config = cfg.model_dump(mode="json")
    t_reached = float(r.time_s[-1]) if len(r.time_s) else 0.0
    mon = model.monitor
    fmt = cfg.outputs.timeseries_format
    if mon.stop_signal is not None:
        r.meta.update(status="interrupted", time_reached_s=max(t_reached, mon.t_last),
                      error=f"interrupted by {signal.Signals(mon.stop_signal).name}")
        raise Interrupted(mon.stop_signal, _save(r, out_dir, fmt))
    if error is None and t_reached < cfg.end_time_s() - 1.5 * cfg.solver.output_sample_s:
        error = "the solver stopped before the end time"
    if error is None:
        error = mon.final_failure()
    if error is None:
        r.meta["status"] = "completed"
        r.meta["time_reached_s"] = t_reached
        if out_dir is not None:
            r.save(out_dir, fmt)
        return r
    fail = mon.failure or {}
    reason = fail.get("reason") or error
    item = fail.get("item")
    hint = fail.get("hint") or ("reduce solver.step_s, or try solver.family implicit (generalized_alpha) "
                                "or explicit (rk44)")
    t_fail = fail.get("time", max(t_reached, mon.t_last))
    r.meta.update(status="failed", time_reached_s=t_fail, error=reason, error_item=item, hint=hint)
    saved = _save(r, out_dir, fmt)
    log.error("case %s failed at t = %.6g s: %s", cfg.case, t_fail, reason)
    if raise_on_failure:
        raise SolverError(cfg.case, t_fail, reason, item, hint, saved)
    return r


def run(config: CaseConfig | str | Path, out_dir: str | Path | None = None, overrides=None,
        progress: Callable[[float, float], None] | None = None, raise_on_failure: bool = True) -> Result:
    """Build and run one case.

    Parameters
    ----------
    config : CaseConfig, path or shipped case name
    out_dir : path, optional
        Where the time series, ``summary.json`` and the manifest go; created and
        probed for writing before the model is built.
    overrides : list of ``key.path=value`` or mapping, optional
        Applied when ``config`` is a path or name.
    progress : callable(t_s, end_time_s), optional
        Called about once per wall-clock second.
    raise_on_failure : bool
        False: a failed run returns its partial result (``meta['status'] == 'failed'``).

    Returns
    -------
    Result

    Examples
    --------
    >>> from exudyn_coupler import simulate
    >>> r = simulate.run("passenger_conventional", overrides=["excitation.cycles=0.2"])
    >>> r.completed
    True
    """
    cfg = config if isinstance(config, CaseConfig) else load_config(config, overrides)
    if out_dir is not None:
        out_dir = prepare_output_dir(out_dir)
    model = build_rig(cfg, progress=progress)
    return run_model(model, out_dir, raise_on_failure)

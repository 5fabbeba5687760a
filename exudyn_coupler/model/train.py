"""Train assembly: vehicles as 1-D bodies, lumped and detailed couplings, external forces; run and collect.

Built from a :class:`~exudyn_coupler.train.plan.TrainPlan` (pure data):

* every vehicle is a 1-D body (``body_1d``) at its centre's track position,
  with mass m (1 + rotating-mass allowance);
* every coupling is a component with ports (front body, rear body); the lumped
  one is a pure force element (:mod:`exudyn_coupler.model.lumped`), the
  detailed one the rig's coupler pair and draft gear units with the car bodies
  as housings (:mod:`exudyn_coupler.model.train_detailed`);
* traction, dynamic brake, air brake, running resistance, grade and curving
  of a vehicle are one user-function force between the ground coordinate and
  the vehicle (a ``CoordinateSpringDamper`` whose force depends on t, u and v:
  Exudyn's loads get no velocity), compiled as an Exudyn symbolic function.

The solver is Exudyn's implicit generalized-alpha by default; with detailed
couplings the whole train steps at their cases' step (:func:`_settings`).  A run that
stops early keeps its partial data (saved with ``status: failed``) and raises
:class:`~exudyn_coupler.errors.SolverError` naming the time reached.
"""

from __future__ import annotations

import logging
import math
import platform
import time as _time
from pathlib import Path
from typing import Any, Callable, Mapping, Sequence

import exudyn as exu
import numpy as np

from .. import __version__
from ..errors import SolverError
from ..results import Result
from ..train.loading import load_train
from ..train.plan import TrainPlan, plan_train
from ..train.schema import TrainConfig
from ..train.summary import coupling_summary, energy_balance, vehicle_summary
from .component import Assembly, Readout
from .lumped import LumpedCoupling, Vehicle1D
from .monitor import RunMonitor
from .rig import penetration_limit
from .solve import resolved_jacobian
from .system import System
from .train_detailed import DetailedTrainCoupling

log = logging.getLogger(__name__)

__all__ = ["build_train", "solve_train", "run_train", "BuiltTrain", "COUPLING_COMPONENTS"]


def _lumped_component(cp, ports: dict, symbolic: bool) -> LumpedCoupling:
    return LumpedCoupling(cp.name, ports, cp.law, cp.e0_m, symbolic)


def _detailed_component(cp, ports: dict, symbolic: bool) -> DetailedTrainCoupling:
    # the case's own solver.user_functions decides how its gears are evaluated
    return DetailedTrainCoupling(f"{cp.name}.", ports, cp.law, cp.e0_m)


#: coupling kind -> component factory
COUPLING_COMPONENTS: dict[str, Callable] = {"lumped": _lumped_component, "detailed": _detailed_component}


class BuiltTrain:
    """A train built into an Exudyn system: plan, system, assembly of components and the run monitor."""

    def __init__(self, plan: TrainPlan, system, assembly, monitor: RunMonitor | None = None):
        self.plan, self.system, self.assembly, self.monitor = plan, system, assembly, monitor

    @property
    def detailed(self) -> list:
        """The detailed coupling components, from the front."""
        return self.assembly.find(DetailedTrainCoupling)

    @property
    def config(self) -> TrainConfig:
        return self.plan.config


def build_train(train: TrainConfig | TrainPlan, progress: Callable[[float, float], None] | None = None) -> BuiltTrain:
    """Build and assemble the Exudyn system of a train (vehicles first, then couplings, from the front)."""
    plan = train if isinstance(train, TrainPlan) else plan_train(train)
    cfg = plan.config
    symbolic = cfg.solver.user_functions == "symbolic"
    system = System(cfg.name)
    comps: list = [Vehicle1D(v.name, v, plan.initial_speed_m_s, symbolic) for v in plan.vehicles]
    for cp in plan.couplings:
        ports = {"front": plan.vehicles[cp.front].name, "rear": plan.vehicles[cp.front + 1].name}
        comps.append(COUPLING_COMPONENTS[cp.kind](cp, ports, symbolic))
    if progress is not None:
        system.on_post_step(_progress_hook(progress, cfg.solver.end_time_s))
    monitor = _monitor(system, cfg, [c for c in comps if isinstance(c, DetailedTrainCoupling)])
    assembly = Assembly(system, comps)
    assembly.build()
    return BuiltTrain(plan, system, assembly, monitor)


def _monitor(system: System, cfg: TrainConfig, detailed: list) -> RunMonitor | None:
    """Finite-value and penetration checks of the detailed couplings (the rig's monitor), if any."""
    if not detailed:
        return None
    cases = [c for d in detailed for c in (d.plan.front_case, d.plan.rear_case)]
    monitor = RunMonitor(cfg.name, cfg.solver.end_time_s, min(c.contacts.penetration_check_period_s for c in cases),
                         None)
    monitor.install(system)
    monitor.penetration_limit_m = min(penetration_limit(c) for c in cases)
    for d in detailed:
        monitor.penetration_sources.append(lambda q, d=d: d.penetration_now(system, q))
        monitor.failure_sources += [c.failure for c in d.pair.pairs]
    return monitor


def _progress_hook(progress: Callable[[float, float], None], end: float) -> Callable:
    state = {"wall": 0.0}

    def hook(mbs, t):
        now = _time.perf_counter()
        if now - state["wall"] > 0.5:
            state["wall"] = now
            progress(float(t), end)

    return hook


def _settings(plan: TrainPlan) -> exu.SimulationSettings:
    """Exudyn settings of a train; with detailed couplings, their cases set the step and the Jacobian.

    One implicit solver integrates the whole system, so the train steps at the
    finest step of its detailed couplings' cases (their step-halving studies) and
    differentiates the whole system numerically where a case asks for it (contact
    friction and the gears' user functions have no analytic Jacobian); Newton's
    tolerances, the method and the spectral radius stay the train's.  The output
    sample period stays the train's: the coupling peaks of a detailed coupling are
    tracked at every step.
    """
    cfg = plan.config
    sol = cfg.solver
    step = plan.step_s
    ss = exu.SimulationSettings()
    ti = ss.timeIntegration
    ti.endTime = sol.end_time_s
    ti.numberOfSteps = max(1, int(round(sol.end_time_s / step)))
    ti.verboseMode = 0
    ti.generalizedAlpha.spectralRadius = sol.spectral_radius
    ti.newton.relativeTolerance = sol.newton_relative_tolerance
    ti.newton.useModifiedNewton = sol.modified_newton
    cases = [c for cp in plan.detailed for c in (cp.law.front_case, cp.law.rear_case)]
    if any(resolved_jacobian(c) == "numerical" for c in cases):
        ti.newton.numericalDifferentiation.doSystemWideDifferentiation = True
    ti.adaptiveStep = True  # reduce the step where Newton fails (slack impacts), grow back afterwards
    ti.minimumStepSize = step * 1e-4
    ss.solution.file.write = False
    ss.solution.sensors.writePeriod = sol.output_sample_s
    ss.parallel.numberOfThreads = 1
    return ss


_SOLVERS = {"generalized_alpha": exu.DynamicSolverType.GeneralizedAlpha,
            "trapezoidal_index2": exu.DynamicSolverType.TrapezoidalIndex2}


def _stored(mbs, sensor) -> np.ndarray:
    try:
        return np.atleast_2d(np.asarray(mbs.GetSensorStoredData(sensor), float))
    except (exu.ExudynError, RuntimeError, ValueError):  # pragma: no cover - nothing stored yet
        return np.zeros((0, 2))


def _collect(built: BuiltTrain) -> tuple[np.ndarray, dict, dict, dict]:
    """Channels of every component, truncated to the common length (interrupted runs)."""
    sy = built.system
    data = {k: _stored(sy.mbs, s) for k, s in sy.sensors.items()}
    n = min(len(d) for d in data.values()) if data else 0
    if n == 0 or any(d.shape[1] < 2 for d in data.values()):
        n, data = 0, {k: np.zeros((0, max(2, d.shape[1]))) for k, d in data.items()}
    r = Readout(sy, data, n)
    chans = built.assembly.channels()
    channels = {c.name: (np.asarray(c.read(r), float)[:n] if n else np.zeros(0)) for c in chans}
    return r.time_s, channels, {c.name: c.unit for c in chans}, {c.name: c.description for c in chans}


def _tracked_peaks(built: BuiltTrain, couplings: list) -> None:
    """Replace sampled extremes of detailed couplings by the step-resolved ones where those are larger."""
    by_prefix = {d.prefix[:-1]: d for d in built.detailed}
    for c, cp in zip(couplings, built.plan.couplings):
        d = by_prefix.get(cp.name)
        if d is None or c["max_tension_N"] is None:
            continue
        fmin, tmin, fmax, tmax = d.peaks
        if fmax > c["max_tension_N"]:
            c["max_tension_N"], c["max_tension_time_s"] = float(fmax), float(tmax)
        if -fmin > c["max_compression_N"]:
            c["max_compression_N"], c["max_compression_time_s"] = float(-fmin), float(tmin)
        c["cases"] = list(cp.law.cases)
        c["peaks"] = "step-resolved"
        # the paper's longitudinal contact force: all contacts on the rear vehicle's coupler (+x = draft)
        pk = d.pair.peaks
        if pk["contact_x"] != [0.0, 0.0]:
            c["max_coupler_tension_N"] = float(max(pk["contact_x"][1], 0.0))
            c["max_coupler_compression_N"] = float(max(-pk["contact_x"][0], 0.0))
            c["max_relative_impact_velocity_m_s"] = float(max(abs(v) for v in pk["relative_velocity"]))


def _summaries(built: BuiltTrain, t: np.ndarray, ch: dict) -> tuple[dict, dict]:
    plan = built.plan
    couplings = coupling_summary(t, [ch[f"{c.name}.force_N"] for c in plan.couplings],
                                 [c.kind for c in plan.couplings])
    _tracked_peaks(built, couplings)
    vehicles = vehicle_summary(t, [ch[f"V{i}.acceleration_m_s2"] for i in range(len(plan.vehicles))])
    for v, veh in zip(vehicles, plan.vehicles):
        v.update(type=veh.type, locomotive=veh.locomotive)
    for c, cp in zip(couplings, plan.couplings):
        c["type"] = cp.type
    eb = energy_balance(plan, t, ch) if len(t) > 1 else {}
    tens = [c["max_tension_N"] for c in couplings if c["max_tension_N"] is not None]
    comp = [c["max_compression_N"] for c in couplings if c["max_compression_N"] is not None]
    acc = [v["max_acceleration_m_s2"] for v in vehicles if v["max_acceleration_m_s2"] is not None]
    jerk = [v["max_jerk_m_s3"] for v in vehicles if v["max_jerk_m_s3"] is not None]
    metrics = {"max_coupling_tension_N": max(tens, default=None), "max_coupling_compression_N": max(comp, default=None),
               "max_vehicle_acceleration_m_s2": max(acc, default=None), "max_vehicle_jerk_m_s3": max(jerk, default=None),
               "energy_relative_residual": eb.get("relative_residual")}
    mon = built.monitor
    if mon is not None:
        mp = mon.max_penetration_m
        metrics["max_penetration_m"] = float(mp) if math.isfinite(mp) else None
        metrics["max_penetration_pair"] = mon.max_penetration_pair
    return metrics, {"couplings": couplings, "vehicles": vehicles, "energy_balance": eb}


def _meta(cfg: TrainConfig, plan: TrainPlan) -> dict:
    return {"case": cfg.name, "kind": "train", "solver": cfg.solver.method, "step_s": plan.step_s,
            "output_sample_s": cfg.solver.output_sample_s, "end_time_s": cfg.solver.end_time_s,
            "vehicles_count": len(plan.vehicles), "couplings_count": len(plan.couplings),
            "detailed_positions": [c.front for c in plan.detailed], "user_functions": cfg.solver.user_functions,
            "exudyn_coupler_version": __version__, "exudyn_version": exu.__version__,
            "python_version": platform.python_version(), "config_sha256": cfg.sha256(),
            "config_file": cfg.source_file()}


def solve_train(built: BuiltTrain, out_dir: str | Path | None = None, raise_on_failure: bool = True) -> Result:
    """Solve and collect a built train into a :class:`~exudyn_coupler.results.Result`.

    The result's ``meta`` (and so ``summary.json``) carries ``couplings`` (from
    the front: kind, max_tension_N, max_compression_N, their times,
    final_force_N; tension positive; a detailed coupling's extremes are tracked
    at every step), ``vehicles`` (max acceleration and jerk) and
    ``energy_balance``.  A run that stops early saves its partial data with
    ``status: failed`` and raises :class:`~exudyn_coupler.errors.SolverError`
    (unless ``raise_on_failure`` is False).
    """
    cfg, mbs, plan = built.config, built.system.mbs, built.plan
    t0 = _time.perf_counter()
    error = None
    try:
        ok = mbs.SolveDynamic(_settings(plan), solverType=_SOLVERS[cfg.solver.method], storeSolver=True,
                              showHints=False)
        if ok is False:
            error = "Exudyn's dynamic solver did not converge"
    except (exu.ExudynError, RuntimeError, ValueError, ArithmeticError) as exc:
        error = (str(exc).strip().splitlines() or [type(exc).__name__])[0]
    wall = _time.perf_counter() - t0
    t, ch, units, desc = _collect(built)
    metrics, extra = _summaries(built, t, ch)
    meta = _meta(cfg, plan)
    meta.update(extra, wall_time_s=wall, steps=int(round(cfg.solver.end_time_s / plan.step_s)))
    t_reached = float(t[-1]) if len(t) else 0.0
    if error is None and t_reached < cfg.solver.end_time_s - 1.5 * cfg.solver.output_sample_s:
        error = "the solver stopped before the end time"
    if error is None and built.monitor is not None:
        error = built.monitor.final_failure()
    meta.update(status="completed" if error is None else "failed", time_reached_s=t_reached)
    r = Result(cfg.name, t, ch, units, desc, metrics, meta, dict(cfg._raw))
    item = None
    if error is not None:
        fail = (built.monitor.failure if built.monitor is not None else None) or {}
        error, item = fail.get("reason") or error, fail.get("item")
        hint = fail.get("hint") or "reduce solver.step_s, or check the slack and lock-up stiffness"
        meta.update(error=error, error_item=item, hint=hint)
    saved = str(r.save(out_dir)) if out_dir is not None else None
    if error is not None:
        log.error("train %s failed at t = %.6g s: %s", cfg.name, t_reached, error)
        if raise_on_failure:
            raise SolverError(cfg.name, t_reached, error, item, meta["hint"], saved)
    return r


def run_train(train: str | Path | TrainConfig, out_dir: str | Path | None = None,
              overrides: Sequence[str] | Mapping[str, Any] | None = None,
              progress: Callable[[float, float], None] | None = None, raise_on_failure: bool = True) -> Result:
    """Load (if needed), build and run a train.

    Parameters
    ----------
    train : str, Path or TrainConfig
        A train file, the name of a shipped train (``uniform_pull``) or a loaded config.
    out_dir : str or Path, optional
        Where to write ``timeseries.npz``, ``summary.json`` and ``config.resolved.json``.
    overrides : list of str or mapping, optional
        ``--set`` style overrides (only when ``train`` is a file or name).
    progress : callable, optional
        ``progress(t_s, end_time_s)``, called about twice a second of wall time.
    raise_on_failure : bool
        Raise :class:`~exudyn_coupler.errors.SolverError` (after saving the partial data) if the run stops early.

    Returns
    -------
    Result
        Channels ``V{i}.position_m``, ``V{i}.speed_m_s``, ``V{i}.acceleration_m_s2``, ``C{j}.force_N``,
        ``C{j}.extension_m``, ``C{j}.extension_rate_m_s`` (vehicles and couplings numbered from the front).
    """
    cfg = train if isinstance(train, TrainConfig) else load_train(train, overrides)
    return solve_train(build_train(cfg, progress), out_dir, raise_on_failure)

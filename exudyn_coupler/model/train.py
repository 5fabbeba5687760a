"""Train assembly: vehicles as 1-D bodies, lumped and detailed couplings, external forces; and how a train runs.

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

The solver is Exudyn's implicit generalized-alpha by default; with detailed couplings the whole
train steps at their cases' step (:meth:`BuiltTrain.solver_plan`). A train runs through the one run
pipeline of :mod:`exudyn_coupler.model.run`: the same signals, monitor, failure records and saves as a
case.
"""

from __future__ import annotations

import math
import time
from pathlib import Path
from typing import Callable

from ..results.result import Result
from ..results.folders import check_replaceable, prepare_output_dir
from ..train.chain import lumped_part_problems
from ..train.plan import TrainPlan, plan_train
from ..train.schema import TrainConfig
from ..train.ltd_summary import ltd_from_channels
from ..train.summary import coupling_summary, energy_balance, vehicle_summary
from .component import Assembly
from .coupling_parts import case_jacobian, penetration_limit, prepare_contacts
from .lumped import LumpedCoupling, Vehicle1D
from .lumped_part import CompiledLumpedPart
from .monitor import RunMonitor
from .run import BuiltRun, machine_load, run_model
from .solvers import SolverPlan
from .system import System
from .train_chain import build_chain
from .train_detailed import DetailedTrainCoupling

__all__ = ["build_train", "run_train", "BuiltTrain", "COUPLING_COMPONENTS", "compiled_lumped_part"]


def _lumped_component(cp, ports: dict, symbolic: bool, compiled: bool = False) -> LumpedCoupling:
    return LumpedCoupling(cp.name, ports, cp.law, cp.e0_m, symbolic, cp.front if compiled else None)


def _detailed_component(cp, ports: dict, symbolic: bool, compiled: bool = False) -> DetailedTrainCoupling:
    # the case's own solver.user_functions decides how its gears are evaluated
    return DetailedTrainCoupling(f"{cp.name}.", ports, cp.law, cp.e0_m)


#: coupling kind -> component factory
COUPLING_COMPONENTS: dict[str, Callable] = {"lumped": _lumped_component, "detailed": _detailed_component}


class BuiltTrain(BuiltRun):
    """A train built into an Exudyn system: plan, system, assembly of components and the run monitor."""

    failure_hint = "reduce solver.step_s, or check the slack and lock-up stiffness"

    def __init__(self, plan: TrainPlan, system: System, assembly: Assembly, monitor: RunMonitor):
        self.plan, self.system, self.assembly, self.monitor = plan, system, assembly, monitor
        self.config: TrainConfig = plan.config

    @property
    def detailed(self) -> list:
        """The detailed coupling components, from the front."""
        return self.assembly.find(DetailedTrainCoupling)

    def solver_plan(self) -> SolverPlan:
        """The train's solver; with detailed couplings, their cases set the step and the Jacobian.

        One implicit solver integrates the whole system, so the train steps at the finest step of its
        detailed couplings' cases (their step-halving studies) and differentiates the whole system
        numerically where a case asks for it (contact friction and the gears' user functions have no
        analytic Jacobian); Newton's tolerances, the method and the spectral radius stay the train's.
        The output sample period stays the train's: the coupling peaks of a detailed coupling are
        tracked at every step. Newton reduces the step where it fails (slack impacts) down to 1e-4 of it.
        """
        sol, step = self.config.solver, self.plan.step_s
        cases = [c for cp in self.plan.detailed for c in (cp.law.front_case, cp.law.rear_case)]
        return SolverPlan(sol.method, step, sol.end_time_s, sol.output_sample_s, sol.spectral_radius,
                          sol.newton_relative_tolerance, modified_newton=sol.modified_newton,
                          modified_newton_iterations=sol.modified_newton_iterations,
                          numerical_jacobian=any(case_jacobian(c) == "numerical" for c in cases),
                          min_step_s=step * 1e-4)

    def finish(self, res: Result) -> dict:
        """Per coupling its extremes (tension positive), per vehicle its acceleration and jerk, the energy balance,
        the LTD benchmark's quantities."""
        plan, t, ch = self.plan, res.time_s, res.channels
        couplings = coupling_summary(t, [ch[f"{c.name}.force_N"] for c in plan.couplings],
                                     [c.kind for c in plan.couplings])
        self._tracked_peaks(couplings)
        vehicles = vehicle_summary(t, [ch[f"{v.name}.acceleration_m_s2"] for v in plan.vehicles])
        for v, veh in zip(vehicles, plan.vehicles):
            v.update(name=veh.name, type=veh.type, locomotive=veh.locomotive)
        for c, cp in zip(couplings, plan.couplings):
            c["type"] = cp.type
        eb = energy_balance(plan, t, ch) if len(t) > 1 else {}
        ltd = ltd_from_channels(plan, t, ch) if len(t) > 1 else {}

        def largest(rows, key):
            return max((r[key] for r in rows if r[key] is not None), default=None)

        res.metrics = {"max_coupling_tension_N": largest(couplings, "max_tension_N"),
                       "max_coupling_compression_N": largest(couplings, "max_compression_N"),
                       "max_vehicle_acceleration_m_s2": largest(vehicles, "max_acceleration_m_s2"),
                       "max_vehicle_jerk_m_s3": largest(vehicles, "max_jerk_m_s3"),
                       "energy_relative_residual": eb.get("relative_residual")}
        if self.detailed:
            mp = self.monitor.max_penetration_m
            res.metrics["max_penetration_m"] = float(mp) if math.isfinite(mp) else None
            res.metrics["max_penetration_pair"] = self.monitor.max_penetration_pair
        return {"couplings": couplings, "vehicles": vehicles, "energy_balance": eb, "ltd": ltd}

    def _tracked_peaks(self, couplings: list) -> None:
        """Replace sampled extremes of detailed couplings by the step-resolved ones where those are larger."""
        by_prefix = {d.prefix[:-1]: d for d in self.detailed}
        for c, cp in zip(couplings, self.plan.couplings):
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

    def meta(self) -> dict:
        cfg, plan = self.config, self.plan
        return {"case": cfg.name, "kind": "train", "engine": "exudyn", "solver": cfg.solver.method,
                "vehicles_count": len(plan.vehicles), "couplings_count": len(plan.couplings),
                "detailed_positions": [c.position for c in plan.detailed], "user_functions": cfg.solver.user_functions,
                "lumped_forces": "compiled" if self.assembly.find(CompiledLumpedPart) else "items",
                "standing_friction": cfg.solver.standing_friction, "machine": machine_load()}


def _monitor(system: System, cfg: TrainConfig, detailed: list,
             progress: Callable[[float, float], None] | None) -> RunMonitor:
    """The run monitor: progress, finite values, and the penetration checks of the detailed couplings (if any)."""
    cases = [c for d in detailed for c in (d.plan.front_case, d.plan.rear_case)]
    period = min((c.contacts.penetration_check_period_s for c in cases), default=cfg.solver.output_sample_s)
    monitor = RunMonitor(cfg.name, cfg.solver.end_time_s, period, progress)
    monitor.install(system)
    if cases:
        monitor.penetration_limit_m = min(penetration_limit(c) for c in cases)
    for d in detailed:
        monitor.penetration_sources.append(lambda q, d=d: d.penetration_now(system, q))
        monitor.failure_sources += [c.failure for c in d.pair.pairs]
    return monitor


#: a consist of more vehicles than this gets a line when its build starts and one when it ends
BUILD_NOTE_VEHICLES = 200


def compiled_lumped_part(cfg: TrainConfig) -> bool:
    """Whether the vehicle forces and lumped couplings of an Exudyn train are one compiled object
    (``solver.lumped_forces``; :mod:`exudyn_coupler.model.lumped_part`)."""
    mode = cfg.solver.lumped_forces
    if mode != "auto":
        return mode == "compiled"
    return cfg.solver.user_functions == "symbolic" and not lumped_part_problems(cfg)


def build_train(train: TrainConfig | TrainPlan, progress: Callable[[float, float], None] | None = None,
                notes: Callable[[str], None] | None = None) -> BuiltTrain:
    """Build and assemble the Exudyn system of a train (vehicles first, then couplings, from the front).

    ``notes(text)`` receives a line when the build of a consist of more than :data:`BUILD_NOTE_VEHICLES`
    vehicles starts and when it ends (the build takes about 1.3 ms per vehicle).
    """
    t0 = time.perf_counter()
    n = sum(e.count for e in train.consist) if isinstance(train, TrainConfig) else len(train.vehicles)
    note = notes if notes is not None and n > BUILD_NOTE_VEHICLES else None
    if note is not None:
        note(f"building train '{train.name}': {n} vehicles, {n - 1} couplings")
    built = _build(train, progress)
    if note is not None:
        note(f"built train '{train.name}' in {time.perf_counter() - t0:.1f} s "
             f"({built.mbs.systemData.ODE2Size()} coordinates)")
    return built


def _build(train: TrainConfig | TrainPlan, progress: Callable[[float, float], None] | None) -> BuiltTrain:
    plan = train if isinstance(train, TrainPlan) else plan_train(train)
    cfg = plan.config
    prepare_contacts([c for cp in plan.detailed for c in (cp.law.front_case, cp.law.rear_case)], progress)
    symbolic = cfg.solver.user_functions == "symbolic"
    compiled = compiled_lumped_part(cfg)
    system = System(cfg.name)
    comps: list = [Vehicle1D(v.name, v, plan.initial_speed_m_s, symbolic, i if compiled else None)
                   for i, v in enumerate(plan.vehicles)]
    for cp in plan.couplings:
        ports = {"front": plan.vehicles[cp.front].name, "rear": plan.vehicles[cp.front + 1].name}
        comps.append(COUPLING_COMPONENTS[cp.kind](cp, ports, symbolic, compiled))
    if compiled:
        comps.append(CompiledLumpedPart(plan))
    monitor = _monitor(system, cfg, [c for c in comps if isinstance(c, DetailedTrainCoupling)], progress)
    assembly = Assembly(system, comps)
    assembly.build()
    return BuiltTrain(plan, system, assembly, monitor)


def run_train(cfg: TrainConfig, out_dir: str | Path | None = None,
              progress: Callable[[float, float], None] | None = None, raise_on_failure: bool = True,
              overwrite: bool = False, notes: Callable[[str], None] | None = None) -> Result:
    """Build and run a train (the output folder is created and probed for writing before the build).

    Parameters
    ----------
    cfg : TrainConfig
        The train (:meth:`TrainConfig.load` reads one; :func:`exudyn_coupler.api.run_train` takes names and files).
    out_dir : str or Path, optional
        Where the time series, ``summary.json`` and the manifest go.
    progress : callable, optional
        ``progress(t_s, end_time_s)``, called about once per wall-clock second.
    raise_on_failure : bool
        Raise :class:`~exudyn_coupler.errors.SolverError` (after saving the partial data) if the run stops early.
    overwrite : bool
        Replace the result of another case or files the package did not write in ``out_dir``
        (:func:`~exudyn_coupler.results.folders.check_replaceable`); refused by default.
    notes : callable, optional
        ``notes(text)``: the build lines of a large consist (:func:`build_train`).

    Returns
    -------
    Result
        Channels ``V{n}.position_m``, ``V{n}.speed_m_s``, ``V{n}.acceleration_m_s2``, ``C{n}.force_N``,
        ``C{n}.extension_m``, ``C{n}.extension_rate_m_s`` (vehicles and connections numbered from 1, connection
        n behind vehicle n) and, with a sticking standing friction, ``V{n}.standing_friction_N``.
        ``meta`` (and so ``summary.json``) carries ``couplings`` (from the front: kind, max_tension_N,
        max_compression_N, their times, final_force_N; tension positive; a detailed coupling's extremes
        are tracked at every step), ``vehicles`` (max acceleration and jerk), ``energy_balance`` and ``ltd``
        (the LTD benchmark's quantities). On the chain engine (``solver.engine: chain``) the run is a
        :class:`~exudyn_coupler.model.train_chain.ChainTrain` through the same pipeline, and its reporting
        series is saved beside the result as ``report_*`` (:func:`~exudyn_coupler.model.train_chain.report_of`).
    """
    if out_dir is not None:
        out_dir = prepare_output_dir(out_dir)
        check_replaceable(out_dir, cfg.name, "train", overwrite, cfg.outputs.timeseries_format)
    built = (build_chain(cfg, progress) if cfg.solver.engine == "chain" else build_train(cfg, progress, notes))
    return run_model(built, out_dir, raise_on_failure, overwrite)

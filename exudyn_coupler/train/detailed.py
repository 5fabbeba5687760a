"""Detailed couplings of a train file: their case files, the mating check and their plan (no Exudyn).

A ``detailed`` coupling type names a case file (``case: freight_detailed``) or
one per unit (``case: [front, rear]``).  The rig's x axis runs from its left
unit to its right one and draft pulls the right unit towards +x; in a train x
points in the direction of travel, so the **front vehicle's rear unit is the
case's right unit** (SF2) and the **rear vehicle's front unit its left unit**
(SF1).  From the cases come the masses, both draft gears (unless the coupling type names
the train's ``gear``, which then replaces the case's ``draft_gears``), the contour and
slacks, the contact laws and the solver step; the car bodies take the place
of the draft gear housings.  The rig's excitation, its ground support and its
locking spring SF0 (the rig's stand-in for the stiffness of what holds the
left housing) are not part of a train.

Two heads mate when both cases use the same contour file (an H-type head has
horn and wing pocket features that an E-type head lacks) and the same contact
section (one contact law set acts between both heads); the slacks of each unit
(d_rk, d_rc, d_lh from the front case's right unit; d_lk, d_lc, d_uh from the
rear case's left unit) must
give an admissible initial placement (:func:`exudyn_coupler.geometry.mated.placement`).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Mapping
from pathlib import Path

from ..geometry import contours as geometry
from ..geometry.mated import MatedPair, build_mated_pair, placement
from ..config.schema import CaseConfig
from ..documents.provenance import provenance_for
from ..errors import ConfigError, ExudynCouplerError, Problem
from ..geometry.topology import UNIT_SLACKS, free_play_m  # UNIT_SLACKS: right = the front vehicle's unit
from .gears import gear_model

__all__ = ["SLACK_POSITION", "UNIT_SLACKS", "DetailedCouplingPlan", "pair_slacks", "mated_pair", "load_cases",
           "detailed_problems", "detailed_plan", "finest_step_s", "initial_extension_detailed"]

#: train ``initial.slack`` -> the case files' ``initial.slack_position`` (0 full draft, 1 first buff contact)
SLACK_POSITION = {"bunched": 1.0, "centered": 0.5, "stretched": 0.0}


@dataclass
class DetailedCouplingPlan:
    """What the model layer needs to build one detailed coupling."""

    front_case: CaseConfig            # the pair's right unit: the front vehicle's rear unit
    rear_case: CaseConfig             # the pair's left unit (the rear vehicle's front unit); contacts, joints
    slack_position: float             # 0 full draft ... 1 first buff contact
    free_play_m: float                # d_lk + d_rk + min(d_lc, d_rc) of the mated pair
    step_s: float                     # the finest solver step of its cases

    @property
    def cases(self) -> tuple[str, str]:
        return self.front_case.case, self.rear_case.case


def pair_slacks(front: CaseConfig, rear: CaseConfig) -> dict:
    """Slacks of a mated pair: the right unit's from the front case, the left unit's from the rear case."""
    out = rear.slacks.model_dump()
    theirs = front.slacks.model_dump()
    out.update({k: theirs[k] for k in UNIT_SLACKS["right"]})
    return out


def mated_pair(plan: "DetailedCouplingPlan") -> MatedPair:
    """The coupler pair of a detailed coupling at its initial slack position (pure geometry)."""
    contours = geometry.load_contours(plan.rear_case.contour_path())
    return build_mated_pair(contours, pair_slacks(plan.front_case, plan.rear_case), plan.slack_position)


def _case_path(name: str, source_file: str) -> str | Path:
    if source_file and not source_file.startswith("<"):
        cand = Path(source_file).parent / name
        if cand.is_file():
            return cand
    return name


def _gear_overrides(cfg, ct) -> dict:
    """Case overrides that put the train's gears (``gear`` of a detailed coupling type) into its case(s).

    The front vehicle's gear is the pair's right unit (SF2), the rear vehicle's its left unit (SF1).
    Unknown gear names are reported by the train's own reference checks, so they are skipped here.
    """
    if ct.gear is None:
        return {}
    front, rear = [ct.gear, ct.gear] if isinstance(ct.gear, str) else (list(ct.gear) + [None, None])[:2]
    out = {}
    for side, name in (("right", front), ("left", rear)):
        if name not in cfg.gears:
            continue
        try:
            model, params = gear_model(cfg.gears[name], cfg.source_file)
        except (FileNotFoundError, ConfigError):   # reported by the train's gear checks
            continue
        out[f"draft_gears.{side}"] = {"model": model, "parameters": params}
    return out


def _set_by(cfg, ct_name: str, overrides: Mapping[str, Any]) -> dict[str, str]:
    """Per override key of a detailed coupling's case, what set it: its ``case_overrides`` entry, or its gear,
    in the train file that set that entry (a train file extending another one may add to its overrides)."""
    ct, out = cfg.coupling_types[ct_name], {}
    for key in overrides:
        if key in ct.case_overrides:
            where = f"coupling_types.{ct_name}.case_overrides"
            path = f"{where}.{key}"
        else:
            where = path = f"coupling_types.{ct_name}.gear"
        out[key] = f"{where} of {provenance_for(path, cfg.provenance, cfg.source_file)}"
    return out


def load_cases(cfg, ct_name: str) -> tuple[list[CaseConfig], list[Problem]]:
    """The case configs of a detailed coupling type ([front, rear]) and the problems loading them."""
    ct = cfg.coupling_types[ct_name]
    base = f"coupling_types.{ct_name}.case"
    names = ct.cases()
    if not names:
        return [], [Problem(base, "a detailed coupling needs the case file of its coupler pair, e.g. "
                                  "case: freight_detailed", None)]
    overrides = {**_gear_overrides(cfg, ct), **ct.case_overrides}
    set_by = _set_by(cfg, ct_name, overrides)
    cases, problems = [], []
    cache: dict = {}
    for i, name in enumerate(names):
        path = base if isinstance(ct.case, str) else f"{base}[{i}]"
        if name in cache and cache[name] is None:
            continue                        # its problem is reported once
        try:
            if name not in cache:
                cache[name] = None
                # the overrides' errors point at the train file's coupling type, not at a --set
                cache[name] = CaseConfig.load(_case_path(name, cfg.source_file), overrides, set_by)
            case = cache[name]
        except ConfigError as exc:
            where = f" ({exc.file})" if exc.file else ""
            why = "; ".join(str(p) for p in exc.problems) or str(exc)
            problems.append(Problem(path, f"the case file does not load{where}: {why}", name))
            continue
        if case.model != "detailed":
            problems.append(Problem(path, f"case '{case.case}' ({case.source_file}) has model '{case.model}'; a "
                                          "detailed coupling needs a case with model: detailed", name))
            continue
        cases.append(case)
    return cases, problems


def _mating_problems(ct_name: str, front: CaseConfig, rear: CaseConfig, slack: str) -> list[Problem]:
    path = f"coupling_types.{ct_name}.case"
    out = []
    fp, rp = front.contour_path(), rear.contour_path()
    if fp.resolve() != rp.resolve():
        out.append(Problem(path, f"the two heads do not mate: the front unit's case '{front.case}' has the head "
                                 f"'{fp.name}', the rear unit's case '{rear.case}' the head '{rp.name}'; both units "
                                 "of a detailed coupling need the same contour family", [front.case, rear.case]))
        return out
    differ = _differing_keys(front.contacts.model_dump(mode="json"), rear.contacts.model_dump(mode="json"), "contacts")
    if differ:
        shown = ", ".join(differ[:5]) + (f" and {len(differ) - 5} more" if len(differ) > 5 else "")
        out.append(Problem(path, f"the contact sections of the front unit's {_case_name(front, rear)} and the rear "
                                 f"unit's {_case_name(rear, front)} differ at {shown}; one contact law set acts "
                                 "between both heads, so they must be equal"))
    sl = pair_slacks(front, rear)
    try:
        placement(sl, SLACK_POSITION[slack])
    except ExudynCouplerError as exc:
        out.append(Problem(path, f"the slacks give no admissible placement at initial.slack '{slack}': {exc}",
                           [front.case, rear.case]))
    return out


def _case_name(case: CaseConfig, other: CaseConfig) -> str:
    """``case 'name'``, with its file where the other case has the same name (two files, one case name)."""
    same = case.case == other.case and case.source_file != other.source_file
    return f"case '{case.case}'" + (f" ({case.source_file})" if same else "")


def _differing_keys(a, b, path: str) -> list[str]:
    """Key paths where two plain documents differ (a key present in one only counts)."""
    if isinstance(a, dict) and isinstance(b, dict):
        out: list[str] = []
        for k in sorted(set(a) | set(b)):
            out += _differing_keys(a.get(k), b.get(k), f"{path}.{k}")
        return out
    return [] if a == b else [path]


def detailed_problems(cfg) -> list[Problem]:
    """Problems of every detailed coupling type of a train file (cases, mating, placement, lumped-only keys)."""
    out: list[Problem] = []
    for name, ct in cfg.coupling_types.items():
        if ct.kind != "detailed":
            if ct.case is not None or ct.case_overrides:
                out.append(Problem(f"coupling_types.{name}.case", "only detailed couplings take a case file; "
                                   "set kind: detailed", ct.case))
            continue
        for key in ("slack_m", "locking"):  # a detailed pair's free play follows from its contours
            if key in ct.model_fields_set:
                out.append(Problem(f"coupling_types.{name}.{key}", "a detailed coupling takes its slack and gear "
                                   "travel from its case file (slacks, draft_gears); remove this key",
                                   getattr(ct, key) if key == "slack_m" else "set"))
        cases, problems = load_cases(cfg, name)
        out += problems
        if len(cases) == 2:
            out += _mating_problems(name, cases[0], cases[1], cfg.initial.slack)
    return out


def finest_step_s(cfg) -> float:
    """The train's step, or the finest solver step of the detailed couplings it uses if smaller [s]."""
    # an unknown coupling type name is reported by the train's reference checks
    used = {n for n in cfg.coupling_names() if n in cfg.coupling_types and cfg.coupling_types[n].kind == "detailed"}
    steps = [cfg.solver.step_s]
    for name in sorted(used):
        cases, _ = load_cases(cfg, name)
        steps += [c.solver.step_s for c in cases]
    return min(steps)


def detailed_plan(cfg, ct_name: str) -> DetailedCouplingPlan:
    """The plan of a detailed coupling type (the file has passed :func:`detailed_problems`)."""
    (front, rear), problems = load_cases(cfg, ct_name)
    if problems:  # pragma: no cover - caught when the file was loaded
        raise ConfigError("detailed coupling", cfg.source_file, problems)
    sl = pair_slacks(front, rear)
    free = free_play_m(sl["d_lk_m"], sl["d_rk_m"], sl["d_lc_m"], sl["d_rc_m"])
    return DetailedCouplingPlan(front, rear, SLACK_POSITION[cfg.initial.slack], free,
                                min(front.solver.step_s, rear.solver.step_s))


def initial_extension_detailed(plan: DetailedCouplingPlan) -> float:
    """Extension e0 at t = 0 (slack included, 0 at the middle of the free play) [m]."""
    return (0.5 - plan.slack_position) * plan.free_play_m

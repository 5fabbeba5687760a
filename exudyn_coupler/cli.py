"""Command line interface: ``exudyn-coupler COMMAND ...`` (also ``python -m exudyn_coupler``).

Every command that reads a configuration takes ``--set key.path=value``
overrides (repeatable).  Errors of the package are printed as one message
and exit with status 2 (configuration) or 3 (simulation).
"""

from __future__ import annotations

import argparse
import json
import logging
import sys
from pathlib import Path
from typing import Sequence

from . import __version__
from .errors import ConfigError, ExudynCouplerError, Interrupted, OutputError, SolverError

log = logging.getLogger("exudyn_coupler")

COMMANDS: dict = {}
_ARGS: dict = {}

#: modules that register further commands with :func:`command` when imported
COMMAND_MODULES = ("exudyn_coupler.cli_reproduce", "exudyn_coupler.cli_study", "exudyn_coupler.cli_train")


def command(name: str, help: str, args=None):
    """Register a sub-command (registry, no if/elif dispatch); ``args(parser)`` adds its arguments."""
    def deco(fn):
        COMMANDS[name] = (fn, help)
        if args is not None:
            _ARGS[name] = args
        return fn
    return deco


def add_set_option(p: argparse.ArgumentParser) -> None:
    """The ``--set key.path=value`` option shared by every command that reads a configuration."""
    _add_set(p)


def _add_set(p: argparse.ArgumentParser) -> None:
    p.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY.PATH=VALUE",
                   help="override a configuration value (repeatable), e.g. --set excitation.frequency_hz=0.5")


# ---------------------------------------------------------------------------------------------
def _validate_args(p):
    p.add_argument("configs", nargs="+", help="case, study or train files, or names of shipped ones")
    p.add_argument("--no-build", action="store_true",
                   help="check the files only; by default every model is also built (no solving), which checks what "
                        "needs the geometry and the Exudyn layer: contact laws against the realization, contact faces")
    _add_set(p)


def _config_kind(name: str) -> str:
    """'study', 'train' or 'case': a file's kind from its top-level keys, a shipped name by where it is shipped."""
    from .batch.kinds import document_kind
    from .batch.spec import STUDY_KEYS, shipped_studies
    from .config import read_yaml, shipped_configs
    from .train.schema import shipped_trains

    path = Path(name)
    if path.is_file():
        try:
            doc = read_yaml(path)
        except ConfigError:
            return "case"                     # the case loader reports the broken file
        # a study has only study keys, among them one that no case or train file has (base, grid, zip, cases)
        if isinstance(doc, dict) and set(doc) <= set(STUDY_KEYS) and {"base", "grid", "zip", "cases"} & set(doc):
            return "study"
        return document_kind(path) or "case"
    shipped = {"cases": shipped_configs(), "studies": shipped_studies(), "trains": shipped_trains()}
    for kind, names in zip(("case", "study", "train"), shipped.values()):
        if name in names:
            return kind
    import difflib

    close = difflib.get_close_matches(name, [n for names in shipped.values() for n in names], n=3, cutoff=0.4)
    raise ConfigError(f"'{name}' is neither a file nor a shipped case, study or train; "
                      + (f"closest: {close}" if close else
                         "; ".join(f"shipped {k}: {v}" for k, v in shipped.items())))


def _build(kind: str, cfg) -> int:
    """Build the model of a case or train config without solving; its number of Exudyn objects."""
    if kind == "train":
        from .model.train import build_train

        return build_train(cfg).system.mbs.systemData.NumberOfObjects()
    from .model import build_model

    return build_model(cfg).mbs.systemData.NumberOfObjects()


def _validate_one(name: str, overrides, build: bool) -> str:
    """Check one file (and build its models); the OK line's text, or an ExudynCouplerError."""
    kind = _config_kind(name)
    if kind == "study":
        from .batch import load_study_file

        study = load_study_file(name, overrides)
        cases = study.expand()
        failures = []
        for c in cases if build else ():
            try:
                _build(study.kind, c.config)
            except ExudynCouplerError as exc:
                # the study sets its cases' values as overrides: say so instead of "--set" (as expand does)
                text = str(exc).replace(" [set in --set]", " [set in the study]").replace("\n", "\n    ")
                error = "" if isinstance(exc, ConfigError) else f"{type(exc).__name__}: "
                failures.append(f"case '{c.label}': {error}{text}")
        if failures:
            raise ConfigError(f"{len(failures)} of {len(cases)} case(s) do not build:\n  " + "\n  ".join(failures),
                              study.source)
        return (f"study '{study.name}', {len(cases)} case(s) on {study.kind} files"
                + (", every model built" if build else ""))
    if kind == "train":
        from .train.loading import load_train

        cfg = load_train(name, overrides)
        head = f"train '{cfg.name}'"
    else:
        from .config import load_config

        cfg = load_config(name, overrides)
        head = f"case '{cfg.case}', {cfg.coupling} {cfg.model}, {cfg.excitation.frequency_hz:g} Hz"
    built = f", built ({_build(kind, cfg)} Exudyn objects)" if build else ""
    return f"{head}, sha256 {cfg.sha256()[:12]}{built}"


@command("validate", "check case, study and train files (schema, physical checks, laws and their parameters) and "
                     "build their models", args=_validate_args)
def _validate(args) -> int:
    bad = 0
    for name in args.configs:
        try:
            print(f"OK   {name}: {_validate_one(name, args.overrides, not args.no_build)}")
        except ExudynCouplerError as exc:
            bad += 1
            kind = "configuration error" if isinstance(exc, ConfigError) else type(exc).__name__
            print(f"FAIL {kind}: {exc}", file=sys.stderr)
    return 2 if bad else 0


def _schema_args(p):
    p.add_argument("--out", help="write to this file instead of standard output")


@command("schema", "print the JSON Schema of a case file (for editor completion)", args=_schema_args)
def _schema(args) -> int:
    from .config import json_schema

    text = json.dumps(json_schema(), indent=2)
    if args.out:
        out = Path(args.out)
        if out.is_dir():
            print(f"schema: --out {out} is a folder; give a file name, e.g. {out / 'case.schema.json'}",
                  file=sys.stderr)
            return 2
        if not out.parent.is_dir():
            print(f"schema: --out {out}: the folder {out.parent} does not exist", file=sys.stderr)
            return 2
        try:
            out.write_text(text)
        except OSError as exc:
            print(f"schema: cannot write {out}: {exc.strerror or exc}", file=sys.stderr)
            return 2
        print(f"wrote {args.out}")
    else:
        print(text)
    return 0


def _draftgear_args(p):
    p.add_argument("configs", nargs="*", default=["passenger_detailed", "freight_detailed"],
                   help="configs whose left draft gear is drawn (default: the passenger and freight cases)")
    p.add_argument("--out", required=True, help="output directory")
    _add_set(p)


@command("draftgear", "draw Fig. 11: draft gear fits to the reference curves and 3-D force surfaces",
         args=_draftgear_args)
def _draftgear(args) -> int:
    from . import draftgear as dg
    from .config import load_config
    from .fitting import FITTERS, load_reference_curves
    from .figures.draftgear import draw_fig11

    laws, refs = {}, {}
    for name in args.configs:
        cfg = load_config(name, args.overrides)
        spec = cfg.draft_gears.left
        law = dg.create_law(spec.model, spec.parameters)
        fitter = FITTERS.get(spec.model)
        key = fitter.reference if fitter is not None else None
        if key is None:
            print(f"note: {name}: draft gear model '{spec.model}' has no reference curves; drawn without them",
                  file=sys.stderr)
            key = spec.model
        else:
            refs[key] = load_reference_curves(key)
        laws[key] = law
    paths = draw_fig11(laws, refs, args.out)
    for p in paths:
        print(f"wrote {p}")
    return 0


def _fit_args(p):
    p.add_argument("--out", default=".", metavar="DIR",
                   help="directory the refitted configs are written to, created if needed "
                        "(default: the current directory; never the installed package)")
    p.add_argument("--dry-run", action="store_true", help="fit and report, do not write the parameter files")


@command("fit-draftgear", "fit the draft gear laws to the reference curves and write the draft gear configs "
         "(configs/draftgear/*.yaml) into --out", args=_fit_args)
def _fit(args) -> int:
    from .fitting import SHIPPED_CONFIGS, fit_all

    out = Path(args.out)
    results = fit_all(write_configs=not args.dry_run, config_dir=out)
    for name, (law, rep) in results.items():
        where = "not written (dry run)" if args.dry_run else f"wrote {out / SHIPPED_CONFIGS[name].filename}"
        print(f"{name}: {law.name}, relative rms residual {100 * rep.relative_rms:.2f} %; {where}")
    return 0


def _geometry_args(p):
    p.add_argument("configs", nargs="+")
    p.add_argument("--out", required=True, help="output directory")
    p.add_argument("--slack-position", type=float, default=0.0,
                   help="0: full-draft contact (default; clearances then equal the slacks), 1: full buff")
    _add_set(p)


@command("geometry", "draw the mated coupler pair in top view with every clearance labelled", args=_geometry_args)
def _geometry(args) -> int:
    from . import geometry
    from .config import load_config
    from .figures.geometry import draw_mated_pair

    out = Path(args.out)
    for name in args.configs:
        cfg = load_config(name, args.overrides)
        contours = geometry.load_contours(cfg.contour_path())
        mated = geometry.build_mated_pair(contours, cfg.slacks.model_dump(), args.slack_position)
        path = draw_mated_pair(mated, out / f"geometry_{cfg.case}.png",
                               title=f"{cfg.case}: {contours.description} (slack position {args.slack_position:g})")
        print(f"wrote {path}")
    return 0


def _run_args(p):
    p.add_argument("config", help="config file or shipped case name")
    p.add_argument("--out", required=True, help="output directory")
    p.add_argument("--quiet", action="store_true", help="no progress line")
    _add_set(p)


@command("run", "simulate one case; writes timeseries and summary.json", args=_run_args)
def _run(args) -> int:
    from .config import load_config
    from .simulate import run

    from .progress import RunProgress

    cfg = load_config(args.config, args.overrides)
    prog = RunProgress(cfg.case, cfg.outputs.progress and not args.quiet)
    out = Path(args.out)
    try:
        r = run(cfg, out, progress=prog)
    finally:
        prog.close()
    m = r.metrics
    print(f"{cfg.case}: completed in {r.meta['wall_time_s']:.1f} s ({r.meta['steps']} steps); results in {out}")
    for k in ("max_longitudinal_contact_force_N", "max_lateral_contact_force_N", "max_draft_gear_reaction_N",
              "max_draft_gear_deflection_m", "max_relative_impact_velocity_m_s"):
        v = m.get(k)
        print(f"  {k:36s} {'null' if v is None else f'{v:.6g}'}")
    return 0


def _load_command_modules() -> None:
    import importlib

    for mod in COMMAND_MODULES:
        try:
            importlib.import_module(mod)
        except ModuleNotFoundError as exc:
            if exc.name != mod:
                raise


def build_parser() -> argparse.ArgumentParser:
    _load_command_modules()
    p = argparse.ArgumentParser(prog="exudyn-coupler", description="Dynamics of AAR railway couplers on Exudyn "
                                "(Yadav & Vyas 2023 reproduction and beyond).")
    p.add_argument("--version", action="version", version=f"exudyn_coupler {__version__}")
    p.add_argument("-v", "--verbose", action="store_true", help="debug logging")
    sub = p.add_subparsers(dest="command", required=True)
    for name, (fn, help_) in COMMANDS.items():
        sp = sub.add_parser(name, help=help_, description=help_)
        _ARGS.get(name, lambda _p: None)(sp)
        sp.set_defaults(func=fn)
    return p


def main(argv: Sequence[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    logging.basicConfig(level=logging.DEBUG if args.verbose else logging.WARNING,
                        format="%(levelname)s %(name)s: %(message)s")
    try:
        return int(args.func(args) or 0)
    except ConfigError as exc:
        print(f"configuration error: {exc}", file=sys.stderr)
        return 2
    except OutputError as exc:
        print(f"output error: {exc}", file=sys.stderr)
        return 2
    except SolverError as exc:
        print(f"simulation failed: {exc}", file=sys.stderr)
        return 3
    except ExudynCouplerError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 4
    except Interrupted as exc:
        print(f"interrupted: {exc}", file=sys.stderr)
        return 128 + exc.signum
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())

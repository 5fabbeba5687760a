"""Study files: the spec language, its validation, and the validated :class:`Study` and :class:`StudyCase`.

A study file (YAML) names a base case and the variations over key paths of
its configuration::

    name: contour_slack_freight
    base: freight_detailed              # shipped case name, or a path relative to this file
    overrides:                          # applied to every case
      excitation.cycles: 2
    grid:                               # cartesian product
      excitation.frequency_hz: [0.5, 5.0]
      bodies.coupler.mass_kg: {scale: [0.5, 1.0, 1.5]}   # relative to the base value
    zip:                                # paired lists (equal lengths)
      slacks.d_lc_m: [0.0, 0.01, 0.02]
      slacks.d_rc_m: [0.0, 0.01, 0.02]
    cases:                              # explicit cases, each optionally named (and with its own base)
      - {name: stiff, contacts.laws.linear.stiffness_N_per_m: 4.0e+9}
      - {name: nominal}

The base may also be a train file (``kind: train``, or detected from the file:
:mod:`.kinds`); the key paths are then those of the train schema
(``couplings.positions``, ``coupling_types.aar_e.slack_m``, ``air_brake.schedule``).

The cases are the product ``cases x grid x zip`` (:mod:`.expand`).  Key paths
are checked against the configuration schema (:mod:`.keypaths`); every problem
of a document is collected and reported at once, naming the file and the key.
"""

from __future__ import annotations

import copy
import dataclasses
import difflib
import math
import re
from pathlib import Path
from typing import Any, Iterable, Mapping, Sequence

from ..config import configs_dir, parse_set_option, read_yaml
from ..errors import ConfigError, Problem
from .kinds import BASE_KINDS, DEFAULT_KIND, document_kind

__all__ = ["StudyError", "Study", "StudyCase", "read_study", "load_study_file", "study_from_dict", "studies_dir",
           "STUDY_KEYS", "RELATIVE_FORMS", "HASH_CHARS"]

#: keys of a study file
STUDY_KEYS = ("name", "description", "kind", "base", "overrides", "grid", "zip", "cases")
#: relative value forms: ``{scale: f}`` (base x f) and ``{offset: d}`` (base + d)
RELATIVE_FORMS = ("scale", "offset")
#: characters of the config hash in a case folder's name
HASH_CHARS = 12


class StudyError(ConfigError):
    """A study file (or study mapping) is malformed, or its cases are invalid.

    A :class:`~exudyn_coupler.errors.ConfigError`, so the CLI reports it as a
    configuration error; the message names the study file and the key.
    """


@dataclasses.dataclass(frozen=True)
class _Rel:
    """A value relative to the base value: ``base * factor`` (scale) or ``base + factor`` (offset)."""

    form: str
    factor: float

    def resolve(self, base: float) -> float:
        v = base * self.factor if self.form == "scale" else base + self.factor
        return float(f"{v:.12g}")      # 0.012 * 1.5 -> 0.018, not 0.018000000000000002

    def __str__(self) -> str:
        return f"x{self.factor:g}" if self.form == "scale" else f"{self.factor:+g}"


@dataclasses.dataclass(frozen=True)
class _Entry:
    """One explicit case of ``cases:``."""

    name: str | None
    base: str | None
    assignments: dict


def studies_dir() -> Path:
    """Directory of the shipped example studies (``configs/studies``)."""
    return configs_dir() / "studies"


def shipped_studies() -> list[str]:
    """Names of the shipped study files (``configs/studies``)."""
    d = studies_dir()
    return sorted(x.stem for x in d.glob("*.yaml")) if d.is_dir() else []


def _resolve_study_path(name_or_path: str | Path) -> Path:
    p = Path(name_or_path)
    if p.is_file():
        return p.resolve()
    for cand in (studies_dir() / p, studies_dir() / f"{p}.yaml"):
        if cand.is_file():
            return cand.resolve()
    names = shipped_studies()
    close = difflib.get_close_matches(str(name_or_path), names, n=3, cutoff=0.4)
    hint = f"; closest shipped studies: {close}" if close else f"; shipped studies: {names}"
    raise StudyError(f"study '{name_or_path}' is neither a file nor a shipped study{hint}")


def read_study(name_or_path: str | Path) -> dict:
    """The document of a study file (or shipped study name) as a plain mapping, to edit and pass to
    :func:`study_from_dict` or :func:`run_study`; relative ``base`` paths are made absolute."""
    path = _resolve_study_path(name_or_path)
    doc = read_yaml(path)
    _absolute_bases(doc, path.parent)
    return doc


def _absolute_bases(doc: dict, study_dir: Path) -> None:
    def fix(v):
        if isinstance(v, str) and (study_dir / v).is_file():
            return str((study_dir / v).resolve())
        return v
    if "base" in doc:
        doc["base"] = fix(doc["base"])
    for e in doc.get("cases") or []:
        if isinstance(e, dict) and "base" in e:
            e["base"] = fix(e["base"])


def load_study_file(name_or_path: str | Path, overrides: Sequence[str] | Mapping[str, Any] | None = None) -> "Study":
    """Read and validate a study file (a path or the name of a shipped study).

    Parameters
    ----------
    name_or_path : str or Path
        A YAML study file, or a name in ``configs/studies`` (``contour_slack_freight``).
    overrides : list of ``key.path=value`` or mapping, optional
        Added to the study's ``overrides`` (they win), e.g. from ``--set``.

    Raises
    ------
    StudyError
        Names the file and the key.
    """
    path = _resolve_study_path(name_or_path)
    return study_from_dict(read_yaml(path), str(path), path.parent, overrides)


def _closest(key: str, valid: Iterable[str]) -> str:
    valid = list(valid)
    close = difflib.get_close_matches(key, valid, n=3, cutoff=0.5)
    return (f"did you mean {close}? " if close else "") + f"valid keys: {valid}"


def _is_relative(v: Any) -> bool:
    return isinstance(v, dict) and len(v) == 1 and next(iter(v)) in RELATIVE_FORMS


def _flatten(key: str, value: Any, out: dict) -> None:
    """Mapping values are merged into the configuration: ``{a: {b: 1}}`` sets ``a.b``."""
    if isinstance(value, dict) and value and not _is_relative(value):
        for k, v in value.items():
            _flatten(f"{key}.{k}", v, out)
    else:
        out[key] = value


def _number(v: Any) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


class _Checker:
    """Collects the problems of one study document."""

    def __init__(self, source: str, kind: str = DEFAULT_KIND):
        self.source = source
        self.kind = kind            # the base's kind: which schema the key paths are checked against
        self.problems: list[Problem] = []

    def add(self, path: str, message: str, value: Any = None) -> None:
        self.problems.append(Problem(path, message, value))

    def key(self, where: str, key: Any) -> bool:
        if not isinstance(key, str):
            self.add(where, f"key {key!r} must be a string key path")
            return False
        if key == "extends":
            self.add(f"{where}.{key}", "a study cannot change 'extends'; use another base")
            return False
        msg = BASE_KINDS[self.kind].key_path_problem(key)
        if msg:
            self.add(f"{where}.{key}", msg)
            return False
        return True

    def value(self, where: str, value: Any, allow_relative: bool) -> Any:
        """A literal value or a :class:`_Rel` (one scalar relative form)."""
        if _is_relative(value):
            form, factor = next(iter(value.items()))
            if not allow_relative:
                self.add(where, f"'{form}' (a value relative to the base) is not allowed here", value)
                return value
            if not _number(factor):
                self.add(where, f"'{form}' needs a finite number", factor)
                return value
            return _Rel(form, float(factor))
        return value

    def raise_if_any(self) -> None:
        if self.problems:
            raise StudyError(f"{len(self.problems)} problem(s) in study", self.source, self.problems)


def _assignments(chk: _Checker, where: str, mapping: Any, allow_relative: bool) -> dict:
    """Validated, flattened ``key.path -> value`` assignments of ``overrides:`` or a case entry."""
    if isinstance(mapping, list):     # ["key=value", ...] as on the command line
        items = {}
        for i, s in enumerate(mapping):
            try:
                k, v = parse_set_option(s) if isinstance(s, str) else (None, None)
            except ConfigError as exc:
                chk.add(f"{where}[{i}]", str(exc), s)
                continue
            if k is None:
                chk.add(f"{where}[{i}]", "expected 'key.path=value'", s)
                continue
            items[k] = v
        mapping = items
    if not isinstance(mapping, dict):
        chk.add(where, "expected a mapping of key paths to values", mapping)
        return {}
    flat: dict = {}
    for k, v in mapping.items():
        if not isinstance(k, str):
            chk.add(where, f"key {k!r} must be a string key path")
            continue
        _flatten(k, v, flat)
    out = {}
    for k, v in flat.items():
        if chk.key(where, k):
            out[k] = chk.value(f"{where}.{k}", v, allow_relative)
    return out


def _axis_values(chk: _Checker, where: str, values: Any) -> list | None:
    """The values of one grid or zip axis: a non-empty list, or ``{scale: [...]}`` / ``{offset: [...]}``."""
    if _is_relative(values):
        form, factors = next(iter(values.items()))
        if not isinstance(factors, list) or not factors:
            chk.add(where, f"'{form}' needs a non-empty list of numbers", factors)
            return None
        bad = [f for f in factors if not _number(f)]
        if bad:
            chk.add(where, f"'{form}' values must be finite numbers", bad)
            return None
        return [_Rel(form, float(f)) for f in factors]
    if not isinstance(values, list) or not values:
        chk.add(where, "expected a non-empty list of values, or {scale: [...]} / {offset: [...]} "
                       "relative to the base value", values)
        return None
    return [chk.value(f"{where}[{i}]", v, allow_relative=True) for i, v in enumerate(values)]


def _axes(chk: _Checker, where: str, mapping: Any) -> dict:
    if not isinstance(mapping, dict) or not mapping:
        chk.add(where, "expected a non-empty mapping of key paths to lists of values", mapping)
        return {}
    out = {}
    for k, vals in mapping.items():
        if chk.key(where, k):
            v = _axis_values(chk, f"{where}.{k}", vals)
            if v is not None:
                out[k] = v
    return out


def _find_base(base: str, base_dir: Path | None, kind: str | None) -> Path:
    """The file of a base: a path (relative to ``base_dir``) or a shipped name of ``kind`` (any kind if None)."""
    p = Path(base)
    if base_dir is not None and not p.is_absolute() and (base_dir / p).is_file():
        return (base_dir / p).resolve()
    errors = []
    for name in [kind] if kind is not None else list(BASE_KINDS):
        try:
            return BASE_KINDS[name].resolve(base)
        except ConfigError as exc:
            errors.append(str(exc))
    raise ConfigError("; ".join(errors))


def _study_kind(chk: _Checker, kind: Any) -> str | None:
    """The study's ``kind`` key (None if absent: the base file decides)."""
    if kind is None or kind in BASE_KINDS:
        return kind
    chk.add("kind", "unknown kind of base; " + _closest(str(kind), BASE_KINDS), kind)
    return None


def _resolve_base(chk: _Checker, where: str, base: Any, base_dir: Path | None,
                  kind: str | None = None) -> tuple[Path | None, str | None]:
    """(file, kind) of a base; the kind is ``kind`` if given (checked against the file), else the file's."""
    what = " or ".join(f"a {k.what}" for k in BASE_KINDS.values()) if kind is None else f"a {BASE_KINDS[kind].what}"
    if not isinstance(base, str) or not base:
        chk.add(where, f"expected a shipped name or a path to {what}", base)
        return None, None
    try:
        path = _find_base(base, base_dir, kind)
    except ConfigError as exc:
        chk.add(where, str(exc), base)
        return None, None
    found = document_kind(path)
    if kind is not None and found is not None and found != kind:
        chk.add(where, f"'{path.name}' is a {BASE_KINDS[found].what}, but the study says kind: {kind}", base)
        return None, None
    return path, kind or found or DEFAULT_KIND


@dataclasses.dataclass
class StudyCase:
    """One case of a study.

    Attributes
    ----------
    label : str
        Readable name from the varied values, e.g. ``d_lc_m=0.01, frequency_hz=5``.
    config_sha256 : str
        Hash of the resolved configuration (its ``sha256()``: case or train config).
    folder : str
        Folder of the case relative to the study folder, ``cases/<hash[:12]>_<label>``.
    params : dict
        Value of every varied key path in this case (resolved), plus ``<key>.scale`` /
        ``<key>.offset`` for values given relative to the base, and ``name`` / ``base``
        when the study has named cases or several bases.
    overrides : dict
        All key path assignments applied to the base (the study's overrides and the variation).
    base : str
        The base configuration file.
    kind : str
        Its kind (``case`` or ``train``, :data:`~.kinds.BASE_KINDS`).
    """

    label: str
    config_sha256: str
    folder: str
    params: dict
    overrides: dict
    base: str
    config: Any = dataclasses.field(default=None, repr=False, compare=False)
    kind: str = DEFAULT_KIND

    def to_json(self) -> dict:
        return {"label": self.label, "config_sha256": self.config_sha256, "folder": self.folder,
                "params": self.params, "overrides": self.overrides, "base": self.base, "kind": self.kind}

    @classmethod
    def from_json(cls, d: Mapping) -> "StudyCase":
        return cls(d["label"], d["config_sha256"], d["folder"], dict(d.get("params", {})),
                   dict(d.get("overrides", {})), d.get("base", ""), kind=d.get("kind", DEFAULT_KIND))


@dataclasses.dataclass
class Study:
    """A validated study: a base, common overrides and variations (see the module docstring).

    ``kind`` is the kind of its base (a key of :data:`~.kinds.BASE_KINDS`: ``case`` or ``train``).
    """

    name: str
    source: str
    base: Path
    overrides: dict
    grid: dict
    zips: list
    entries: list
    description: str = ""
    document: dict = dataclasses.field(default_factory=dict, repr=False)
    kind: str = DEFAULT_KIND

    def varied_keys(self) -> list[str]:
        """Key paths varied by the study (cases, grid, zip), in order of appearance."""
        keys: list[str] = []
        for e in self.entries:
            keys += [k for k in e.assignments if k not in keys]
        keys += [k for k in self.grid if k not in keys]
        for z in self.zips:
            keys += [k for k in z if k not in keys]
        return keys

    def expand(self) -> list[StudyCase]:
        """All cases, each validated and hashed; raises :class:`StudyError` listing every invalid case."""
        from .expand import expand_study

        return expand_study(self)

    def __len__(self) -> int:
        n = max(1, len(self.entries))
        for vals in self.grid.values():
            n *= len(vals)
        for z in self.zips:
            n *= len(next(iter(z.values())))
        return n


def _unknown_keys(chk: _Checker, data: Mapping) -> None:
    """Report every top-level key that is not a study key."""
    for k in data:
        if k not in STUDY_KEYS:
            chk.add(str(k), "unknown study key; " + _closest(str(k), STUDY_KEYS))


def _study_base(chk: _Checker, data: Mapping, bdir: Path) -> tuple[Path | None, str]:
    """(file, kind) of the study's base; the kind is the ``kind`` key, else the base file's, else the default."""
    kind = _study_kind(chk, data.get("kind"))
    base = None
    if "base" not in data:
        chk.add("base", "required key is missing (a shipped name or a path to a case or train file)")
    else:
        base, found = _resolve_base(chk, "base", data["base"], bdir, kind)
        kind = kind or found
    return base, kind or DEFAULT_KIND


def _study_name(chk: _Checker, data: Mapping, source: str) -> Any:
    """The ``name`` key, by default the stem of the study file (``study`` for a mapping)."""
    name = data.get("name") or (Path(source).stem if not source.startswith("<") else "study")
    if not isinstance(name, str) or not re.fullmatch(r"[A-Za-z0-9_.+-]+", name):
        chk.add("name", "study name must be a non-empty string of letters, digits and _ . + -", name)
    return name


def _study_description(chk: _Checker, data: Mapping) -> Any:
    desc = data.get("description", "")
    if not isinstance(desc, str):
        chk.add("description", "expected a string", desc)
    return desc


def _common_overrides(chk: _Checker, data: Mapping,
                      overrides: Sequence[str] | Mapping[str, Any] | None) -> dict:
    """The ``overrides:`` of the study updated by the command line's ``--set`` assignments."""
    common = _assignments(chk, "overrides", data.get("overrides") or {}, allow_relative=False)
    if overrides:
        common.update(_assignments(chk, "--set", overrides if not isinstance(overrides, Mapping) else dict(overrides),
                                   allow_relative=False))
    return common


def _zip_groups(chk: _Checker, spec: Any) -> list:
    """The groups of ``zip:`` (one mapping, or a list of them), each with lists of equal length."""
    zips: list = []
    groups = spec if isinstance(spec, list) else [spec]
    for gi, g in enumerate(groups):
        where = "zip" if not isinstance(spec, list) else f"zip[{gi}]"
        axes = _axes(chk, where, g)
        lengths = {k: len(v) for k, v in axes.items()}
        if len(set(lengths.values())) > 1:
            chk.add(where, f"zip lists have unequal lengths: {lengths}; every list of a zip group pairs "
                           "one value per case")
        elif axes:
            zips.append(axes)
    return zips


def _case_entry(chk: _Checker, where: str, e: Any, bdir: Path, kind: str) -> _Entry | None:
    """One entry of ``cases:``: its optional name and base, and its assignments (None if not a mapping)."""
    if not isinstance(e, dict):
        chk.add(where, "expected a mapping (key path -> value, optional name and base)", e)
        return None
    e = dict(e)
    ename = e.pop("name", None)
    if ename is not None and (not isinstance(ename, (str, int, float)) or isinstance(ename, bool)):
        chk.add(f"{where}.name", "expected a string", ename)
    ebase = e.pop("base", None)
    ebase_path = _resolve_base(chk, f"{where}.base", ebase, bdir, kind)[0] if ebase is not None else None
    return _Entry(None if ename is None else str(ename),
                  str(ebase_path) if ebase_path else None,
                  _assignments(chk, where, e, allow_relative=True))


def _case_entries(chk: _Checker, cases: Any, bdir: Path, kind: str) -> list:
    """The entries of ``cases:`` (a non-empty list of mappings)."""
    if not isinstance(cases, list) or not cases:
        chk.add("cases", "expected a non-empty list of mappings (key path -> value, optional name and base)", cases)
        return []
    entries = [_case_entry(chk, f"cases[{i}]", e, bdir, kind) for i, e in enumerate(cases)]
    return [e for e in entries if e is not None]


def _check_overlaps(chk: _Checker, grid: dict, zips: list, entries: list) -> None:
    """One key must not be varied by two variation kinds (the product would repeat cases)."""
    seen: dict = {}
    for variation, keys in [("grid", list(grid))] + [(f"zip group {i}", list(z)) for i, z in enumerate(zips)]:
        for k in keys:
            if k in seen:
                chk.add(k, f"varied both in {seen[k]} and in {variation}")
            seen[k] = variation
    for i, e in enumerate(entries):
        for k in e.assignments:
            if k in seen:
                chk.add(f"cases[{i}].{k}", f"also varied in {seen[k]}; the product would repeat cases")


def _check_case_names(chk: _Checker, entries: list) -> None:
    names = [e.name for e in entries if e.name is not None]
    dup = sorted({n for n in names if names.count(n) > 1})
    if dup:
        chk.add("cases", f"case names must be unique: {dup}")


def study_from_dict(data: Mapping[str, Any], source: str = "<dict>", base_dir: str | Path | None = None,
                    overrides: Sequence[str] | Mapping[str, Any] | None = None) -> Study:
    """Validate a study given as a mapping (relative ``base`` paths against ``base_dir``, default cwd).

    Examples
    --------
    >>> s = study_from_dict({"base": "freight_conventional",
    ...                      "grid": {"excitation.frequency_hz": [0.5, 5.0]},
    ...                      "zip": {"slacks.d_lc_m": [0.0, 0.01], "slacks.d_rc_m": [0.0, 0.01]}})
    >>> len(s)
    4
    """
    chk = _Checker(source)
    if not isinstance(data, Mapping):
        raise StudyError(f"a study must be a mapping of keys to values, got {type(data).__name__}", source)
    data = copy.deepcopy(dict(data))
    _unknown_keys(chk, data)
    bdir = Path(base_dir) if base_dir is not None else Path.cwd()
    base, kind = _study_base(chk, data, bdir)
    chk.kind = kind
    name = _study_name(chk, data, source)
    desc = _study_description(chk, data)
    common = _common_overrides(chk, data, overrides)
    grid = _axes(chk, "grid", data["grid"]) if "grid" in data else {}
    zips = _zip_groups(chk, data["zip"]) if "zip" in data else []
    entries = _case_entries(chk, data["cases"], bdir, kind) if "cases" in data else []
    _check_overlaps(chk, grid, zips, entries)
    _check_case_names(chk, entries)
    chk.raise_if_any()
    return Study(name, source, base, common, grid, zips, entries, desc, data, kind)

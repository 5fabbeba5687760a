"""The base of case and train configurations, and the one pipeline that reads them.

A :class:`Document` is a pydantic model validated from a YAML document: ``extends`` resolved
(next to the file, then among the shipped files of its kind), ``--set key.path=value`` overrides
applied, booleans refused where numbers are expected, pydantic errors turned into problems that
name the file that set each value, then the document's own checks (:meth:`Document.problems`).
It remembers where it came from (:attr:`~Document.source_file`), the resolved document
(:attr:`~Document.raw`) and which file set each value (:attr:`~Document.provenance`).
"""
from __future__ import annotations

import copy
import hashlib
import json
from pathlib import Path
from typing import Any, ClassVar, Mapping, Sequence

from pydantic import BaseModel, ConfigDict, PrivateAttr, ValidationError

from ..errors import ConfigError, Problem
from .paths import configs_dir, resolve, shipped_dir
from .provenance import apply_overrides, resolve_document, with_source
from .validation import bool_problems, format_validation_error
from .yaml_io import check_keys, parse_yaml, read_yaml

__all__ = ["Strict", "Document", "name_problem"]

Overrides = Sequence[str] | Mapping[str, Any] | None


class Strict(BaseModel):
    """Base of every schema section: unknown keys are errors, NaN/inf are rejected, defaults are validated."""

    model_config = ConfigDict(extra="forbid", allow_inf_nan=False, validate_default=True)


class Document(Strict):
    """A configuration read from a YAML document (see the module docstring).

    Subclasses set :attr:`kind` (a key of :data:`~exudyn_coupler.documents.paths.SHIPPED`: where its
    shipped files are) and :attr:`label` (how messages call the document), and may add
    :meth:`problems`, the checks that need more than the schema.
    """

    kind: ClassVar[str] = "case"
    label: ClassVar[str] = "configuration"

    _source_file: str = PrivateAttr(default="<dict>")
    _raw: dict = PrivateAttr(default_factory=dict)
    _provenance: dict = PrivateAttr(default_factory=dict)

    # -- where it came from ----------------------------------------------------------------------
    @property
    def source_file(self) -> str:
        """The file the document was read from (``<dict>``, ``<string>`` for documents given in code)."""
        return self._source_file

    @property
    def raw(self) -> dict:
        """The resolved (merged, overridden) document this configuration was validated from."""
        return copy.deepcopy(self._raw)

    @property
    def provenance(self) -> dict:
        """Key path -> the file (or ``--set``) that set it."""
        return dict(self._provenance)

    def sha256(self) -> str:
        """Hash of the resolved configuration (canonical JSON of the validated model)."""
        text = json.dumps(self.model_dump(mode="json"), sort_keys=True, separators=(",", ":"))
        return hashlib.sha256(text.encode()).hexdigest()

    def located(self, problem: Problem) -> Problem:
        """``problem`` with the file that set its key path (``[set in FILE]``), where that is not this file."""
        return with_source(problem, self._provenance, self._source_file)

    def problems(self) -> list[Problem]:
        """Checks that need more than the schema (cross references, laws, files); none by default."""
        return []

    # -- reading ---------------------------------------------------------------------------------
    @classmethod
    def search_dirs(cls) -> list[Path]:
        """Folders where an ``extends`` that is not next to the file is looked up."""
        own = shipped_dir(cls.kind)
        return [own] if own == configs_dir() else [own, configs_dir()]

    @classmethod
    def from_dict(cls, data: Mapping[str, Any], source: str = "<dict>", base_dir: Path | str | None = None,
                  overrides: Overrides = None, overrides_from: str | Mapping[str, str] = "--set"):
        """Validate a document given as a mapping (``extends`` resolved relative to ``base_dir``).

        ``overrides_from`` names what set the overrides in messages (``--set``; a study; a train's
        ``case_overrides``), or that by override key.

        Raises
        ------
        ConfigError
            Naming the file that set the value, the key path and the value.
        """
        if not isinstance(data, Mapping):
            raise ConfigError(f"the {cls.label} must be a mapping, got {type(data).__name__}", source)
        data = dict(data)
        check_keys(data, "", source)
        prov: dict = {}
        base = Path(base_dir) if base_dir is not None else None
        try:
            merged = resolve_document(data, source, base, (source,), prov, cls.search_dirs())
        except RecursionError:
            raise ConfigError(f"{cls.label} nested too deeply", source) from None
        return cls._validated(apply_overrides(merged, overrides, prov, overrides_from), prov, source)

    @classmethod
    def _validated(cls, merged: dict, prov: dict, source: str):
        """The document of a resolved mapping: booleans, the schema, then :meth:`problems`."""
        bools: list[Problem] = []
        bool_problems(cls, merged, "", bools)
        if bools:
            raise ConfigError(f"{len(bools)} problem(s) in {cls.label}", source,
                              [with_source(p, prov, source) for p in bools])
        try:
            doc = cls.model_validate(merged)
        except ValidationError as exc:
            raise format_validation_error(cls, exc, prov, source, cls.label) from None
        except RecursionError:
            raise ConfigError(f"{cls.label} nested too deeply", source) from None
        doc._source_file, doc._raw, doc._provenance = source, merged, prov
        problems = doc.problems()
        if problems:
            raise ConfigError(f"{len(problems)} problem(s) in {cls.label}", source, problems)
        return doc

    def with_overrides(self, overrides: Overrides, overrides_from: str | Mapping[str, str] = "--set"):
        """This document with more overrides applied on top (validated again; the record of which file set
        each value is kept). No overrides: the document itself."""
        if not overrides:
            return self
        prov = dict(self._provenance)
        return type(self)._validated(apply_overrides(self._raw, overrides, prov, overrides_from), prov,
                                     self._source_file)

    @classmethod
    def from_text(cls, text: str, source: str = "<string>", base_dir: Path | str | None = None,
                  overrides: Overrides = None):
        """Validate a document given as YAML text."""
        if not isinstance(text, str):
            raise ConfigError(f"expected YAML text, got {type(text).__name__}", source)
        return cls.from_dict(parse_yaml(text, source), source, base_dir, overrides)

    @classmethod
    def load(cls, name_or_path: str | Path, overrides: Overrides = None,
             overrides_from: str | Mapping[str, str] = "--set"):
        """Read, compose and validate a file, or the shipped file of that name (:func:`~.paths.resolve`)."""
        path = resolve(cls.kind, name_or_path)
        return cls.from_dict(read_yaml(path), str(path), path.parent, overrides, overrides_from)


def name_problem(name: str) -> str | None:
    """Why a case or train name cannot be used in file names and messages (None if it can)."""
    bad = sorted(set(name) & set('/\\:*?"<>|'))
    if bad:
        return f"the name must be usable as a file name; remove {bad}"
    if not name.isprintable():
        return "the name must be printable text (no NUL, tab, newline or other control characters)"
    if name.strip() in ("", ".", ".."):
        return "the name must be more than blanks or dots"
    return None

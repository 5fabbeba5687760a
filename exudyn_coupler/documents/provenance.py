"""Composition of case files and the record of which file set each value.

``extends`` chains are deep-merged in order (the extending file last), ``--set key.path=value``
overrides come on top; ``prov`` maps every key path to the file (or ``--set``) that set it, so
error messages can name it.
"""
from __future__ import annotations

import copy
import re
from pathlib import Path
from typing import Any, Mapping, Sequence

import yaml

from ..errors import ConfigError, Problem
from .yaml_io import read_yaml, yaml_error_text, yaml_load


def deep_merge(base: dict, top: dict, prov: dict | None, top_source: str, prefix: str = "") -> dict:
    """Merge ``top`` into a copy of ``base``; dicts merge recursively, everything else is replaced.

    Records ``top_source`` as the origin of every value of ``top`` in ``prov``; ``prov=None`` records
    nothing (a resolved extended document, whose values were recorded with their own files).
    """
    out = dict(base)
    for k, v in top.items():
        path = f"{prefix}.{k}" if prefix else k
        if isinstance(v, dict) and isinstance(out.get(k), dict):
            out[k] = deep_merge(out[k], v, prov, top_source, path)
        else:
            out[k] = copy.deepcopy(v)
            if prov is not None:
                record_source(prov, v, path, top_source)
    return out


def record_source(prov: dict, v: Any, path: str, source: str) -> None:
    """Record that ``source`` set the value at ``path`` (replacing what was recorded below it)."""
    for pk in [p for p in prov if p == path or p.startswith(path + ".")]:
        del prov[pk]
    set_source(prov, v, path, source)


def set_source(prov: dict, v: Any, path: str, source: str) -> None:
    if isinstance(v, dict) and v:
        for k, sub in v.items():
            set_source(prov, sub, f"{path}.{k}", source)
    else:
        prov[path] = source


def resolve_document(data: dict, source: str, base_dir: Path | None, chain: tuple[str, ...], prov: dict,
                     search: Sequence[Path] = ()) -> dict:
    """Resolve ``extends`` recursively and return the merged document (without ``extends``).

    An extended file is looked up next to the extending one, then in the folders ``search`` (the
    shipped files of the document's kind).
    """
    data = dict(data)
    ext = data.pop("extends", None)
    merged: dict = {}
    if ext is not None:
        items = [ext] if isinstance(ext, str) else ext
        if not isinstance(items, list) or not all(isinstance(i, str) for i in items):
            raise ConfigError("extends must be a file name or a list of file names", source,
                              [Problem("extends", "expected str or list of str", ext)])
        for item in items:
            cand = [(base_dir / item) if base_dir else Path(item), *(d / item for d in search)]
            path = next((c for c in cand if c.is_file()), None)
            if path is None:
                where = " or ".join(str(d) for d in search)
                raise ConfigError("extended file not found", source,
                                  [Problem("extends", f"no file '{item}' next to {source}"
                                           + (f" or in {where}" if where else ""), item)])
            path = path.resolve()
            if str(path) in chain:
                raise ConfigError("extends forms a cycle: " + " -> ".join(chain + (str(path),)), source)
            sub = resolve_document(read_yaml(path), str(path), path.parent, chain + (str(path),), prov, search)
            # the recursion recorded each value of ``sub`` with the file that set it (nested extends)
            merged = deep_merge(merged, sub, None, str(path))
    return deep_merge(merged, data, prov, source)


def parse_set_option(item: str) -> tuple[str, Any]:
    """Parse one ``key.path=value`` override; the value is read as a YAML scalar/flow value."""
    if "=" not in item:
        raise ConfigError(f"override '{_shown(item)}' must look like key.path=value")
    key, text = item.split("=", 1)
    key = key.strip()
    if not key or any(not part for part in key.split(".")):
        raise ConfigError(f"override '{_shown(item)}': empty key path")
    try:
        value = yaml_load(text) if text.strip() != "" else ""
    except yaml.YAMLError as exc:
        raise ConfigError(f"override '{_shown(item)}': the value is not valid YAML ({yaml_error_text(exc)})") from None
    except (ValueError, TypeError, RecursionError) as exc:      # an alias bomb, a recursive alias
        raise ConfigError(f"override '{_shown(key)}=...': the value is not a usable YAML value: {exc}") from None
    return key, value


def _shown(item: str, limit: int = 80) -> str:
    """An override as a message shows it: printable, at most ``limit`` characters."""
    text = item.encode("unicode_escape").decode("ascii") if not item.isprintable() else item
    return text if len(text) <= limit else text[:limit - 3] + "..."


def key_parts(key: str) -> list[str]:
    """The parts of a key path; a list index may be written ``consist.1.count`` or ``consist[1].count``."""
    return re.sub(r"\[(\d+)\]", r".\1", key).split(".")


def apply_overrides(data: dict, overrides: Sequence[str] | Mapping[str, Any] | None, prov: dict,
                    source: str | Mapping[str, str] = "--set") -> dict:
    """Set dotted key paths in a copy of ``data``; creates intermediate mappings as needed.

    A part that is a number indexes a list (``consist.1.count``: the count of the second consist entry).
    ``source`` is what set the values (``--set``, a study, a train's ``case_overrides``), or that by key
    (keys it lacks: ``--set``): the provenance names it, so an error points at it.
    """
    if not overrides:
        return data
    items = overrides.items() if isinstance(overrides, Mapping) else [parse_set_option(o) for o in overrides]
    data = copy.deepcopy(data)
    for key, value in items:
        src = source.get(key, "--set") if isinstance(source, Mapping) else source
        parts = key_parts(key)
        node: Any = data
        for i, part in enumerate(parts[:-1]):
            rest = ".".join(parts[i:])
            if isinstance(node, dict) and rest in node:
                # a mapping keyed by key paths (a train's case_overrides): the rest of the path is one of its keys
                parts = parts[:i] + [rest]
                break
            node = _descend(node, part, parts[:i + 1], key, src)
        _assign(node, parts, value, key, src)
        record_source(prov, value, ".".join(parts), src)
    return data


def _index(node: list, part: str, parts: list[str], key: str, source: str) -> int:
    if not part.isdigit() or int(part) >= len(node):
        where = ".".join(parts[:-1])
        raise ConfigError(f"override '{key}': '{where}' is a list of {len(node)} entries, so the part after it is "
                          f"an index 0..{len(node) - 1}", source, [Problem(".".join(parts), "no such list entry", part)])
    return int(part)


def _descend(node: Any, part: str, parts: list[str], key: str, source: str) -> Any:
    if isinstance(node, list):
        nxt = node[_index(node, part, parts, key, source)]
    else:
        nxt = node.get(part)
        if nxt is None:
            nxt = node[part] = {}
    if not isinstance(nxt, (dict, list)):
        raise ConfigError(f"override '{key}': '{'.'.join(parts)}' is a value, not a mapping", source,
                          [Problem(".".join(parts), "cannot descend into a value", nxt)])
    return nxt


def _assign(node: Any, parts: list[str], value: Any, key: str, source: str) -> None:
    if isinstance(node, list):
        node[_index(node, parts[-1], parts, key, source)] = value
    else:
        node[parts[-1]] = value


def provenance_for(path: str, prov: dict, default: str) -> str:
    if path in prov:
        return prov[path]
    # the closest recorded ancestor or descendant
    parts = path.split(".")
    for i in range(len(parts) - 1, 0, -1):
        anc = ".".join(parts[:i])
        if anc in prov:
            return prov[anc]
    for p, src in prov.items():
        if p.startswith(path + "."):
            return src
    return default


def fields_note(fields: Sequence[str], prov: dict, default: str) -> str:
    """`` [coupling: set in a.yaml; locking_spring.enabled: default]`` for a rule across ``fields``."""
    parts = []
    for f in fields:
        recorded = f in prov or any(p.startswith(f + ".") for p in prov)
        parts.append(f"{f}: {'set in ' + provenance_for(f, prov, default) if recorded else 'schema default'}")
    return " [" + "; ".join(parts) + "]"


def with_source(p: Problem, prov: dict, default: str) -> Problem:
    src = provenance_for(p.path.split("[")[0], prov, default)     # a list element: the file of the list
    return Problem(p.path, p.message + (f" [set in {src}]" if src != default else ""), p.value)

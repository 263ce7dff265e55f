"""The key tables of the file references (docs/missions.md, docs/vehicles.md,
docs/gains.md, docs/suites.md), generated from the pydantic models: one section per
mapping of a file, one row per key, with its type, unit, default, bounds, an example and
its description. Everything comes from the models: the description from
``Field(description=...)``, the unit from :func:`auvpf.config.field`, the type and the
bounds from the JSON Schema, the example from the shipped files (the first shipped
file that sets the key, read in the order of :func:`auvpf.shipped.shipped_files`), else
from the field's default."""

from __future__ import annotations

import json
import typing
from collections.abc import Iterator
from dataclasses import dataclass, field
from typing import Any

from pydantic import BaseModel
from pydantic_core import PydanticUndefined

from auvpf.config import unit_of
from auvpf.config.messages import _members

__all__ = ["Section", "sections", "key_table", "numeric_without_unit", "shipped_values", "render_sections"]

AXIS = "AXIS"
"""The placeholder of a mapping's key in a dotted path (``disturbance.axes.AXIS.bias``)."""

_TAGS = ("type", "law", "method", "model", "controller")
"""The keys that tell the members of a tagged union apart."""


@dataclass
class Section:
    """One mapping of a file: the model, the dotted paths where it appears (with the tag
    that selects it in a tagged union, if any), and the models it links to."""

    model: type[BaseModel]
    paths: list[str] = field(default_factory=list)
    tag: str = ""


def _is_model(tp: Any) -> bool:
    return isinstance(tp, type) and issubclass(tp, BaseModel)


def _tag_of(model: type[BaseModel]) -> str:
    """``type: helix``: the Literal field with one value that tells a union member apart."""
    for name in _TAGS:
        f = model.model_fields.get(name)
        if f is None:
            continue
        args = [a for m in _members(f.annotation) if typing.get_origin(m) is typing.Literal for a in typing.get_args(m)]
        if args:
            return f"{name}: " + " or ".join(str(a) for a in args)
    return ""


def _children(annotation: Any, prefix: str) -> Iterator[tuple[str, type[BaseModel]]]:
    """(dotted path, model) of the mappings a field of this annotation holds: a model, a
    list of models (``path[]``), a mapping of models (``path.AXIS``)."""
    for m in _members(annotation):
        origin = typing.get_origin(m)
        if _is_model(m):
            yield prefix, m
        elif origin in (list, tuple):
            yield from _children(typing.get_args(m)[0], prefix + "[]")
        elif origin is dict:
            yield from _children(typing.get_args(m)[1], f"{prefix}.{AXIS}")


def sections(root: type[BaseModel], stop: tuple[type[BaseModel], ...] = ()) -> list[Section]:
    """Every mapping below ``root`` in the order a reader meets them (depth first), each
    model once with every path it appears at; a member of a tagged union carries its tag
    (``type: helix``). The models of ``stop`` (a mission's vehicle and gains, which have
    pages of their own) are not entered."""
    found: dict[type[BaseModel], Section] = {}

    def walk(model: type[BaseModel], path: str, tagged: bool) -> None:
        if model in found:
            if path not in found[model].paths:
                found[model].paths.append(path)
            return
        found[model] = Section(model, [path], _tag_of(model) if tagged else "")
        for name, info in model.model_fields.items():
            kids = [(sub, c) for sub, c in _children(info.annotation, f"{path}.{name}".lstrip(".")) if c not in stop]
            for sub, child in kids:
                walk(child, sub, len(kids) > 1)

    walk(root, "", False)
    return list(found.values())


# --------------------------------------------------------------------------- the cells
def _resolve(prop: dict, defs: dict) -> dict:
    ref = prop.get("$ref")
    return defs[ref.split("/")[-1]] if ref else prop


def _type_text(prop: dict, defs: dict) -> str:
    """The type of a JSON Schema property in a YAML reader's words."""
    if "anyOf" in prop or "oneOf" in prop:
        options = [o for o in prop.get("anyOf", prop.get("oneOf")) if o.get("type") != "null"]
        return " or ".join(dict.fromkeys(_type_text(o, defs) for o in options))
    if "const" in prop:
        return f"`{prop['const']}`"
    if "enum" in prop:
        return "one of " + ", ".join(f"`{v}`" for v in prop["enum"])
    if "$ref" in prop:
        return "mapping"
    typ = prop.get("type")
    if typ == "array":
        items = prop.get("items", {})
        n, most = prop.get("minItems"), prop.get("maxItems")
        each = _type_text(items, defs)
        plural = each if each == "mapping" or each.startswith("list") else each
        if n is not None and n == most:
            return f"list of {n} {_plural(plural)}"
        if n:
            return f"list of at least {n} {_plural(plural)}"
        return f"list of {_plural(plural)}"
    if typ == "object":
        values = prop.get("additionalProperties")
        keys = prop.get("propertyNames", {})
        inner = _type_text(values, defs) if isinstance(values, dict) and values else "anything"
        named = " or ".join(f"`{v}`" for v in keys.get("enum", [])) if keys.get("enum") else "name"
        return f"mapping of {named} to {inner}"
    return {"number": "number", "integer": "integer", "string": "text", "boolean": "true or false"}.get(typ, "any")


def _plural(text: str) -> str:
    if text.startswith("list"):
        return text.replace("list", "lists", 1)
    return {"number": "numbers", "integer": "integers", "text": "texts", "mapping": "mappings"}.get(text, text)


_RELATIONS = (("exclusiveMinimum", ">"), ("minimum", ">="), ("exclusiveMaximum", "<"), ("maximum", "<="))


def _num(x: float) -> str:
    return f"{x:.6g}" if isinstance(x, float) else str(x)


def _bounds_text(prop: dict, defs: dict, each: bool = False) -> str:
    """The bounds of a property: ``> 0``, ``>= 0, < 1``, ``each > 0``, a pattern, a length."""
    if "anyOf" in prop:
        return "; ".join(dict.fromkeys(b for o in prop["anyOf"] if (b := _bounds_text(o, defs, each))))
    parts = [f"{op} {_num(prop[k])}" for k, op in _RELATIONS if k in prop]
    if "maxLength" in prop:
        parts.append(f"at most {prop['maxLength']} characters")
    if "pattern" in prop:
        parts.append(f"pattern `{prop['pattern']}`")
    text = ", ".join(parts)
    if text and each:
        text = "each " + text
    if prop.get("type") == "array":
        inner = _bounds_text(prop.get("items", {}), defs, each=True)
        text = "; ".join(t for t in (text, inner) if t)
    return text


def _value_text(value: Any) -> str:
    """A value as YAML flow text, in backticks."""
    if isinstance(value, BaseModel):
        value = value.model_dump(mode="json", exclude_none=True)
    text = json.dumps(value, ensure_ascii=False)
    if isinstance(value, str):
        text = value if value and not value[0].isdigit() else text
    elif isinstance(value, dict):
        text = "{" + ", ".join(f"{k}: {_value_text(v).strip('`')}" for k, v in value.items()) + "}"
    text = text.replace("|", "\\|")
    return f"`{text}`"


def _example_text(value: Any, most: int = 48) -> str:
    """An example value, short: none for a mapping (its section shows its keys); a long
    list by its first entry."""
    if value is None or isinstance(value, dict) or (isinstance(value, list) and value and isinstance(value[0], dict)):
        return ""
    text = _value_text(value)
    if len(text) > most and isinstance(value, list) and value:
        text = _value_text(value[:1])[:-2] + ", ...]`"
    return text if len(text) <= most + 12 else ""


def _default_text(info: Any) -> str:
    if info.default_factory is not None:
        return _value_text(info.default_factory())
    if info.default is PydanticUndefined:
        return "required"
    if info.default is None:
        return "absent"
    return _value_text(info.default)


def _cell(text: str) -> str:
    return " ".join(str(text).split()).replace("|", "\\|")


def key_table(section: Section, defs: dict, examples: dict[str, Any], links: dict[str, str] | None = None) -> str:
    """The Markdown table of one section's keys."""
    model = section.model
    schema = model.model_json_schema()
    props = schema.get("properties", {})
    defs = {**defs, **schema.get("$defs", {})}
    rows = ["| key | type | unit | default | bounds | example | description |", "|---|---|---|---|---|---|---|"]
    for name, info in model.model_fields.items():
        prop = props.get(name, {})
        typ = (links or {}).get(name) or _type_text(prop, defs)
        unit = unit_of(info) or ""
        example = next((examples[k] for k in _example_keys(section, name) if k in examples), None)
        shown = _example_text(example)
        desc = info.description or ""
        rows.append(
            f"| `{name}` | {_cell(typ)} | {_cell(unit)} | {_cell(_default_text(info))} | "
            f"{_cell(_bounds_text(prop, defs))} | {_cell(shown)} | {_cell(desc)} |"
        )
    return "\n".join(rows)


def _example_keys(section: Section, name: str) -> Iterator[str]:
    """The keys of :func:`shipped_values` that give an example of ``name`` in ``section``:
    for a member of a tagged union, only those of mappings with its tag (or without the
    tag key, when the tag is the default)."""
    if not section.tag:
        for p in section.paths:
            yield f"{p}.{name}".lstrip(".")
        return
    key, _, values = section.tag.partition(": ")
    info = section.model.model_fields[key]
    tags = values.split(" or ") + ([""] if info.default is not PydanticUndefined else [])
    for p in section.paths:
        for t in tags:
            yield f"{p}@{t}.{name}".lstrip(".")


def _title(section: Section) -> str:
    paths = ", ".join(f"`{p}`" for p in section.paths)
    tag = f" ({section.tag})" if section.tag else ""
    return f"{paths}{tag}"


def render_sections(root: type[BaseModel], examples: dict[str, Any], level: int = 2,
                    stop: tuple[type[BaseModel], ...] = (), links: dict[str, str] | None = None,
                    root_title: str = "Top level") -> str:  # fmt: skip
    """Every section below ``root``: a heading (the paths, the model's name and its tag),
    the model's docstring and its key table. ``links``: the type text of the keys (by
    name) whose values are described on another page (a mission's vehicle and gains)."""
    out = []
    defs = root.model_json_schema().get("$defs", {})
    for sec in sections(root, stop):
        doc = " ".join((sec.model.__doc__ or "").split())
        if sec.model.__doc__ and sec.model.__doc__.strip().startswith(("A base", "Usage docs")):
            doc = ""  # pydantic's own docstring
        title = _title(sec) if sec.paths != [""] else root_title
        out.append(f"{'#' * level} {title}\n\n{doc}".rstrip() + "\n")
        out.append(key_table(sec, defs, examples, links) + "\n")
    return "\n".join(out)


# --------------------------------------------------------------------------- checks and examples
def numeric_without_unit(root: type[BaseModel]) -> list[str]:
    """The dotted paths of the keys below ``root`` that hold a number (an int or a float,
    or a list or mapping of them) and have no unit (:func:`auvpf.config.field`)."""
    missing = []
    for sec in sections(root):
        for name, info in sec.model.model_fields.items():
            if _holds_number(info.annotation) and not unit_of(info):
                missing.extend(f"{p}.{name}".lstrip(".") + f" ({sec.model.__name__})" for p in sec.paths[:1])
    return missing


def _holds_number(tp: Any) -> bool:
    for m in _members(tp):
        if m in (int, float) and m is not bool:
            return True
        origin = typing.get_origin(m)
        if origin in (list, tuple) and any(_holds_number(a) for a in typing.get_args(m)):
            return True
        if origin is dict and _holds_number(typing.get_args(m)[1]):
            return True
    return False


def shipped_values(folder: str) -> dict[str, Any]:
    """The first value of every dotted key path in the shipped YAML files of ``folder``
    (``missions``, ``configs/vehicles``, ``configs/gains``, ``suites``): a mapping's keys
    below an ``axes``-like mapping of models become :data:`AXIS`, list entries ``[]``."""
    from auvpf import shipped
    from auvpf.config import read_yaml

    out: dict[str, Any] = {}
    for rel in shipped.shipped_files():
        if rel.startswith(folder + "/"):
            _collect(read_yaml(shipped.data_root() / rel, "shipped"), "", out)
    return out


_MAPS = {"axes", "gains_for", "overrides"}
"""Keys whose mapping's keys are names (an axis, a controller), shown as AXIS in paths."""


def _collect(node: Any, path: str, out: dict[str, Any], tagged: bool = True) -> None:
    if path:
        out.setdefault(path, _plain(node))
    if isinstance(node, dict) and tagged:  # the same under the path qualified by its tag
        tag = next((str(node[k]) for k in _TAGS if k in node and isinstance(node[k], str)), "")
        _collect(node, f"{path}@{tag}", out, tagged=False)
    if isinstance(node, dict):
        last = path.rsplit(".", 1)[-1]
        for k, v in node.items():
            if last in _MAPS and last != "overrides":
                _collect(v, f"{path}.{AXIS}", out)
            else:
                _collect(v, f"{path}.{k}".lstrip("."), out)
    elif isinstance(node, list):
        for v in node[:1]:
            if isinstance(v, dict):
                _collect(v, path + "[]", out)


def _plain(node: Any) -> Any:
    if isinstance(node, dict):
        return {k: _plain(v) for k, v in node.items()}
    if isinstance(node, list):
        return [_plain(v) for v in node]
    return node

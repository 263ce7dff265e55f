"""Messages for bad input: pydantic's errors worded as ``FILE: field.path: what is wrong
(what was expected) (line N)``, every problem at once, with "did you mean" for close keys."""

from __future__ import annotations

import difflib
import types
import typing
from collections.abc import Callable
from pathlib import Path
from typing import Annotated, Any, Literal, Union

from pydantic import (
    BaseModel,
    ValidationError,
)

from auvpf.config.actuators import INPUTS
from auvpf.config.base import _MINIMUM_ONLY, DIMENSIONLESS, _show, unit_of
from auvpf.config.gains import CONTROLLER_KINDS
from auvpf.config.simulation import AdaptiveSimulation, Simulation
from auvpf.config.yamlfile import _display, _line_of

__all__ = ["known_keys", "close_key", "Where", "located", "format_errors", "FILE_PARTS"]

# --------------------------------------------------------------------------- messages
_MASS = "masses and inertias are positive, 13.3"


_WHY = {
    **{f"m{i}{i}": _MASS for i in range(1, 7)},
    "d11": "the proof needs d11 > 0, 13.70",
    "d22": "the proof needs d22 > 0, 13.88",
    "d33": "the proof needs d33 > 0, 13.88",
    **{f"d{i}{i}": "the proof needs D20 = diag(d44, d55, d66) > 0, 13.64" for i in (4, 5, 6)},
    "d_v3": "the proof needs d_v3 > 0, 13.87",
    "d_w3": "the proof needs d_w3 > 0, 13.87",
    "radius": "R > 0 keeps the helix regular, Assumption 13.1, 13.14",
}
"""Why a field must be positive, for the fields where the reason is the chapter's proof
or Assumption 13.1, keyed by field name (these names occur in one model only)."""


def _key_text(key: Any) -> str:
    """A key or list index as one part of a field path: plain keys as they are, any
    other key (with spaces, dots, control characters, or not text) quoted."""
    if isinstance(key, int) and not isinstance(key, bool):
        return str(key)
    if isinstance(key, str) and key and key.isprintable() and not any(c in key for c in " .:'\""):
        return key
    return repr(key) if isinstance(key, str) else _show(key)


def _bound(x: Any) -> str:
    x = float(x)
    return str(int(x)) if x.is_integer() and abs(x) < 1e15 else repr(x)


def _alternatives(expected: str) -> str:
    """pydantic's "'a', 'b' or 'c'" as "'a', 'b', 'c'"."""
    return expected.replace(" or ", ", ")


def _either(expected: str) -> str:
    """pydantic's "'a', 'b', 'c'" as "'a', 'b' or 'c'"."""
    head, sep, last = expected.rpartition(", ")
    return f"{head} or {last}" if sep else expected


_UNION_TAGS = {
    "path": ("type", "path type"),
    "gains": ("controller", "controller"),
    "speed": ("law", "speed law"),
    "simulation": ("method", "integration method"),
    "current": ("model", "current model"),
}
"""The tag key of each tagged union of a mission, and what its values are called."""


def _members(tp: Any) -> list[Any]:
    """The types a value of annotation ``tp`` may take: Annotated, Optional and unions unwrapped."""
    origin = typing.get_origin(tp)
    if origin is Annotated:
        return _members(typing.get_args(tp)[0])
    if origin is Union or origin is types.UnionType:
        return [m for a in typing.get_args(tp) for m in _members(a)]
    return [tp]


def _is_model(tp: Any) -> bool:
    return isinstance(tp, type) and issubclass(tp, BaseModel)


def _has_tag(model: type[BaseModel], tag: str) -> bool:
    """Whether a field of ``model`` is a Literal that admits ``tag`` (a union member's tag)."""
    for f in model.model_fields.values():
        for m in _members(f.annotation):
            if typing.get_origin(m) is Literal and tag in typing.get_args(m):
                return True
    return False


def known_keys(model: type[BaseModel], loc: tuple) -> list[str]:
    """The keys of the mapping at the raw pydantic location ``loc`` below ``model``
    (union tags and list indices included in ``loc``, as pydantic gives them)."""
    cands = [model]
    for part in loc:
        flat = [m for c in cands for m in _members(c)]
        if isinstance(part, int):
            cands = [a for m in flat if typing.get_origin(m) in (list, tuple) for a in typing.get_args(m)[:1]]
            continue
        models = [m for m in flat if _is_model(m)]
        with_field = [m.model_fields[part].annotation for m in models if part in m.model_fields]
        values = [typing.get_args(m)[1] for m in flat if typing.get_origin(m) is dict]  # a mapping's key
        if with_field or values:
            cands = with_field + values
        else:  # a union member's tag
            cands = [m for m in models if _has_tag(m, part)] or models
    keys: list[str] = []
    for m in (m for c in cands for m in _members(c)):
        if _is_model(m):
            keys.extend(k for k in m.model_fields if k not in keys)
    return keys


def unit_at(model: type[BaseModel], loc: tuple) -> str | None:
    """The unit (:func:`auvpf.config.base.field`) of the field at the raw pydantic location
    ``loc`` below ``model`` (the field itself, or the list or mapping that holds the value),
    or None."""
    cands: list[Any] = [model]
    info = None
    for part in loc:
        flat = [m for c in cands for m in _members(c)]
        if isinstance(part, int):
            cands = [a for m in flat if typing.get_origin(m) in (list, tuple) for a in typing.get_args(m)[:1]]
            continue
        models = [m for m in flat if _is_model(m)]
        infos = [m.model_fields[part] for m in models if part in m.model_fields]
        values = [typing.get_args(m)[1] for m in flat if typing.get_origin(m) is dict]
        if infos:
            info = infos[0]
            cands = [i.annotation for i in infos] + values
        elif values:
            cands = values
        else:  # a union member's tag
            cands = [m for m in models if _has_tag(m, part)] or models
    return unit_of(info) if info is not None else None


_LOOKALIKE = str.maketrans("lio", "110")
"""Letters typed for the digits they look like (m1l for m11, m5O for m50), after case folding."""


def close_key(key: str, keys: list[str]) -> str | None:
    """The known key that ``key`` is a near-typo of, or None: difflib's closest match
    (ratio >= 0.7), else the closest after case folding and reading l, i as 1 and o as 0
    (the chapter's names are short, letters and digits: 'm1l' is one character from
    'm11', a ratio of 0.67)."""
    close = difflib.get_close_matches(key, keys, n=1, cutoff=0.7)
    if close:
        return close[0]
    folded = {}
    for k in keys:
        folded.setdefault(k.lower().translate(_LOOKALIKE), k)
    close = difflib.get_close_matches(key.lower().translate(_LOOKALIKE), list(folded), n=1, cutoff=0.7)
    if close:
        return folded[close[0]]
    # a key written out or cut short: 'maximum' for 'max', 'dur' for 'duration'
    low = key.lower()
    within = [
        k for k in keys if min(len(k), len(low)) >= 3 and (low.startswith(k.lower()) or k.lower().startswith(low))
    ]
    return min(within, key=lambda k: abs(len(k) - len(low))) if within else None


def _unknown_key(err: dict, model: type[BaseModel] | None) -> str:
    """``unknown key (did you mean 'duration'?)`` when a known key of that mapping is
    close to the given one (difflib), else ``unknown key (not part of the schema)``."""
    key = err["loc"][-1] if err["loc"] else None
    if model is not None and isinstance(key, str):
        close = close_key(key, known_keys(model, tuple(err["loc"][:-1])))
        if close:
            return f"unknown key (did you mean {close!r}?)"
    return "unknown key (not part of the schema)"


_BOUNDS = {"greater_than": (">", "gt"), "greater_than_equal": (">=", "ge"), "less_than": ("<", "lt"),
           "less_than_equal": ("<=", "le")}  # fmt: skip
"""pydantic's bound errors: the relation a value must have, and the key of the bound in the
error's context."""


_PLAIN = {
    **dict.fromkeys(("float_type", "float_parsing"), "must be a number"),
    **dict.fromkeys(
        ("int_type", "int_parsing", "int_from_float"), "must be an integer"
    ),  # an int field: a seed, a count
    **dict.fromkeys(("bool_type", "bool_parsing"), "must be true or false"),
    "finite_number": "must be a finite number",
    **dict.fromkeys(("string_type", "string_unicode"), "must be text"),
    "string_pattern_mismatch": "must contain only letters, digits, '_', '.' and '-'",
    "string_too_short": "must not be empty",
    **dict.fromkeys(("list_type", "tuple_type"), "must be a list"),
    **dict.fromkeys(("dict_type", "mapping_type"), "must be a mapping of keys"),
}
"""pydantic's errors whose message is a fixed text, then what the value was."""

_NUMBER_ERRORS = {"float_type", "float_parsing", "int_type", "int_parsing"}
"""The errors of a number given as something else: a text among them names the unit."""


def _describe(err: dict, loc: tuple, model: type[BaseModel] | None = None) -> str:
    """The "what is wrong (what was expected)" part of a message for one pydantic error
    (``model``: the validated model, for the "did you mean" hint of an unknown key)."""
    typ = err["type"]
    ctx = err.get("ctx") or {}
    got = err.get("input")
    shown = _show(got)
    field = loc[-1] if loc else None
    why = f" ({_WHY[field]})" if field in _WHY else ""
    if typ == "extra_forbidden":
        if len(loc) == 2 and loc[0] == "simulation":
            # a key of the other integration method
            if isinstance(field, str) and field in AdaptiveSimulation.model_fields:
                return "not a key of method rk4 (expected with method: bs3 or dopri5)"
            if field in Simulation.model_fields:
                return "not a key of the adaptive methods bs3 and dopri5 (expected with method: rk4)"
        return _unknown_key(err, model)
    if typ == "invalid_key":
        return f"key {'null' if got is None else _show(got)} is not text (expected a key name)"
    if typ == "missing":
        return "missing required field"
    if typ in _BOUNDS:
        op, key = _BOUNDS[typ]
        return f"must be {op} {_bound(ctx[key])} (got {shown}){why if typ == 'greater_than' else ''}"
    if typ in _PLAIN:
        unit = unit_at(model, tuple(err["loc"])) if model is not None and typ in _NUMBER_ERRORS else None
        if unit and unit != DIMENSIONLESS and isinstance(got, str):  # '7 min': say the unit it is read in
            return f"{_PLAIN[typ].replace('a ', 'a plain ', 1)}, in {unit} (got {shown})"
        return f"{_PLAIN[typ]} (got {shown})"
    if typ == "string_too_long":
        return f"must be at most {ctx.get('max_length')} characters (got {len(got)})"
    if typ == "literal_error":
        expected = ctx.get("expected", "")
        if " or " in expected or "," in expected:
            return f"must be one of {_alternatives(expected)} (got {shown})"
        return f"must be {expected} (got {shown})"
    if typ in ("too_short", "too_long"):
        n = ctx.get("min_length") if typ == "too_short" else ctx.get("max_length")
        actual = ctx.get("actual_length")
        if actual is None and isinstance(got, list):
            actual = len(got)
        entries = "entry" if n == 1 else "entries"
        how = "at least" if typ == "too_short" and loc and loc[-1] in _MINIMUM_ONLY else "exactly"
        return f"must have {how} {n} {entries} (got {actual if actual is not None else 'more'})"
    if typ in ("model_type", "model_attributes_type", "dataclass_type"):
        if len(loc) == 1 and loc[0] in _PARTS:
            what = _PARTS[loc[0]]
            return f"must be a mapping of {what} keys or the path of a {what} file (got {shown})"
        return f"must be a mapping of keys (got {shown})"
    if typ == "union_tag_invalid":
        key, noun = _UNION_TAGS.get(loc[-2] if len(loc) >= 2 else None, ("type", "path type"))
        tag = got.get(key, ctx.get("tag")) if isinstance(got, dict) else ctx.get("tag")
        return f"unknown {noun} {_show(tag)} (expected {_either(ctx.get('expected_tags', ''))})"
    if typ == "union_tag_not_found":
        if len(loc) >= 2 and loc[-2] == "current":
            return "missing required field 'model' (expected 'constant' or 'gauss_markov')"
        return "missing required field (expected 'helix' or 'line')"
    msg = err["msg"]
    if typ == "auvpf_check":
        return msg
    for lead in ("Value error, ", "Assertion failed, "):
        if msg.startswith(lead):  # a ValueError of another module's validator: add what it got
            msg = msg[len(lead) :]
            return msg if "(got " in msg or isinstance(got, (dict, list)) else f"{msg} (got {shown})"
    return f"{msg[:1].lower()}{msg[1:]} (got {shown})"


def _error_loc(err: dict, data: Any) -> tuple[tuple, tuple | None]:
    """The field path of a pydantic error in the file's own terms, and where a union
    member's tag was dropped from it (the path of the union field), or None.

    pydantic's locations hold the tags of union members ('helix', 'float',
    "literal['auto']", a model's name) and '[key]' markers for dict keys. Walking the
    location along the data tells them apart from keys: a tag is a part that is not a
    key of the mapping (unless it names a missing key), or any text part below a
    scalar. A bad or missing path type points at ``type``."""
    clean: list = []
    union = None
    node = data
    parts = err["loc"][:-1] if err["type"] == "invalid_key" else err["loc"]  # the key's mapping
    for i, part in enumerate(parts):
        if isinstance(part, str) and part.startswith("["):
            continue
        if isinstance(node, dict):
            try:
                present = part in node
            except TypeError:
                present = False
            if present:
                clean.append(part)
                node = node[part]
            elif (i == len(parts) - 1 and err["type"] == "missing") or isinstance(part, int):
                clean.append(part)
                node = None
            else:
                union = tuple(clean)
        elif isinstance(node, list) and isinstance(part, int):
            clean.append(part)
            node = node[part] if 0 <= part < len(node) else None
        elif isinstance(part, str):
            union = tuple(clean)
        else:
            clean.append(part)
            node = None
    if err["type"] in ("union_tag_invalid", "union_tag_not_found"):
        clean.append(_UNION_TAGS.get(clean[-1] if clean else None, ("type",))[0])
    return tuple(clean), union


_TYPE_ERRORS = {
    "model_type", "model_attributes_type", "dict_type", "list_type", "float_type", "string_type",
    "literal_error", "finite_number", "int_type", "bool_type", "none_required",
}  # fmt: skip


def _merge_unions(found: list[tuple[tuple, tuple | None, dict, str]]) -> list[tuple[tuple, dict, str]]:
    """(loc, text) of the errors, with the members of each union merged: a member whose
    only error is that the value has the wrong type is left out when another member
    took the value and found deeper problems; if every member refused the value's
    type, one "must be A or B (got V)" is left."""
    out: list[tuple[tuple, dict, str]] = []
    groups: dict[tuple, list] = {}
    for loc, union, err, text in found:
        if union is None:
            out.append((loc, err, text))
        else:
            groups.setdefault(union, []).append((loc, err, text))
    for union, items in groups.items():
        shallow = [it for it in items if it[0] == union and it[1]["type"] in _TYPE_ERRORS]
        deep = [it for it in items if it not in shallow]
        if deep:
            out.extend(deep)
            continue
        wants = [text.split(" (got ")[0] for _, _, text in shallow]
        if all(w.startswith("must be ") for w in wants):
            got = shallow[0][2].split(" (got ", 1)[1] if " (got " in shallow[0][2] else ""
            merged = " or ".join(dict.fromkeys(w[len("must be ") :] for w in wants))
            out.append((union, shallow[0][1], f"must be {merged}" + (f" (got {got}" if got else "")))
        else:
            out.extend(shallow)
    return out


Where = Callable[[tuple, str], str]
"""For a mission built from command-line options: ``where(field_path, text)`` is what a
message says in place of ``FILE: field.path`` (for example ``--pitch``, or a points file
and its line), or that and the text reworded in the options' terms."""


def _messages(problems: list[tuple[tuple, int | None, str]], file: str, prefix: tuple = (),
              where: Where | None = None) -> list[str]:  # fmt: skip
    """``FILE: field.path: text (line N)`` for each (loc, line, text), in line order
    (problems without a line, such as missing top-level keys, last); with ``where``,
    ``where(loc, text): text``."""
    out = []
    for loc, line, text in sorted(problems, key=lambda p: (p[1] is None, p[1] or 0)):
        if where is not None:
            label = where(tuple(loc), text)
            if isinstance(label, tuple):  # the field's name and the text in the caller's terms
                label, text = label
            out.append(f"{label}: {text}")
            continue
        field = ".".join(_key_text(p) for p in prefix + tuple(loc)) or "(top level)"
        out.append(_located(file, field, text, line))
    return out


def _located(shown: str, field: str, text: str, line: int | None) -> str:
    """``FILE: field.path: text (line N)``, the form of every message about a file's
    field (``shown``: the file as :func:`_display` shows it); no line part without a line."""
    at = f" (line {line})" if line else ""
    return f"{shown}: {field}: {text}{at}"


def located(file: str | Path, field: str, text: str, line: int | None = None) -> str:
    """``FILE: field.path: text (line N)`` for the dotted ``field`` of ``file``, as this
    module writes its messages (for the other file kinds of auvpf: suites)."""
    return _located(_display(Path(file)), field, text, line)


_FIELDS_OF_TEXT = (
    (
        "waypoints.points",
        "waypoints.radius",
        "initial.s",
        "speed.law",
        "current.step",
        "current.speed.limits",
        "current.elevation.limits",
    )
    + tuple(f"actuators.{i}.{k}" for i in INPUTS for k in ("time_constant", "rate"))
    + ("actuators.anti_windup",)
    + ("sensing.preset",)
    + tuple(f"sensing.{g}.rate" for g in ("position", "attitude", "velocity", "angular_rate"))
    + tuple(f"gains_for.{c}" for c in CONTROLLER_KINDS)
)
"""Field paths that a model-level validator names at the start of its message (``initial.s:
...``): the message is filed under that field (its line, its option)."""


def _field_of_text(loc: tuple, text: str) -> tuple[tuple, str]:
    """(loc, text) of a validator's message that begins with a field path of
    :data:`_FIELDS_OF_TEXT` below ``loc``: that path and the rest of the text."""
    for path in _FIELDS_OF_TEXT:
        full = tuple(path.split("."))
        if full[: len(loc)] == tuple(loc) and text.startswith(path + ": "):
            return full, text[len(path) + 2 :]
    return loc, text


def _problems(exc: ValidationError, data: Any, skip: Any = None,
              model: type[BaseModel] | None = None) -> list[tuple[tuple, int | None, str]]:  # fmt: skip
    """(loc, line, text) of every error of ``exc`` (raised by validating ``model``);
    errors whose input is ``skip`` are left out."""
    found = []
    for err in exc.errors():
        if skip is not None and err.get("input") is skip:
            continue
        loc, union = _error_loc(err, data)
        text = _describe(err, loc, model)
        if err["type"] == "value_error":
            loc, text = _field_of_text(loc, text)
        found.append((loc, union, err, text))
    lines = {  # a key that is not text: the line of that key
        id(err): _line_of(data, loc + (err["input"],)) for loc, _, err, _ in found if err["type"] == "invalid_key"
    }
    return [
        (loc, lines[id(err)] if id(err) in lines else _line_of(data, loc), text)
        for loc, err, text in _merge_unions(found)
    ]


def _format_errors(exc: ValidationError, file: Path, data: Any, prefix: tuple = (),
                   model: type[BaseModel] | None = None) -> list[str]:  # fmt: skip
    """The messages of every error of ``exc`` (raised by validating ``model``) for
    ``data`` read from ``file`` (for other loaders built on this module, such as
    :mod:`auvpf.batch`)."""
    return _messages(_problems(exc, data, model=model), _display(Path(file)), prefix)


format_errors = _format_errors
"""pydantic errors as ``FILE: field.path: message (line N)`` lines."""


_PARTS = {"vehicle": "vehicle", "nominal_vehicle": "vehicle", "gains": "gains"}
"""Mission fields that are a mapping or the path of a file, and the kind of that file."""

FILE_PARTS = _PARTS
"""Mission fields that are a mapping or the path of a file, and the kind of that file."""

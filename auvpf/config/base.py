"""The base of every file model (:class:`StrictModel`: unknown keys are errors, models
are frozen, defaults validated), the number types, :class:`ConfigError` and the axes."""

from __future__ import annotations

from collections.abc import Callable
from typing import Annotated, Any

from pydantic import (
    BaseModel,
    ConfigDict,
    Field,
    Strict,
)
from pydantic_core import PydanticCustomError, PydanticUndefined

__all__ = [
    "AXES", "printable", "ConfigError", "Num", "Pos", "NonNeg", "Vec3", "PosVec3", "StrictModel",
    "DIMENSIONLESS", "field", "unit_of",
]  # fmt: skip

AXES = ("u", "v", "w", "p", "q", "r")
"""The six body axes, in the order of tau_E = [tau_1E; tau_2E] (13.8)."""


def printable(text: str) -> str:
    """``text`` with every character that is not printable (NUL, escape, a line break,
    ...) written as its Python escape (``\\x00``, ``\\x1b``, ``\\n``), so that a message
    stays one line and shows what the file holds."""
    if text.isprintable():
        return text
    return "".join(c if c.isprintable() else repr(c)[1:-1] for c in text)


class ConfigError(Exception):
    """One or more problems in input files; ``messages`` holds one line per problem,
    each with its control characters escaped (:func:`printable`)."""

    def __init__(self, messages: list[str]):
        self.messages = [printable(str(m)) for m in messages]
        super().__init__("\n".join(self.messages))


def _Check(message: str) -> PydanticCustomError:
    """A problem found by one of the validators below; ``message`` is the whole
    "what is wrong (what was expected)" text, shown as it is."""
    return PydanticCustomError("auvpf_check", message)  # no context: the text is not formatted


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True, validate_default=True)


Num = Annotated[float, Strict(), Field(allow_inf_nan=False)]
"""A finite number: an int or a float, not a boolean and not a string."""


Pos = Annotated[Num, Field(gt=0)]


NonNeg = Annotated[Num, Field(ge=0)]


Vec3 = Annotated[list[Num], Field(min_length=3, max_length=3)]


PosVec3 = Annotated[list[Pos], Field(min_length=3, max_length=3)]


# Every list with a length constraint has an exact length (min_length == max_length),
# except those of _MINIMUM_ONLY: the messages say "must have exactly N entries", or
# "at least N entries" for those.
_MINIMUM_ONLY = {"points", "scenarios"}
"""Names of the list fields with a least length only (waypoints.points; a suite's scenarios)."""


# --------------------------------------------------------------------------- units
DIMENSIONLESS = "dimensionless"
"""The unit of a pure number (a ratio, a fraction, a count, a seed)."""


def field(default: Any = PydanticUndefined, *, unit: str, description: str, **constraints: Any) -> Any:
    """A field that holds a number or numbers, with its ``unit`` (SI and rad, as written in
    the files: ``"m/s"``, ``"N m"``, :data:`DIMENSIONLESS`; a field whose unit depends on
    the axis says so: ``"N (u, v, w) or N m (p, q, r)"``). The unit is kept in the field's
    JSON Schema as ``"unit"``, where the reference pages (:mod:`auvpf.reference`), the
    messages and ``auvpf schema`` read it, so ``description`` need not repeat it.
    ``constraints`` are pydantic's (``gt``, ``le``, ``default_factory``, ...).
    tests/test_reference.py requires every numeric field of every file to have one."""
    return Field(default, description=description, json_schema_extra={"unit": unit}, **constraints)


def unit_of(info: Any) -> str | None:
    """The unit of a pydantic ``FieldInfo`` made by :func:`field`, or None."""
    extra = getattr(info, "json_schema_extra", None)
    return extra.get("unit") if isinstance(extra, dict) else None


def _f(desc: str, unit: str, positive: bool = True):
    """A required number > 0 (``positive``) or >= 0, of ``unit``."""
    return field(unit=unit, description=desc, **({"gt": 0} if positive else {"ge": 0}))


def _tag(key: str, default: str) -> Callable[[Any], str]:
    """The discriminator of a union of models: the ``key`` of a mapping (the input) or
    the attribute ``key`` of a model, ``default`` where it is not given."""

    def tag(v: Any) -> str:
        return str(v.get(key, default) if isinstance(v, dict) else getattr(v, key, default))

    return tag


def _fmt_num(x: float) -> str:
    return f"{x:.6g}"


StrictModel = _Strict
"""The base of every file model: unknown keys are errors, models are frozen, defaults validated."""


def _show(v: Any) -> str:
    """A value as written in YAML, short: what a message says it got."""
    if v is None:
        return "nothing"
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        text = str(v)
        return text if len(text) <= 20 else f"an integer of {len(text)} digits"
    if isinstance(v, float):
        return repr(v)
    if isinstance(v, str):
        return repr(v) if len(v) <= 60 else repr(v[:57] + "...")
    if isinstance(v, dict):
        return "a mapping"
    if isinstance(v, list):
        return f"a list of {len(v)} entries" if len(v) != 1 else "a list of 1 entry"
    if isinstance(v, bytes):
        return "binary data"
    text = str(v)
    return f"{type(v).__name__} {text[:40]}"

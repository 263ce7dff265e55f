"""Reading YAML files within limits, enforced while reading and parsing (never after): a
regular file of at most :data:`MAX_FILE_BYTES` bytes, at most :data:`MAX_YAML_NODES`
YAML values (:data:`MAX_VALUES` once aliases are expanded), :data:`MAX_YAML_DEPTH`
levels of nesting and :data:`MAX_SCALAR_CHARS` characters in one value; mappings and
lists that remember the line of each key."""

from __future__ import annotations

import os
import re
import stat
from pathlib import Path
from typing import Any

import yaml

from auvpf.config.base import ConfigError, _show, printable

__all__ = [
    "MAX_FILE_BYTES",
    "MAX_YAML_NODES",
    "MAX_VALUES",
    "MAX_YAML_DEPTH",
    "MAX_SCALAR_CHARS",
    "read_text_file",
    "parse_yaml",
    "read_yaml",
    "line_of",
    "duplicate_keys",
    "Yaml11Number",
]

MAX_FILE_BYTES = 4 * 2**20
"""Bytes, 4 MiB: the largest input file (mission, vehicle, gains, suite, waypoints)."""


MAX_YAML_NODES = 100_000
"""Most values (scalars, lists and mappings) written in one YAML input file."""


MAX_VALUES = 1_000_000
"""Most values in one YAML input file once its aliases are expanded."""


MAX_YAML_DEPTH = 100
"""Most levels of nesting of lists and mappings in one YAML input file."""


MAX_SCALAR_CHARS = 4096
"""Most characters of one YAML value (a path can be 4096 bytes long)."""


# --------------------------------------------------------------------------- YAML reading
class _LinedDict(dict):
    """A mapping read from YAML: ``lines[key]`` is the 1-based line of each key, and
    ``duplicates`` lists (key, first line, repeated line) of keys given twice."""

    def __init__(self, data: dict, lines: dict, duplicates: list):
        super().__init__(data)
        self.lines = lines
        self.duplicates = duplicates


class _LinedList(list):
    """A sequence read from YAML: ``lines[i]`` is the 1-based line of item i."""

    def __init__(self, data: list, lines: list):
        super().__init__(data)
        self.lines = lines


class _LimitError(yaml.YAMLError):
    """A YAML value beyond one of the reading limits (:data:`MAX_YAML_NODES`, ...)."""

    def __init__(self, problem: str, mark: Any = None):
        super().__init__(problem)
        self.problem = problem
        self.problem_mark = mark


class _LineLoader(yaml.SafeLoader):
    """SafeLoader that remembers the line of every mapping key and sequence item, and
    every key repeated within one mapping, and that enforces the reading limits while it
    composes the file, before any large value exists in memory: at most
    :data:`MAX_YAML_NODES` values written in the file, :data:`MAX_VALUES` once aliases
    are expanded, :data:`MAX_YAML_DEPTH` levels of nesting and :data:`MAX_SCALAR_CHARS`
    characters in one value."""

    def __init__(self, stream: Any):
        super().__init__(stream)
        self._nodes = 0  # values written in the file
        self._depth = 0
        self._size: dict[int, int] = {}  # id(collection node) -> its values, aliases expanded

    def compose_node(self, parent: Any, index: Any) -> Any:
        if self.check_event(yaml.AliasEvent):
            return super().compose_node(parent, index)  # its size is that of its anchor
        event = self.peek_event()
        self._nodes += 1
        if self._nodes > MAX_YAML_NODES:
            raise _LimitError(f"more than {MAX_YAML_NODES} values (expected a smaller file)", event.start_mark)
        if self._depth >= MAX_YAML_DEPTH:
            raise _LimitError(f"nested more than {MAX_YAML_DEPTH} levels deep (expected a plainer file)",
                              event.start_mark)  # fmt: skip
        if isinstance(event, yaml.ScalarEvent) and len(event.value) > MAX_SCALAR_CHARS:
            raise _LimitError(f"a value of {len(event.value)} characters (expected at most "
                              f"{MAX_SCALAR_CHARS})", event.start_mark)  # fmt: skip
        self._depth += 1
        try:
            node = super().compose_node(parent, index)
        finally:
            self._depth -= 1
        if isinstance(node, (yaml.SequenceNode, yaml.MappingNode)):
            children = node.value if isinstance(node, yaml.SequenceNode) else [n for kv in node.value for n in kv]
            size = 1 + sum(self._size.get(id(c), 1) for c in children)
            if size > MAX_VALUES:
                raise _LimitError(f"more than {MAX_VALUES} values once YAML aliases are expanded "
                                  "(expected a plainer file)", event.start_mark)  # fmt: skip
            self._size[id(node)] = size
        return node


_MERGE_TAG = "tag:yaml.org,2002:merge"


def _construct_mapping(loader: _LineLoader, node: yaml.MappingNode) -> _LinedDict:
    n_own = sum(1 for key_node, _ in node.value if key_node.tag != _MERGE_TAG)
    loader.flatten_mapping(node)  # '<<' merge keys, as SafeLoader does; merged pairs come first
    n_merged = len(node.value) - n_own
    mapping: dict = {}
    lines: dict = {}
    own: dict = {}
    duplicates = []
    for i, (key_node, value_node) in enumerate(node.value):
        key = loader.construct_object(key_node, deep=True)
        try:
            hash(key)
        except TypeError:
            raise yaml.constructor.ConstructorError(
                "while constructing a mapping",
                node.start_mark,
                "found a key that is a list or a mapping",
                key_node.start_mark,
            ) from None
        line = key_node.start_mark.line + 1
        if i >= n_merged:  # a key written in this mapping (merged keys may be overridden)
            if key in own:
                duplicates.append((key, own[key], line))
            own[key] = line
        mapping[key] = loader.construct_object(value_node, deep=True)
        lines[key] = line
    return _LinedDict(mapping, lines, duplicates)


def _construct_sequence(loader: _LineLoader, node: yaml.SequenceNode) -> _LinedList:
    items = [loader.construct_object(child, deep=True) for child in node.value]
    return _LinedList(items, [child.start_mark.line + 1 for child in node.value])


_LineLoader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, _construct_mapping)
_LineLoader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_SEQUENCE_TAG, _construct_sequence)


# --------------------------------------------------------------------------- YAML 1.2 numbers
class Yaml11Number(str):
    """A plain value that YAML 1.1 (PyYAML's SafeLoader) reads as a number and YAML 1.2's
    core schema as text or as another number: octal ``0132`` (132 in 1.2), sexagesimal
    ``1:30``, ``9_0``, ``0x5A``, ``0o132``, ``0b1011010``. It stays its text (a text field
    keeps it); a number field refuses it, saying what YAML 1.1 would have read
    (``meaning``, ``value``), so no file means one number and gets another."""

    meaning: str
    value: int | float | str


_INT_1_2 = re.compile(r"^[-+]?(?:0|[1-9][0-9]*)$")
"""YAML 1.2 core schema integers, without the leading zeros that YAML 1.1 reads as octal."""


_FLOAT_1_2 = re.compile(r"^(?:[-+]?(?:\.[0-9]+|[0-9]+(?:\.[0-9]*)?)(?:[eE][-+]?[0-9]+)?"
                        r"|[-+]?\.(?:inf|Inf|INF)|\.(?:nan|NaN|NAN))$")  # fmt: skip
"""YAML 1.2 core schema floats (1e-9 and 1.0e6 too, which YAML 1.1 reads as text)."""


_NUMBER_1_1 = re.compile(r"""^(?:[-+]?0b[0-1_]+|[-+]?0o?[0-7_]+|[-+]?0x[0-9a-fA-F_]+
    |[-+]?[0-9][0-9_]*(?:\.[0-9_]*)?(?:[eE][-+]?[0-9]+)?|[-+]?\.[0-9_]+(?:[eE][-+]?[0-9]+)?
    |[-+]?[1-9][0-9_]*(?::[0-5]?[0-9])+(?:\.[0-9_]*)?)$""", re.X)  # fmt: skip
"""What YAML 1.1 reads as a number and YAML 1.2 does not (given after the 1.2 forms)."""


def _meaning_1_1(text: str) -> tuple[str, int | float | str]:
    """What YAML 1.1 (PyYAML's SafeConstructor) reads ``text`` as: a word and the value."""
    body = text.lstrip("+-").replace("_", "")
    sign = -1 if text.startswith("-") else 1
    if ":" in body:
        value: float = 0
        for part in body.split(":"):
            value = value * 60 + float(part)
        value = value if "." in body else int(value)
        return "sexagesimal", sign * value
    for prefix, base, word in (("0b", 2, "binary"), ("0x", 16, "hexadecimal"), ("0o", 8, "octal")):
        if body.startswith(prefix):
            return word, sign * int(body[2:], base)
    if body.startswith("0") and body.isdigit() and len(body) > 1:
        if set(body) <= set("01234567"):
            return "octal", sign * int(body, 8)
        return "text", body  # 08: not octal, so text in YAML 1.1; 8 in YAML 1.2
    value = float(body) if any(c in body for c in ".eE") else int(body)
    return "digits with underscores", sign * value


def _construct_1_1(loader: yaml.SafeLoader, node: yaml.ScalarNode) -> Yaml11Number:
    text = Yaml11Number(loader.construct_scalar(node))
    try:
        text.meaning, text.value = _meaning_1_1(str(text))
    except ValueError:  # '0o' or '0x_': not even a YAML 1.1 number
        text.meaning, text.value = "a number", float("nan")
    return text


_TAG_1_1 = "tag:auvpf,2026:yaml-1.1-number"
_NUMBER_TAGS = ("tag:yaml.org,2002:int", "tag:yaml.org,2002:float")
# Numbers are YAML 1.2 core schema (the README's promise): SafeLoader's YAML 1.1 int and
# float resolvers are replaced, for this loader only, by the 1.2 forms, then the forms
# that only YAML 1.1 reads as numbers, which are kept as text that knows its 1.1 meaning.
_LineLoader.yaml_implicit_resolvers = {
    first: [(tag, regexp) for tag, regexp in resolvers if tag not in _NUMBER_TAGS]
    for first, resolvers in yaml.SafeLoader.yaml_implicit_resolvers.items()
}
_LineLoader.add_implicit_resolver(_TAG_1_1, re.compile(r"^[-+]?0[0-9_]+$"), list("-+0"))  # 0132: octal in 1.1
_LineLoader.add_implicit_resolver(_NUMBER_TAGS[0], _INT_1_2, list("-+0123456789"))
_LineLoader.add_implicit_resolver(_NUMBER_TAGS[1], _FLOAT_1_2, list("-+.0123456789"))
_LineLoader.add_implicit_resolver(_TAG_1_1, _NUMBER_1_1, list("-+.0123456789"))
_LineLoader.add_constructor(_TAG_1_1, _construct_1_1)


def _display(path: Path) -> str:
    """A path as shown in messages: as given, with ``a/../`` folded, and any character that
    is not printable (a line or record separator would split the message) escaped."""
    return printable(os.path.normpath(str(path)))


def _file_type(mode: int) -> str:
    for test, name in ((stat.S_ISFIFO, "a named pipe (FIFO)"), (stat.S_ISCHR, "a character device"),
                       (stat.S_ISBLK, "a block device"), (stat.S_ISSOCK, "a socket")):  # fmt: skip
        if test(mode):
            return name
    return "not a regular file"


def read_text_file(path: str | Path, what: str, form: str = "YAML") -> str:
    """The text of the input file ``path`` (a ``form`` ``what`` file: YAML mission, CSV
    waypoints, ...), read
    with at most :data:`MAX_FILE_BYTES` bytes; :class:`ConfigError` for a file that is
    missing, not a regular file (a folder, a FIFO, a device such as /dev/zero), larger
    than the limit, unreadable or not UTF-8.

    The file is opened without blocking (a FIFO without a writer does not hang) and
    checked with ``fstat`` before anything is read; reading stops one byte past the
    limit, so a file that grows while it is read is refused too."""
    name = _display(Path(path))
    flags = os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_NOCTTY", 0) | getattr(os, "O_CLOEXEC", 0)
    try:
        fd = os.open(path, flags)
    except FileNotFoundError:
        raise ConfigError([f"{name}: file not found (expected an existing {what} file)"]) from None
    except (OSError, ValueError) as exc:
        raise ConfigError([f"{name}: cannot read: {getattr(exc, 'strerror', None) or exc}"]) from None
    too_big = f"(expected a {what} file of at most {MAX_FILE_BYTES} bytes, {MAX_FILE_BYTES // 2**20} MiB)"
    try:
        st = os.fstat(fd)
        if stat.S_ISDIR(st.st_mode):
            raise ConfigError([f"{name}: is a directory (expected a {what} file)"])
        if not stat.S_ISREG(st.st_mode):
            raise ConfigError([f"{name}: is {_file_type(st.st_mode)}, not a regular file (expected a {what} file)"])
        if st.st_size > MAX_FILE_BYTES:
            raise ConfigError([f"{name}: is {st.st_size} bytes {too_big}"])
        chunks, total = [], 0
        while total <= MAX_FILE_BYTES:
            chunk = os.read(fd, min(2**20, MAX_FILE_BYTES + 1 - total))
            if not chunk:
                break
            chunks.append(chunk)
            total += len(chunk)
        if total > MAX_FILE_BYTES:
            raise ConfigError([f"{name}: is more than {MAX_FILE_BYTES} bytes {too_big}"])
    except OSError as exc:
        raise ConfigError([f"{name}: cannot read: {exc.strerror or exc}"]) from None
    finally:
        os.close(fd)
    data = b"".join(chunks)
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise ConfigError(
            [f"{name}: not UTF-8 text: {exc.reason} at byte {exc.start} (expected a {form} {what} file)"]
        ) from None


def parse_yaml(text: str, name: str, what: str) -> Any:
    """The data of the YAML ``text`` of the file shown as ``name``, read by
    :class:`_LineLoader` within its limits; :class:`ConfigError` for text that is not
    YAML or breaks a limit, with the line and column."""
    try:
        return yaml.load(text, Loader=_LineLoader)  # noqa: S506 - a SafeLoader subclass
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None) or getattr(exc, "context_mark", None)
        where = f" (line {mark.line + 1}, column {mark.column + 1})" if mark else ""
        problem = getattr(exc, "problem", None) or str(exc).splitlines()[0]
        if isinstance(exc, _LimitError):
            raise ConfigError([f"{name}: {problem}{where}"]) from None
        sort = "YAML error" if isinstance(exc, yaml.constructor.ConstructorError) else "YAML syntax error"
        raise ConfigError([f"{name}: {sort}: {problem}{where}"]) from None
    except RecursionError:
        raise ConfigError([f"{name}: YAML nested too deeply (expected a plain {what} file)"]) from None


def _read_yaml(path: Path, what: str) -> _LinedDict:
    """The top-level mapping of a YAML file (:func:`read_text_file`, :func:`parse_yaml`);
    :class:`ConfigError` for a file that is missing, not a regular file, too large,
    unreadable, not YAML, beyond a reading limit, empty or not a mapping. Duplicate keys
    are not raised here: they are in ``duplicates`` of each mapping (see
    :func:`_duplicates`)."""
    name = _display(Path(path))
    data = parse_yaml(read_text_file(path, what), name, what)
    if data is None:
        raise ConfigError([f"{name}: (top level): empty file (expected a mapping of keys)"])
    if not isinstance(data, dict):
        raise ConfigError([f"{name}: (top level): must be a mapping of keys (got {_show(data)})"])
    return data


def _duplicates(data: Any, prefix: tuple = ()) -> list[tuple[tuple, int, str]]:
    """(loc, line, text) of every key repeated within one mapping, at any depth."""
    out = []
    if isinstance(data, _LinedDict):
        for key, first, again in data.duplicates:
            out.append((prefix + (key,), again, f"key given twice, on lines {first} and {again} "
                        "(expected each key once)"))  # fmt: skip
        for key, value in data.items():
            out.extend(_duplicates(value, prefix + (key,)))
    elif isinstance(data, list):
        for i, value in enumerate(data):
            out.extend(_duplicates(value, prefix + (i,)))
    return out


def _line_of(data: Any, loc: tuple) -> int | None:
    """The line of the deepest key or item of ``loc`` found in ``data``."""
    line = None
    node = data
    for part in loc:
        if isinstance(node, dict):
            try:
                present = part in node
            except TypeError:
                break
            if not present:
                break
            if isinstance(node, _LinedDict):
                line = node.lines.get(part, line)
            node = node[part]
        elif isinstance(node, list) and isinstance(part, int) and 0 <= part < len(node):
            if isinstance(node, _LinedList):
                line = node.lines[part]
            node = node[part]
        else:
            break
    return line


# Public names of the loading machinery, for the other file kinds of auvpf (suites).
read_yaml = _read_yaml
"""Read a YAML file with line numbers; raise :class:`ConfigError` with the file's problems."""


line_of = _line_of
"""The line of a field path in data read by :func:`read_yaml`, or None."""


duplicate_keys = _duplicates
"""Keys given twice in data read by :func:`read_yaml`: (path, line, message) triples."""

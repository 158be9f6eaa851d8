"""Bounded YAML: leaderboard files read within limits, written as plain YAML, atomically.

Files are read within limits (:data:`MAX_FILE_BYTES`, :data:`MAX_NODES` after alias expansion,
:data:`MAX_DEPTH`, scalar lengths) and every failure is one :class:`Problem` naming the file,
the entry (numbered from 1 in file order) and the field. No Python object tag is ever
constructed. A key given twice in one mapping is refused (PyYAML keeps the last silently, so
``agent: sac`` ... ``agent: evil`` would read as ``evil``), and numbers are YAML 1.2's (core
schema): ``1:2:3`` is text, not the YAML 1.1 sexagesimal 3723, ``012`` is twelve and ``1_000``
is text.
"""
from __future__ import annotations

import datetime as _dt
import os
import re
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import yaml

from musclebench.fileio import write_text_atomic
from musclebench.leaderboard.schema import Problem, ValidationError, _one_line, _short

# Limits of what a leaderboard file may be. A board of a few dozen full entries (each with its
# agent config and a curve of a hundred points) is well inside them; every hostile input
# (billion laughs, deep nesting, megabytes of text, thousands of digits) is refused in a fraction
# of a second, before anything is built from it.
MAX_FILE_BYTES = 1 << 20
MAX_NODES = 50_000  # YAML nodes after alias expansion (a full entry with a 100-point curve: ~900)
MAX_DEPTH = 32
MAX_INT_CHARS = 20  # 2**63 has 19 digits
MAX_FLOAT_CHARS = 40
MAX_SCALAR_CHARS = 10_000

_INT_TAG = "tag:yaml.org,2002:int"
_FLOAT_TAG = "tag:yaml.org,2002:float"
_TIMESTAMP_TAG = "tag:yaml.org,2002:timestamp"


class _Resolver12(yaml.resolver.Resolver):
    """PyYAML's resolver with YAML 1.2's integers and floats (core schema) in place of YAML
    1.1's: no sexagesimal ``1:2:3``, no ``_`` separators, no ``0b``; ``0o17`` is octal and
    ``012`` decimal; ``1e5`` is a float (YAML 1.1 wanted a dot)."""


_Resolver12.yaml_implicit_resolvers = {
    first: [(tag, regexp) for tag, regexp in resolvers if tag not in (_INT_TAG, _FLOAT_TAG)]
    for first, resolvers in yaml.resolver.Resolver.yaml_implicit_resolvers.items()
}
_Resolver12.add_implicit_resolver(_INT_TAG, re.compile(r"^(?:[-+]?[0-9]+|0o[0-7]+|0x[0-9a-fA-F]+)$"),
                                  list("-+0123456789"))
_Resolver12.add_implicit_resolver(
    _FLOAT_TAG,
    re.compile(r"^(?:[-+]?(?:\.[0-9]+|[0-9]+(?:\.[0-9]*)?)(?:[eE][-+]?[0-9]+)?|[-+]?\.(?:inf|Inf|INF)|\.(?:nan|NaN|NAN))$"),
    list("-+0123456789."))


def _construct_int12(loader: Any, node: Any) -> int:
    """A YAML 1.2 integer: decimal (leading zeros and all), ``0o`` octal or ``0x`` hex."""
    value = str(loader.construct_scalar(node))
    if value.startswith("0o"):
        return int(value[2:], 8)
    if value.startswith("0x"):
        return int(value[2:], 16)
    if not re.fullmatch(r"[-+]?[0-9]+", value):
        raise ValueError(f"not a YAML 1.2 integer: {_short(value)}")
    return int(value, 10)


class _LimitExceeded(Exception):
    def __init__(self, labels: Sequence[Any], message: str, mark: Any = None):
        self.labels = tuple(labels)
        line = f" (line {mark.line + 1})" if mark is not None else ""
        super().__init__(message + line)


class _BoundedComposer(yaml.composer.Composer):
    """PyYAML's composer counting as it goes: nodes after alias expansion, nesting depth, and
    the length of every scalar, each checked before the next event is read."""

    def __init__(self) -> None:
        super().__init__()
        self._expanded = 0
        self._anchor_sizes: dict[str, int] = {}
        self._labels: list[Any] = []

    def _count(self, n: int, mark: Any) -> None:
        self._expanded += n
        if self._expanded > MAX_NODES:
            raise _LimitExceeded(self._labels, f"more than {MAX_NODES:,} YAML nodes once aliases are "
                                 "expanded (an alias bomb, or far too much data)", mark)

    def compose_node(self, parent: Any, index: Any) -> Any:
        if self.check_event(yaml.AliasEvent):
            event = self.peek_event()
            node = super().compose_node(parent, index)
            self._count(self._anchor_sizes.get(event.anchor, 1), event.start_mark)
            return node
        event = self.peek_event()
        if isinstance(index, yaml.ScalarNode):
            label: Any = _short(str(index.value), 40)
        elif isinstance(index, int) and not isinstance(index, bool):
            label = index
        else:
            label = None  # a mapping key, or the document
        if label is not None:
            self._labels.append(label)
        if len(self._labels) > MAX_DEPTH:
            raise _LimitExceeded(self._labels[:MAX_DEPTH], f"nested deeper than {MAX_DEPTH} levels",
                                 event.start_mark)
        start = self._expanded
        node = super().compose_node(parent, index)
        self._count(1, event.start_mark)
        if isinstance(node, yaml.MappingNode):
            self._check_keys(node)
        if event.anchor is not None:
            self._anchor_sizes[event.anchor] = self._expanded - start
        if isinstance(node, yaml.ScalarNode):
            self._check_scalar(node)
        if label is not None:
            self._labels.pop()
        return node

    def _check_keys(self, node: Any) -> None:
        """A key given twice in one mapping is refused: PyYAML would keep the last silently."""
        seen: dict[tuple[str, str], Any] = {}
        for key, _ in node.value:
            if not isinstance(key, yaml.ScalarNode) or key.tag == "tag:yaml.org,2002:merge":
                continue
            first = seen.setdefault((key.tag, key.value), key)
            if first is not key:
                raise _LimitExceeded([*self._labels, _short(str(key.value), 40)],
                                     f"the key {_short(str(key.value), 40)!r} is given twice (first on line "
                                     f"{first.start_mark.line + 1}); a duplicate would silently replace it",
                                     key.start_mark)

    def _check_scalar(self, node: Any) -> None:
        value, tag = node.value, node.tag
        limit = {_INT_TAG: MAX_INT_CHARS, _FLOAT_TAG: MAX_FLOAT_CHARS}.get(tag, MAX_SCALAR_CHARS)
        if len(value) > limit:
            kind = {_INT_TAG: "an integer", _FLOAT_TAG: "a number"}.get(tag, "a text")
            raise _LimitExceeded(self._labels, f"{kind} of {len(value):,} characters (at most {limit:,})",
                                 node.start_mark)
        if tag == _TIMESTAMP_TAG:
            try:
                yaml.constructor.SafeConstructor.construct_yaml_timestamp(self, node)
            except (ValueError, OverflowError) as exc:
                raise _LimitExceeded(self._labels, f"not a valid date: {_short(value)} ({exc})",
                                     node.start_mark) from None


if getattr(yaml, "__with_libyaml__", False):
    from yaml._yaml import CParser as _Parser  # events from libyaml, composed in Python

    class _BoundedLoader(_BoundedComposer, _Parser, yaml.constructor.SafeConstructor, _Resolver12):
        def __init__(self, stream: str) -> None:
            _Parser.__init__(self, stream)
            _BoundedComposer.__init__(self)
            yaml.constructor.SafeConstructor.__init__(self)
            _Resolver12.__init__(self)
else:  # pragma: no cover - PyYAML without libyaml
    class _BoundedLoader(yaml.reader.Reader, yaml.scanner.Scanner, yaml.parser.Parser,  # type: ignore[no-redef]
                         _BoundedComposer, yaml.constructor.SafeConstructor, _Resolver12):
        def __init__(self, stream: str) -> None:
            yaml.reader.Reader.__init__(self, stream)
            yaml.scanner.Scanner.__init__(self)
            yaml.parser.Parser.__init__(self)
            _BoundedComposer.__init__(self)
            yaml.constructor.SafeConstructor.__init__(self)
            _Resolver12.__init__(self)


_BoundedLoader.add_constructor(_INT_TAG, _construct_int12)


def _where(labels: Sequence[Any]) -> tuple[str | None, str | None]:
    """(entry, field) of a position inside a board, a list of entries or a single entry."""
    labels = list(labels)
    entry = None
    if labels[:1] == ["entries"] and len(labels) > 1 and isinstance(labels[1], int):
        entry, labels = f"entry {labels[1] + 1}", labels[2:]
    elif labels and isinstance(labels[0], int):
        entry, labels = f"entry {labels[0] + 1}", labels[1:]
    return entry, _field_path(labels) or None


def _field_path(labels: Sequence[Any]) -> str:
    text = ""
    for label in labels:
        text += f"[{label}]" if isinstance(label, int) else (f".{label}" if text else str(label))
    return text


def load_yaml(path: str | os.PathLike[str]) -> Any:
    """Parse a file with PyYAML's safe constructor, within the limits above.

    No Python object tags are ever constructed; a file over :data:`MAX_FILE_BYTES`, an alias
    expansion over :data:`MAX_NODES` nodes, nesting deeper than :data:`MAX_DEPTH`, an integer
    of more than :data:`MAX_INT_CHARS` characters, an overlong text or an invalid date is
    refused with one :class:`Problem` naming the file, the entry and the field.
    """
    path = Path(path)

    def refuse(message: str, entry: str | None = None, field: str | None = None) -> ValidationError:
        return ValidationError([Problem(str(path), entry, field, message)])

    try:
        with open(path, "rb") as fh:
            raw = fh.read(MAX_FILE_BYTES + 1)
        if len(raw) > MAX_FILE_BYTES:
            raise refuse(f"larger than {MAX_FILE_BYTES:,} bytes, the limit of a leaderboard file")
        text = raw.decode("utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise refuse(f"cannot read: {_one_line(exc)}") from exc
    loader = _BoundedLoader(text)
    try:
        return loader.get_single_data()
    except _LimitExceeded as exc:
        entry, field = _where(exc.labels)
        raise refuse(str(exc), entry, field) from None
    except yaml.constructor.ConstructorError as exc:
        raise refuse(f"not plain YAML (tags such as !!python/object are refused): {_one_line(exc)}") from exc
    except yaml.YAMLError as exc:
        raise refuse(f"not valid YAML: {_one_line(exc)}") from exc
    except (ValueError, OverflowError, TypeError, RecursionError) as exc:  # constructor edge cases
        raise refuse(f"not valid YAML: {type(exc).__name__}: {_one_line(exc)}") from exc
    finally:
        loader.dispose()


class _Dumper(getattr(yaml, "CSafeDumper", yaml.SafeDumper)):  # type: ignore[misc]  # libyaml's emitter: faster
    """The safe dumper quoting every text that YAML 1.1 *or* 1.2 would read as a number (``1e5``,
    ``0o17``, ``1_000``), so that what is written reads back the same under either."""


for _first, _resolvers in _Resolver12.yaml_implicit_resolvers.items():
    for _tag, _regexp in _resolvers:
        if _tag in (_INT_TAG, _FLOAT_TAG):
            _Dumper.add_implicit_resolver(_tag, _regexp, [_first])
_DUMPER = _Dumper


def dump_yaml(data: Any) -> str:
    return yaml.dump(_plain(data), Dumper=_DUMPER, sort_keys=False, default_flow_style=None, width=100,
                     allow_unicode=False)


def write_yaml_atomic(path: str | os.PathLike[str], data: Any) -> Path:
    """Write YAML through a temporary file in the same folder and ``os.replace`` it."""
    return write_text_atomic(path, dump_yaml(data))


def _plain(value: Any) -> Any:
    """numpy scalars and tuples to the plain types safe_dump accepts."""
    if isinstance(value, Mapping):
        return {str(k): _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    if isinstance(value, (bool, type(None), _dt.date)):
        return value
    if isinstance(value, str):
        return str(value)  # str subclasses (torch's version string) are not safe_dump-able
    if hasattr(value, "item") and callable(value.item):  # numpy scalar
        return value.item()
    if isinstance(value, int):
        return int(value)
    if isinstance(value, float):
        return float(value)
    if isinstance(value, os.PathLike):
        return os.fspath(value)
    return value

"""Bounded YAML: leaderboard files read within limits, written as plain YAML, atomically.

Files are read within limits (:data:`MAX_FILE_BYTES`, :data:`MAX_NODES` after alias expansion,
:data:`MAX_DEPTH`, scalar lengths) and every failure is one :class:`Problem` naming the file,
the entry (numbered from 1 in file order) and the field. No Python object tag is ever
constructed.
"""
from __future__ import annotations

import datetime as _dt
import os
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
        if event.anchor is not None:
            self._anchor_sizes[event.anchor] = self._expanded - start
        if isinstance(node, yaml.ScalarNode):
            self._check_scalar(node)
        if label is not None:
            self._labels.pop()
        return node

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

    class _BoundedLoader(_BoundedComposer, _Parser, yaml.constructor.SafeConstructor, yaml.resolver.Resolver):
        def __init__(self, stream: str) -> None:
            _Parser.__init__(self, stream)
            _BoundedComposer.__init__(self)
            yaml.constructor.SafeConstructor.__init__(self)
            yaml.resolver.Resolver.__init__(self)
else:  # pragma: no cover - PyYAML without libyaml
    class _BoundedLoader(yaml.reader.Reader, yaml.scanner.Scanner, yaml.parser.Parser,  # type: ignore[no-redef]
                         _BoundedComposer, yaml.constructor.SafeConstructor, yaml.resolver.Resolver):
        def __init__(self, stream: str) -> None:
            yaml.reader.Reader.__init__(self, stream)
            yaml.scanner.Scanner.__init__(self)
            yaml.parser.Parser.__init__(self)
            _BoundedComposer.__init__(self)
            yaml.constructor.SafeConstructor.__init__(self)
            yaml.resolver.Resolver.__init__(self)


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


_DUMPER = getattr(yaml, "CSafeDumper", yaml.SafeDumper)  # libyaml's emitter writes the same text, faster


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

"""Strict YAML loading with source locations, and schema validation that reports them.

YAML is read with ruamel.yaml. Refused before validation: files over 1 MiB, duplicate keys, tags,
anchors and aliases, syntax errors. Validation is done by pydantic models derived from
`StrictModel` (unknown keys and NaN/inf refused); each pydantic error is turned into a `Problem`
pointing at the line and column of the offending key or item.
"""

from __future__ import annotations

import io
import re
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Annotated, Any, TypeVar, get_args

from pydantic import BaseModel, ConfigDict, Field, StrictFloat, ValidationError
from ruamel.yaml import YAML
from ruamel.yaml.error import MarkedYAMLError
from ruamel.yaml.events import AliasEvent, CollectionStartEvent, ScalarEvent
from ruamel.yaml.nodes import MappingNode, Node, ScalarNode, SequenceNode
from ruamel.yaml.reader import ReaderError

from runtime.errors import InputError, Problem, did_you_mean

MAX_FILE_BYTES = 1 << 20
"""Largest YAML file accepted [bytes] (1 MiB)."""

FieldPath = tuple[str | int, ...]

Real = StrictFloat
"""A finite number; an integer is accepted, a string or boolean is not."""
PositiveReal = Annotated[StrictFloat, Field(gt=0)]
NonNegativeReal = Annotated[StrictFloat, Field(ge=0)]
Vector2 = tuple[Real, Real]
Vector3 = tuple[Real, Real, Real]


@dataclass(frozen=True)
class YamlDocument:
    """Plain data of a YAML file plus the 1-based (line, column) of every key and list item."""

    path: Path
    data: Any
    locations: Mapping[FieldPath, tuple[int, int]]

    def location(self, field_path: FieldPath) -> tuple[int, int]:
        """Location of `field_path`, or of its nearest located ancestor; (1, 1) for the root."""
        for end in range(len(field_path), 0, -1):
            found = self.locations.get(tuple(field_path[:end]))
            if found is not None:
                return found
        return (1, 1)

    def problem(self, field_path: FieldPath, message: str) -> Problem:
        line, column = self.location(field_path)
        return Problem(self.path, line, column, format_field_path(field_path), message)


def format_field_path(field_path: FieldPath) -> str:
    """`('phases', 2, 'duration')` → `phases[2].duration`."""
    text = ""
    for part in field_path:
        text += f"[{part}]" if isinstance(part, int) else (f".{part}" if text else str(part))
    return text


def _mark_problem(path: Path, error: MarkedYAMLError) -> Problem:
    mark = error.problem_mark or error.context_mark
    line, column = (mark.line + 1, mark.column + 1) if mark is not None else (0, 0)
    what = " ".join(str(x) for x in (error.context, error.problem) if x)
    return Problem(path, line, column, "", f"invalid YAML: {what}")


def _refuse_tags_and_aliases(yaml: YAML, path: Path, text: str) -> None:
    for event in yaml.parse(io.StringIO(text)):
        mark = event.start_mark
        where = (mark.line + 1, mark.column + 1)
        if isinstance(event, AliasEvent):
            raise InputError(
                [Problem(path, *where, "", f"YAML aliases are not allowed (found '*{event.anchor}')")]
            )
        if isinstance(event, ScalarEvent | CollectionStartEvent):
            if event.anchor is not None:
                raise InputError(
                    [Problem(path, *where, "", f"YAML anchors are not allowed (found '&{event.anchor}')")]
                )
            explicit_tag = event.tag is not None and not (
                isinstance(event, ScalarEvent) and event.implicit[0] and event.tag == "!"
            )
            if explicit_tag:
                raise InputError(
                    [Problem(path, *where, "", f"YAML tags are not allowed (found '{event.tag}')")]
                )


_STRING_TAG = "tag:yaml.org,2002:str"


def _collect_locations(
    path: Path, node: Node, prefix: FieldPath, out: dict[FieldPath, tuple[int, int]]
) -> None:
    """Record the 1-based location of every key and item; refuse keys that are not plain strings
    (`true`, `~`, `0x1f`, a list) and merge keys (`<<`), which would hide or rename fields."""
    if isinstance(node, MappingNode):
        for key_node, value_node in node.value:
            where = (key_node.start_mark.line + 1, key_node.start_mark.column + 1)
            field = format_field_path(prefix)
            if isinstance(key_node, ScalarNode) and key_node.value == "<<" and key_node.style is None:
                raise InputError([Problem(path, *where, field, "YAML merge keys (<<) are not allowed")])
            if not isinstance(key_node, ScalarNode) or key_node.tag != _STRING_TAG:
                shown = key_node.value if isinstance(key_node, ScalarNode) else "a collection"
                raise InputError(
                    [Problem(path, *where, field, f"keys must be text, found {shown!r} (quote it)")]
                )
            key = prefix + (str(key_node.value),)
            out[key] = (key_node.start_mark.line + 1, key_node.start_mark.column + 1)
            _collect_locations(path, value_node, key, out)
    elif isinstance(node, SequenceNode):
        for index, item in enumerate(node.value):
            key = prefix + (index,)
            out[key] = (item.start_mark.line + 1, item.start_mark.column + 1)
            _collect_locations(path, item, key, out)


def _code_point(character: object) -> int:
    """ruamel's ReaderError carries the offending character as a str or as its code point."""
    return character if isinstance(character, int) else ord(str(character))


def load_yaml(path: Path | str, raw: bytes | None = None) -> YamlDocument:
    """Read a YAML file strictly (its bytes `raw` when given: shipped to a worker that has no such
    file). Raises `InputError` naming file, line and column."""
    path = Path(path)
    try:
        raw = path.read_bytes() if raw is None else raw
    except OSError as error:
        raise InputError.single(path, f"cannot read file: {error.strerror}") from None
    if len(raw) > MAX_FILE_BYTES:
        raise InputError.single(path, f"file is {len(raw)} bytes, more than the {MAX_FILE_BYTES} allowed")
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as error:
        raise InputError.single(path, f"not UTF-8 text (byte {error.start})") from None
    try:
        yaml = YAML(typ="safe", pure=True)
        _refuse_tags_and_aliases(yaml, path, text)
        root = yaml.compose(text)
        locations: dict[FieldPath, tuple[int, int]] = {}
        data = None
        if root is not None:
            _collect_locations(path, root, (), locations)
            data = yaml.constructor.construct_document(root)
    except MarkedYAMLError as error:
        raise InputError([_mark_problem(path, error)]) from None
    except ReaderError as error:
        breaks = list(re.finditer(r"\r\n|\r|\n", text[: error.position]))  # YAML breaks lines at CR too
        line = len(breaks) + 1
        column = error.position - (breaks[-1].end() if breaks else 0) + 1
        raise InputError(
            [
                Problem(
                    path,
                    line,
                    column,
                    "",
                    f"invalid YAML: unacceptable character #x{_code_point(error.character):04x} (control characters are not allowed)",
                )
            ]
        ) from None
    if not isinstance(data, dict):
        found = "nothing (the file is empty)" if data is None else f"a {type(data).__name__}"
        raise InputError(
            [Problem(path, 1, 1, "", f"expected a mapping of keys (such as `robot: ...`), found {found}")]
        )
    return YamlDocument(path, data, locations)


class StrictModel(BaseModel):
    """Base of every schema model: unknown keys refused with a suggestion, NaN/inf refused."""

    model_config = ConfigDict(extra="forbid", allow_inf_nan=False, frozen=True, populate_by_name=True)


ModelT = TypeVar("ModelT", bound=BaseModel)


def validate(model: type[ModelT], document: YamlDocument) -> ModelT:
    """Validate `document` against `model`; every error becomes a located `Problem`."""
    try:
        return model.model_validate(document.data)
    except ValidationError as error:
        problems = []
        for item in error.errors(include_url=False):
            field_path: FieldPath = tuple(p for p in item["loc"] if not _is_tag_segment(p))
            message = item["msg"]
            if item["type"] == "extra_forbidden":
                known = _keys_at(model, field_path[:-1])
                key = str(field_path[-1])
                message = f"unknown key '{key}'{did_you_mean(key, known)}; expected one of: {', '.join(sorted(known))}"
            elif item["type"] in ("enum", "literal_error"):
                choices = re.findall(r"'([^']*)'", str(item.get("ctx", {}).get("expected", "")))
                message = f"{message}, found {item['input']!r}{did_you_mean(str(item['input']), choices)}"
            elif item["type"] == "value_error":
                message = message.removeprefix("Value error, ")
            elif item["type"] != "missing" and "input" in item and not isinstance(item["input"], dict | list):
                message = f"{message} (found {item['input']!r})"
            problems.append(document.problem(field_path, message))
        raise InputError(problems) from None


def _model_in(annotation: Any) -> type[BaseModel] | None:
    """The schema model inside an annotation such as `Foo | None`, `list[Foo]` or `dict[str, Foo]`."""
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return annotation
    for argument in get_args(annotation):
        found = _model_in(argument)
        if found is not None:
            return found
    return None


def _keys_at(model: type[BaseModel], field_path: FieldPath) -> set[str]:
    """The keys the schema allows in the mapping at `field_path` (list indices and dict keys walked through)."""
    current: type[BaseModel] | None = model
    for segment in field_path:
        if current is None:
            return set()
        if isinstance(segment, str) and segment in current.model_fields:
            current = _model_in(current.model_fields[segment].annotation)
    if current is None:
        return set()
    return set(current.model_fields) | {f.alias for f in current.model_fields.values() if f.alias}


def _is_tag_segment(segment: str | int) -> bool:
    """pydantic puts union member names such as `function-after[...]` into error locations."""
    return isinstance(segment, str) and ("[" in segment or segment.startswith(("function-", "tagged-union")))

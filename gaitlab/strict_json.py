"""JSON that every parser reads: Python's `json` writes NaN and ±Infinity, which are not JSON
(RFC 8259) and which strict readers (browsers, jq, other languages) refuse. Every JSON gaitlab
writes (check reports, table metadata, episode figures) goes through `dumps`: a non-finite number,
a limit that is off or a value that does not apply, is written as null."""

from __future__ import annotations

import json
import math
from typing import Any

import numpy as np


def finite(value: Any) -> Any:
    """`value` with every non-finite float (also numpy's) in dicts, lists and tuples replaced by None;
    numpy scalars and arrays become Python numbers and lists."""
    if isinstance(value, dict):
        return {key: finite(item) for key, item in value.items()}
    if isinstance(value, list | tuple):
        return [finite(item) for item in value]
    if isinstance(value, np.ndarray):
        return finite(value.tolist())
    if isinstance(value, np.generic):
        value = value.item()
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


def dumps(value: Any, **options: Any) -> str:
    """`json.dumps` of `finite(value)`, refusing anything non-finite that is left (`allow_nan=False`)."""
    return json.dumps(finite(value), allow_nan=False, **options)


def loads_strict(text: str | bytes) -> Any:
    """Parse JSON refusing NaN and ±Infinity (what `json.loads` accepts beyond the standard)."""

    def refuse(constant: str) -> Any:
        raise ValueError(f"not JSON: {constant}")

    return json.loads(text, parse_constant=refuse)

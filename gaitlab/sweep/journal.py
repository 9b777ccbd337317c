"""The sweep's journal: one JSON line per finished variant, appended and synced as each arrives.

Nothing is lost when a driver or a worker dies: what is in the journal is done, what is not is done by
`--resume`. A line torn by a driver killed mid-write is cut off when the journal is opened again.
Each variant is recorded once: a record for an index already there is not written again. Records are
strict JSON: a non-finite value (a check that does not apply) is written as null.
"""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any

from gaitlab import strict_json
from runtime.errors import InputError

Record = dict[str, Any]


class Journal:
    """An append-only file of records keyed by `index`."""

    def __init__(self, path: Path):
        self.path = path
        self.records: dict[int, Record] = {}
        if path.exists():
            self._read()

    def _read(self) -> None:
        data = self.path.read_bytes()
        good = 0
        for number, line in enumerate(data.split(b"\n")[:-1], start=1):
            try:
                record = json.loads(line)
            except json.JSONDecodeError as error:
                raise InputError.single(self.path, f"not a journal line: {error}", number) from None
            if not isinstance(record, dict) or not isinstance(record.get("index"), int):
                raise InputError.single(self.path, "a journal record needs an integer index", number)
            self.records.setdefault(record["index"], record)
            good += len(line) + 1
        if good < len(data):  # the last line was torn: the driver died while writing it
            with self.path.open("r+b") as stream:
                stream.truncate(good)

    def append(self, record: Record) -> bool:
        """Write `record` (one line, synced) unless its index is recorded; whether it was written."""
        index = record["index"]
        if index in self.records:
            return False
        line = (strict_json.dumps(record, sort_keys=True) + "\n").encode()
        descriptor = os.open(self.path, os.O_WRONLY | os.O_APPEND | os.O_CREAT, 0o644)
        try:
            os.write(descriptor, line)
            os.fsync(descriptor)
        finally:
            os.close(descriptor)
        self.records[index] = record
        return True

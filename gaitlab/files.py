"""Writing output files so that an interrupted or failed run leaves no partial file."""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

from runtime.errors import InputError


def write_atomically(path: Path, data: bytes) -> None:
    """Write `data` to `path` through a temporary file in the same folder and an atomic rename."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    handle, temporary = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(handle, "wb") as stream:
            stream.write(data)
            stream.flush()
            os.fsync(stream.fileno())
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(temporary, 0o666 & ~umask)  # mkstemp creates 0600; give the file the usual permissions
        os.replace(temporary, path)
    except BaseException:
        Path(temporary).unlink(missing_ok=True)
        raise


class OutputClaims:
    """The files one command writes, each from one source: a second gait of the same name in the same
    run would silently overwrite the first one's table, so it is refused instead."""

    def __init__(self) -> None:
        self._source_of: dict[Path, Path] = {}

    def refusal(self, path: Path, source: Path) -> InputError | None:
        """None when `source` may write `path`, else the error naming the source that already did."""
        first = self._source_of.setdefault(Path(path), Path(source))
        if first == Path(source):
            return None
        return InputError.single(
            source,
            f"its table {path} was already written from {first} in this run (two gaits of the same "
            "name); write them to separate folders",
        )

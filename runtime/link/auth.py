"""Authentication of the hardware link (protocol version 2, docs/hardware-protocol.md): a shared
key from a file, an HMAC-SHA256 tag over every packet, and a session the robot picks at each
handshake so that no packet of another session (a recording replayed) verifies.

The key file holds the key as hex digits (at least 32 bytes, 64 digits; whitespace around them is
ignored), e.g. `python -c "import secrets; print(secrets.token_hex(32))" > link.key; chmod 600
link.key`. It must be a regular file that neither group nor others may read or write (mode 0600 or
0400): anything else is refused before a socket is opened. The key is never printed: `LinkKey`
shows only where it came from and its length.
"""

from __future__ import annotations

import hashlib
import hmac
import secrets
import stat
from dataclasses import dataclass, field
from pathlib import Path

from runtime.errors import InputError

MIN_KEY_BYTES = 32
"""Shortest key accepted [bytes] (the SHA-256 block is 64; 32 random bytes are 256 bits)."""
SESSION_BYTES = 16
"""Size of the session field of every version-2 header [bytes]."""
TAG_BYTES = 32
"""Size of the HMAC-SHA256 tag that ends every version-2 packet [bytes]."""
NO_BINDING = b""


@dataclass(frozen=True)
class LinkKey:
    """A link key; `repr` and `str` never show its bytes."""

    secret: bytes = field(repr=False)
    source: str = "memory"
    """Where it came from (the file), for messages."""

    def __repr__(self) -> str:
        return f"LinkKey({len(self.secret)} bytes from {self.source})"

    __str__ = __repr__

    def tag(self, *parts: bytes) -> bytes:
        """HMAC-SHA256 of the concatenated `parts` [32 bytes]."""
        mac = hmac.new(self.secret, digestmod=hashlib.sha256)
        for part in parts:
            mac.update(part)
        return mac.digest()

    def verifies(self, tag: bytes, *parts: bytes) -> bool:
        """Whether `tag` is this key's tag of `parts` (compared in constant time)."""
        return hmac.compare_digest(tag, self.tag(*parts))


def load_key(path: Path | str) -> LinkKey:
    """The key in `path`; refuses a missing file, one that group or others may access, a
    non-regular file, and content that is not hex of at least `MIN_KEY_BYTES` bytes (`InputError`,
    naming the file and what was wrong, never the key)."""
    path = Path(path)
    try:
        info = path.stat()
    except OSError as error:
        raise InputError.single(path, f"cannot read the link key: {error.strerror}") from None
    if not stat.S_ISREG(info.st_mode):
        raise InputError.single(path, "the link key must be a regular file")
    mode = stat.S_IMODE(info.st_mode)
    if mode & 0o077:
        raise InputError.single(
            path,
            f"the link key file has mode {mode:04o}: group or others may access it; it must be 0600 "
            f"(chmod 600 {path})",
        )
    try:
        text = path.read_text(encoding="ascii").strip()
        secret = bytes.fromhex(text)
    except (OSError, UnicodeDecodeError, ValueError):
        raise InputError.single(
            path, "the link key must be hex digits (e.g. secrets.token_hex(32))"
        ) from None
    if len(secret) < MIN_KEY_BYTES:
        raise InputError.single(
            path, f"the link key has {len(secret)} bytes, at least {MIN_KEY_BYTES} are needed"
        )
    return LinkKey(secret, str(path))


def new_session() -> bytes:
    """A fresh random session (or HELLO nonce) [SESSION_BYTES bytes]."""
    return secrets.token_bytes(SESSION_BYTES)


@dataclass(frozen=True)
class Seal:
    """What a version-2 packet is sealed with: the key, the session written into its header, and a
    `binding` covered by the tag but not sent (a WELCOME's: the nonce of the HELLO it answers)."""

    key: LinkKey
    session: bytes
    binding: bytes = NO_BINDING

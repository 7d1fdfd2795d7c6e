"""The user's cache of things computed from shipped inputs (the demo table's spline node
derivatives): one ``.npz`` per entry, named by the SHA-256 of everything it was computed
from, so that an entry whose inputs changed is never found, let alone used.

Where: ``$LOSSOFLOAD_CACHE_DIR`` if set, else the platform's user cache directory
(``$XDG_CACHE_HOME/lossofload`` or ``~/.cache/lossofload`` on Linux,
``~/Library/Caches/lossofload`` on macOS, ``%LOCALAPPDATA%\\lossofload\\Cache`` on
Windows). Delete the directory to clear it. When it cannot be written, the entry is
computed each time and a :class:`CacheWarning` says so."""
from __future__ import annotations

import contextlib
import hashlib
import os
import sys
import warnings
from pathlib import Path
from typing import Any

import numpy as np


class CacheWarning(UserWarning):
    """The cache could not be read or written: the value was computed instead."""


def cache_dir() -> Path:
    """The cache directory (not created here)."""
    env = os.environ.get("LOSSOFLOAD_CACHE_DIR")
    if env:
        return Path(env)
    if sys.platform == "win32":
        return Path(os.environ.get("LOCALAPPDATA", Path.home() / "AppData" / "Local")) / "lossofload" / "Cache"
    if sys.platform == "darwin":
        return Path.home() / "Library" / "Caches" / "lossofload"
    return Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache") / "lossofload"


def key_of(*parts: bytes | str) -> str:
    """SHA-256 (hex) of the parts, each length-prefixed so that no two sequences collide."""
    h = hashlib.sha256()
    for part in parts:
        data = part.encode() if isinstance(part, str) else bytes(part)
        h.update(len(data).to_bytes(8, "little"))
        h.update(data)
    return h.hexdigest()


def entry_path(name: str, key: str) -> Path:
    return cache_dir() / f"{name}-{key}.npz"


def load(name: str, key: str) -> dict[str, np.ndarray] | None:
    """The arrays of entry ``name`` made from inputs with SHA-256 ``key``, or None."""
    path = entry_path(name, key)
    if not path.is_file():
        return None
    try:
        with np.load(path, allow_pickle=False) as z:
            if str(z["cache_key"]) != key:
                return None
            return {k: z[k] for k in z.files if k != "cache_key"}
    except (OSError, ValueError, KeyError) as exc:  # a damaged entry: computed again, and replaced
        warnings.warn(f"cache entry {path} could not be read ({exc}): computed again", CacheWarning, stacklevel=2)
        return None


def store(name: str, key: str, arrays: dict[str, np.ndarray]) -> Path | None:
    """Write entry ``name`` for ``key`` (atomically: a reader sees all of it or none);
    None, with a CacheWarning, when the cache cannot be written."""
    path = entry_path(name, key)
    tmp = path.with_name(f"{path.stem}.{os.getpid()}.tmp.npz")
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        contents: dict[str, Any] = {"cache_key": np.array(key), **arrays}
        np.savez(tmp, **contents)
        os.replace(tmp, path)
    except OSError as exc:
        with contextlib.suppress(OSError):
            tmp.unlink(missing_ok=True)
        warnings.warn(f"the cache {path.parent} cannot be written ({exc.strerror or exc}): {name} is computed at "
                      "each run (set LOSSOFLOAD_CACHE_DIR to a writable folder)", CacheWarning, stacklevel=2)
        return None
    return path


# -- entries kept as a file of their own format (the BEM results of lossofload.bem, NetCDF)
def file_path(name: str, key: str, suffix: str) -> Path:
    """Where entry ``name`` for ``key`` is kept as a file ending in ``suffix`` (its writer
    writes it atomically, like `store`)."""
    return cache_dir() / f"{name}-{key}{suffix}"

"""On-disk cache of solver outcomes, keyed by the solver's hash of the sub-case plus a hash of that solver's
source code.

The key covers the physical model and that solver's numerics section
(cases.hashing.solver_hash), the bytes of every Python file of the solver
package and of the shared `cases` package, so editing one solver's settings or code re-runs that solver only and
the other solver's entries stay valid. Entries are pickles written atomically
(write to a temporary file, then rename), so parallel runs sharing a cache
directory never read half a file, and an interrupted write leaves no entry.

Where it lives by default: ``$WHIRLPAIR_CACHE_DIR`` if set, else
``$XDG_CACHE_HOME/whirlpair``, else ``~/.cache/whirlpair`` (one cache per user,
whatever the working directory); ``--cache-dir`` overrides it.
"""

from __future__ import annotations

import hashlib
import importlib.util
import os
import pickle
import tempfile
from functools import cache
from pathlib import Path
from typing import Any

from cases.hashing import solver_hash
from cases.loader import SubCase

FORMAT = "whirlpair-cache-2"
"""Bumped when the pickled outcome's layout or meaning changes, so old entries simply miss (2: statuses partial
and failed for results with dropped airspeeds, recorded warnings)."""


def default_cache_dir() -> Path:
    """The per-user cache: $WHIRLPAIR_CACHE_DIR, else $XDG_CACHE_HOME/whirlpair, else ~/.cache/whirlpair."""
    if os.environ.get("WHIRLPAIR_CACHE_DIR"):
        return Path(os.environ["WHIRLPAIR_CACHE_DIR"]).expanduser()
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "whirlpair"


class CacheDirError(OSError):
    """The cache directory cannot be used (it is a file, or not writable); the message names it."""


@cache
def source_hash(module: str) -> str:
    """Digest of every .py file of an importable module or package (paths and contents, in sorted order)."""
    spec = importlib.util.find_spec(module)
    if spec is None or spec.origin is None:
        raise ModuleNotFoundError(f"no solver module '{module}'")
    if spec.submodule_search_locations:
        root = Path(next(iter(spec.submodule_search_locations)))
        files = sorted(root.rglob("*.py"))
    else:
        root, files = Path(spec.origin).parent, [Path(spec.origin)]
    digest = hashlib.sha256()
    for path in files:
        digest.update(str(path.relative_to(root)).encode())
        digest.update(b"\0")
        digest.update(path.read_bytes())
    return digest.hexdigest()[:16]


def cache_key(subcase: SubCase, solver: str, module: str, numerics_section: str | None = None) -> str:
    # `cases` code (loader, result schema) shapes every outcome too, so it enters the key beside the solver's own
    text = "|".join((FORMAT, solver, module, solver_hash(subcase, solver, numerics_section), source_hash(module),
                     source_hash("cases")))
    return hashlib.sha256(text.encode()).hexdigest()[:32]


class ResultCache:
    """Outcomes by cache key under one directory; ``ResultCache(None)`` is a cache that never hits."""

    def __init__(self, directory: Path | str | None):
        self.directory = None if directory is None else Path(directory)

    def check(self) -> None:
        """Make the directory and prove it writable, before any computing; CacheDirError names what is wrong."""
        if self.directory is None:
            return
        try:
            self.directory.mkdir(parents=True, exist_ok=True)
            handle, probe = tempfile.mkstemp(dir=self.directory, suffix=".probe")
            os.close(handle)
            os.unlink(probe)
        except FileExistsError:
            raise CacheDirError(f"{self.directory} is not a directory (a file is in the way); expected a directory "
                                "for the result cache") from None
        except NotADirectoryError:
            raise CacheDirError(f"{self.directory}: a part of the path is a file; expected a directory path") \
                from None
        except OSError as exc:
            raise CacheDirError(f"{self.directory} cannot be used ({exc.strerror or exc}); expected a writable "
                                "directory") from None

    def _path(self, key: str) -> Path:
        return self.directory / key[:2] / f"{key}.pkl"

    def get(self, key: str) -> Any | None:
        if self.directory is None:
            return None
        try:
            with open(self._path(key), "rb") as handle:
                return pickle.load(handle)
        except (OSError, pickle.UnpicklingError, EOFError, AttributeError, ImportError):
            return None  # absent, or written by an incompatible version: recompute

    def put(self, key: str, value: Any) -> None:
        if self.directory is None:
            return
        path = self._path(key)
        path.parent.mkdir(parents=True, exist_ok=True)
        handle, temporary = tempfile.mkstemp(dir=path.parent, suffix=".tmp")
        try:
            with os.fdopen(handle, "wb") as out:
                pickle.dump(value, out, protocol=pickle.HIGHEST_PROTOCOL)
            os.replace(temporary, path)
        except BaseException:  # Ctrl-C or a full disk mid-write: no half entry, no stray temporary
            try:
                os.unlink(temporary)
            except FileNotFoundError:
                pass
            raise

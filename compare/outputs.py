"""Output directories: checked before any computing, written in a staging directory, moved into place at the end.

A run's tables and report are written into a hidden staging directory beside
``--out`` (same file system, so the final move is one rename) and only then
moved into place, so a reader never sees half a run and two runs into one
directory cannot mix their tables: the second to finish either replaces the
first whole (``--force``) or is refused and keeps its own tables in the
staging directory it names. A directory that holds output of another run is
refused unless ``--force`` is given, and ``--force`` replaces only a
directory whirlpair wrote (it carries ``MARKER``), never an arbitrary one.
"""

from __future__ import annotations

import errno
import json
import os
import shutil
import tempfile
from datetime import UTC, datetime
from pathlib import Path

from cases.results import VERSION

MARKER = "whirlpair-output.json"
"""Written into every output directory: what made it (command, cases, version, time)."""

RUN_FILES = ("runs.parquet", "eigen.parquet", "trim.parquet")
"""A directory with these (and no MARKER) was written by an earlier whirlpair: it is whirlpair output too."""


class OutputError(Exception):
    """An output directory cannot be used; the message is one line naming it and what was expected."""


def is_whirlpair_output(directory: Path) -> bool:
    return (directory / MARKER).is_file() or all((directory / name).is_file() for name in RUN_FILES)


def _is_empty_dir(directory: Path) -> bool:
    return directory.is_dir() and not any(directory.iterdir())


class Staging:
    """A staging directory for one output directory; ``publish()`` moves it into place."""

    def __init__(self, out: Path, *, force: bool, command: str, replaces_itself: bool = False):
        self.out = Path(out).absolute()
        self.force = force or replaces_itself
        self.command = command
        self.published = False
        self.kept = False
        self._check(replaces_itself)
        try:
            self.out.parent.mkdir(parents=True, exist_ok=True)
            self.path = Path(tempfile.mkdtemp(prefix=f".{self.out.name}.whirlpair-", dir=self.out.parent))
        except FileExistsError:
            raise OutputError(f"--out {out}: a part of the path is a file; expected a directory path") from None
        except NotADirectoryError:
            raise OutputError(f"--out {out}: a part of the path is a file; expected a directory path") from None
        except OSError as exc:
            raise OutputError(f"--out {out}: cannot write in {self.out.parent} ({exc.strerror or exc}); expected "
                              "a writable place") from None

    def _check(self, replaces_itself: bool) -> None:
        out = self.out
        if out.exists() and not out.is_dir():
            raise OutputError(f"--out {out} is a file; expected a directory (new, empty, or a whirlpair output "
                              "with --force)")
        if not out.exists() or _is_empty_dir(out) or replaces_itself:
            return
        if not is_whirlpair_output(out):
            raise OutputError(f"--out {out} is a non-empty directory that whirlpair did not write; expected a new "
                              "or empty directory (whirlpair replaces only its own output, even with --force)")
        if not self.force:
            raise OutputError(f"--out {out} holds the output of another run; give --force to replace it, or "
                              "choose another directory")

    def publish(self, subcases: list[str]) -> Path:
        """Write the marker and move the staging directory into place (replacing a whirlpair output with force)."""
        (self.path / MARKER).write_text(json.dumps({
            "command": self.command, "subcases": subcases, "whirlpair_version": VERSION,
            "written_utc": datetime.now(UTC).isoformat(timespec="seconds")}, indent=2) + "\n")
        for _ in range(20):  # each turn loses only to another run publishing into the same place at that moment
            try:
                os.rename(self.path, self.out)  # atomic onto a missing or empty directory
                self.published = True
                return self.out
            except OSError as exc:
                if exc.errno not in (errno.ENOTEMPTY, errno.EEXIST):
                    raise
            if not (self.force and is_whirlpair_output(self.out)):
                self.kept = True
                raise OutputError(f"--out {self.out} was written by another run while this one computed; this "
                                  f"run's output is in {self.path}")
            old = Path(tempfile.mkdtemp(prefix=f".{self.out.name}.replaced-", dir=self.out.parent))
            try:
                os.rename(self.out, old / "old")
            except FileNotFoundError:
                shutil.rmtree(old, ignore_errors=True)
                continue
            try:
                os.rename(self.path, self.out)
                self.published = True
                return self.out
            except OSError as exc:
                if exc.errno not in (errno.ENOTEMPTY, errno.EEXIST):
                    raise
            finally:
                shutil.rmtree(old, ignore_errors=True)
        self.kept = True
        raise OutputError(f"--out {self.out} kept changing under other runs; this run's output is in {self.path}")

    def discard(self) -> None:
        """Remove the staging directory unless it was published or kept for the user (a lost race)."""
        if not self.published and not self.kept:
            shutil.rmtree(self.path, ignore_errors=True)

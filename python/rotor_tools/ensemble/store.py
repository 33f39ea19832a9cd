"""The row store of docs/ensembles.md ("The row"): DIR/cases.csv, append-only, and DIR/ensemble.toml,
a copy of the ensemble file.

- Rows are appended as cases finish, in any order, one line each (error messages are one line,
  case.py), flushed and fsynced per batch.
- Opening a store with the same file (same fingerprint, spec.fingerprint) resumes it: the cases
  present are skipped (Store.done). Another file into the same DIR is refused.
- A crash mid-write leaves a torn last line (no final newline): it is dropped on opening and its
  case is run again.
- A case already in the store is never appended twice (a Dask task rerun after a worker died
  returns rows that may have arrived before).
- Reals are written as repr(float), the shortest string that parses back to the same bits;
  Integers and enumerations as integers; Booleans as 0 or 1; a missing value as an empty field.
"""

from __future__ import annotations

import csv
import io
import os
import tomllib
from pathlib import Path

from .spec import fingerprint

CASES = "cases.csv"
COPY = "ensemble.toml"


class StoreError(RuntimeError):
    pass


def format_value(value) -> str:
    if value is None:
        return ""
    if isinstance(value, bool):
        return "1" if value else "0"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        return repr(value)
    return str(value)


def parse_value(text: str):
    """A field back as int, float or None (empty); the error column stays text."""
    if text == "":
        return None
    try:
        return int(text)
    except ValueError:
        return float(text)


def _check_copy(directory: Path, spec):
    copy = directory / COPY
    if copy.exists():
        try:
            theirs = fingerprint(tomllib.loads(copy.read_text(encoding="utf-8")))
        except (OSError, tomllib.TOMLDecodeError) as e:
            raise StoreError(f"{copy}: unreadable ({e})") from None
        if theirs != spec.fingerprint:
            raise StoreError(f"{directory} holds the rows of another ensemble file ({copy} differs): "
                             "choose another --out")
    else:
        copy.write_text(spec.text, encoding="utf-8")


def _drop_torn_line(path: Path) -> bool:
    """Truncates a last line without its newline (a write cut by a crash). True if it did."""
    size = path.stat().st_size
    if size == 0:
        return False
    with open(path, "rb+") as f:
        f.seek(size - 1)
        if f.read(1) == b"\n":
            return False
        # Find the last newline, reading back in blocks.
        end = size
        keep = 0
        while end > 0:
            start = max(0, end - 65536)
            f.seek(start)
            block = f.read(end - start)
            j = block.rfind(b"\n")
            if j >= 0:
                keep = start + j + 1
                break
            end = start
        f.truncate(keep)
    return True


def read(directory) -> tuple[list[str], list[dict]]:
    """(columns, rows) of DIR/cases.csv, fields as text; a torn last line is left out."""
    path = Path(directory) / CASES
    if not path.is_file():
        raise StoreError(f"{path} does not exist: not a store of rotor-ensemble run")
    data = path.read_bytes()
    if not data.endswith(b"\n"):
        data = data[: data.rfind(b"\n") + 1]
    lines = io.StringIO(data.decode("utf-8"), newline="")
    reader = csv.reader(lines)
    try:
        columns = next(reader)
    except StopIteration:
        return [], []
    rows = []
    for number, fields in enumerate(reader, start=2):
        if len(fields) != len(columns):
            raise StoreError(f"{path}:{number}: {len(fields)} fields, the header has {len(columns)}")
        rows.append(dict(zip(columns, fields)))
    return columns, rows


class Store:
    """DIR/cases.csv of one ensemble file, opened for appending."""

    def __init__(self, directory, spec):
        self.directory = Path(directory)
        self.directory.mkdir(parents=True, exist_ok=True)
        self.columns = spec.columns
        _check_copy(self.directory, spec)
        self.path = self.directory / CASES
        self.torn = False
        self.done = set()
        if self.path.exists():
            self.torn = _drop_torn_line(self.path)
            columns, rows = read(self.directory)
            if columns and columns != self.columns:
                raise StoreError(f"{self.path}: its columns {columns} are not the ensemble's {self.columns}")
            self.done = {int(r["case"]) for r in rows}
            if not columns:
                self.path.write_text("", encoding="utf-8")
        if not self.path.exists() or self.path.stat().st_size == 0:
            self._write([self.columns])

    def _write(self, records):
        buffer = io.StringIO(newline="")
        writer = csv.writer(buffer, lineterminator="\n")
        writer.writerows(records)
        with open(self.path, "a", encoding="utf-8", newline="") as f:
            f.write(buffer.getvalue())
            f.flush()
            os.fsync(f.fileno())

    def append(self, rows) -> list[dict]:
        """Appends the rows of cases not yet in the store; returns those rows."""
        new = []
        for row in rows:
            i = int(row["case"])
            if i in self.done:
                continue
            self.done.add(i)
            new.append(row)
        if new:
            self._write([[format_value(row.get(c)) for c in self.columns] for row in new])
        return new

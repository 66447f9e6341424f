"""tests/docs (room: docs): the reference tables of the docs, read from the Markdown, and the same
facts read from the program (its JSON, its --help, the Python package), for test_reference.py.

A key table is the Markdown table right after a marker line `<!-- json keys: KIND PATH -->`
(PATH `(top)` for the top level, `faults[]` for the objects of an array, `<strategy>` for any
strategy name). Its first column names the keys in backticks; `a.b` in a table of PATH names
key `b` of the object `PATH.a` (and `a` itself). docs/testing.md#reference-tables.
"""
from __future__ import annotations

import dataclasses
import json
import re
import subprocess
from pathlib import Path

MARKER = re.compile(r"^<!--\s*json keys:\s*(?P<kind>\S+)\s+(?P<path>\S+)\s*-->\s*$")
STRATEGIES = ("robot_first", "human_first", "optimal")
TOP = "(top)"


@dataclasses.dataclass
class Table:
    path: Path
    line: int                  # the marker's line
    kind: str
    object_path: str
    rows: list[list[str]]      # the body's cells
    row_lines: list[int]


def split_row(line: str) -> list[str]:
    """The cells of a Markdown table row (`\\|` is a pipe inside a cell)."""
    cells, cell, i = [], "", 0
    text = line.strip()
    if text.startswith("|"):
        text = text[1:]
    if text.endswith("|") and not text.endswith("\\|"):
        text = text[:-1]
    while i < len(text):
        if text[i] == "\\" and i + 1 < len(text) and text[i + 1] == "|":
            cell += "|"
            i += 2
            continue
        if text[i] == "|":
            cells.append(cell.strip())
            cell = ""
        else:
            cell += text[i]
        i += 1
    cells.append(cell.strip())
    return cells


def table_after(lines: list[str], index: int) -> tuple[list[list[str]], list[int]]:
    """The body rows (and their 1-based lines) of the table starting after lines[index],
    skipping blank lines before it; ([], []) when no table follows."""
    i = index + 1
    while i < len(lines) and not lines[i].strip():
        i += 1
    rows, numbers = [], []
    start = i
    while i < len(lines) and lines[i].lstrip().startswith("|"):
        if i - start >= 2:                       # after the header and the |---| line
            rows.append(split_row(lines[i]))
            numbers.append(i + 1)
        i += 1
    return rows, numbers


def key_tables(documents: list[Path]) -> list[Table]:
    out = []
    for document in documents:
        lines = document.read_text(encoding="utf-8").split("\n")
        for index, line in enumerate(lines):
            m = MARKER.match(line.strip())
            if m:
                rows, numbers = table_after(lines, index)
                out.append(Table(document, index + 1, m.group("kind"), m.group("path"), rows, numbers))
    return out


def names_in(cell: str) -> list[str]:
    return re.findall(r"`([^`]+)`", cell)


def join(path: str, key: str) -> str:
    return key if path == TOP else f"{path}.{key}"


def documented(tables: list[Table]) -> dict[tuple[str, str], dict[str, str]]:
    """(kind, object path) -> {key: where it is documented}."""
    out: dict[tuple[str, str], dict[str, str]] = {}
    for table in tables:
        for cells, number in zip(table.rows, table.row_lines):
            for name in names_in(cells[0]) if cells else []:
                where = f"{table.path.name}:{number}"
                if ".." in name or "." not in name:
                    out.setdefault((table.kind, table.object_path), {})[name] = where
                    continue
                parts = name.split(".")
                path = table.object_path
                for part in parts[:-1]:        # `joints[].name`: key `joints`, then its items' key
                    out.setdefault((table.kind, path), {})[part.removesuffix("[]")] = where
                    path = join(path, part)
                out.setdefault((table.kind, path), {})[parts[-1]] = where
    return out


def observe(value, path: str, out: dict[str, set[str]], parent_key: str = "") -> None:
    """Every object path of a JSON value and its keys (strategy names as `<strategy>`)."""
    if isinstance(value, dict):
        keys = out.setdefault(path, set())
        for key, item in value.items():
            name = "<strategy>" if parent_key == "strategies" and key in STRATEGIES else key
            keys.add(name)
            observe(item, join(path, name), out, key)
    elif isinstance(value, list):
        for item in value:
            observe(item, f"{path}[]" if path != TOP else "[]", out, parent_key)


def column_names(columns: list[str]) -> set[str]:
    """A sweep's columns as its tables write them: `S_...` for a strategy's, `q1..qn`."""
    out = set()
    for column in columns:
        for s in STRATEGIES:
            if column.startswith(s + "_"):
                column = "S_" + column[len(s) + 1:]
        out.add("q1..qn" if re.fullmatch(r"q[0-9]+", column) else column)
    return out


def csv_names(columns: list[str]) -> set[str]:
    """`solve`'s CSV columns as scenario-format.md writes them: `final_jump_<c>`, `torque_j<j>`."""
    out = set()
    for column in columns:
        column = re.sub(r"_(fx|fy|fz|mx|my|mz)$", "_<c>", column)
        out.add(re.sub(r"_j[0-9]+$", "_j<j>", column))
    return out


def series_names(columns: list[str], components: list[str]) -> set[str]:
    """A simulation's series columns as simulation.md writes them: `f_<c>`, `tau_<j>`."""
    out = set()
    for column in columns:
        head, _, tail = column.partition("_")
        if tail in components:
            out.add(f"{head}_<c>")
        elif tail.isdigit():
            out.add(f"{head}_<j>")
        else:
            out.add(column)
    return out


def run_json(cli: Path, args: list[str], cwd: Path, ok=(0,)) -> dict:
    run = subprocess.run([str(cli), *args], cwd=cwd, capture_output=True, text=True, timeout=120)
    assert run.returncode in ok, f"ftforce {' '.join(args)}: exit {run.returncode}: {run.stderr.strip()[:300]}"
    return json.loads(run.stdout)

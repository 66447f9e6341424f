"""tests/docs (room: docs): the fenced blocks of a Markdown file and the transcript matcher of
the checked examples (docs/testing.md#checked-examples). Pure text: no process is run here.

A ```console block is a transcript: `$ command` lines (continued by `> ` lines), each followed
by the output it prints (stdout and stderr together), then `[N]` when it exits with N != 0.
Expected lines match the output's lines exactly (trailing blanks ignored), except:
  `... (re)`   the rest of the line is a Python regular expression matching the whole line;
  `... (glob)` `*` any text, `?` one character (`\\*` a literal star);
  `...`        a line of its own: any number of lines (also none).
A block whose first line is `# not run by the tests: WHY` is not run (WHY is required).
"""
from __future__ import annotations

import dataclasses
import fnmatch
import re
from pathlib import Path

NOT_RUN = re.compile(r"^\s*#\s*not run by the tests:\s*(?P<why>.*\S)?\s*$")
FENCE = re.compile(r"^(?P<indent> {0,3})(?P<fence>`{3,}|~{3,})(?P<info>[^`]*)$")
EXIT = re.compile(r"^\[(?P<status>[0-9]+)\]$")
SHELLS = {"sh", "bash", "shell"}


@dataclasses.dataclass
class Block:
    """One fenced block: its info string's first word, its lines, and where it is."""
    path: Path
    lang: str
    start: int            # 1-based line of the opening fence
    lines: list[str]      # the block's lines, without the fences
    closed: bool = True

    @property
    def first_line(self) -> int:
        return self.start + 1

    @property
    def text(self) -> str:
        return "".join(line + "\n" for line in self.lines)

    def not_run_reason(self) -> str | None:
        """The reason of a `# not run by the tests: WHY` first line ("" when WHY is missing),
        or None when the block is run."""
        for line in self.lines:
            if not line.strip():
                continue
            m = NOT_RUN.match(line)
            if not m:
                return None
            return m.group("why") or ""
        return None


def blocks(path: Path) -> list[Block]:
    """Every fenced block of a Markdown file, in order (CommonMark fences: ``` or ~~~, the
    closing fence at least as long as the opening one)."""
    out: list[Block] = []
    current: Block | None = None
    fence = ""
    for number, line in enumerate(path.read_text(encoding="utf-8").split("\n"), start=1):
        if current is None:
            m = FENCE.match(line)
            if m:
                fence = m.group("fence")
                info = m.group("info").strip()
                current = Block(path, info.split()[0] if info else "", number, [])
        else:
            stripped = line.strip()
            if stripped.startswith(fence[0] * len(fence)) and set(stripped) == {fence[0]}:
                out.append(current)
                current = None
            else:
                current.lines.append(line)
    if current is not None:
        current.closed = False
        out.append(current)
    return out


# --- console transcripts ------------------------------------------------------------------

@dataclasses.dataclass
class Command:
    """One `$ command` of a console block and the output the doc shows for it."""
    block: Block
    line: int                 # 1-based line of the `$`
    command: str              # the shell text (continuation lines joined with newlines)
    expected: list[str]       # the shown output lines (masks as written; `[N]` included)
    expected_line: int        # 1-based line of the first shown output line

    @property
    def where(self) -> str:
        return f"{self.block.path.name}:{self.line}"


def commands(block: Block) -> list[Command]:
    """The commands of a console block. Lines before the first `$ ` are an error."""
    out: list[Command] = []
    lines = block.lines
    i = 0
    while i < len(lines):
        line = lines[i]
        number = block.first_line + i
        if not line.startswith("$ ") and line != "$":
            if out:
                out[-1].expected.append(line)
                i += 1
                continue
            raise ValueError(f"{block.path.name}:{number}: a console block starts with a `$ command` line, "
                             f"not {line[:60]!r}")
        text = [line[2:]]
        i += 1
        while i < len(lines) and (lines[i].startswith("> ") or lines[i] == ">"):
            text.append(lines[i][2:])
            i += 1
        out.append(Command(block, number, "\n".join(text), [], block.first_line + i))
    return out


def _glob(pattern: str, line: str) -> bool:
    regex, i = "", 0
    while i < len(pattern):
        c = pattern[i]
        if c == "\\" and i + 1 < len(pattern):
            regex += re.escape(pattern[i + 1])
            i += 2
            continue
        regex += ".*" if c == "*" else "." if c == "?" else re.escape(c)
        i += 1
    return re.fullmatch(regex, line) is not None


def line_matches(expected: str, actual: str) -> bool:
    """One expected line against one output line (both without trailing blanks)."""
    if expected.endswith(" (re)"):
        try:
            return re.fullmatch(expected[:-5], actual) is not None
        except re.error:
            return False
    if expected.endswith(" (glob)"):
        return _glob(expected[:-7], actual)
    return expected == actual


def _is_any(line: str) -> bool:
    return line == "..."


def escape(actual: str) -> str:
    """An output line as an expected line that matches exactly that line."""
    if actual == "..." or actual.endswith((" (re)", " (glob)")):
        return re.escape(actual) + " (re)"
    return actual


def output_lines(output: str) -> list[str]:
    lines = [line.rstrip() for line in output.split("\n")]
    if lines and lines[-1] == "":
        lines.pop()
    return lines


def _split_status(expected: list[str]) -> tuple[list[str], int]:
    """The shown lines without a last `[N]`, and N (0 without one): the exit status is always
    compared on its own, never taken by a `...`."""
    lines = [e.rstrip() for e in expected]
    if lines and EXIT.match(lines[-1]):
        return lines[:-1], int(lines[-1][1:-1])
    return lines, 0


def match(expected: list[str], actual: list[str], status: int = 0) -> bool:
    """Whether the expected lines (with their masks and `[N]`) match the output lines and the
    exit status exactly."""
    expected, shown_status = _split_status(expected)
    if shown_status != status:
        return False
    n, m = len(expected), len(actual)
    # ok[i][j]: expected[i:] matches actual[j:]
    ok = [[False] * (m + 1) for _ in range(n + 1)]
    ok[n][m] = True
    for i in range(n - 1, -1, -1):
        for j in range(m, -1, -1):
            if _is_any(expected[i]):
                ok[i][j] = ok[i + 1][j] or (j < m and ok[i][j + 1])
            else:
                ok[i][j] = j < m and line_matches(expected[i], actual[j]) and ok[i + 1][j + 1]
    return ok[0][0]


def updated(expected: list[str], actual: list[str], status: int = 0) -> list[str]:
    """The expected lines rewritten to match the output: the masks that still match a line
    (and every `...`) stay, the rest becomes the output's lines. An alignment that keeps the
    most expected lines (a longest common subsequence where a mask matches any line it fits)."""
    expected, _ = _split_status(expected)
    n, m = len(expected), len(actual)
    best = [[0] * (m + 1) for _ in range(n + 1)]
    for i in range(n - 1, -1, -1):
        for j in range(m, -1, -1):
            if _is_any(expected[i]):
                best[i][j] = max(best[i + 1][j] + 1, best[i][j + 1] if j < m else 0)
                continue
            options = [best[i + 1][j]]
            if j < m:
                options.append(best[i][j + 1])
                if line_matches(expected[i], actual[j]):
                    options.append(best[i + 1][j + 1] + 1)
            best[i][j] = max(options)
    out: list[str] = []
    i = j = 0
    while i < n or j < m:
        if i < n and _is_any(expected[i]):
            if j < m and best[i][j] == best[i][j + 1]:
                j += 1            # the `...` takes this line
            else:
                out.append(expected[i])
                i += 1
            continue
        if i < n and j < m and line_matches(expected[i], actual[j]) and best[i][j] == best[i + 1][j + 1] + 1:
            out.append(expected[i])
            i += 1
            j += 1
        elif i < n and best[i][j] == best[i + 1][j]:
            i += 1                # an expected line the output no longer has
        else:
            out.append(escape(actual[j]))
            j += 1
    if status != 0:
        out.append(f"[{status}]")
    return out


# Commands a test must never run, even by mistake (they build or install the project, need root,
# start services or run benchmarks): a block with one of them must be marked not run.
UNSAFE = {"make", "cmake", "ctest", "apt-get", "apt", "sudo", "dpkg", "dask", "dask-scheduler", "dask-worker",
          "valgrind", "callgrind_annotate", "chrt", "taskset", "git", "rm", "debootstrap", "chroot"}
_ASSIGNMENT = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*=\S*$")


def unsafe_commands(text: str) -> list[str]:
    """The commands of a shell text that a test must not run (first words of its simple commands,
    after variable assignments; comments ignored)."""
    found = []
    for line in text.split("\n"):
        line = line.split(" #", 1)[0] if not line.lstrip().startswith("#") else ""
        for part in re.split(r"&&|\|\||;|\|", line):
            words = part.split()
            while words and _ASSIGNMENT.match(words[0]):
                words.pop(0)
            if words and words[0].split("/")[-1] in UNSAFE:
                found.append(words[0])
    return found

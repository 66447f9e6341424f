"""tests/docs (room: docs): the set-up of the checked examples (docs/testing.md#checked-examples).

Where the program is (ctest passes FTFORCE_CLI, FTFORCE_SOURCE_DIR, FTFORCE_BUILD_DIR and
FTFORCE_WITH_MUJOCO), which documents are checked, and one sandbox per document: a temporary
folder that looks like the project folder (a copy of the tree without .git, a link to the build
folder, `ftforce` on PATH), where that document's examples run in order.
With FTFORCE_UPDATE_DOCS=1 the console blocks whose output changed are rewritten in place at
the end of the run (the masks that still match are kept): review the diff before committing.
"""
from __future__ import annotations

import os
import shutil
import sys
from pathlib import Path

import pytest

sys.dont_write_bytecode = True
os.environ.setdefault("MPLBACKEND", "Agg")  # the Python examples draw into files only
sys.path.insert(0, str(Path(__file__).resolve().parent))

import mdblocks  # noqa: E402

SOURCE_DIR = Path(os.environ.get("FTFORCE_SOURCE_DIR", Path(__file__).resolve().parents[2])).resolve()
BUILD_DIR = Path(os.environ.get("FTFORCE_BUILD_DIR", SOURCE_DIR / "build")).resolve()
CLI = Path(os.environ.get("FTFORCE_CLI", BUILD_DIR / "ftforce")).resolve()
WITH_MUJOCO = os.environ.get("FTFORCE_WITH_MUJOCO", "ON").upper() not in ("OFF", "0", "FALSE", "NO")
UPDATE = os.environ.get("FTFORCE_UPDATE_DOCS", "") not in ("", "0")

# The documents whose examples are checked: the README and every page of docs/.
DOCUMENTS = [SOURCE_DIR / "README.md", *sorted((SOURCE_DIR / "docs").glob("*.md"))]

HOW_TO_UPDATE = ("to take the program's output into the doc: FTFORCE_UPDATE_DOCS=1 ctest -R doc_examples "
                 "(in the build folder), then review `git diff` (docs/testing.md#checked-examples)")


def rel(path: Path) -> str:
    return str(path.relative_to(SOURCE_DIR))


class Sandbox:
    """A temporary project folder for one document's examples."""

    def __init__(self, root: Path):
        self.root = root
        self.work = root / "project"
        self.bin = root / "bin"
        self.home = root / "home"
        for folder in (self.work, self.bin, self.home):
            folder.mkdir()
        (self.bin / "ftforce").symlink_to(CLI)
        # A copy of the tree (about 3 MB), so that no example can write into the checkout;
        # only the build folder is a link (the examples run its programs).
        for entry in SOURCE_DIR.iterdir():
            if entry.name == ".git" or entry.name.startswith("build") or entry.resolve() == BUILD_DIR:
                continue
            if entry.is_dir() and not entry.is_symlink():
                shutil.copytree(entry, self.work / entry.name, symlinks=True)
            else:
                shutil.copy2(entry, self.work / entry.name, follow_symlinks=False)
        (self.work / "build").symlink_to(BUILD_DIR)

    def env(self) -> dict[str, str]:
        """What a user's shell in the project folder has: no FTFORCE_* or PYTHONPATH of the test."""
        env = {k: v for k, v in os.environ.items()
               if not k.startswith(("FTFORCE_", "PYTHON", "MPL", "LC_", "COLUMNS", "LINES", "TERM"))}
        env.update(PATH=f"{self.bin}:/usr/local/bin:/usr/bin:/bin", HOME=str(self.home), LC_ALL="C.UTF-8",
                   TZ="UTC", MPLBACKEND="Agg", MPLCONFIGDIR=str(self.home / "matplotlib"),
                   PYTHONDONTWRITEBYTECODE="1")
        return env


@pytest.fixture(scope="session")
def sandboxes(tmp_path_factory):
    made: dict[Path, Sandbox] = {}

    def get(document: Path) -> Sandbox:
        if document not in made:
            made[document] = Sandbox(tmp_path_factory.mktemp(document.stem.replace(".", "_")))
        return made[document]
    return get


@pytest.fixture(scope="session", autouse=True)
def _cli_built():
    if not CLI.exists():
        pytest.exit(f"the ftforce CLI is not built ({CLI}); build it first (cmake --build build)", returncode=1)


# --- FTFORCE_UPDATE_DOCS=1: the rewritten outputs, applied once at the end --------------------

_UPDATES: dict[Path, list[tuple[int, int, list[str]]]] = {}


def record_update(command: mdblocks.Command, lines: list[str]) -> None:
    """Replaces the shown output of `command` (its lines [expected_line, +len)) at the end."""
    _UPDATES.setdefault(command.block.path, []).append(
        (command.expected_line, len(command.expected), lines))


def pytest_sessionfinish(session, exitstatus):
    for path, edits in _UPDATES.items():
        lines = path.read_text(encoding="utf-8").split("\n")
        for first, count, new in sorted(edits, reverse=True):
            lines[first - 1:first - 1 + count] = new
        path.write_text("\n".join(lines), encoding="utf-8")
        print(f"\nftforce docs: rewrote {len(edits)} output(s) in {rel(path)}", file=sys.stderr)

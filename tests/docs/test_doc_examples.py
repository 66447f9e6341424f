"""tests/docs (room: docs): the command examples of README.md and docs/*.md, run.

- ```console blocks: each `$ command` runs (bash, in the document's sandbox, stdout and stderr
  together) and its output must match the lines the doc shows (mdblocks.py: masks, `[N]`);
- ```sh blocks: every command runs, in order, and must exit 0 (their output is not shown, so
  not compared): an option, a file or a command the program no longer has fails;
- every block that shows a transcript (`$ ` lines) or the CLI's messages (`ftforce: ...`) must be
  a console block, and a block that is not run says why in its first line.
How to write one: docs/testing.md#checked-examples.
"""
from __future__ import annotations

import difflib
import subprocess

import pytest

import mdblocks
from conftest import DOCUMENTS, HOW_TO_UPDATE, UPDATE, WITH_MUJOCO, record_update, rel

TIMEOUT = 120  # s, per command


def _console_commands():
    for document in DOCUMENTS:
        for block in mdblocks.blocks(document):
            if block.lang == "console" and block.not_run_reason() is None:
                try:
                    found = mdblocks.commands(block)
                except ValueError:
                    continue  # test_blocks_are_well_formed names it
                for command in found:
                    yield pytest.param(command, id=f"{rel(document)}:{command.line}")


def _shell_blocks():
    for document in DOCUMENTS:
        for block in mdblocks.blocks(document):
            if block.lang in mdblocks.SHELLS and block.not_run_reason() is None:
                yield pytest.param(block, id=f"{rel(document)}:{block.start}")


def _needs_mujoco(text: str) -> bool:
    return "simulate" in text


def _refuse_unsafe(text: str, where: str) -> None:
    unsafe = mdblocks.unsafe_commands(text)
    if unsafe:
        pytest.fail(f"{where}: `{unsafe[0]}` is not run by a test (it builds, installs, needs root or other machines, "
                    f"or changes the tree): make the block's first line `# not run by the tests: WHY`", pytrace=False)


@pytest.mark.parametrize("command", list(_console_commands()))
def test_console_example(command, sandboxes):
    if not WITH_MUJOCO and _needs_mujoco(command.command):
        pytest.skip("a build without MuJoCo (FTFORCE_WITH_MUJOCO=OFF) has no `ftforce simulate`")
    _refuse_unsafe(command.command, f"{rel(command.block.path)}:{command.line}")
    box = sandboxes(command.block.path)
    try:
        run = subprocess.run(["bash", "-c", command.command], cwd=box.work, env=box.env(), stdin=subprocess.DEVNULL,
                             stdout=subprocess.PIPE, stderr=subprocess.STDOUT, timeout=TIMEOUT)
    except subprocess.TimeoutExpired:
        pytest.fail(f"{rel(command.block.path)}:{command.line}: `{command.command}` ran longer than {TIMEOUT} s",
                    pytrace=False)
    actual = mdblocks.output_lines(run.stdout.decode("utf-8", "backslashreplace"))
    if mdblocks.match(command.expected, actual, run.returncode):
        return
    new = mdblocks.updated(command.expected, actual, run.returncode)
    if UPDATE:
        record_update(command, new)
    diff = "\n".join(difflib.unified_diff(
        [e.rstrip() for e in command.expected], new, lineterm="",
        fromfile=f"{rel(command.block.path)}:{command.expected_line} (the doc)", tofile="the program's output"))
    pytest.fail(f"{rel(command.block.path)}:{command.line}: the output of `{command.command}` is not what the "
                f"doc shows ('-' the doc, '+' the program; the masks that still match are kept):\n{diff}\n"
                f"{'rewritten in the doc at the end of this run (FTFORCE_UPDATE_DOCS=1)' if UPDATE else HOW_TO_UPDATE}",
                pytrace=False)


@pytest.mark.parametrize("block", list(_shell_blocks()))
def test_shell_example(block, sandboxes):
    if not WITH_MUJOCO and _needs_mujoco(block.text):
        pytest.skip("a build without MuJoCo (FTFORCE_WITH_MUJOCO=OFF) has no `ftforce simulate`")
    _refuse_unsafe(block.text, f"{rel(block.path)}:{block.start}")
    box = sandboxes(block.path)
    # Line 1 reports the failing command with its line in the doc; line 2 stops there.
    offset = block.first_line - 3
    script = (f"trap 'echo \"ftforce-docs: line $((LINENO + {offset})): exit $?: $BASH_COMMAND\" >&2' ERR\n"
              "set -e -o pipefail\n" + block.text)
    try:
        run = subprocess.run(["bash", "-c", script], cwd=box.work, env=box.env(), stdin=subprocess.DEVNULL,
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, timeout=TIMEOUT)
    except subprocess.TimeoutExpired:
        pytest.fail(f"{rel(block.path)}:{block.start}: the block ran longer than {TIMEOUT} s", pytrace=False)
    if run.returncode != 0:
        stderr = run.stderr.decode("utf-8", "backslashreplace").strip().split("\n")
        where = next((line for line in reversed(stderr) if line.startswith("ftforce-docs: line ")), "")
        pytest.fail(f"{rel(block.path)}:{block.start}: a command of this sh block failed "
                    f"({where.removeprefix('ftforce-docs: ') or f'exit {run.returncode}'}); what it printed on stderr:\n"
                    + "\n".join(line for line in stderr[-15:] if not line.startswith("ftforce-docs: ")) +
                    "\nFix the command in the doc, or, if it cannot run in a test, make its first line "
                    "`# not run by the tests: WHY` (docs/testing.md#checked-examples)", pytrace=False)


@pytest.mark.parametrize("document", DOCUMENTS, ids=rel)
def test_blocks_are_well_formed(document):
    """Every transcript is a console block that parses; every block that is not run says why."""
    problems = []
    for block in mdblocks.blocks(document):
        where = f"{rel(document)}:{block.start}"
        if not block.closed:
            problems.append(f"{where}: the fenced block is never closed")
            continue
        reason = block.not_run_reason()
        if reason == "":
            problems.append(f"{where}: `# not run by the tests:` needs the reason after the colon")
        if block.lang == "console":
            if reason is None:
                try:
                    mdblocks.commands(block)
                except ValueError as e:
                    problems.append(str(e).replace(block.path.name, rel(document), 1))
            continue
        shows = [line for line in block.lines if line.startswith("$ ") or line.startswith("ftforce: ")]
        if shows:
            problems.append(f"{where}: a ```{block.lang} block shows a transcript or the CLI's output "
                            f"({shows[0][:50]!r}): make it a ```console block, which the tests run")
    assert not problems, "\n".join(problems)

"""tests/docs (room: docs): the ```python blocks of README.md and docs/*.md, run in order.

Each document's blocks share one namespace and run in the document's sandbox (a temporary
project folder, conftest.py), so a snippet may use what an earlier one of the same page made.
A block of `>>>` lines is a doctest: where the doc shows a result under a line, the result
must match it (doctest's ELLIPSIS and NORMALIZE_WHITESPACE: `...` stands for any text);
a line without a shown result is only run. Any other block runs as a script.
A block whose first line is `# not run by the tests: WHY` is not run.
"""
from __future__ import annotations

import doctest
import io
import sys
import traceback

import pytest

import mdblocks
from conftest import DOCUMENTS, WITH_MUJOCO, rel

_STATE: dict = {}   # document -> {"namespace": dict, "failed": "where" or None}


@pytest.fixture(scope="module", autouse=True)
def _close_clusters():
    """A page may start a Dask cluster (python.md's LocalCluster): closed after the last block."""
    yield
    for state in _STATE.values():
        for value in list(state["namespace"].values()):
            if type(value).__name__ in ("Client", "LocalCluster"):
                value.close()


def _python_blocks():
    for document in DOCUMENTS:
        for block in mdblocks.blocks(document):
            if block.lang == "python" and block.not_run_reason() is None:
                yield pytest.param(block, id=f"{rel(document)}:{block.start}")


class _Checker(doctest.OutputChecker):
    """A line whose result the doc does not show is only run."""

    def check_output(self, want, got, optionflags):
        return want == "" or super().check_output(want, got, optionflags)


def _run_doctest(block, namespace) -> str | None:
    parser = doctest.DocTestParser()
    name = rel(block.path)
    test = doctest.DocTest(parser.get_examples(block.text, name), namespace, name, name, block.start, block.text)
    out = io.StringIO()
    runner = doctest.DocTestRunner(checker=_Checker(),
                                   optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE | doctest.FAIL_FAST)
    result = runner.run(test, out=out.write, clear_globs=False)
    namespace.update(test.globs)  # DocTest runs in a copy of the namespace
    return out.getvalue() if result.failed else None


def _run_script(block, namespace) -> str | None:
    # Padded so that a traceback names the doc's own line numbers.
    code = compile("\n" * block.start + block.text, rel(block.path), "exec")
    try:
        exec(code, namespace)
    except Exception:
        kind, value, tb = sys.exc_info()
        frames = [f for f in traceback.extract_tb(tb) if f.filename == rel(block.path)]
        where = f"{rel(block.path)}:{frames[-1].lineno}" if frames else rel(block.path)
        return f"{where}: {kind.__name__}: {value}\n" + "".join(traceback.format_exception(kind, value, tb)[-6:])
    return None


@pytest.mark.parametrize("block", list(_python_blocks()))
def test_python_example(block, sandboxes, monkeypatch):
    if not WITH_MUJOCO and "simulate" in block.text:
        pytest.skip("a build without MuJoCo (FTFORCE_WITH_MUJOCO=OFF) has no ftforce.simulate")
    state = _STATE.setdefault(block.path, {"namespace": {"__name__": "__doc__"}, "failed": None})
    if state["failed"]:
        pytest.skip(f"the block at {state['failed']} of the same page failed first")
    box = sandboxes(block.path)
    monkeypatch.chdir(box.work)
    lines = [line for line in block.lines if line.strip()]
    doctest_block = bool(lines) and lines[0].lstrip().startswith(">>>")
    problem = (_run_doctest if doctest_block else _run_script)(block, state["namespace"])
    if "matplotlib.pyplot" in sys.modules:
        sys.modules["matplotlib.pyplot"].close("all")
    if problem:
        state["failed"] = f"{rel(block.path)}:{block.start}"
        pytest.fail(f"{rel(block.path)}:{block.start}: this Python example fails (the page's earlier blocks ran "
                    f"before it, in a temporary project folder):\n{problem}\nFix the example or the program; an example "
                    "that cannot run in a test starts with `# not run by the tests: WHY` "
                    "(docs/testing.md#checked-examples)", pytrace=False)


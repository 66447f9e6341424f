"""ftforce.fault_table and ftforce.sweep against the CLI (`ftforce faults --format json`,
`ftforce sweep` CSV): the same document, the same columns and values row for row (parsed here
by Python's csv module and float(), independently of pandas), and the CLI's error messages.
The distributed sweep is in test_distributed.py."""
import csv
import io
import math
import subprocess

import numpy as np
import pytest
from hypothesis import given, strategies as st

import ftforce
from conftest import CLI, SCENARIOS

CASE2 = SCENARIOS / "paper_case2.yaml"


def cli_text(*args):
    if not CLI.exists():
        pytest.skip(f"the ftforce CLI is not built ({CLI})")
    out = subprocess.run([str(CLI), *map(str, args)], check=True, capture_output=True, text=True)
    return out.stdout


def cli_error(*args):
    out = subprocess.run([str(CLI), *map(str, args)], capture_output=True, text=True)
    assert out.returncode == 2, out
    prefix = "ftforce: error: "
    assert out.stderr.startswith(prefix)
    return out.stderr[len(prefix):].strip()


def assert_frame_is_csv(df, text):
    """Every cell of the DataFrame equals the CLI's CSV cell: text as text, numbers exactly."""
    rows = list(csv.reader(io.StringIO(text)))
    header, body = rows[0], rows[1:]
    assert list(df.columns) == header
    assert len(df) == len(body)
    for c, name in enumerate(header):
        column = df[name].tolist()
        for r, row in enumerate(body):
            cell, value = row[c], column[r]
            if isinstance(value, str):
                assert value == cell, (name, r)
            elif cell == "":
                assert math.isnan(value), (name, r, value)
            else:
                assert float(value) == float(cell), (name, r, value, cell)


@pytest.fixture
def case(tmp_path):
    """Case II with every single and double fault of the arm joints (6 fault sets)."""
    path = tmp_path / "case.yaml"
    path.write_text(CASE2.read_text().replace("faults:\n  - [2]\n", "faults: {up_to: 2}\n"))
    return path


def test_fault_table_equals_cli_faults_json(cli, case):
    for extra in ([], ["--up-to", "1"], ["--up-to", "3"]):
        ref = cli("faults", case, "--format", "json", *extra)
        up_to = int(extra[1]) if extra else None
        table = ftforce.fault_table(case, up_to=up_to)
        assert table == ref
        assert table == ftforce.fault_table(ftforce.load_scenario(case), up_to=up_to)
    table = ftforce.fault_table(case)
    # Worst first by the optimal strategy's final jump; the summary's counts by a plain loop.
    finals = [f["strategies"]["optimal"]["final_jump_norm"] for f in table["faults"]]
    assert finals == sorted(finals, reverse=True)
    ok = sum(f["strategies"]["optimal"]["status"] == "ok" for f in table["faults"])
    assert table["summary"]["strategies"]["optimal"]["recoverable"] == ok
    assert table["summary"]["fault_sets"] == 6


def test_fault_table_bad_up_to(case):
    message = cli_error("faults", case, "--up-to", "4")
    with pytest.raises(ValueError) as info:
        ftforce.fault_table(case, up_to=4)
    assert str(info.value) == message
    with pytest.raises(ValueError, match="up_to: expected"):
        ftforce.fault_table(case, up_to=1.5)


@pytest.mark.parametrize("args, kwargs", [
    (["--grid", "2:40:80:5,3:-10:30:4"], dict(grid="2:40:80:5,3:-10:30:4")),
    (["--grid", "2:40:80:5,3:-10:30:4"], dict(grid=[(2, 40, 80, 5), (3, -10, 30, 4)])),
    (["--grid", "1:0:30:3", "--per-fault"], dict(grid="1:0:30:3", per_fault=True)),
    (["--samples", "40", "--seed", "7"], dict(samples=40, seed=7)),
    (["--samples", "25"], dict(samples=25)),
    (["--samples", "12", "--seed", "3", "--per-fault"], dict(samples=12, seed=3, per_fault=True)),
])
def test_sweep_equals_cli_csv(case, args, kwargs):
    text = cli_text("sweep", case, *args)
    for threads in (None, 1, 2):
        df = ftforce.sweep(case, threads=threads, **kwargs)
        assert_frame_is_csv(df, text)


def test_sweep_path_with_t_and_infeasible_poses(tmp_path, case):
    path = tmp_path / "path.csv"
    # The last pose breaks the human's limit before any fault: a row with its status.
    path.write_text("t,q1,q2,q3,q4,q5,q6\n0,25,60,10,0,0,0\n0.5,25,61,10,0,0,0\n1.0,25,62,11,0,0,0\n")
    for per_fault in (False, True):
        extra = ["--per-fault"] if per_fault else []
        text = cli_text("sweep", case, "--path", path, *extra)
        df = ftforce.sweep(case, path=path, per_fault=per_fault)
        assert_frame_is_csv(df, text)
        assert list(df.columns[:3]) == ["pose", "t", "q1"]
    bad = tmp_path / "bad.yaml"
    bad.write_text(case.read_text().replace("force: [5, 10, 5]", "force: [50, 10, 5]"))
    text = cli_text("sweep", bad, "--path", path)
    df = ftforce.sweep(bad, path=path)
    assert_frame_is_csv(df, text)
    assert set(df["status"]) == {"infeasible_before_fault"}
    assert df["rank"].isna().all() and (df["worst_jump_at_fault_locked"] == "").all()


def test_sweep_rows_equal_the_fault_table_at_each_pose(case):
    """Independent of the CLI: each row's worst entries are the fault table's at that pose."""
    df = ftforce.sweep(case, grid="2:50:70:3")
    for _, row in df.iterrows():
        moved = case.parent / "moved.yaml"
        moved.write_text(case.read_text().replace("q: [25, 60, 10", f"q: [25, {row['q2']!r}, 10"))
        table = ftforce.fault_table(moved)
        worst = table["summary"]["strategies"]["optimal"]["worst"]
        assert row["optimal_worst_final_jump"] == worst["final_jump_norm"]
        assert row["optimal_worst_locked"] == "+".join(map(str, worst["locked"]))
        assert row["fault_sets"] == table["summary"]["fault_sets"]


@given(st.lists(st.tuples(st.floats(-100, 100), st.floats(-100, 100), st.integers(1, 4)),
                min_size=1, max_size=2),
       st.integers(0, 2**64 - 1))
def test_sweep_property_grid_and_seed(tmp_path_factory, axes, seed):
    """Random grids over joints 2 and 3 and random seeds: the DataFrame is the CLI's CSV."""
    folder = tmp_path_factory.mktemp("prop")
    case = folder / "case.yaml"
    case.write_text(CASE2.read_text())
    grid = ",".join(f"{j + 2}:{a!r}:{b!r}:{n}" for j, (a, b, n) in enumerate(axes))
    assert_frame_is_csv(ftforce.sweep(case, grid=grid, threads=2), cli_text("sweep", case, "--grid", grid))
    assert_frame_is_csv(ftforce.sweep(case, samples=3, seed=seed),
                        cli_text("sweep", case, "--samples", "3", "--seed", str(seed)))


def test_sweep_grid_order_and_units(case):
    df = ftforce.sweep(case, grid="2:0:10:2,3:5:6:2")
    assert df["q2"].tolist() == [0, 0, 10, 10] and df["q3"].tolist() == [5, 6, 5, 6]
    assert (df["q1"] == 25).all()  # the scenario's q, in its unit (deg)
    assert df["pose"].tolist() == [0, 1, 2, 3]


@pytest.mark.parametrize("args, kwargs", [
    (["--grid", "2:0:1"], dict(grid="2:0:1")),
    (["--grid", "9:0:1:3"], dict(grid="9:0:1:3")),
    (["--grid", "2:0:1:0"], dict(grid="2:0:1:0")),
    (["--grid", "2:a:1:3"], dict(grid="2:a:1:3")),
    (["--grid", "2:1e999:1:3"], dict(grid="2:1e999:1:3")),
    (["--grid", "2:0:1:3,2:0:1:3"], dict(grid="2:0:1:3,2:0:1:3")),
    (["--samples", "0"], dict(samples=0)),
    (["--samples", "5", "--seed", "-1"], dict(samples=5, seed=-1)),
    (["--seed", "3", "--grid", "2:0:1:2"], dict(seed=3, grid="2:0:1:2")),
    (["--samples", "5", "--grid", "2:0:1:2"], dict(samples=5, grid="2:0:1:2")),
    ([], dict()),
])
def test_sweep_errors_have_the_cli_message(case, args, kwargs):
    message = cli_error("sweep", case, *args)
    with pytest.raises(ValueError) as info:
        ftforce.sweep(case, **kwargs)
    assert str(info.value) == message


def test_sweep_path_errors_have_the_cli_message(tmp_path, case):
    for name, text in [("short.csv", "q1,q2,q3,q4,q5,q6\n1,2,3\n"), ("header.csv", "a,b\n1,2\n"),
                       ("nan.csv", "q1,q2,q3,q4,q5,q6\n1,2,x,4,5,6\n"), ("empty.csv", "q1,q2,q3,q4,q5,q6\n")]:
        path = tmp_path / name
        path.write_text(text)
        message = cli_error("sweep", case, "--path", path)
        with pytest.raises(ValueError) as info:
            ftforce.sweep(case, path=path)
        assert str(info.value) == message
    missing = tmp_path / "missing.csv"
    with pytest.raises(ValueError) as info:
        ftforce.sweep(case, path=missing)
    assert str(info.value) == cli_error("sweep", case, "--path", missing)


def test_sweep_argument_errors(tmp_path, case):
    torque = tmp_path / "torque.yaml"
    torque.write_text(case.read_text().replace("  force: [45, 70, 5]\n", "  torque: [1, 2, 3]\n"))
    with pytest.raises(ValueError) as info:
        ftforce.sweep(torque, samples=3)
    assert str(info.value) == cli_error("sweep", torque, "--samples", "3")
    with pytest.raises(ValueError, match="threads: expected None or a number >= 1"):
        ftforce.sweep(case, samples=3, threads=0)
    with pytest.raises(ValueError, match="samples: expected a whole number"):
        ftforce.sweep(case, samples=2.5)
    with pytest.raises(ValueError, match="grid: expected"):
        ftforce.sweep(case, grid=[(2, "a", 1)])
    with pytest.raises(FileNotFoundError):
        ftforce.sweep(tmp_path / "nope.yaml", samples=3)


def test_sweep_json_text_equals_cli(case):
    """The binding's JSON text (the library's RowWriter) is the CLI's, byte for byte."""
    from ftforce import _core

    sc = ftforce.load_scenario(case)
    spec = dict(grid="2:40:80:3", samples="", seed="", path="", path_text=None)
    assert _core._sweep_text(sc, per_fault=False, format="json", **spec) == \
        cli_text("sweep", case, "--grid", "2:40:80:3", "--format", "json")
    assert _core._sweep_text(sc, per_fault=True, threads=2, **spec) == \
        cli_text("sweep", case, "--grid", "2:40:80:3", "--per-fault")
    # A slice keeps the global pose index.
    part = _core._sweep_text(sc, per_fault=False, begin=1, end=2, **spec).splitlines()
    whole = cli_text("sweep", case, "--grid", "2:40:80:3").splitlines()
    assert part == [whole[0], whole[2]]
    assert np.isfinite(ftforce.sweep(case, grid="2:40:80:3")["optimal_worst_final_jump"]).all()


def test_sweep_releases_the_gil(case):
    # While one Python thread runs a sweep, the main thread keeps running Python code: some of
    # its clock readings fall well inside the sweep (none could, were the GIL held throughout).
    import threading
    import time

    span = {}

    def run():
        span["start"] = time.perf_counter()
        span["df"] = ftforce.sweep(case, samples=1000, seed=1, threads=1)
        span["end"] = time.perf_counter()

    worker = threading.Thread(target=run)
    worker.start()
    ticks = []
    while worker.is_alive():
        ticks.append(time.perf_counter())
    worker.join()
    assert len(span["df"]) == 1000
    start, end = span["start"], span["end"]
    assert [t for t in ticks if start + 0.2 * (end - start) < t < end - 0.2 * (end - start)]


def test_ctrl_c_stops_a_sweep(case):
    """SIGINT to a process in a long sweep: KeyboardInterrupt within seconds, not at the end."""
    import os
    import signal
    import sys
    import time

    code = ("import sys, ftforce; print('started', flush=True); "
            f"ftforce.sweep({str(case)!r}, samples=10**9, threads=2)")
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(p for p in sys.path if p))
    child = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                             text=True, env=env)
    try:
        assert child.stdout.readline().strip() == "started"
        time.sleep(1.0)  # into the sweep
        child.send_signal(signal.SIGINT)
        sent = time.monotonic()
        _, err = child.communicate(timeout=20)
        assert time.monotonic() - sent < 10
    finally:
        if child.poll() is None:
            child.kill()
            child.communicate()
    assert child.returncode != 0
    assert "KeyboardInterrupt" in err


def test_public_functions_have_stubs_and_docstrings():
    """Every name ftforce and ftforce.distributed export is in their .pyi stubs and documented."""
    import ast
    from pathlib import Path

    import ftforce.distributed

    folder = Path(ftforce.__file__).parent
    for module, stub in ((ftforce, "__init__.pyi"), (ftforce.distributed, "distributed.pyi")):
        tree = ast.parse((folder / stub).read_text())
        names = {n.name for n in tree.body if isinstance(n, (ast.FunctionDef, ast.ClassDef))}
        names |= {a.asname or a.name for n in tree.body if isinstance(n, ast.ImportFrom) for a in n.names}
        names |= {n.target.id for n in tree.body if isinstance(n, ast.AnnAssign)}  # constants: MAX_TASKS: int
        for name in module.__all__:
            assert name in names, f"{stub} lacks {name}"
            value = getattr(module, name)
            if callable(value):
                assert (value.__doc__ or "").strip(), f"{module.__name__}.{name} has no docstring"


def test_rows_do_not_depend_on_threads_on_a_redundant_task():
    """The Panda's 6-D wrench (the optimum iterates, and warm starts would move its last
    digits): one thread, two threads and two halves give the same rows, bit for bit."""
    panda = SCENARIOS / "panda_wrench.yaml"
    one = ftforce.sweep(panda, samples=3000, seed=4, threads=1)
    two = ftforce.sweep(panda, samples=3000, seed=4, threads=2)
    assert one.equals(two)
    from ftforce import _core

    spec = dict(grid="", samples="3000", seed="4", path="", path_text=None)
    sc = ftforce.load_scenario(panda)
    whole = _core._sweep_text(sc, per_fault=False, threads=1, **spec).splitlines()
    halves = (_core._sweep_text(sc, per_fault=False, threads=2, begin=0, end=1500, **spec).splitlines()
              + _core._sweep_text(sc, per_fault=False, threads=2, begin=1500, end=3000, **spec).splitlines()[1:])
    assert halves == whole
    assert whole == cli_text("sweep", panda, "--samples", "3000", "--seed", "4", "--threads", "2").splitlines()

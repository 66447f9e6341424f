"""Issue 26's Python rows ("bad days, round two"), each against what the CLI or the C++ API
does with the same input: pickle and copy of Chain, Solver, Scenario and Result give the same
numbers bit for bit; arguments the CLI refuses are refused (an empty or repeated fault set,
an empty joint list, a bool as a grid joint, NaN in frames' q); the thread budget; the input
cap on path files; and Ctrl-C stopping solve_batch (a child interpreter, signalled by the test).
The distributed rows are in test_distributed.py."""
import copy
import os
import pickle
import signal
import stat
import subprocess
import sys
import textwrap
import time
import warnings

import numpy as np
import pytest

import ftforce
from conftest import SCENARIOS

CASE2 = SCENARIOS / "paper_case2.yaml"
PANDA = SCENARIOS / "panda_wrench.yaml"


def same(a, b):
    """Equal bit for bit (NaN where the other has NaN)."""
    a, b = np.asarray(a), np.asarray(b)
    return a.shape == b.shape and a.dtype == b.dtype and np.array_equal(a, b, equal_nan=a.dtype.kind == "f")


def roundtrips(value):
    """pickle (every protocol), copy.copy and copy.deepcopy of value."""
    out = [pickle.loads(pickle.dumps(value, protocol=p)) for p in range(2, pickle.HIGHEST_PROTOCOL + 1)]
    return out + [copy.copy(value), copy.deepcopy(value)]


# ---- row 17: pickle and copy -------------------------------------------------------------------

CHAIN_PROPERTIES = ["name", "description", "dof", "joint_names", "joint_types", "has_inertials", "gravity",
                    "base", "tool"]


@pytest.mark.parametrize("chain", [ftforce.robot(n) for n in ftforce.robot_names()] + [
    ftforce.robot("panda").with_tool(np.array([[0, -1, 0, 0.1], [1, 0, 0, 0], [0, 0, 1, 0.2], [0, 0, 0, 1.0]]))
    .with_gravity([0.5, 0, -9.7]),
    ftforce.dh([{"a": 0.4, "alpha": 0.0, "type": "prismatic", "theta": 0.3, "q_min": 0, "q_max": 1, "torque_limit": 50},
                [0.3, 0.1, 0.2, 0.05]], convention="modified", name="mixed")],
    ids=lambda c: c.name)
def test_chain_pickles_and_copies_to_the_same_model(chain):
    rng = np.random.default_rng(7)
    qs = rng.uniform(-2, 2, size=(20, chain.dof))
    for other in roundtrips(chain):
        assert type(other) is ftforce.Chain and other is not chain
        for name in CHAIN_PROPERTIES:
            assert same(getattr(other, name), getattr(chain, name)), name
        for a, b in zip(other.limits + other.torque_limits, chain.limits + chain.torque_limits):
            assert same(a, b)
        for q in qs:
            assert same(other.forward_kinematics(q), chain.forward_kinematics(q))
            assert same(other.jacobian(q, "base"), chain.jacobian(q, "base"))
            if chain.has_inertials:
                assert same(other.gravity_torque(q), chain.gravity_torque(q))
            for key, frames in chain.frames(q).items():
                assert same(other.frames(q)[key], frames), key


def test_solver_and_result_pickle_and_copy_to_the_same_answers():
    sc = ftforce.load_scenario(PANDA)
    limits = (np.full(7, -40.0), np.full(7, 40.0))
    makers = [sc.solver, lambda: ftforce.Solver(
        sc.chain, components=["fx", "fy", "fz", "mx", "my", "mz"], joints=[0, 1, 2, 3, 4, 5, 6], frame="base",
        torque_limits=limits, gravity=False, prefer="human", tie_tolerance=0.0, jump_tolerance=1e-8,
        max_iterations=50, fast_paths=False)]
    state = sc.state()
    cases = [(f, s) for f in ([1], [0, 3], [6]) for s in ("robot_first", "human_first", "optimal")]

    def answers(solver):
        # The optimum's last bits depend on the working sets kept from the solves before
        # (warm starts): compare sequences that start from the same history.
        out = []
        for f, s in cases:
            r = solver.solve(**state, faults=f, strategy=s)
            out.append([getattr(r, n) for n in ("status", "final_jump_norm", "final_jump", "torque", "human_force",
                                                "jump_at_fault", "human_change", "torque_violation")])
        return out

    def equal(a, b):
        return all(same(x, y) if not isinstance(x, list) else x == y for ra, rb in zip(a, b) for x, y in zip(ra, rb))

    results = []
    for make in makers:
        original = make()
        fresh = answers(make())
        assert equal(answers(original), fresh)
        for protocol in range(2, pickle.HIGHEST_PROTOCOL + 1):
            other = pickle.loads(pickle.dumps(original, protocol=protocol))
            assert type(other) is ftforce.Solver and not other.has_state  # no state: the next solve sets it
            for name in ("components", "joints", "frame", "task_size", "task_joint_count", "torque_min",
                         "torque_max", "motor_torque_bounded"):
                assert same(getattr(other, name), getattr(original, name)), name
            assert equal(answers(other), fresh)  # a Solver as new
        # copy and deepcopy keep the state and the warm starts: they continue as the original.
        for other in (copy.copy(original), copy.deepcopy(original)):
            assert other.has_state and same(other.task_force, original.task_force)
            assert equal(answers(other), answers(original))
        results += [original.solve(**state, faults=f, strategy=s) for f, s in cases]
    # Results: every property, answered ones and one without an answer.
    failed = makers[0]().solve(np.full(7, np.nan), manipulator_force=np.zeros(6), faults=[1])
    assert failed.status < 0 and failed.message
    for r in results + [failed]:
        for other in roundtrips(r):
            assert type(other) is ftforce.Result
            for name in ("status", "status_name", "message", "strategy", "faults", "rank_after", "jump_at_fault",
                         "torque", "torque_change", "manipulator_force", "human_force", "human_change",
                         "final_jump", "final_jump_norm", "locked", "human_saturated", "human_active",
                         "torque_active", "torque_violation", "motor_torque_bounded", "iterations"):
                a, b = getattr(other, name), getattr(r, name)
                assert (a == b) if isinstance(b, (str, list)) else same(a, b), name
            assert repr(other) == repr(r)


def test_scenario_pickles_as_the_text_it_was_read_from(tmp_path):
    path = tmp_path / "case.yaml"
    path.write_bytes(CASE2.read_bytes() + b"# a comment that is not UTF-8: \xff\n")
    sc = ftforce.load_scenario(path)
    before = ftforce.solve_scenario(sc)
    path.write_text("robot: [broken\n")  # edited since: the copies do not read it again
    for other in roundtrips(sc):
        assert type(other) is ftforce.Scenario
        assert other.source == sc.source and same(other.q, sc.q) and other.faults == sc.faults
        assert ftforce.solve_scenario(other) == before
        assert pickle.loads(pickle.dumps(other)).source == str(path)
    # A relative URDF path is resolved against the scenario's folder, wherever it is unpickled.
    urdf = ftforce.load_scenario(SCENARIOS / "ur5e_urdf_push.yaml")
    here = os.getcwd()
    os.chdir(tmp_path)
    try:
        assert ftforce.solve_scenario(pickle.loads(pickle.dumps(urdf))) == ftforce.solve_scenario(urdf)
    finally:
        os.chdir(here)


# ---- row 17: arguments the CLI refuses ---------------------------------------------------------

def test_arguments_the_cli_refuses_are_refused():
    sc = ftforce.load_scenario(CASE2)
    solver = sc.solver()
    # Solver(joints=()) silently meant every joint.
    with pytest.raises(ValueError, match=r"joints: the list is empty \(None means every joint"):
        ftforce.Solver(sc.chain, joints=())
    assert ftforce.Solver(sc.chain, joints=None).joints == list(range(6))
    # solve(faults=[]) and faults=[1, 1] were solved (the CLI and the files refuse both).
    for call in (solver.solve, solver.solve_batch):
        state = sc.state() if call == solver.solve else {k: np.atleast_2d(v) for k, v in sc.state().items()}
        with pytest.raises(ValueError, match="faults: the fault set is empty"):
            call(**state, faults=[])
        with pytest.raises(ValueError, match="faults: joint 1 is named twice"):
            call(**state, faults=[1, 1])
    # Chain.frames(NaN) returned NaN where forward_kinematics raises: the same error now.
    q = np.array([0.1, np.nan, 0, 0, 0, 0])
    with pytest.raises(ValueError) as fk:
        sc.chain.forward_kinematics(q)
    with pytest.raises(ValueError) as frames:
        sc.chain.frames(q)
    assert str(frames.value) == str(fk.value)
    # A grid tuple (True, 0, 1, 3) was joint 1.
    for bad in ([(True, 0, 1, 3)], [(2, False, 1, 3)], [(2, 0, 1, True)], [(2, "0", 1, 3)]):
        with pytest.raises(ValueError, match="grid: expected"):
            ftforce.sweep(sc, grid=bad)
    assert len(ftforce.sweep(sc, grid=[(2, 0, 1, 3)])) == 3


def test_one_thread_budget():
    sc = ftforce.load_scenario(CASE2)
    budget = ftforce.max_threads()
    assert budget == 4 * max(1, os.cpu_count() or 1)
    message = f"threads: {budget + 1} is more than the thread budget of {budget} \\(4 per core"
    # threads=1000 started 1000 threads (under a memory limit: an abort of the interpreter).
    with pytest.raises(ValueError, match=message):
        ftforce.sweep(sc, samples=3, threads=budget + 1)
    state = {k: np.atleast_2d(v) for k, v in sc.state().items()}
    with pytest.raises(ValueError, match=message):
        sc.solver().solve_batch(**state, faults=[1], threads=budget + 1)
    with pytest.raises(ValueError, match="threads: expected None or a number >= 1"):
        ftforce.sweep(sc, samples=3, threads=0)
    assert len(ftforce.sweep(sc, samples=3, threads=np.int64(budget))) == 3


def test_sweep_warns_of_poses_outside_the_joint_limits_as_the_cli_does(tmp_path):
    sc = ftforce.load_scenario(CASE2)
    with pytest.warns(UserWarning, match="--grid entry 1: joint 2 from 0 to 300 deg leaves its range"):
        df = ftforce.sweep(sc, grid="2:0:300:4")
    assert list(df["q2"]) == [0, 100, 200, 300]
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        ftforce.sweep(sc, grid="2:40:80:3")


# ---- row 2: the input cap on path files ---------------------------------------------------------

def test_a_path_from_an_endless_device_is_refused_at_the_cap(tmp_path):
    if os.geteuid() != 0:
        pytest.skip("making device nodes needs root")
    zero = tmp_path / "zero"
    try:
        os.mknod(zero, stat.S_IFCHR | 0o666, os.makedev(1, 5))
        os.close(os.open(zero, os.O_RDONLY))
    except OSError as e:
        pytest.skip(f"no device here: {e}")
    start = time.monotonic()
    with pytest.raises(ValueError, match="cannot read the file: is larger than the input limit of 16 MiB"):
        ftforce.sweep(CASE2, path=zero)
    with pytest.raises(ValueError, match="is larger than the input limit of 16 MiB"):
        ftforce._core._read_input(str(zero))
    assert time.monotonic() - start < 30


# ---- row 17: Ctrl-C stops solve_batch ----------------------------------------------------------

def test_ctrl_c_stops_solve_batch_within_a_second():
    script = textwrap.dedent(f"""
        import sys, time
        import numpy as np
        import ftforce
        sc = ftforce.load_scenario({str(PANDA)!r})
        solver = sc.solver()
        n = 300_000  # the Panda's wrench by the optimum: seconds on one thread, 200 MB
        q = np.tile(sc.q, (n, 1))
        force = np.tile(sc.manipulator_force, (n, 1))
        print("start", flush=True)
        t = time.monotonic()
        try:
            solver.solve_batch(q, manipulator_force=force, human_force=sc.human_force, faults=[1],
                               strategy="optimal", threads=1)
            print("finished", time.monotonic() - t, flush=True)
        except KeyboardInterrupt:
            print("interrupted", time.monotonic() - t, flush=True)
    """)
    child = subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.PIPE, text=True,
                             env=dict(os.environ, PYTHONDONTWRITEBYTECODE="1"))
    try:
        assert child.stdout.readline().strip() == "start"
        time.sleep(0.3)
        sent = time.monotonic()
        child.send_signal(signal.SIGINT)
        line = child.stdout.readline().split()
        assert child.wait(timeout=30) == 0
    finally:
        child.kill()
    # It ran to the end (~9 s for a million rows) whatever Ctrl-C said.
    assert line[0] == "interrupted", line
    assert time.monotonic() - sent < 3.0

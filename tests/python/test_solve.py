"""The Solver through the bindings against the CLI (`ftforce solve --format json`) on the
example scenarios and on random states, and solve_batch against solve row by row."""
import math

import numpy as np
import pytest
from hypothesis import given, strategies as st

import ftforce
from conftest import builtin_scenarios, run_cli

STRATEGIES = ["robot_first", "human_first", "optimal"]


def as_array(values):
    """A JSON vector with null (no bound / locked joint) as NaN."""
    return np.array([np.nan if v is None else v for v in values], dtype=float)


def check_result(r, ref, solver, rtol=1e-12, atol=1e-12):
    """A Result equals one strategy's entry of the CLI JSON (joints 1-based there)."""
    assert r.status_name == ref["status"]
    joints = solver.joints
    locked = [joints[i] for i in range(len(joints)) if ref["torque"][i] is None]
    assert r.locked == locked
    open_ = [i for i in range(len(joints)) if ref["torque"][i] is not None]
    for key in ("torque", "torque_change"):
        np.testing.assert_allclose(getattr(r, key)[open_], as_array(ref[key])[open_], rtol=rtol, atol=atol)
    for key in ("manipulator_force", "human_force", "human_change", "final_jump"):
        np.testing.assert_allclose(getattr(r, key), as_array(ref[key]), rtol=rtol, atol=atol)
    assert r.final_jump_norm == pytest.approx(ref["final_jump_norm"], rel=rtol, abs=atol)
    comps = solver.components
    assert r.human_saturated == [c for c, f in zip(comps, ref["human_saturated"]) if f]
    assert r.torque_violation == [j for j, f in zip(joints, ref["torque_violation"]) if f]
    if r.strategy == "optimal":
        assert r.human_active == [c for c, f in zip(comps, ref["active"]["human"]) if f]
        assert r.torque_active == [j for j, f in zip(joints, ref["active"]["joints"]) if f]
        assert r.motor_torque_bounded == (ref["torque_bound"] == "motor")


@pytest.mark.parametrize("path", builtin_scenarios(), ids=lambda p: p.name)
def test_example_scenarios_against_cli(cli, path):
    ref = cli("solve", str(path), "--format", "json")
    # One implementation: the dict is the CLI's document.
    assert ftforce.solve_scenario(path) == ref
    sc = ftforce.load_scenario(path)
    assert sc.components == ref["components"]
    assert [j + 1 for j in sc.joints] == ref["joints"]
    solver = sc.solver()
    for fault, fref in zip(sc.faults, ref["faults"]):
        assert [j + 1 for j in fault] == fref["locked"]
        for strategy in sc.strategies:
            r = solver.solve(**sc.state(), faults=fault, strategy=strategy)
            np.testing.assert_allclose(r.jump_at_fault, fref["jump_at_fault"], rtol=1e-12, atol=1e-12)
            assert r.rank_after == fref["rank"]
            check_result(r, fref["strategies"][strategy], solver)
        np.testing.assert_allclose(solver.task_force, ref["task_force"], rtol=1e-12, atol=1e-12)


def test_paper_case2_values():
    sc = ftforce.load_scenario(ftforce_path("paper_case2.yaml"))
    solver = ftforce.Solver(ftforce.robot("puma560"), joints=(0, 1, 2), frame="tool")
    r = solver.solve(sc.q, manipulator_force=[45, 70, 5], human_force=[5, 10, 5],
                     human_min=[-20] * 3, human_max=[20] * 3, faults=1, strategy="robot_first")
    assert r.status in (ftforce.Status.Ok, ftforce.Status.Degraded)
    assert r.faults == [1] and r.locked == [1]
    assert r.torque.shape == (3,) and r.final_jump.shape == (3,)
    out = ftforce.solve_scenario(sc)
    ref = out["faults"][0]["strategies"]["robot_first"]
    np.testing.assert_allclose(r.final_jump, ref["final_jump"], rtol=1e-12, atol=1e-12)


def ftforce_path(name):
    from conftest import SCENARIOS
    return SCENARIOS / name


def yaml_list(values):
    return "[" + ", ".join(repr(float(v)) for v in values) + "]"


def scenario_text(q, mf, hf, limit, fault):
    return (
        "robot: puma560\nangle_unit: rad\n"
        f"q: {yaml_list(q)}\n"
        "task: {frame: tool, components: [fx, fy, fz], joints: [1, 2, 3]}\n"
        f"manipulator: {{force: {yaml_list(mf)}}}\n"
        f"human: {{force: {yaml_list(hf)}, limit: {yaml_list(limit)}}}\n"
        f"faults: [[{fault + 1}]]\n"
        "strategies: [robot_first, human_first, optimal]\n")


finite = st.floats(-60, 60, allow_nan=False)


@given(q=st.lists(st.floats(-3, 3), min_size=6, max_size=6),
       mf=st.lists(finite, min_size=3, max_size=3),
       hf=st.lists(st.floats(-30, 30), min_size=3, max_size=3),   # at times beyond the limit
       limit=st.lists(st.floats(10, 40), min_size=3, max_size=3),
       fault=st.integers(0, 2))
def test_random_states_against_scenario_and_cli(tmp_path, q, mf, hf, limit, fault):
    path = tmp_path / "random.yaml"
    path.write_text(scenario_text(q, mf, hf, limit, fault))
    solver = ftforce.Solver(ftforce.robot("puma560"))
    ref = ftforce.solve_scenario(path)
    if ref["status"] != "ok":
        # No answer (the human beyond its limit before the fault): the Solver says so too.
        assert ref["status"] == "infeasible_before_fault"
        r = solver.solve(q, manipulator_force=mf, human_force=hf, human_min=-np.array(limit),
                         human_max=limit, faults=fault, strategy="robot_first")
        assert r.status == ftforce.Status.InfeasibleBeforeFault and r.message in ref["message"]
        return
    for strategy in STRATEGIES:
        r = solver.solve(q, manipulator_force=mf, human_force=hf, human_min=-np.array(limit),
                         human_max=limit, faults=[fault], strategy=strategy)
        check_result(r, ref["faults"][0]["strategies"][strategy], solver, rtol=1e-9, atol=1e-9)


def test_random_states_against_cli_process(cli, tmp_path):
    # The in-process answer equals the CLI process's (a handful: each is a process start).
    rng = np.random.default_rng(3)
    for k in range(4):
        q, mf, hf = rng.uniform(-2, 2, 6), rng.uniform(-50, 50, 3), rng.uniform(-5, 5, 3)
        path = tmp_path / f"s{k}.yaml"
        path.write_text(scenario_text(q, mf, hf, [20, 20, 20], k % 3))
        assert ftforce.solve_scenario(path) == cli("solve", str(path), "--format", "json")


BATCH_KEYS_M = ["jump_at_fault", "manipulator_force", "human_force", "human_change", "final_jump"]
BATCH_KEYS_NT = ["torque", "torque_change"]


def compare_batch(solver, out, rows, faults, strategy):
    for i, kwargs in enumerate(rows):
        r = solver.solve(**kwargs, faults=faults, strategy=strategy)
        assert out["status"][i] == int(r.status)
        if r.status < 0:
            assert all(np.isnan(out[k][i]).all() for k in BATCH_KEYS_M + BATCH_KEYS_NT)
            continue
        for k in BATCH_KEYS_M + BATCH_KEYS_NT:
            np.testing.assert_allclose(out[k][i], getattr(r, k), rtol=1e-10, atol=1e-10, err_msg=k)
        assert out["final_jump_norm"][i] == pytest.approx(r.final_jump_norm, rel=1e-10, abs=1e-10)
        assert out["rank_after"][i] == r.rank_after
        np.testing.assert_allclose(out["task_force"][i], solver.task_force, rtol=1e-12, atol=1e-12)
        comps, joints = solver.components, solver.joints
        assert [c for c, f in zip(comps, out["human_saturated"][i]) if f] == r.human_saturated
        assert [j for j, f in zip(joints, out["torque_violation"][i]) if f] == r.torque_violation
        assert [c for c, f in zip(comps, out["human_active"][i]) if f] == r.human_active
        assert [j for j, f in zip(joints, out["torque_active"][i]) if f] == r.torque_active


@pytest.mark.parametrize("strategy", STRATEGIES)
@pytest.mark.parametrize("threads", [1, 2, None])
def test_batch_equals_solve_puma(strategy, threads):
    rng = np.random.default_rng(11)
    N = 150
    q = rng.uniform(-3, 3, (N, 6))
    mf = rng.uniform(-60, 60, (N, 3))
    hf = rng.uniform(-10, 10, (N, 3))
    solver = ftforce.Solver(ftforce.robot("puma560"))
    # A few rows with no answer: human_min > human_max is invalid input.
    hmin = np.tile([-20.0, -20.0, -20.0], (N, 1))
    hmin[::37, 0] = 30.0
    out = solver.solve_batch(q, manipulator_force=mf, human_force=hf, human_min=hmin, human_max=[20, 20, 20],
                             faults=[1], strategy=strategy, threads=threads)
    assert out["final_jump"].shape == (N, 3) and out["torque"].shape == (N, 3)
    assert out["status"].shape == (N,) and (out["status"] == int(ftforce.Status.InvalidInput)).sum() == len(range(0, N, 37))
    rows = [dict(q=q[i], manipulator_force=mf[i], human_force=hf[i], human_min=hmin[i], human_max=[20, 20, 20])
            for i in range(N)]
    compare_batch(solver, out, rows, [1], strategy)


def test_batch_by_torque_with_limits_ur5e():
    rng = np.random.default_rng(5)
    N = 60
    chain = ftforce.robot("ur5e")
    solver = ftforce.Solver(chain, joints=range(6), torque_limits=(-60, [60, 60, 60, 28, 28, 28]))
    q = rng.uniform(-3, 3, (N, 6))
    tau = rng.uniform(-10, 10, (N, 6))
    out = solver.solve_batch(q, torque=tau, human_force=[1, 2, 3], human_min=[-10] * 3, human_max=[10] * 3,
                             faults=(1, 2), strategy="optimal", threads=2)
    rows = [dict(q=q[i], torque=tau[i], human_force=[1, 2, 3], human_min=[-10] * 3, human_max=[10] * 3)
            for i in range(N)]
    compare_batch(solver, out, rows, (1, 2), "optimal")


@given(q=st.lists(st.lists(st.floats(-3, 3), min_size=7, max_size=7), min_size=1, max_size=8),
       strategy=st.sampled_from(STRATEGIES), fault=st.integers(0, 6))
def test_batch_equals_solve_panda_wrench(q, strategy, fault):
    q = np.array(q)
    N = len(q)
    solver = ftforce.Solver(ftforce.robot("panda"), components=("fx", "fy", "fz", "mx", "my", "mz"),
                            joints=None)
    mf = np.tile([10, -5, 20, 1.0, -0.5, 0.3], (N, 1))
    out = solver.solve_batch(q, manipulator_force=mf, human_force=[3, 0, 5, 0.2, 0, 0],
                             human_min=[-10, -10, -15, -2, -2, -1], human_max=[10, 10, 15, 2, 2, 1],
                             faults=fault, strategy=strategy)
    rows = [dict(q=q[i], manipulator_force=mf[i], human_force=[3, 0, 5, 0.2, 0, 0],
                 human_min=[-10, -10, -15, -2, -2, -1], human_max=[10, 10, 15, 2, 2, 1]) for i in range(N)]
    compare_batch(solver, out, rows, fault, strategy)


def test_status_below_zero_is_reported_not_raised():
    solver = ftforce.Solver(ftforce.robot("puma560"))
    q = np.radians([25, 60, 10, 0, 0, 0])
    r = solver.solve(q, manipulator_force=[45, 70, 5], human_force=[5, 10, 5], human_min=[30, -20, -20],
                     human_max=[20, 20, 20], faults=1)
    assert r.status == ftforce.Status.InvalidInput and r.status < 0 and r.status_name == "invalid_input"
    assert r.message and np.isnan(r.final_jump).all() and math.isnan(r.final_jump_norm)
    # A locked joint outside the task, outside the chain, negative.
    for faults in (4, 9, -1, [0, 40]):
        r = solver.solve(q, manipulator_force=[45, 70, 5], faults=faults)
        assert r.status == ftforce.Status.InvalidInput and r.message, faults
    # A human force already beyond its limit: infeasible before the fault.
    r = solver.solve(q, manipulator_force=[45, 70, 5], human_force=[50, 0, 0], human_min=[-20] * 3,
                     human_max=[20] * 3, faults=1, strategy="optimal")
    assert r.status == ftforce.Status.InfeasibleBeforeFault and "human" in r.message


def test_solver_options_and_state():
    chain = ftforce.robot("ur5e")
    s = ftforce.Solver(chain, components=["fx", "fy", "fz"], joints=[0, 1, 2, 3, 4, 5], frame="base",
                       torque_limits="none", gravity=False, prefer="human")
    assert s.joints == list(range(6)) and s.frame == "base" and s.task_size == 3 and s.task_joint_count == 6
    assert np.all(np.isinf(s.torque_min)) and not s.has_state and s.task_force is None
    r = s.solve(np.zeros(6) + 0.3, manipulator_force=[10, 0, 0], faults=[0], strategy="human_first")
    assert s.has_state and s.task_pinv.shape == (3, 6) and s.rank == 3
    assert r.strategy == "human_first" and "ok" in repr(r)
    s2 = ftforce.Solver(chain, joints=range(6), torque_limits=(-28, 28))
    np.testing.assert_array_equal(s2.torque_max, [28] * 6)
    assert s2.motor_torque_bounded


def test_tie_tolerance_keeps_the_least_human_change_at_a_tilted_case2():
    """Case II, joint 3 locked, the tool turned by 1e-8 rad: the exact lexicographic optimum
    (tie_tolerance=0) jumps to an end of the near-tie (fy = +-20 N), the default keeps the
    human's force (fy = 10 N) at a jump within the tolerance."""
    chain = ftforce.robot("puma560")
    q = np.radians([25, 60, 10, 0, 0, 0])
    q[3] = 1e-8
    state = dict(manipulator_force=[45, 70, 5], human_force=[5, 10, 5], human_min=[-20] * 3,
                 human_max=[20] * 3, faults=2, strategy="optimal")
    exact = ftforce.Solver(chain, tie_tolerance=0.0).solve(q, **state)
    tied = ftforce.Solver(chain).solve(q, **state)
    assert abs(exact.human_force[1]) == pytest.approx(20.0, abs=1e-6)
    assert tied.human_force[1] == pytest.approx(10.0, abs=1e-9)
    assert exact.final_jump_norm <= tied.final_jump_norm <= exact.final_jump_norm + 1e-7 * 160
    for bad in (-1.0, float("nan"), float("inf")):
        with pytest.raises(ValueError, match="tie_tolerance"):
            ftforce.Solver(chain, tie_tolerance=bad)


def test_batch_releases_the_gil():
    # While one Python thread runs a long batch, the main thread keeps running Python code:
    # some of its clock readings fall inside the batch (none could, were the GIL held).
    import threading
    import time
    solver = ftforce.Solver(ftforce.robot("panda"), components=("fx", "fy", "fz", "mx", "my", "mz"), joints=None)
    N = 20000
    q = np.random.default_rng(2).uniform(-2, 2, (N, 7))
    mf = np.tile([10, -5, 20, 1.0, -0.5, 0.3], (N, 1))
    span = {}

    def batch():
        span["start"] = time.perf_counter()
        span["out"] = solver.solve_batch(q, manipulator_force=mf, human_min=[-10] * 6, human_max=[10] * 6,
                                         faults=3, threads=1)
        span["end"] = time.perf_counter()

    worker = threading.Thread(target=batch)
    worker.start()
    ticks = []
    while worker.is_alive():
        ticks.append(time.perf_counter())
    worker.join()
    assert span["out"]["status"].shape == (N,)
    start, end = span["start"], span["end"]
    inside = [t for t in ticks if start + 0.2 * (end - start) < t < end - 0.2 * (end - start)]
    assert inside, "the main thread did not run during the batch"

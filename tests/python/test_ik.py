"""Inverse kinematics and the tool through the bindings (ftforce.ik, IkSolver, Tool): the
CLI's answers to the bit, every `ok` checked by forward kinematics, batches independent of
the thread count, NaN rows for what is not reached, the GIL released, and bad input as
ValueError naming the argument."""
import json
import subprocess
import threading
import time

import numpy as np
import pytest

import ftforce
from conftest import CLI

ROBOTS = ftforce.robot_names()


def random_q(chain, rng):
    lo, hi = chain.limits
    lo = np.where(np.isfinite(lo), lo, -np.pi)
    hi = np.where(np.isfinite(hi), hi, np.pi)
    return rng.uniform(lo, hi)


def quaternion(R):
    """(x, y, z, w) of a rotation matrix (Shepperd's method, enough for tests)."""
    w = np.sqrt(max(0.0, 1 + np.trace(R))) / 2
    if w > 1e-3:
        return np.array([(R[2, 1] - R[1, 2]) / (4 * w), (R[0, 2] - R[2, 0]) / (4 * w), (R[1, 0] - R[0, 1]) / (4 * w), w])
    i = int(np.argmax(np.diag(R)))
    j, k = (i + 1) % 3, (i + 2) % 3
    v = np.zeros(4)
    v[i] = np.sqrt(max(0.0, 1 + R[i, i] - R[j, j] - R[k, k])) / 2
    v[3] = (R[k, j] - R[j, k]) / (4 * v[i])
    v[j] = (R[j, i] + R[i, j]) / (4 * v[i])
    v[k] = (R[k, i] + R[i, k]) / (4 * v[i])
    return v


def pose_row(T):
    return np.concatenate([T[:3, 3], quaternion(T[:3, :3])])


def pose_error(A, B):
    p = np.linalg.norm(A[:3, 3] - B[:3, 3])
    R = A[:3, :3].T @ B[:3, :3]
    s = np.linalg.norm([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]]) / 2
    return max(p, np.arctan2(s, (np.trace(R) - 1) / 2))  # the angle, accurate near 0 (arccos is not)


def targets(chain, count, seed=3):
    rng = np.random.default_rng(seed)
    return np.array([pose_row(chain.forward_kinematics(random_q(chain, rng))) for _ in range(count)])


@pytest.mark.parametrize("name", ROBOTS)
def test_batch_reaches_every_pose_by_forward_kinematics(name):
    chain = ftforce.robot(name)
    poses = targets(chain, 200)
    poses = np.vstack([poses, [[5.0, 0, 0, 0, 0, 0, 1]]])  # beyond reach, the last row
    out = ftforce.ik(chain, poses, time_budget=0, max_attempts=300, threads=2)
    assert out["q"].shape == (201, chain.dof) and out["best_q"].shape == (201, chain.dof)
    assert out["ok"][:-1].mean() >= 0.99
    assert not out["ok"][-1] and out["status"][-1] == "not_reached"
    assert np.isnan(out["q"][-1]).all() and np.isfinite(out["best_q"][-1]).all()
    lo, hi = chain.limits
    for k in np.flatnonzero(out["ok"]):
        q = out["q"][k]
        assert np.all(q >= lo) and np.all(q <= hi)
        T = chain.forward_kinematics(q)
        target = np.eye(4)
        target[:3, 3] = poses[k, :3]
        x, y, z, w = poses[k, 3:]
        target[:3, :3] = [[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                          [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                          [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]]
        assert pose_error(T, target) <= 1e-9, (k, out["position_error"][k], out["orientation_error"][k])
    # The answers do not depend on the thread count.
    one = ftforce.ik(chain, poses, time_budget=0, max_attempts=300, threads=1)
    np.testing.assert_array_equal(one["best_q"], out["best_q"])
    np.testing.assert_array_equal(one["iterations"], out["iterations"])


def test_single_pose_equals_the_cli_to_the_bit(cli):
    chain = ftforce.robot("ur5e")
    row = targets(chain, 1, seed=11)[0]
    r = ftforce.ik(chain, row, time_budget=0, max_attempts=200)
    assert r.status == ftforce.IkStatus.Ok and r.q.shape == (6,)
    ref = cli("ik", "--robot", "ur5e", "--pose=" + ",".join(repr(float(v)) for v in row), "--time-budget", "0",
              "--attempts", "200", "--format", "json")
    assert ref["results"][0]["status"] == "ok"
    np.testing.assert_array_equal(r.q, ref["results"][0]["q"])
    assert r.iterations == ref["results"][0]["iterations"]
    # A (4, 4) target is the same target.
    T = chain.forward_kinematics(r.q)
    again = ftforce.ik(chain, T, q_seed=r.q)
    assert again.status == ftforce.IkStatus.Ok and again.attempts == 1
    np.testing.assert_allclose(again.q, r.q, atol=1e-9)


def test_position_only_and_held_joints():
    panda = ftforce.robot("panda")
    rng = np.random.default_rng(5)
    q0 = random_q(panda, rng)
    p = panda.forward_kinematics(q0)[:3, 3]
    r = ftforce.ik(panda, p, position_only=True)
    assert r.status == ftforce.IkStatus.Ok and np.isnan(r.orientation_error)
    assert np.linalg.norm(panda.forward_kinematics(r.q)[:3, 3] - p) <= 1e-9
    solver = ftforce.IkSolver(panda, time_budget=0, max_attempts=300)
    seed = random_q(panda, rng)
    seed[3] = q0[3]
    held = solver.solve(panda.forward_kinematics(q0), q_seed=seed, held=[3])
    assert held.status == ftforce.IkStatus.Ok
    assert held.q[3] == q0[3]


def test_solve_distinct_finds_the_branches():
    ur5e = ftforce.robot("ur5e")
    solver = ftforce.IkSolver(ur5e, time_budget=0, max_attempts=400)
    T = ur5e.forward_kinematics(np.array([0.3, -1.2, 1.4, -0.5, 1.1, 0.2]))
    found = solver.solve_distinct(T, max_solutions=16)
    assert len(found) >= 4
    for a, r in enumerate(found):
        assert r.status == ftforce.IkStatus.Ok
        assert pose_error(ur5e.forward_kinematics(r.q), T) <= 1e-9
        for b in found[:a]:
            assert np.max(np.abs(b.q - r.q)) > 1e-3


def test_tool_moves_the_tcp_and_adds_the_payload():
    panda = ftforce.robot("panda")
    tool = ftforce.Tool(xyz=[0, 0, 0.103], rpy=[0, 0, -np.pi / 4], mass=2.0, com=[0, 0, 0.05])
    assert tool.mass == 2.0 and tool.offset.shape == (4, 4)
    hand = panda.with_tool(tool)
    q = random_q(panda, np.random.default_rng(8))
    np.testing.assert_allclose(hand.forward_kinematics(q), panda.forward_kinematics(q) @ tool.offset, atol=1e-14)
    # The payload's share of G: dV/dq of 2 kg at the point 5 cm beyond the TCP, by differences.
    def payload_height(qq):
        return (hand.forward_kinematics(qq) @ np.array([0, 0, 0.05, 1]))[2]
    h = 1e-6
    fd = np.array([(payload_height(q + h * e) - payload_height(q - h * e)) / (2 * h) for e in np.eye(7)])
    np.testing.assert_allclose(hand.gravity_torque(q) - panda.gravity_torque(q), 2.0 * 9.81 * fd, atol=1e-6)
    with pytest.raises(ValueError, match="link inertials"):
        ftforce.robot("iiwa14").with_tool(ftforce.Tool(mass=1.0))
    with pytest.raises(ValueError, match="mass"):
        ftforce.Tool(mass=-1.0)
    with pytest.raises(ValueError, match="not both"):
        ftforce.Tool(offset=np.eye(4), xyz=[0, 0, 1])


def test_bad_input_names_the_argument():
    chain = ftforce.robot("ur5e")
    with pytest.raises(ValueError, match="pose"):
        ftforce.ik(chain, [1, 2, 3])
    with pytest.raises(ValueError, match="pose"):
        ftforce.ik(chain, np.zeros((3, 6)))
    with pytest.raises(ValueError, match="unit quaternion"):
        ftforce.ik(chain, [0.4, 0.2, 0.3, 0, 0, 0, 0])
    with pytest.raises(ValueError, match="not finite"):
        ftforce.ik(chain, [0.4, np.nan, 0.3, 1, 0, 0, 0])
    with pytest.raises(ValueError, match="q_seed"):
        ftforce.ik(chain, [0.4, 0.2, 0.3, 1, 0, 0, 0], q_seed=[0, 0])
    with pytest.raises(ValueError, match="max_attempts"):
        ftforce.ik(chain, [0.4, 0.2, 0.3, 1, 0, 0, 0], time_budget=0)
    with pytest.raises(ValueError, match="position_tolerance"):
        ftforce.IkSolver(chain, position_tolerance=0)
    r = ftforce.IkSolver(chain).solve([0.4, 0.2, 0.3, 1, 0, 0, 0], q_seed=np.full(6, 7.0), held=[0])
    assert r.status == ftforce.IkStatus.InvalidInput  # held beyond its limit: an answer, not a claim


def test_cli_exit_3_when_some_are_not_reached(tmp_path):
    if not CLI.exists():
        pytest.skip("the ftforce CLI is not built")
    f = tmp_path / "poses.csv"
    f.write_text("x,y,z,qx,qy,qz,qw\n0.4,0.2,0.3,1,0,0,0\n5,0,0,0,0,0,1\n")
    run = subprocess.run([str(CLI), "ik", "--robot", "ur5e", "--poses", str(f), "--format", "json"],
                         capture_output=True, text=True)
    assert run.returncode == 3
    doc = json.loads(run.stdout)
    assert [r["status"] for r in doc["results"]] == ["ok", "not_reached"]
    assert "pose 1: not_reached" in run.stderr


def test_batch_releases_the_gil():
    chain = ftforce.robot("panda")
    poses = targets(chain, 3000, seed=4)
    span = {}

    def batch():
        span["start"] = time.perf_counter()
        span["out"] = ftforce.ik(chain, poses, threads=1)
        span["end"] = time.perf_counter()

    worker = threading.Thread(target=batch)
    worker.start()
    ticks = []
    while worker.is_alive():
        ticks.append(time.perf_counter())
    worker.join()
    assert span["out"]["q"].shape == (3000, 7)
    start, end = span["start"], span["end"]
    inside = [t for t in ticks if start + 0.2 * (end - start) < t < end - 0.2 * (end - start)]
    assert inside, "the main thread did not run during the batch"


UR5E_TASK = ("task: {frame: tool, components: [fx, fy, fz], joints: [1, 2, 3, 4, 5, 6]}\n"
             "manipulator: {force: [5, -5, 30]}\nhuman: {force: [2, 0, 10], limit: [15, 15, 25]}\n"
             "faults: [[3], [2]]\n")


def test_scenario_by_pose_solves_as_the_scenario_by_its_q():
    ur5e = ftforce.robot("ur5e")
    q = np.radians([20, -110, 100, -80, -90, 10])
    T = ur5e.forward_kinematics(q)
    x, y, z = T[:3, 3]
    qx, qy, qz, qw = quaternion(T[:3, :3])
    text = (f"robot: ur5e\nangle_unit: rad\npose:\n  position: [{x!r}, {y!r}, {z!r}]\n"
            f"  orientation: {{quaternion: [{qx!r}, {qy!r}, {qz!r}, {qw!r}]}}\n" + UR5E_TASK)
    by_pose = ftforce._core.load_scenario_text(text, "pose.yaml")
    reached = by_pose.chain.forward_kinematics(by_pose.q)
    np.testing.assert_allclose(reached, T, atol=1e-9)
    assert by_pose.notes and by_pose.notes[0].startswith("pose: inverse kinematics gave q = [")
    by_q = ftforce._core.load_scenario_text(
        "robot: ur5e\nangle_unit: rad\nq: [" + ", ".join(repr(float(v)) for v in by_pose.q) + "]\n" + UR5E_TASK,
        "pose.yaml")
    assert by_q.notes == []
    assert ftforce.solve_scenario(by_pose) == ftforce.solve_scenario(by_q)
    with pytest.raises(ftforce.ScenarioError, match=r"pose.yaml:4: pose: inverse kinematics did not reach"):
        ftforce._core.load_scenario_text("robot: ur5e\nangle_unit: rad\n\npose: {position: [4, 0, 0]}\n" + UR5E_TASK,
                                         "pose.yaml")


def test_cartesian_sweep_rows_reach_their_poses(tmp_path):
    scenario = ftforce._core.load_scenario_text(
        "robot: ur5e\nangle_unit: deg\nq: [20, -110, 100, -80, -90, 10]\n" + UR5E_TASK, "push.yaml")
    start = scenario.chain.forward_kinematics(np.radians([20, -110, 100, -80, -90, 10]))
    points = [start[:3, 3] + [0, dy, 0] for dy in np.linspace(-0.1, 0.1, 11)] + [np.array([3.0, 0, 0])]
    path = tmp_path / "line.csv"
    path.write_text("x,y,z\n" + "".join(f"{p[0]!r},{p[1]!r},{p[2]!r}\n" for p in points))
    df = ftforce.sweep(scenario, path=path, threads=2)
    assert list(df.columns[:13]) == ["pose", "x", "y", "z"] + [f"q{j}" for j in range(1, 7)] + [
        "joint_step", "over_max_step", "rank"]
    assert list(df["status"][:-1] != "unreachable") == [True] * 11 and df["status"].iloc[-1] == "unreachable"
    for k in range(11):
        T = scenario.chain.forward_kinematics(np.radians(df.loc[k, [f"q{j}" for j in range(1, 7)]].to_numpy(float)))
        np.testing.assert_allclose(T[:3, 3], points[k], atol=1e-9)
        np.testing.assert_allclose(T[:3, :3], start[:3, :3], atol=1e-9)
    assert (df["joint_step"][1:11] < 10).all() and (df["over_max_step"][1:11] == 0).all()
    flagged = ftforce.sweep(scenario, path=path, threads=1, max_step=1e-9)
    assert (flagged["over_max_step"][1:11] == 1).all()
    text = ftforce.sweep(scenario, cartesian_grid="x:0.25:0.75:3,z:0.3:0.5:2")
    tuples = ftforce.sweep(scenario, cartesian_grid=[("x", 0.25, 0.75, 3), ("z", 0.3, 0.5, 2)])
    assert text.equals(tuples) and len(text) == 6 and list(text["x"]) == [0.25, 0.25, 0.5, 0.5, 0.75, 0.75]
    with pytest.raises(ValueError, match="the axis 'w' is not x, y or z"):
        ftforce.sweep(scenario, cartesian_grid="w:0:1:2")
    with pytest.raises(ValueError, match="--max-step needs a Cartesian --path"):
        ftforce.sweep(scenario, grid="2:0:1:2", max_step=5)

"""One behaviour for every front end (issue 20): the Python Solver's weights and gravity equal
the scenario's and the CLI's, the scenario's on_unreachable is applied by solve_scenario,
fault_table and sweep as by the CLI, and the statuses (over_torque_limit, force_unreachable)
reach Python as the JSON names them."""
import json
import subprocess
import warnings

import numpy as np
import pytest

import ftforce
from conftest import CLI, SCENARIOS

PANDA = SCENARIOS / "panda_wrench.yaml"

# A straight 2R arm (both links along x at q = 0) pushing along itself: a force it cannot make.
STRAIGHT_2R = """robot:
  name: straight-2r
  convention: standard
  joints:
    - {type: revolute, a: 0.5, alpha: 0, d: 0}
    - {type: revolute, a: 0.4, alpha: 0, d: 0}
angle_unit: deg
q: [0, 0]
task: {frame: base, components: [fx, fy]}
manipulator: {force: [10, 0]}
human: {force: [0, 0], limit: [20, 20]}
faults: all
"""


def cli(*args):
    if not CLI.exists():
        pytest.skip(f"the ftforce CLI is not built ({CLI})")
    return subprocess.run([str(CLI), *map(str, args)], capture_output=True, text=True)


def weighted_panda(tmp_path):
    path = tmp_path / "panda_weights.yaml"
    path.write_text(PANDA.read_text().replace("  joints: [1, 2, 3, 4, 5, 6, 7]\n",
                                              "  joints: [1, 2, 3, 4, 5, 6, 7]\n  weights: [1, 1, 1, 10, 10, 10]\n"))
    return path


def test_solver_weights_equal_the_scenario_and_the_cli(tmp_path):
    path = weighted_panda(tmp_path)
    doc = json.loads(cli("solve", path, "--format", "json").stdout)
    assert doc["weights"] == [1, 1, 1, 10, 10, 10]
    sc = ftforce.load_scenario(path)
    solver = ftforce.Solver(ftforce.robot("panda"), components=("fx", "fy", "fz", "mx", "my", "mz"), joints=None,
                            weights=[1, 1, 1, 10, 10, 10])
    plain = ftforce.Solver(ftforce.robot("panda"), components=("fx", "fy", "fz", "mx", "my", "mz"), joints=None)
    differs = False
    for strategy in ("robot_first", "human_first", "optimal"):
        ref = doc["faults"][0]["strategies"][strategy]
        r = solver.solve(**sc.state(), faults=3, strategy=strategy)
        # The same numbers as the CLI, to the last bit: the same C++ Solver with the same weights.
        assert r.status_name == ref["status"], strategy
        assert r.final_jump_norm == ref["final_jump_norm"], strategy
        assert r.jump_at_fault.tolist() == doc["faults"][0]["jump_at_fault"]
        assert r.final_jump.tolist() == ref["final_jump"], strategy
        healthy = [k for k in range(7) if k != 3]
        assert r.torque_change[healthy].tolist() == [ref["torque_change"][k] for k in healthy], strategy
        # The norm is the weighted one: ||W dF||, not ||dF||.
        w = np.array([1, 1, 1, 10, 10, 10.0])
        assert r.final_jump_norm == pytest.approx(np.linalg.norm(w * r.final_jump), rel=1e-12, abs=1e-12)
        unweighted = plain.solve(**sc.state(), faults=3, strategy=strategy)
        differs = differs or unweighted.final_jump_norm != r.final_jump_norm
    assert differs
    # The scenario's own Solver is the same Solver.
    again = sc.solver().solve(**sc.state(), faults=3, strategy="optimal")
    assert again.final_jump_norm == doc["faults"][0]["strategies"]["optimal"]["final_jump_norm"]


@pytest.mark.parametrize("weights, text", [
    ([1, 1, 1], r"weights: expected shape \(6,\), got \(3,\)"),
    ([1, 1, 0, 1, 1, 1], r"weight 3 \(fz\) must be positive and finite"),
    ([1, 1, 1, 1, -1, 1], r"weight 5 \(my\) must be positive and finite"),
    ([1, 1, 1, 1, 1, np.nan], r"weight 6 \(mz\) must be positive and finite"),
    ("heavy", r"weights: expected an array of numbers"),
])
def test_solver_weights_errors(weights, text):
    with pytest.raises(ValueError, match=text):
        ftforce.Solver(ftforce.robot("panda"), components=("fx", "fy", "fz", "mx", "my", "mz"), joints=None,
                       weights=weights)


def test_solver_gravity_true_without_link_masses_is_the_scenarios_error(tmp_path):
    for name in ("planar3", "iiwa14"):
        chain = ftforce.robot(name)
        assert not chain.has_inertials
        with pytest.raises(ValueError, match=f"gravity: true needs the link masses, and robot '{name}' has none"):
            ftforce.Solver(chain, gravity=True)
        # The scenario file says the same.
        path = tmp_path / f"{name}.yaml"
        n = chain.dof
        path.write_text(f"robot: {name}\nangle_unit: rad\nq: {[0.3] * n}\nmanipulator: {{force: [1, 2, 3]}}\n"
                        "human: {force: [0, 0, 0], limit: none}\nfaults: [[2]]\ngravity: true\n")
        with pytest.raises(ftforce.ScenarioError, match=f"gravity: true needs the link masses, and robot '{name}' has none"):
            ftforce.load_scenario(path)
        # None (the default) and False: tau + U.
        assert not ftforce.Solver(chain).motor_torque_bounded
        assert not ftforce.Solver(chain, gravity=False).motor_torque_bounded
    puma = ftforce.robot("puma560")
    assert ftforce.Solver(puma).motor_torque_bounded and ftforce.Solver(puma, gravity=True).motor_torque_bounded
    assert not ftforce.Solver(puma, gravity=False).motor_torque_bounded
    assert not ftforce.Solver(puma, gravity=np.bool_(False)).motor_torque_bounded
    with pytest.raises(ValueError, match="gravity: expected None, True or False"):
        ftforce.Solver(puma, gravity="yes")


def test_on_unreachable_error_is_applied_as_by_the_cli(tmp_path):
    error = tmp_path / "error.yaml"
    error.write_text(STRAIGHT_2R + "on_unreachable: error\n")
    warn = tmp_path / "warn.yaml"
    warn.write_text(STRAIGHT_2R)
    run = cli("solve", error)
    assert run.returncode == 2 and run.stdout == ""
    message = run.stderr.strip().removeprefix("ftforce: error: ")
    assert "manipulator.force: the arm cannot make this force" in message and "(on_unreachable: error)" in message
    # solve_scenario and fault_table raise the CLI's error (its message, without the prefix).
    for call in (ftforce.solve_scenario, ftforce.fault_table):
        with pytest.raises(ftforce.ScenarioError) as caught:
            call(error)
        assert str(caught.value) == message
        with pytest.raises(ftforce.ScenarioError, match=r"\(--strict\)"):
            call(warn, strict=True)
    strict = cli("faults", warn, "--strict")
    assert strict.returncode == 2
    # warn: the document, with the warning in it.
    doc = ftforce.solve_scenario(warn)
    assert any("the arm cannot make this force" in w for w in doc["warnings"])


def test_sweep_applies_on_unreachable_per_pose_as_the_cli(tmp_path):
    error = tmp_path / "error.yaml"
    error.write_text(STRAIGHT_2R + "on_unreachable: error\n")
    warn = tmp_path / "warn.yaml"
    warn.write_text(STRAIGHT_2R)
    for path, strict, status in ((error, False, "force_unreachable"), (warn, True, "force_unreachable"),
                                 (warn, False, "ok")):
        with pytest.warns(UserWarning, match=r"cannot make this force at 1 of 3 poses \(the first: pose 0\)"):
            df = ftforce.sweep(path, grid="2:0:30:3", strict=strict)
        assert df["status"].tolist() == [status, "ok", "ok"]
        if status == "force_unreachable":
            assert df.loc[0, "optimal_failed"] == 2 and df.loc[0, "optimal_recoverable"] == 0
        args = ["sweep", path, "--grid", "2:0:30:3"] + (["--strict"] if strict else [])
        run = cli(*args)
        assert run.returncode == 0
        lines = run.stdout.splitlines()
        assert lines[0].split(",") == list(df.columns)
        assert lines[1].split(",")[4] == status
        assert "cannot make this force at 1 of 3 poses" in run.stderr
        with pytest.warns(UserWarning):
            per_fault = ftforce.sweep(path, grid="2:0:30:3", per_fault=True, strict=strict)
        assert per_fault.loc[0, "optimal_status"] == status
    # A pose the arm can make gives no warning.
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        ftforce.sweep(error, grid="2:10:30:3")


def test_statuses_reach_python_as_the_json_names_them():
    assert int(ftforce.Status.OverTorqueLimit) == 3 and int(ftforce.Status.ForceUnreachable) == -4
    sc = ftforce.load_scenario(SCENARIOS / "ur5e_urdf_push.yaml")
    doc = ftforce.solve_scenario(sc)
    r = sc.solver().solve(**sc.state(), faults=sc.faults[0], strategy="robot_first")
    assert r.status == ftforce.Status.OverTorqueLimit and r.status_name == "over_torque_limit"
    assert doc["faults"][0]["strategies"]["robot_first"]["status"] == "over_torque_limit"
    assert r.final_jump_norm < 1e-9 and r.torque_violation == [3]  # recovered, but wrist 1 beyond 28 N m
    table = ftforce.fault_table(sc)
    assert table["summary"]["strategies"]["robot_first"]["recoverable"] == 0
    assert table["summary"]["strategies"]["robot_first"]["over_torque_limit"] == 1
    batch = sc.solver().solve_batch(np.array([sc.q]), manipulator_force=[sc.manipulator_force],
                                    human_force=sc.human_force, human_min=sc.human_min, human_max=sc.human_max,
                                    faults=sc.faults[0], strategy="robot_first")
    assert batch["status"].tolist() == [3]

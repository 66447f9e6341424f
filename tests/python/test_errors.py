"""Every error path of the bindings raises the documented exception, with a message that
names the argument (and the expected shape) or is the C++ library's own."""
import numpy as np
import pytest

import ftforce
from conftest import SCENARIOS

Q6 = np.zeros(6)


@pytest.fixture
def puma():
    return ftforce.robot("puma560")


@pytest.fixture
def solver(puma):
    return ftforce.Solver(puma)


def test_unknown_robot_has_the_cpp_message():
    with pytest.raises(ValueError, match="puma560") as info:
        ftforce.robot("nope")
    assert "nope" in str(info.value)


@pytest.mark.parametrize("q, text", [
    (np.zeros(5), r"q: expected shape \(6,\), got \(5,\)"),
    (np.zeros((2, 6)), r"q: expected shape \(6,\), got \(2, 6\)"),
    (["a"] * 6, "q: expected an array of numbers"),
    (np.zeros(6, dtype=complex), "q: expected an array of numbers"),
    ("abcdef", "q: expected an array of numbers"),
])
def test_kinematics_shapes_and_dtypes(puma, q, text):
    for call in (puma.forward_kinematics, puma.jacobian, puma.gravity_torque, puma.frames):
        with pytest.raises(ValueError, match=text):
            call(q)


def test_kinematics_accepts_convertible_inputs(puma):
    ref = puma.forward_kinematics(np.zeros(6))
    np.testing.assert_array_equal(puma.forward_kinematics([0, 0, 0, 0, 0, 0]), ref)
    np.testing.assert_array_equal(puma.forward_kinematics(np.zeros(6, dtype=np.float32)), ref)
    np.testing.assert_array_equal(puma.forward_kinematics(np.zeros(12)[::2]), ref)


def test_bad_frame_and_no_inertials(puma):
    with pytest.raises(ValueError, match="frame: 'world' is not one of: tool, base"):
        puma.jacobian(Q6, frame="world")
    with pytest.raises(ValueError, match="no link inertials"):
        ftforce.robot("iiwa14").gravity_torque(np.zeros(7))


def test_bad_transforms(puma):
    with pytest.raises(ValueError, match=r"tool: expected shape \(4, 4\)"):
        puma.with_tool(np.eye(3))
    bad = np.eye(4)
    bad[0, 0] = 2
    with pytest.raises(ValueError, match="tool: expected a rigid transform"):
        puma.with_tool(bad)
    with pytest.raises(ValueError, match=r"gravity: expected shape \(3,\)"):
        puma.with_gravity([0, 0])


def test_dh_errors():
    with pytest.raises(ValueError, match=r"rows\[0\]\.b: unknown key"):
        ftforce.dh([{"b": 1}])
    with pytest.raises(ValueError, match=r"rows\[1\]: expected shape \(4,\)"):
        ftforce.dh([[0, 0, 0, 0], [1, 2]])
    with pytest.raises(ValueError, match=r"rows\[0\]\.type: 'hinge'"):
        ftforce.dh([{"type": "hinge"}])
    with pytest.raises(ValueError, match=r"rows\[0\]\.a: expected a number"):
        ftforce.dh([{"a": "x"}])
    with pytest.raises(ValueError, match="convention: 'craig'"):
        ftforce.dh([[0, 0, 0, 0]], convention="craig")
    with pytest.raises(ValueError, match=r"rows\[0\]\.a: must be a finite number, got \.inf"):  # the file's message
        ftforce.dh([[np.inf, 0, 0, 0]])
    with pytest.raises(ValueError):                         # more than MAX_DOF joints
        ftforce.dh([[0.1, 0, 0, 0]] * (ftforce.MAX_DOF + 1))


def test_urdf_errors(tmp_path):
    with pytest.raises(FileNotFoundError):
        ftforce.load_urdf(tmp_path / "missing.urdf")
    bad = tmp_path / "bad.urdf"
    bad.write_text("<robot name='x'><link name='a'/>")
    with pytest.raises(ValueError, match="bad.urdf"):
        ftforce.load_urdf(bad)
    from test_kinematics import URDF
    good = tmp_path / "good.urdf"
    good.write_text(URDF)
    with pytest.raises(ValueError, match="nowhere"):
        ftforce.load_urdf(good, tip="nowhere")
    # A bundled name that is found but cannot give the request is a ValueError, not a missing file.
    with pytest.raises(ValueError, match="nowhere") as caught:
        ftforce.load_urdf("erd_panda.urdf", tip="nowhere")
    assert not isinstance(caught.value, FileNotFoundError)
    with pytest.raises(FileNotFoundError, match="looked at"):
        ftforce.load_urdf("no_such_robot.urdf")


@pytest.mark.parametrize("kwargs, text", [
    (dict(components=["fq"]), "components: 'fq' is not one of"),
    (dict(frame="world"), "frame: 'world'"),
    (dict(prefer="nobody"), "prefer: 'nobody'"),
    (dict(weights=[1, 2]), r"weights: expected shape \(3,\), got \(2,\)"),
    (dict(weights=[1, 0, 1]), r"weight 2 \(fy\) must be positive and finite"),
    (dict(torque_limits="all"), "torque_limits: expected None"),
    (dict(torque_limits=(1, 2, 3)), "torque_limits: expected None"),
    (dict(torque_limits=(-1, [1, 2])), r"torque_limits\[1\]: expected a number or shape \(3,\)"),
    (dict(joints=[0, 9]), "joint"),          # the C++ resolve_task message
    (dict(joints=[2, 1]), "joint"),
    (dict(joints="abc"), "joints: expected a joint index"),
])
def test_solver_construction_errors(puma, kwargs, text):
    with pytest.raises(ValueError, match=text):
        ftforce.Solver(puma, **kwargs)


def test_solve_argument_errors(solver):
    with pytest.raises(ValueError, match="exactly one of manipulator_force"):
        solver.solve(Q6, faults=1)
    with pytest.raises(ValueError, match="exactly one of manipulator_force"):
        solver.solve(Q6, manipulator_force=[1, 2, 3], torque=[1, 2, 3], faults=1)
    with pytest.raises(ValueError, match=r"manipulator_force: expected shape \(3,\), got \(2,\)"):
        solver.solve(Q6, manipulator_force=[1, 2], faults=1)
    with pytest.raises(ValueError, match=r"human_max: expected shape \(3,\)"):
        solver.solve(Q6, manipulator_force=[1, 2, 3], human_max=[1], faults=1)
    with pytest.raises(ValueError, match=r"q: expected shape \(6,\)"):
        solver.solve(np.zeros(3), manipulator_force=[1, 2, 3], faults=1)
    with pytest.raises(ValueError, match="strategy: 'best'"):
        solver.solve(Q6, manipulator_force=[1, 2, 3], faults=1, strategy="best")
    with pytest.raises(ValueError, match="faults: expected a joint index"):
        solver.solve(Q6, manipulator_force=[1, 2, 3], faults="x")
    with pytest.raises(ValueError, match="faults: expected a joint index"):
        solver.solve(Q6, manipulator_force=[1, 2, 3], faults=[1.5])
    with pytest.raises(TypeError):
        solver.solve(Q6, manipulator_force=[1, 2, 3])   # faults is required


def test_solve_batch_argument_errors(solver):
    q = np.zeros((4, 6))
    with pytest.raises(ValueError, match=r"q: expected shape \(N, 6\), got \(4, 5\)"):
        solver.solve_batch(np.zeros((4, 5)), manipulator_force=np.zeros((4, 3)), faults=1)
    with pytest.raises(ValueError, match=r"q: expected shape \(N, 6\), got \(6,\)"):
        solver.solve_batch(Q6, manipulator_force=np.zeros((4, 3)), faults=1)
    with pytest.raises(ValueError, match=r"manipulator_force: expected shape \(4, 3\), got \(3, 3\)"):
        solver.solve_batch(q, manipulator_force=np.zeros((3, 3)), faults=1)
    with pytest.raises(ValueError, match=r"human_force: expected shape \(4, 3\) or \(3,\), got \(2,\)"):
        solver.solve_batch(q, manipulator_force=np.zeros((4, 3)), human_force=[1, 2], faults=1)
    with pytest.raises(ValueError, match=r"torque: expected shape \(4, 3\)"):
        solver.solve_batch(q, torque=np.zeros(3), faults=1)
    with pytest.raises(ValueError, match="exactly one of"):
        solver.solve_batch(q, faults=1)
    with pytest.raises(ValueError, match="threads: expected None or a number >= 1"):
        solver.solve_batch(q, manipulator_force=np.zeros((4, 3)), faults=1, threads=0)
    with pytest.raises(ValueError, match="threads: expected None or a number >= 1"):
        solver.solve_batch(q, manipulator_force=np.zeros((4, 3)), faults=1, threads=1.5)
    with pytest.raises(ValueError, match="human_min: expected an array of numbers"):
        solver.solve_batch(q, manipulator_force=np.zeros((4, 3)), human_min=["a", "b", "c"], faults=1)
    with pytest.raises(ValueError, match="strategy"):
        solver.solve_batch(q, manipulator_force=np.zeros((4, 3)), faults=1, strategy="x")
    empty = solver.solve_batch(np.zeros((0, 6)), manipulator_force=np.zeros((0, 3)), faults=1)
    assert empty["final_jump"].shape == (0, 3)


def test_scenario_errors(tmp_path):
    with pytest.raises(FileNotFoundError, match="missing.yaml"):
        ftforce.load_scenario(tmp_path / "missing.yaml")
    bad = tmp_path / "bad.yaml"
    bad.write_text((SCENARIOS / "paper_case2.yaml").read_text().replace("limit: [20, 20, 20]", "limit: [20, 20]"))
    with pytest.raises(ftforce.ScenarioError, match=r"bad.yaml:\d+: human.limit") as info:
        ftforce.load_scenario(bad)
    assert isinstance(info.value, ValueError)
    with pytest.raises(ftforce.ScenarioError):
        ftforce.solve_scenario(bad)
    infeasible = tmp_path / "infeasible.yaml"
    infeasible.write_text((SCENARIOS / "paper_case2.yaml").read_text().replace("force: [5, 10, 5]", "force: [50, 10, 5]"))
    # No answer before the fault is not an exception: the document says so, as the CLI's does.
    out = ftforce.solve_scenario(infeasible)
    assert out["status"] == "infeasible_before_fault" and "human" in out["message"]
    assert all(r["status"] == "infeasible_before_fault" for r in out["faults"][0]["strategies"].values())

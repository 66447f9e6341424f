"""ftforce.optimize (issue 22): the CLI's document (`ftforce optimize --format json`) and the
chosen q in library units, by the same C++ search; its refusals as ValueErrors."""
import json
import math
import subprocess

import numpy as np
import pytest

import ftforce
from conftest import CLI

# A 6-D wrench held by every Panda joint, weighted as the walk (panda_wrench.yaml's numbers).
PANDA = """robot: panda
angle_unit: deg
q: [0, -30, 0, -130, 0, 110, 45]
task:
  frame: tool
  components: [fx, fy, fz, mx, my, mz]
  joints: all
  weights: [1, 1, 1, 10, 10, 10]
manipulator: {force: [10, -5, 20, 1.0, -0.5, 0.3]}
human:
  force: [3, 0, 5, 0.2, 0, 0]
  limit: {min: [-10, -10, -15, -2, -2, -1], max: [10, 10, 15, 2, 2, 1]}
faults: all
strategies: [robot_first, human_first, optimal]
"""


def cli(*args):
    if not CLI.exists():
        pytest.skip(f"the ftforce CLI is not built ({CLI})")
    return subprocess.run([str(CLI), *map(str, args)], capture_output=True, text=True)


@pytest.fixture
def panda(tmp_path):
    path = tmp_path / "panda.yaml"
    path.write_text(PANDA)
    return path


def test_the_document_is_the_clis_and_q_is_the_chosen_one_in_radians(panda):
    doc, q = ftforce.optimize(panda, strategy="robot_first")
    run = cli("optimize", panda, "--strategy", "robot_first", "--format", "json")
    assert run.returncode == 0, run.stderr
    assert doc == json.loads(run.stdout)
    assert isinstance(q, np.ndarray) and q.shape == (7,)
    np.testing.assert_allclose(q, np.radians(doc["chosen"]["q"]), rtol=0, atol=1e-12)
    assert doc["objective"] == "worst_final_jump" and doc["strategy"] == "robot_first"
    assert doc["chosen"]["objective"] < doc["given"]["objective"]
    assert doc["faults"]["summary"]["fault_sets"] == 7
    assert doc["search"]["samples"] + doc["search"]["refinements"] == len(doc["search"]["points"])
    assert min(p["objective"] for p in doc["search"]["points"]) == pytest.approx(doc["chosen"]["objective"], abs=1e-9)


def test_a_scenario_object_and_its_path_give_the_same_answer(panda):
    by_path, q1 = ftforce.optimize(panda, objective="worst_jump_at_fault", up_to=1)
    by_object, q2 = ftforce.optimize(ftforce.load_scenario(panda), objective="worst_jump_at_fault", up_to=1)
    assert by_path == by_object
    assert np.array_equal(q1, q2)
    assert by_path["chosen"]["objective"] == by_path["chosen"]["worst_jump_at_fault"]


@pytest.mark.parametrize("kwargs, says", [
    ({"objective": "least"}, "objective"),
    ({"strategy": "best"}, "strategy"),
    ({"up_to": 0}, "up-to"),
    ({"up_to": 1.5}, "up_to"),
])
def test_bad_arguments_are_value_errors(panda, kwargs, says):
    with pytest.raises(ValueError, match=says):
        ftforce.optimize(panda, **kwargs)


def test_an_unreachable_pose_is_the_scenarios_error(tmp_path):
    path = tmp_path / "far.yaml"
    path.write_text(PANDA.replace("q: [0, -30, 0, -130, 0, 110, 45]", "pose: {position: [3, 0, 0.5]}"))
    with pytest.raises(ftforce.ScenarioError, match="beyond the arm's reach"):
        ftforce.optimize(path)


def test_self_motion_draws_the_points_and_marks_the_given_and_the_chosen(panda):
    import matplotlib

    matplotlib.use("Agg")
    import ftforce.plot as plot

    doc, _ = ftforce.optimize(panda, strategy="robot_first")
    ax = plot.self_motion(doc)
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    assert {"sampled", "given", "chosen"} <= set(labels)
    assert ax.get_xlabel() == "joint 1 (deg), the self-motion's parameter"
    assert "weighted norm" in ax.get_ylabel() and "worst final jump" in ax.get_ylabel()
    # Every point is drawn at its parameter joint's value and objective.
    drawn = np.concatenate([c.get_offsets() for c in ax.collections if c.get_label() in ("sampled", "refined")])
    assert len(drawn) == len(doc["search"]["points"])
    chosen = [c for c in ax.collections if c.get_label() == "chosen"][0].get_offsets()[0]
    assert chosen[0] == pytest.approx(doc["chosen"]["q"][0]) and chosen[1] == pytest.approx(doc["chosen"]["objective"])
    given = [c for c in ax.collections if c.get_label() == "given"][0].get_offsets()[0]
    assert given[1] == pytest.approx(doc["given"]["objective"])
    with pytest.raises(TypeError, match="self_motion: document"):
        plot.self_motion({"faults": {}})


def test_self_motion_of_a_six_joint_arm_is_its_branches(tmp_path):
    import matplotlib

    matplotlib.use("Agg")
    import ftforce.plot as plot
    from conftest import SCENARIOS

    doc, _ = ftforce.optimize(SCENARIOS / "ur5e_push_line.yaml", objective="worst_jump_at_fault")
    ax = plot.self_motion(doc)
    assert ax.get_xlabel().startswith("IK branch")
    bars = [p.get_height() for p in ax.patches]
    assert bars == pytest.approx([b["objective"] for b in doc["branches"]])
    given = [c for c in ax.collections if c.get_label() == "given"][0].get_offsets()[0]
    assert given[1] == pytest.approx(doc["given"]["objective"])
    assert ax.get_ylabel() == "worst jump at the fault over the fault sets (N)"

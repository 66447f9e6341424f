# test_scenario_parity.py — Python reads DH rows and limits by the scenario file's own code
# (issue 20 item 4; ftforce/dh_table.hpp, ftforce/limits.hpp): every row the YAML reader
# refuses, ftforce.dh refuses with the same problem text at the same key; an accepted row
# builds the same chain; the short forms (a number for every entry, task.joints: all) read
# as the long forms they stand for.
import numpy as np
import pytest

import ftforce

# A two-joint standard table around one row under test (angle_unit rad, as Python's).
YAML_TAIL = ("angle_unit: rad\nq: [0.1, 0.2]\nmanipulator: {force: [1, 1, 0]}\n"
             "human: {force: [0, 0, 0], limit: [5, 5, 0]}\nfaults: [[2]]\n")
GOOD_ROW = {"type": "revolute", "a": 0.4, "alpha": 0.0, "d": 0.0}


def yaml_value(value):
    if isinstance(value, dict):
        return "{" + ", ".join(f"{k}: {yaml_value(v)}" for k, v in value.items()) + "}"
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(yaml_value(v) for v in value) + "]"
    if isinstance(value, float) and np.isinf(value):
        return ".inf" if value > 0 else "-.inf"
    return str(value)


def scenario_text(rows):
    lines = "".join(f"    - {yaml_value(r)}\n" for r in rows)
    return "robot:\n  convention: standard\n  joints:\n" + lines + YAML_TAIL


# (what, rows): each refused by the file reader; the first bad row is the one named. (A
# torque_limit [min, max] is Python's pair, as in Solver(torque_limits=...), so not here.)
REFUSED = [
    ("revolute with theta", [{"type": "revolute", "a": 0.5, "alpha": 0.0, "d": 0.0, "theta": 0.1}, GOOD_ROW]),
    ("prismatic with d", [GOOD_ROW, {"type": "prismatic", "a": 0.0, "alpha": 0.0, "theta": 0.0, "d": 0.2}]),
    ("revolute without d", [{"type": "revolute", "a": 0.5, "alpha": 0.0}, GOOD_ROW]),
    ("prismatic without theta", [GOOD_ROW, {"type": "prismatic", "a": 0.0, "alpha": 0.0}]),
    ("without alpha", [{"type": "revolute", "a": 0.5, "d": 0.0}, GOOD_ROW]),
    ("a not finite", [{"type": "revolute", "a": np.inf, "alpha": 0.0, "d": 0.0}, GOOD_ROW]),
    ("q_min above q_max", [dict(GOOD_ROW, q_min=1.0, q_max=0.5), GOOD_ROW]),
    ("q_max -inf", [dict(GOOD_ROW, q_max=-np.inf), GOOD_ROW]),
    ("negative torque_limit", [dict(GOOD_ROW, torque_limit=-5), GOOD_ROW]),
    ("torque_limit min above max", [dict(GOOD_ROW, torque_limit={"min": 5, "max": 1}), GOOD_ROW]),
    ("com without mass", [dict(GOOD_ROW, com=[0, 0, 0]), GOOD_ROW]),
    ("negative mass", [dict(GOOD_ROW, mass=-1.0), dict(GOOD_ROW, mass=1.0)]),
    ("mass on one link only", [dict(GOOD_ROW, mass=1.0), GOOD_ROW]),
    ("a name twice", [dict(GOOD_ROW, name="j"), dict(GOOD_ROW, name="j")]),
]


def load_text(text, folder):
    path = folder / "case.yaml"
    path.write_text(text)
    return ftforce.load_scenario(str(path))


def file_problem(rows, folder):
    """The reader's error for the rows as a file: (key, problem)."""
    with pytest.raises(ftforce.ScenarioError) as error:
        load_text(scenario_text(rows), folder)
    source_line, key, problem = str(error.value).split(": ", 2)
    assert source_line.endswith(tuple(f"case.yaml:{n}" for n in range(1, 10)))
    return key, problem


@pytest.mark.parametrize("what,rows", REFUSED, ids=[w for w, _ in REFUSED])
def test_dh_refuses_what_the_file_refuses_with_the_same_message(what, rows, tmp_path):
    key, problem = file_problem(rows, tmp_path)
    assert key.startswith("robot.joints["), key
    with pytest.raises(ValueError) as error:
        ftforce.dh(rows)
    # The file's key robot.joints[i].x is Python's rows[i].x; the problem is the same text.
    assert str(error.value) == key.replace("robot.joints", "rows", 1) + ": " + problem


def test_today_theta_on_a_revolute_joint_is_refused_naming_it():
    # Issue 20's example, word for word: the value was silently accepted before.
    with pytest.raises(ValueError, match=r"^rows\[0\]\.theta: a revolute joint's theta is its variable q"):
        ftforce.dh([{"a": 0.5, "alpha": 0, "d": 0, "theta": 0.1}])


def test_an_accepted_table_is_the_files_chain(tmp_path):
    rows = [{"type": "revolute", "name": "yaw", "a": 0.3, "alpha": 1.2, "d": 0.2, "offset": 0.1, "q_min": -2,
             "q_max": 2, "torque_limit": 40, "mass": 2.0, "com": [0.1, 0, 0]},
            {"type": "revolute", "a": 0.4, "alpha": -0.3, "d": 0.05, "torque_limit": {"min": -20, "max": 30},
             "mass": 1.5},
            {"type": "prismatic", "a": 0.1, "alpha": 0.5, "theta": 0.2, "offset": 0.1, "q_max": 0.5, "mass": 0.5}]
    tail = ("angle_unit: rad\nq: [0.1, 0.2, 0.3]\nmanipulator: {force: [1, 1, 0]}\n"
            "human: {force: [0, 0, 0], limit: [5, 5, 0]}\nfaults: [[2]]\n")
    text = "robot:\n  convention: standard\n  joints:\n" + "".join(f"    - {yaml_value(r)}\n" for r in rows) + tail
    from_file = load_text(text, tmp_path).chain
    from_python = ftforce.dh(rows)
    assert from_python.joint_names == from_file.joint_names == ["yaw", "joint2", "joint3"]
    assert from_python.joint_types == from_file.joint_types
    for a, b in zip(from_python.limits + from_python.torque_limits, from_file.limits + from_file.torque_limits):
        np.testing.assert_array_equal(a, b)
    np.testing.assert_array_equal(from_python.torque_limits[0], [-40, -20, -np.inf])
    q = np.array([0.4, -0.7, 0.2])
    np.testing.assert_array_equal(from_python.forward_kinematics(q), from_file.forward_kinematics(q))
    np.testing.assert_array_equal(from_python.gravity_torque(q), from_file.gravity_torque(q))


def test_dh_keeps_its_python_forms():
    # [a, alpha, d, offset] rows, type defaulting to revolute, torque_min / torque_max and inertia.
    plain = ftforce.dh([[0.5, 0, 0.05, 0], {"a": 0.4, "alpha": 0, "d": 0.05}])
    assert plain.joint_types == ["revolute", "revolute"]
    apart = ftforce.dh([dict(GOOD_ROW, torque_min=-20), dict(GOOD_ROW, torque_max=30)])
    np.testing.assert_array_equal(apart.torque_limits[0], [-20, -np.inf])
    np.testing.assert_array_equal(apart.torque_limits[1], [np.inf, 30])
    with pytest.raises(ValueError, match=r"^rows\[0\]\.torque_min/torque_max: min 5 is greater than max 1$"):
        ftforce.dh([dict(GOOD_ROW, torque_min=5, torque_max=1)])
    with pytest.raises(ValueError, match=r"^rows\[0\]\.torque_limit: give torque_limit or torque_min"):
        ftforce.dh([dict(GOOD_ROW, torque_limit=5, torque_max=1)])
    with pytest.raises(ValueError, match=r"^rows\[0\]\.inertia: an inertia needs the link's mass"):
        ftforce.dh([dict(GOOD_ROW, inertia=np.eye(3))])
    with pytest.raises(ValueError, match=r"^rows\[0\]\.thetta: unknown key \(did you mean 'theta'\?\)"):
        ftforce.dh([dict(GOOD_ROW, thetta=0)])


def test_solver_torque_limits_number_is_every_task_joint():
    puma = ftforce.robot("puma560")
    a = ftforce.Solver(puma, joints=[0, 1, 2], torque_limits=30, gravity=False)
    b = ftforce.Solver(puma, joints=[0, 1, 2], torque_limits=(-30, 30), gravity=False)
    c = ftforce.Solver(puma, joints=[0, 1, 2], torque_limits=([-30] * 3, [30] * 3), gravity=False)
    q = np.radians([25, 60, 10, 0, 0, 0])
    results = [s.solve(q=q, manipulator_force=[45, 70, 5], human_force=[5, 10, 5], human_min=[-20] * 3,
                       human_max=[20] * 3, faults=[1], strategy="optimal") for s in (a, b, c)]
    for r in results[1:]:
        assert r.status_name == results[0].status_name
        np.testing.assert_array_equal(r.torque, results[0].torque)
        np.testing.assert_array_equal(r.human_force, results[0].human_force)
    healthy = results[0].torque[[0, 2]]                     # joint 2 (index 1) is locked
    assert np.max(np.abs(healthy)) <= 30 + 1e-6              # the number bounded every task joint
    with pytest.raises(ValueError, match=r"^torque_limits: a symmetric limit must be >= 0, got -30$"):
        ftforce.Solver(puma, joints=[0, 1, 2], torque_limits=-30)


def test_scenario_short_forms_reach_python_as_the_long_forms(tmp_path):
    base = ("robot: puma560\nangle_unit: deg\nq: [25, 60, 10, 0, 0, 0]\ntask: {joints: JOINTS}\n"
            "manipulator: {force: [45, 70, 5], torque_limit: TORQUE}\nhuman: {force: [5, 10, 5], limit: HUMAN}\n"
            "faults: all\n")

    def text(joints, torque, human):
        return base.replace("JOINTS", joints).replace("TORQUE", torque).replace("HUMAN", human)

    short = load_text(text("all", "60", "12"), tmp_path)
    long = load_text(text("[1, 2, 3, 4, 5, 6]", "[60, 60, 60, 60, 60, 60]", "[12, 12, 12]"), tmp_path)
    np.testing.assert_array_equal(short.human_min, [-12, -12, -12])
    np.testing.assert_array_equal(short.human_max, long.human_max)
    assert ftforce.solve_scenario(short) == ftforce.solve_scenario(long)

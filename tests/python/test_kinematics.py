"""Kinematics through the bindings: equal to the CLI's JSON (the same C++ code, so to the
last bit after the JSON round trip), consistent with finite differences, and the model
constructors (robot, dh, load_urdf) with their properties."""
import numpy as np
import pytest

import ftforce

ROBOTS = ftforce.robot_names()


def random_q(chain, rng):
    lo, hi = chain.limits
    lo = np.where(np.isfinite(lo), lo, -np.pi)
    hi = np.where(np.isfinite(hi), hi, np.pi)
    return rng.uniform(lo, hi)


def q_arg(q):
    return "--q=" + ",".join(repr(float(v)) for v in q)


@pytest.mark.parametrize("name", ROBOTS)
@pytest.mark.parametrize("frame", ["tool", "base"])
def test_against_cli(cli, name, frame):
    chain = ftforce.robot(name)
    rng = np.random.default_rng(len(name))
    for _ in range(3):
        q = random_q(chain, rng)
        ref = cli("kinematics", "--robot", name, q_arg(q), "--frame", frame, "--format", "json")
        assert ref["dof"] == chain.dof
        assert ref["joint_names"] == chain.joint_names
        T = chain.forward_kinematics(q)
        assert T.shape == (4, 4) and T.dtype == np.float64
        np.testing.assert_array_equal(T[:3, 3], ref["tool_pose"]["position"])
        np.testing.assert_array_equal(T[:3, :3], ref["tool_pose"]["rotation"])
        np.testing.assert_array_equal(T[3], [0, 0, 0, 1])
        J = chain.jacobian(q, frame=frame)
        assert J.shape == (6, chain.dof)
        np.testing.assert_array_equal(J, ref["jacobian"])
        if ref["gravity_torque"] is None:
            assert not chain.has_inertials
        else:
            g = chain.gravity_torque(q)
            assert g.shape == (chain.dof,)
            np.testing.assert_array_equal(g, ref["gravity_torque"])


def skew_inv(S):
    return np.array([S[2, 1] - S[1, 2], S[0, 2] - S[2, 0], S[1, 0] - S[0, 1]]) / 2


@pytest.mark.parametrize("name", ROBOTS)
def test_jacobian_finite_differences(name):
    chain = ftforce.robot(name)
    rng = np.random.default_rng(7)
    h = 1e-6
    for _ in range(5):
        q = random_q(chain, rng)
        T = chain.forward_kinematics(q)
        J0 = chain.jacobian(q, frame="base")
        for i in range(chain.dof):
            dq = np.zeros(chain.dof)
            dq[i] = h
            Tp, Tm = chain.forward_kinematics(q + dq), chain.forward_kinematics(q - dq)
            v = (Tp[:3, 3] - Tm[:3, 3]) / (2 * h)
            w = skew_inv((Tp[:3, :3] - Tm[:3, :3]) / (2 * h) @ T[:3, :3].T)
            np.testing.assert_allclose(J0[:3, i], v, atol=1e-7)
            np.testing.assert_allclose(J0[3:, i], w, atol=1e-7)
        # The tool-frame Jacobian is the base one in the tool axes.
        R = T[:3, :3]
        Jn = chain.jacobian(q, frame="tool")
        np.testing.assert_allclose(Jn[:3], R.T @ J0[:3], atol=1e-12)
        np.testing.assert_allclose(Jn[3:], R.T @ J0[3:], atol=1e-12)


def test_gravity_torque_is_the_gradient_of_the_tool_potential():
    # A point mass at the tool of a massless arm: G = dV/dq = -J_v^T (m g).
    m, g = 2.0, np.array([0.0, 0.0, -9.81])
    rows = [{"a": 0.5, "alpha": 0.3, "d": 0.1, "mass": 0.0},
            {"a": 0.4, "alpha": -0.2, "d": 0.0, "mass": 0.0},
            {"a": 0.0, "alpha": 0.0, "d": 0.0, "mass": m, "com": [0.0, 0.0, 0.0]}]
    chain = ftforce.dh(rows)
    q = np.array([0.3, -0.7, 1.1])
    J = chain.jacobian(q, frame="base")
    np.testing.assert_allclose(chain.gravity_torque(q), -J[:3].T @ (m * g), atol=1e-12)


def test_chain_properties():
    puma = ftforce.robot("puma560")
    assert puma.dof == 6 and puma.name == "puma560"
    assert puma.joint_names == [f"joint{i}" for i in range(1, 7)]
    lower, upper = puma.limits
    assert lower.shape == upper.shape == (6,) and lower.dtype == np.float64
    np.testing.assert_allclose(np.degrees(lower[:2]), [-160, -45])
    tmin, tmax = puma.torque_limits
    assert np.all(np.isinf(tmin)) and np.all(np.isinf(tmax))
    planar = ftforce.robot("planar3")
    assert np.all(np.isinf(planar.limits[0])) and np.all(planar.limits[1] == np.inf)
    assert puma.joint_types == ["revolute"] * 6
    np.testing.assert_array_equal(puma.gravity, [0, 0, -9.81])
    assert "puma560" in repr(puma)
    fr = puma.frames(np.zeros(6))
    assert fr["motion"].shape == (6, 4, 4) and fr["link"].shape == (6, 4, 4)
    np.testing.assert_array_equal(fr["tool"], puma.forward_kinematics(np.zeros(6)))


def test_dh_equals_builtin_planar3():
    rows = [{"a": a, "alpha": 0.0, "d": 0.05} for a in (0.5, 0.4, 0.3)]
    mine = ftforce.dh(rows, convention="standard", name="mine")
    same = ftforce.dh([[a, 0.0, 0.05, 0.0] for a in (0.5, 0.4, 0.3)])
    ref = ftforce.robot("planar3")
    q = np.radians([25, 90, 80])
    np.testing.assert_allclose(mine.forward_kinematics(q), ref.forward_kinematics(q), atol=1e-15)
    np.testing.assert_allclose(same.jacobian(q), ref.jacobian(q), atol=1e-15)
    # Two-link planar closed form.
    two = ftforce.dh([[1.0, 0, 0, 0], [0.5, 0, 0, 0]])
    q = np.array([0.4, 0.9])
    p = two.forward_kinematics(q)[:3, 3]
    np.testing.assert_allclose(p, [np.cos(0.4) + 0.5 * np.cos(1.3), np.sin(0.4) + 0.5 * np.sin(1.3), 0], atol=1e-15)


def test_dh_modified_with_limits_and_tool():
    tool = np.eye(4)
    tool[2, 3] = 0.1
    rows = [{"name": "yaw", "a": 0, "alpha": 0, "d": 0.3, "q_min": -1, "q_max": 1, "torque_limit": 50},
            {"name": "pitch", "a": 0, "alpha": np.pi / 2, "d": 0, "torque_min": -20, "torque_max": 30},
            {"name": "slide", "type": "prismatic", "a": 0.4, "alpha": 0, "theta": 0.0}]
    chain = ftforce.dh(rows, convention="modified", name="craig", tool=tool)
    assert chain.joint_names == ["yaw", "pitch", "slide"]
    assert chain.joint_types == ["revolute", "revolute", "prismatic"]
    np.testing.assert_array_equal(chain.limits[0], [-1, -np.inf, -np.inf])
    np.testing.assert_array_equal(chain.torque_limits[1], [50, 30, np.inf])
    np.testing.assert_allclose(chain.tool, tool)
    q = np.array([0.2, 0.3, 0.25])
    J = chain.jacobian(q, frame="base")
    # The prismatic column moves the tool along its axis, no rotation.
    assert np.linalg.norm(J[:3, 2]) == pytest.approx(1.0) and np.allclose(J[3:, 2], 0)
    moved = chain.with_tool(np.eye(4))
    np.testing.assert_allclose(moved.tool, np.eye(4))


URDF = """<?xml version="1.0"?>
<robot name="two_link">
  <link name="base"/>
  <link name="l1"><inertial><mass value="1"/><origin xyz="0.25 0 0"/>
    <inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="l2"><inertial><mass value="0.5"/><origin xyz="0.2 0 0"/>
    <inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="tip"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/>
    <origin xyz="0 0 0"/><axis xyz="0 0 1"/><limit lower="-2" upper="2" effort="40" velocity="1"/></joint>
  <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/>
    <origin xyz="0.5 0 0"/><axis xyz="0 0 1"/><limit lower="-2.5" upper="2.5" effort="20" velocity="1"/></joint>
  <joint name="t" type="fixed"><parent link="l2"/><child link="tip"/><origin xyz="0.4 0 0"/></joint>
</robot>
"""


def test_load_urdf_matches_dh(tmp_path):
    path = tmp_path / "two_link.urdf"
    path.write_text(URDF)
    chain = ftforce.load_urdf(path)
    same = ftforce.load_urdf(str(path), base="base", tip="tip")
    assert chain.joint_names == ["j1", "j2"] and chain.dof == 2
    np.testing.assert_array_equal(chain.limits[0], [-2, -2.5])
    np.testing.assert_array_equal(chain.torque_limits[1], [40, 20])
    assert chain.has_inertials
    ref = ftforce.dh([[0.5, 0, 0, 0], [0.4, 0, 0, 0]])
    q = np.array([0.3, -0.8])
    np.testing.assert_allclose(chain.forward_kinematics(q)[:3, 3], ref.forward_kinematics(q)[:3, 3], atol=1e-15)
    np.testing.assert_allclose(same.jacobian(q, "base"), ref.jacobian(q, "base"), atol=1e-15)


def test_version():
    assert isinstance(ftforce.__version__, str) and ftforce.__version__.count(".") == 2


def test_load_urdf_by_bundled_name_is_the_ur5e_table():
    # A bundled file by name brings its arm (base -> tool0), which is UR's DH table (the
    # built-in ur5e) to about 1e-9 m.
    chain = ftforce.load_urdf("ur-noetic_ur5e.urdf")
    assert chain.dof == 6
    q = np.array([0.3, -1.2, 1.5, -0.4, 1.1, 0.2])
    np.testing.assert_allclose(chain.jacobian(q, frame="base"), ftforce.robot("ur5e").jacobian(q, frame="base"),
                               atol=1e-8)

"""Every plot function, rendered with the Agg backend to a PNG that is checked (size, more
than one colour). Files go to pytest's tmp_path only."""
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.image as mpimg  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

import ftforce  # noqa: E402
import ftforce.plot  # noqa: E402
from conftest import EXAMPLES, SCENARIOS, SOURCE_DIR  # noqa: E402


def check_png(path, min_size=(200, 200)):
    image = mpimg.imread(path)
    h, w = image.shape[:2]
    assert w >= min_size[0] and h >= min_size[1]
    flat = image.reshape(-1, image.shape[-1])
    assert len(np.unique(flat, axis=0)) > 10, "the picture is (nearly) one colour"
    return image


def save(ax, path):
    assert ax is not None
    ax.figure.savefig(path, dpi=60)
    plt.close(ax.figure)
    return check_png(path)


def test_arm_without_forces(tmp_path):
    ax = ftforce.plot.arm(ftforce.robot("ur5e"), np.radians([0, -100, 100, -90, -90, 0]))
    assert ax.name == "3d"
    save(ax, tmp_path / "ur5e.png")


def test_arm_with_forces_pair_and_given_axes(tmp_path):
    fig = plt.figure()
    ax3 = fig.add_subplot(projection="3d")
    puma = ftforce.robot("puma560")
    q = np.radians([25, 60, 10, 0, 0, 0])
    out = ftforce.plot.arm(puma, q, forces=([50, 80, 10], [50, 60, 0]), ax=ax3)
    assert out is ax3
    labels = [t.get_text() for t in ax3.get_legend().get_texts()]
    assert any("before the fault" in s for s in labels) and any("after the fault" in s for s in labels)
    lims = [ax3.get_xlim(), ax3.get_ylim(), ax3.get_zlim()]
    spans = [b - a for a, b in lims]
    assert max(spans) == pytest.approx(min(spans)), "axis scales are not equal"
    save(ax3, tmp_path / "puma.png")


def test_arm_with_task_forces_of_a_solve(tmp_path):
    sc = ftforce.load_scenario(SCENARIOS / "paper_case2.yaml")
    solver = sc.solver()
    r = solver.solve(**sc.state(), faults=[1], strategy="optimal")
    forces = ftforce.plot.task_forces(solver, r)
    assert set(forces) == {"before the fault", "at the fault", "after compensation"}
    np.testing.assert_allclose(forces["at the fault"] - forces["before the fault"], r.jump_at_fault)
    ax = ftforce.plot.arm(sc.chain, sc.q, forces=forces, frame=solver.frame)
    save(ax, tmp_path / "case2.png")


def test_arm_errors():
    puma = ftforce.robot("puma560")
    fig, flat = plt.subplots()
    with pytest.raises(ValueError, match="3-D Axes"):
        ftforce.plot.arm(puma, np.zeros(6), ax=flat)
    with pytest.raises(ValueError, match="frame"):
        ftforce.plot.arm(puma, np.zeros(6), frame="world")
    with pytest.raises(ValueError, match="forces"):
        ftforce.plot.arm(puma, np.zeros(6), forces=[1, 2])
    with pytest.raises(ValueError, match=r"q: expected shape \(6,\)"):
        ftforce.plot.arm(puma, np.zeros(5))
    plt.close("all")
    solver = ftforce.Solver(puma)
    with pytest.raises(ValueError, match="no state"):
        ftforce.plot.task_forces(solver, None)


# The picture each example writes into the folder it is given (examples without one: none).
EXAMPLE_PNGS = {
    "03_fault_map.py": ["fault_map_puma560_case2.png"],
    "04_arm_drawing.py": ["arm_puma560_case2.png"],
    "05_distributed_sweep.py": ["sweep_profile.png"],
    "06_simulation_timeline.py": ["simulation_case2.png"],
}


@pytest.mark.parametrize("script", sorted(p.name for p in EXAMPLES.glob("*.py")))
def test_examples_run(tmp_path, script):
    """Every example in examples/python runs from the project folder and writes its pictures
    into a temporary folder (and nothing else there but its pictures)."""
    out = subprocess.run([sys.executable, str(EXAMPLES / script), str(tmp_path)], cwd=SOURCE_DIR,
                         capture_output=True, text=True, timeout=120, env=_env())
    assert out.returncode == 0, out.stderr
    assert out.stdout
    pngs = EXAMPLE_PNGS.get(script, [])
    for name in pngs:
        check_png(tmp_path / name)
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(pngs)


def test_every_example_is_listed():
    names = {p.name for p in EXAMPLES.glob("*.py")}
    assert set(EXAMPLE_PNGS) <= names
    assert {"01_quickstart.py", "02_paper_case2.py", "03_fault_map.py", "04_arm_drawing.py",
            "05_distributed_sweep.py"} <= names


def _env():
    import os
    env = dict(os.environ)
    env["MPLBACKEND"] = "Agg"
    env["PYTHONPATH"] = os.pathsep.join(sys.path)
    return env


# --- the analysis plots ------------------------------------------------------------------------
# Their data are real answers of the C++ solver (a small grid around the paper's Case II pose,
# every single fault of the arm joints, the three strategies), laid out in the columns of the
# CLI's `sweep` and `faults` outputs; the tests check the drawings, not the numbers.

STRATEGIES = ("robot_first", "human_first", "optimal")


def case2_grid(n2=4, n3=3):
    import pandas as pd

    sc = ftforce.load_scenario(SCENARIOS / "paper_case2.yaml")
    solver = sc.solver()
    rows = []
    for i, q2 in enumerate(np.linspace(40, 80, n2)):
        for k, q3 in enumerate(np.linspace(-10, 30, n3)):
            q = np.radians([25, q2, q3, 0, 0, 0])
            row = {"pose": i * n3 + k, "q1": 25.0, "q2": q2, "q3": q3, "status": "ok"}
            jumps = []
            for s in STRATEGIES:
                finals = []
                for fault in (0, 1, 2):
                    state = sc.state()
                    state["q"] = q
                    r = solver.solve(**state, faults=fault, strategy=s)
                    finals.append(r.final_jump_norm)
                    jumps.append(float(np.linalg.norm(r.jump_at_fault)))
                row[f"{s}_worst_final_jump"] = max(finals)
                row[f"{s}_recoverable"] = sum(f < 1e-9 for f in finals)
            row["worst_jump_at_fault"] = max(jumps)
            rows.append(row)
    rows[1]["status"] = "infeasible_before_fault"  # a pose without an answer is a gap
    return sc, pd.DataFrame(rows)


def test_fault_map_marks_the_scenario_pose(tmp_path):
    sc, df = case2_grid()
    ax = ftforce.plot.fault_map(df, x="q2", y="q3", value="optimal_worst_final_jump", scenario=sc)
    assert ax.get_xlabel() == "q2" and ax.get_ylabel() == "q3"
    assert "N" in ax.figure.axes[-1].get_ylabel()  # the colour bar names the unit
    marked = [line for line in ax.get_lines() if line.get_marker() == "x"]
    assert marked and marked[0].get_xdata()[0] == pytest.approx(60.0) and marked[0].get_ydata()[0] == pytest.approx(10.0)
    save(ax, tmp_path / "fault_map.png")


def test_fault_map_on_given_axes_and_bad_columns(tmp_path):
    _, df = case2_grid(3, 3)
    fig, ax = plt.subplots()
    assert ftforce.plot.fault_map(df, value="robot_first_worst_final_jump", ax=ax, mark=(60, 10)) is ax
    save(ax, tmp_path / "fault_map_rf.png")
    with pytest.raises(ValueError, match="no column 'q9'"):
        ftforce.plot.fault_map(df, x="q9")


def test_fault_ranking_bars_worst_first(tmp_path):
    sc = ftforce.load_scenario(SCENARIOS / "paper_case2.yaml")
    solver = sc.solver()
    faults = []
    for fault in (0, 1, 2):
        entry = {"locked": [fault + 1], "strategies": {}}
        for s in STRATEGIES:
            r = solver.solve(**sc.state(), faults=fault, strategy=s)
            entry["jump_at_fault"] = list(r.jump_at_fault)
            entry["jump_at_fault_norm"] = float(np.linalg.norm(r.jump_at_fault))
            entry["strategies"][s] = {"final_jump_norm": r.final_jump_norm, "status": str(r.status)}
        faults.append(entry)
    faults.sort(key=lambda f: -f["strategies"]["optimal"]["final_jump_norm"])
    faults[-1]["strategies"]["human_first"]["final_jump_norm"] = None  # no answer: an x, no bar
    ax = ftforce.plot.fault_ranking({"faults": faults})
    assert [t.get_text() for t in ax.get_xticklabels()] == ["+".join(map(str, f["locked"])) for f in faults]
    assert len(ax.patches) == 4 * len(faults)
    save(ax, tmp_path / "ranking.png")
    with pytest.raises(ValueError, match="fault table"):
        ftforce.plot.fault_ranking({"faults": []})


def test_path_profile_against_t_and_pose(tmp_path):
    _, df = case2_grid(4, 2)
    ax = ftforce.plot.path_profile(df)
    assert ax.get_xlabel() == "pose"
    assert len(ax.get_lines()) == 1 + len(STRATEGIES)
    save(ax, tmp_path / "profile_pose.png")
    df.insert(1, "t", np.linspace(0.0, 1.4, len(df)))
    ax = ftforce.plot.path_profile(df)
    assert ax.get_xlabel() == "t [s]"
    assert np.isnan(ax.get_lines()[1].get_ydata()[1])  # the pose without an answer is a gap
    save(ax, tmp_path / "profile_t.png")
    with pytest.raises(ValueError, match="sweep DataFrame"):
        ftforce.plot.path_profile(df[["pose", "q1"]])


def test_plots_of_the_real_analysis_outputs(tmp_path):
    """fault_ranking of a real fault_table, fault_map and path_profile of real sweeps."""
    path = tmp_path / "case.yaml"
    path.write_text((SCENARIOS / "paper_case2.yaml").read_text().replace("faults:\n  - [2]\n", "faults: all\n"))
    sc = ftforce.load_scenario(path)
    table = ftforce.fault_table(sc, up_to=2)
    ax = ftforce.plot.fault_ranking(table)
    assert [t.get_text() for t in ax.get_xticklabels()] == ["+".join(map(str, f["locked"])) for f in table["faults"]]
    save(ax, tmp_path / "ranking.png")
    df = ftforce.sweep(sc, grid="2:40:80:6,3:-10:30:5")
    ax = ftforce.plot.fault_map(df, value="optimal_recoverable", scenario=sc)
    save(ax, tmp_path / "map.png")
    poses = tmp_path / "path.csv"
    poses.write_text("t,q1,q2,q3,q4,q5,q6\n" + "".join(f"{k / 4},25,{50 + 2 * k},10,0,0,0\n" for k in range(10)))
    ax = ftforce.plot.path_profile(ftforce.sweep(sc, path=poses))
    assert ax.get_xlabel() == "t [s]"
    save(ax, tmp_path / "profile.png")

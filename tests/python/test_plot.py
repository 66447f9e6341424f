"""The figures of ftforce.plot: each rendered with Agg from fixed data (plot_data.py) and
compared with its baseline image (tests/python/baseline_images, matplotlib's compare_images
at an RMS tolerance of TOLERANCE grey levels), structural checks of what a reader of a paper
needs (units, joint numbers from 1, one colour per count, labels that keep clear of the next
panel, every outcome of an answer drawn), every wrong argument's error, and every example in
examples/python run into a temporary folder. Files go to pytest's tmp_path only, except when
the baselines are regenerated on purpose:

    make figure-baselines    # FTFORCE_REGENERATE_BASELINES=1 pytest tests/python/test_plot.py -k baseline
"""
import os
import shutil
import subprocess
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.image as mpimg  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402
from matplotlib.testing.compare import compare_images  # noqa: E402

import ftforce  # noqa: E402
import ftforce.plot  # noqa: E402
import plot_data  # noqa: E402
from conftest import EXAMPLES, SCENARIOS, SOURCE_DIR  # noqa: E402

BASELINES = Path(__file__).resolve().parent / "baseline_images"
# RMS difference allowed, in grey levels of 0..255 per channel: 0 on the machine that made the
# baselines; a little room for another FreeType's anti-aliasing of the same glyphs.
TOLERANCE = 3.0
DPI = 60  # small baselines (tens of KB)
REGENERATE = bool(os.environ.get("FTFORCE_REGENERATE_BASELINES"))


def check_png(path, min_size=(200, 200)):
    image = mpimg.imread(path)
    h, w = image.shape[:2]
    assert w >= min_size[0] and h >= min_size[1]
    flat = image.reshape(-1, image.shape[-1])
    assert len(np.unique(flat, axis=0)) > 10, "the picture is (nearly) one colour"
    return image


def save(ax, path):
    assert ax is not None
    ax.figure.savefig(path, dpi=DPI)
    plt.close(ax.figure)
    return check_png(path)


def against_baseline(fig, name, tmp_path):
    """Renders fig and compares it with baseline_images/<name>.png (or writes it, on purpose)."""
    actual = tmp_path / f"{name}.png"
    fig.savefig(actual, dpi=DPI)
    plt.close(fig)
    check_png(actual)
    expected = BASELINES / f"{name}.png"
    if REGENERATE:
        BASELINES.mkdir(exist_ok=True)
        shutil.copyfile(actual, expected)
        return
    assert expected.exists(), f"no baseline {expected.name}: make figure-baselines (docs/python.md#tests)"
    problem = compare_images(str(expected), str(actual), tol=TOLERANCE)
    assert problem is None, problem


def colourbar_of(ax):
    bars = [c.colorbar for c in ax.collections if getattr(c, "colorbar", None) is not None]
    assert len(bars) == 1
    return bars[0]


# --- the baseline images: every figure from fixed data ------------------------------------------

def figure_fault_map_norm():
    return ftforce.plot.fault_map(plot_data.grid_sweep(), mark=(60, 0)).figure


def figure_fault_map_count():
    return ftforce.plot.fault_map(plot_data.grid_sweep(), value="optimal_recoverable").figure


def figure_fault_map_two_panels():
    df = plot_data.grid_sweep()
    fig, (left, right) = plt.subplots(1, 2, figsize=(10, 3.8), layout="constrained")
    with ftforce.plot.style():
        ftforce.plot.fault_map(df, value="robot_first_worst_final_jump", ax=left)
        ftforce.plot.fault_map(df, value="robot_first_over_torque_limit", ax=right)
    return fig


def figure_fault_map_cartesian():
    return ftforce.plot.fault_map(plot_data.cartesian_sweep(), value="optimal_worst_final_jump").figure


def figure_fault_ranking():
    return ftforce.plot.fault_ranking(plot_data.fault_document()).figure


def figure_path_profile():
    return ftforce.plot.path_profile(plot_data.path_sweep()).figure


def figure_arm():
    puma = ftforce.robot("puma560")
    q = np.radians([25, 60, 10, 0, 0, 0])
    forces = {"before the fault": [50, 80, 10], "at the fault": [51.5, 55.6, 42.3],
              "after optimal": [50, 80, 10]}
    moments = {"moment at the tool": [0.0, 4.0, 3.0]}
    ax = ftforce.plot.arm(puma, q, forces=forces, moments=moments, locked=[1])
    ax.view_init(elev=20, azim=-60)
    return ax.figure


FIGURES = {name[len("figure_"):]: f for name, f in list(globals().items()) if name.startswith("figure_")}


@pytest.mark.parametrize("name", sorted(FIGURES))
def test_baseline(tmp_path, name):
    against_baseline(FIGURES[name](), name, tmp_path)


def test_every_baseline_is_a_figure_and_small():
    names = {p.stem for p in BASELINES.glob("*.png")}
    assert names == set(FIGURES)
    for p in BASELINES.glob("*.png"):
        assert p.stat().st_size < 60_000, f"{p.name}: {p.stat().st_size} bytes; keep baselines small"


def test_a_changed_figure_fails_its_comparison(tmp_path):
    """The comparison can fail: the count map drawn with another colour map is not its baseline."""
    if REGENERATE:
        pytest.skip("regenerating the baselines")
    fig = figure_fault_map_count()
    fig.axes[0].collections[0].set_cmap("magma")
    actual = tmp_path / "changed.png"
    fig.savefig(actual, dpi=DPI)
    plt.close(fig)
    assert compare_images(str(BASELINES / "fault_map_count.png"), str(actual), tol=TOLERANCE) is not None


# --- structure: what a reader needs ----------------------------------------------------------

def test_a_count_gets_one_colour_per_value():
    """A count column's colour bar: as many colours as values 0..fault sets, ticks on them; every
    cell drawn in one of those colours. (A continuous bar, 0.00 ... 2.00, fails here.)"""
    df = plot_data.grid_sweep()
    ax = ftforce.plot.fault_map(df, x="q2", y="q3", value="optimal_recoverable")
    bar = colourbar_of(ax)
    assert bar.cmap.N == 4  # 0, 1, 2, 3 of 3 fault sets
    assert list(bar.get_ticks()) == [0, 1, 2, 3]
    mesh = ax.collections[0]
    ax.figure.canvas.draw()  # the cells' colours are mapped when drawn
    colours = {tuple(np.round(c, 6)) for c in mesh.get_facecolors() if c[3] > 0}  # not the masked cell
    palette = {tuple(np.round(bar.cmap(i), 6)) for i in range(bar.cmap.N)}
    assert colours <= palette
    shown = df.loc[df["status"] == "ok", "optimal_recoverable"].nunique()
    assert len(colours) == shown
    assert bar.ax.get_ylabel().startswith("optimal: fault sets recovered")
    plt.close(ax.figure)


def test_joint_numbers_start_at_one():
    """The arm's joints are labelled 1..n, as in files and on the command line (not 0..n-1)."""
    ax = ftforce.plot.arm(ftforce.robot("puma560"), np.radians([25, 60, 10, 0, 0, 0]))
    numbers = sorted(int(n) for t in ax.texts for n in t.get_text().split(", "))
    assert numbers == [1, 2, 3, 4, 5, 6]  # joints at one point share a label ("1, 2": the PUMA's shoulder)
    plt.close(ax.figure)


def test_map_labels_in_words_with_units():
    df = plot_data.grid_sweep()
    ax = ftforce.plot.fault_map(df)  # the two columns the grid varies: q2 and q3
    assert ax.get_xlabel() == "joint 2 angle q2 (deg)" and ax.get_ylabel() == "joint 3 angle q3 (deg)"
    bar = colourbar_of(ax)
    assert bar.ax.get_ylabel().replace("\n", " ") == "optimal: worst final jump (N)"
    assert bar.norm.vmin == 0.0  # a jump norm's bar starts at zero: recovered is the bar's end
    assert ax.get_title().startswith("Optimal: worst final jump")
    plt.close(ax.figure)
    ax = ftforce.plot.fault_map(df, x="q3")  # the other varying column for y
    assert ax.get_xlabel().startswith("joint 3") and ax.get_ylabel().startswith("joint 2")
    plt.close(ax.figure)
    ax = ftforce.plot.fault_map(df, y="q2")
    assert ax.get_xlabel().startswith("joint 3") and ax.get_ylabel().startswith("joint 2")
    plt.close(ax.figure)
    df.attrs["ftforce"] = dict(df.attrs["ftforce"], angle_unit="rad", weights=[1.0, 1.0, 10.0])
    ax = ftforce.plot.fault_map(df)
    assert ax.get_xlabel() == "joint 2 angle q2 (rad)"
    assert colourbar_of(ax).ax.get_ylabel().replace("\n", " ") == "optimal: worst final jump, weighted norm"
    plt.close(ax.figure)
    df.attrs.clear()  # a CSV read with pandas: the labels say what is unknown
    ax = ftforce.plot.fault_map(df)
    assert "pass scenario=" in ax.get_xlabel() and "pass scenario=" in colourbar_of(ax).ax.get_ylabel()
    plt.close(ax.figure)


def test_cartesian_sweeps_get_cartesian_axes():
    ax = ftforce.plot.fault_map(plot_data.cartesian_sweep())
    assert ax.get_xlabel() == "TCP x in the base frame (m)" and ax.get_ylabel() == "TCP y in the base frame (m)"
    plt.close(ax.figure)


def test_colourbar_labels_keep_clear_of_the_next_panel():
    fig = figure_fault_map_two_panels()
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    left, right = fig.axes[0], fig.axes[1]
    left_bar = colourbar_of(left)
    label = left_bar.ax.yaxis.label.get_window_extent(renderer)
    ticks = left_bar.ax.get_tightbbox(renderer)
    neighbour = right.get_tightbbox(renderer)
    assert label.x1 < neighbour.x0 and ticks.x1 < neighbour.x0
    plt.close(fig)


def test_the_scenario_pose_is_marked_from_a_scenario_or_its_path(tmp_path):
    df = plot_data.grid_sweep()
    for scenario in (ftforce.load_scenario(SCENARIOS / "paper_case2.yaml"), SCENARIOS / "paper_case2.yaml",
                     str(SCENARIOS / "paper_case2.yaml")):
        ax = ftforce.plot.fault_map(df, scenario=scenario)
        stars = [line for line in ax.get_lines() if line.get_marker() == "*"]
        assert len(stars) == 1
        assert (stars[0].get_xdata()[0], stars[0].get_ydata()[0]) == pytest.approx((60.0, 10.0))
        assert "the scenario's pose" in [t.get_text() for t in ax.get_legend().get_texts()]
        plt.close(ax.figure)


def test_the_scenario_pose_on_cartesian_axes():
    sc = ftforce.load_scenario(SCENARIOS / "paper_case2.yaml")
    tcp = sc.chain.forward_kinematics(sc.q)[:3, 3]
    ax = ftforce.plot.fault_map(plot_data.cartesian_sweep(), scenario=sc)
    star = [line for line in ax.get_lines() if line.get_marker() == "*"][0]
    assert (star.get_xdata()[0], star.get_ydata()[0]) == pytest.approx((tcp[0], tcp[1]))
    plt.close(ax.figure)


def test_poses_without_an_answer_are_grey_and_named():
    ax = ftforce.plot.fault_map(plot_data.grid_sweep())
    assert "no answer" in [t.get_text() for t in ax.get_legend().get_texts()]
    assert int(np.ma.count_masked(ax.collections[0].get_array())) == 1
    plt.close(ax.figure)


def test_fault_ranking_draws_every_outcome():
    doc = plot_data.fault_document()
    ax = ftforce.plot.fault_ranking(doc)
    assert [t.get_text() for t in ax.get_xticklabels()] == ["2+3", "1+2", "2", "1", "3"]
    assert len(ax.patches) == 4 * 5
    hatched = [p for p in ax.patches if p.get_hatch()]
    assert len(hatched) == 2  # robot first's two answers beyond a torque limit
    dots = [line for line in ax.get_lines() if line.get_marker() == "o"]
    assert len(dots) == 5 and all(line.get_ydata()[0] == 0 for line in dots)  # the ok answers, at zero
    crosses = [line for line in ax.get_lines() if line.get_marker() == "x"]
    assert len(crosses) == 1  # human first has no answer for joint 3
    triangles = [line for line in ax.get_lines() if line.get_marker() == "v"]
    assert len(triangles) == 2 and min(line.get_ydata()[0] for line in triangles) > 0
    legend = [t.get_text() for t in ax.get_legend().get_texts()]
    assert {"final jump 0: recovered", "a motor torque beyond its limit", "no answer"} <= set(legend)
    assert ax.get_ylabel() == "jump (N)"
    plt.close(ax.figure)
    doc["components"], doc["weights"] = ["fx", "fy", "fz", "mx", "my", "mz"], [1, 1, 1, 10, 10, 10]
    ax = ftforce.plot.fault_ranking(doc)
    assert ax.get_ylabel() == "jump, weighted norm"
    plt.close(ax.figure)


def test_path_profile_draws_every_outcome():
    df = plot_data.path_sweep()
    ax = ftforce.plot.path_profile(df)
    triangles = [line for line in ax.get_lines() if line.get_marker() == "^"]
    assert len(triangles) == 1 and len(triangles[0].get_xdata()) == 13  # robot first over the limit at 13 poses
    strips = ax.child_axes
    assert len(strips) == 1
    assert [t.get_text() for t in strips[0].get_yticklabels()] == ["robot first", "human first", "optimal"]
    assert strips[0].get_xlabel() == "time t (s)"
    codes = strips[0].collections[0].get_array().reshape(3, -1)
    assert codes.shape == (3, 40)
    assert codes[0, 12] == 2 and codes[0, 11] != 2  # over a torque limit from pose 12
    assert codes[2, 0] == 0 and all(codes[:, 33] == 3)  # optimal recovers at t = 0; pose 33 has no answer
    assert ax.get_ylabel() == "jump (N)"
    plt.close(ax.figure)


def test_path_profile_of_one_fault_set_of_a_per_fault_sweep(tmp_path):
    sc = ftforce.load_scenario(SCENARIOS / "paper_case2.yaml")
    poses = tmp_path / "path.csv"
    poses.write_text("t,q1,q2,q3,q4,q5,q6\n" + "".join(f"{k / 4},25,{50 + 2 * k},10,0,0,0\n" for k in range(10)))
    df = ftforce.sweep(sc, path=poses, per_fault=True)
    ax = ftforce.plot.path_profile(df)
    assert ax.get_ylabel() == "jump (N)" and ax.child_axes[0].get_xlabel() == "time t (s)"
    plt.close(ax.figure)


def test_arm_marks_locked_joints_and_draws_moments_dashed(tmp_path):
    puma = ftforce.robot("puma560")
    ax = ftforce.plot.arm(puma, np.zeros(6), forces=[10, 0, 0], moments={"M": [0, 0, 2]}, locked=(1, 3))
    legend = [t.get_text() for t in ax.get_legend().get_texts()]
    assert "joint 2 locked" in legend and "joint 4 locked" in legend
    assert ax.get_title() == "puma560: joints 2, 4 locked"
    red = {int(n) for t in ax.texts if t.get_fontweight() == "bold" for n in t.get_text().split(", ")}
    assert {2, 4} <= red and not red & {3}
    quivers = [c for c in ax.collections if type(c).__name__ == "Line3DCollection"]
    dashed = [c for c in quivers if any(off is not None and dashes for off, dashes in c.get_linestyles())]
    assert len(dashed) == 2  # the moment: its line and second head, dashed
    assert any("|M| = 2.0 N m" in s for s in legend) and any("|F| = 10.0 N" in s for s in legend)
    save(ax, tmp_path / "arm.png")


def test_task_forces_and_moments_before_at_and_after_each_strategy():
    sc = ftforce.load_scenario(SCENARIOS / "paper_case2.yaml")
    solver = sc.solver()
    results = [solver.solve(**sc.state(), faults=[1], strategy=s) for s in sc.strategies]
    forces = ftforce.plot.task_forces(solver, results)
    assert list(forces) == ["before the fault", "at the fault", "after robot first", "after human first",
                            "after optimal"]
    np.testing.assert_allclose(forces["at the fault"] - forces["before the fault"], results[0].jump_at_fault)
    np.testing.assert_allclose(forces["after optimal"] - forces["before the fault"], results[2].final_jump)
    one = ftforce.plot.task_forces(solver, results[2])
    assert list(one) == ["before the fault", "at the fault", "after optimal"]
    with pytest.raises(ValueError, match="no moment component|none of mx, my, mz"):
        ftforce.plot.task_moments(solver, results)
    other = solver.solve(**sc.state(), faults=[2], strategy="optimal")
    with pytest.raises(ValueError, match="different fault sets"):
        ftforce.plot.task_forces(solver, [results[0], other])
    with pytest.raises(TypeError, match="result: expected"):
        ftforce.plot.task_forces(solver, "optimal")
    ax = ftforce.plot.arm(sc.chain, sc.q, forces=forces, frame=solver.frame, locked=results[0].faults)
    assert ax.get_title() == "puma560: joint 2 locked"
    plt.close(ax.figure)


def test_task_moments_of_a_wrench_task():
    sc = ftforce.load_scenario(SCENARIOS / "panda_wrench.yaml")
    solver = sc.solver()
    r = solver.solve(**sc.state(), faults=sc.faults[0], strategy="optimal")
    moments = ftforce.plot.task_moments(solver, r)
    rows = [list(solver.components).index(c) for c in ("mx", "my", "mz")]
    np.testing.assert_allclose(moments["before the fault"], np.asarray(solver.task_force)[rows])
    ax = ftforce.plot.arm(sc.chain, sc.q, forces=ftforce.plot.task_forces(solver, r), moments=moments,
                          frame=solver.frame, locked=r.faults)
    plt.close(ax.figure)


# --- wrong arguments: each a ValueError or TypeError naming it ------------------------------

def test_fault_map_errors():
    df = plot_data.grid_sweep()
    with pytest.raises(ValueError, match="x and y: both are 'q2'"):
        ftforce.plot.fault_map(df, x="q2", y="q2")
    with pytest.raises(TypeError, match="value: column 'status' holds text"):
        ftforce.plot.fault_map(df, value="status")
    with pytest.raises(TypeError, match="x: column 'optimal_worst_locked' holds text"):
        ftforce.plot.fault_map(df, x="optimal_worst_locked", y="q3")
    with pytest.raises(ValueError, match="x: no column 'q9'"):
        ftforce.plot.fault_map(df, x="q9", y="q3")
    with pytest.raises(TypeError, match="x: expected a column name"):
        ftforce.plot.fault_map(df, x=2, y="q3")
    with pytest.raises(ValueError, match=r"mark: expected a pair \(x, y\) of numbers, got 1 values"):
        ftforce.plot.fault_map(df, mark=(1,))
    with pytest.raises(TypeError, match="mark: expected a pair"):
        ftforce.plot.fault_map(df, mark="60,10")
    with pytest.raises(TypeError, match="scenario: expected an ftforce.Scenario, a scenario file's path"):
        ftforce.plot.fault_map(df, scenario=42)
    with pytest.raises(FileNotFoundError):
        ftforce.plot.fault_map(df, scenario="no-such-scenario.yaml")
    with pytest.raises(ValueError, match="scenario and mark: give one"):
        ftforce.plot.fault_map(df, scenario=SCENARIOS / "paper_case2.yaml", mark=(60, 10))
    with pytest.raises(TypeError, match="df: expected a pandas DataFrame"):
        ftforce.plot.fault_map(df.to_dict())
    with pytest.raises(ValueError, match="df: the DataFrame has no rows"):
        ftforce.plot.fault_map(df.iloc[:0])
    with pytest.raises(ValueError, match="no pose has an answer"):
        ftforce.plot.fault_map(df.assign(status="infeasible_before_fault"))
    fig, flat = plt.subplots()
    with pytest.raises(TypeError, match="ax: expected a matplotlib Axes"):
        ftforce.plot.fault_map(df, ax="left")
    plt.close("all")


def test_fault_map_refuses_what_is_not_a_grid(tmp_path):
    sc = ftforce.load_scenario(SCENARIOS / "paper_case2.yaml")
    samples = ftforce.sweep(sc, samples=50, seed=3)
    with pytest.raises(ValueError, match="varies 6 pose columns"):
        ftforce.plot.fault_map(samples)
    with pytest.raises(ValueError, match="not a grid over q2 and q3.*a samples or path sweep is not a map"):
        ftforce.plot.fault_map(samples, x="q2", y="q3")
    three = ftforce.sweep(sc, grid="2:40:80:3,3:-10:30:3,4:0:10:2")
    with pytest.raises(ValueError, match=r"varies 3 pose columns \(q2, q3, q4\)"):
        ftforce.plot.fault_map(three)
    with pytest.raises(ValueError, match=r"rows repeat an \(q2, q3\) pair: the sweep varies other columns too \(q4\)"):
        ftforce.plot.fault_map(three, x="q2", y="q3")
    ftforce.plot.fault_map(three[three["q4"] == 0], x="q2", y="q3")  # one slice is a map
    line = ftforce.sweep(sc, grid="2:40:80:5")
    with pytest.raises(ValueError, match="does not vary two pose columns"):
        ftforce.plot.fault_map(line)
    path = tmp_path / "all.yaml"
    path.write_text((SCENARIOS / "paper_case2.yaml").read_text().replace("faults:\n  - [2]\n", "faults: all\n"))
    per_fault = ftforce.sweep(path, grid="2:40:80:3,3:-10:30:3", per_fault=True)
    with pytest.raises(ValueError, match="value: no column 'optimal_worst_final_jump'"):
        ftforce.plot.fault_map(per_fault)
    with pytest.raises(ValueError, match=r"one row per pose and fault set \(per_fault=True\)"):
        ftforce.plot.fault_map(per_fault, value="optimal_final_jump_norm")
    one = per_fault[per_fault["locked"] == "2"]  # one fault set is a map again
    ax = ftforce.plot.fault_map(one, value="optimal_final_jump_norm")
    assert colourbar_of(ax).ax.get_ylabel().replace("\n", " ") == "optimal: final jump (N)"
    plt.close("all")


def test_ranking_and_profile_errors():
    with pytest.raises(TypeError, match="table: expected the fault table document"):
        ftforce.plot.fault_ranking("table.json")
    with pytest.raises(ValueError, match="non-empty 'faults' list"):
        ftforce.plot.fault_ranking({"faults": []})
    with pytest.raises(ValueError, match=r"table\['faults'\]\[0\]: expected an object with 'locked'"):
        ftforce.plot.fault_ranking({"faults": [{"locked": 2}]})
    df = plot_data.path_sweep()
    with pytest.raises(ValueError, match="df: expected a sweep DataFrame"):
        ftforce.plot.path_profile(df[["pose", "q1"]])
    with pytest.raises(TypeError, match="df: expected a pandas DataFrame"):
        ftforce.plot.path_profile([1, 2, 3])
    with pytest.raises(ValueError, match="must be finite and increase"):
        ftforce.plot.path_profile(df.iloc[::-1])
    with pytest.raises(TypeError, match="title: expected a str"):
        ftforce.plot.path_profile(df, title=3)
    plt.close("all")


def test_path_profile_of_a_per_fault_sweep_of_several_fault_sets(tmp_path):
    path = tmp_path / "all.yaml"
    path.write_text((SCENARIOS / "paper_case2.yaml").read_text().replace("faults:\n  - [2]\n", "faults: all\n"))
    per_fault = ftforce.sweep(path, grid="2:40:80:4", per_fault=True)
    with pytest.raises(ValueError, match=r"per_fault=True\) of 3 fault sets; select one first"):
        ftforce.plot.path_profile(per_fault)
    ax = ftforce.plot.path_profile(per_fault[per_fault["locked"] == "2"])
    assert len(ax.child_axes[0].get_yticklabels()) == 3
    plt.close(ax.figure)


def test_arm_errors():
    puma = ftforce.robot("puma560")
    fig, flat = plt.subplots()
    with pytest.raises(ValueError, match="3-D Axes"):
        ftforce.plot.arm(puma, np.zeros(6), ax=flat)
    with pytest.raises(ValueError, match="frame"):
        ftforce.plot.arm(puma, np.zeros(6), frame="world")
    with pytest.raises(ValueError, match="forces"):
        ftforce.plot.arm(puma, np.zeros(6), forces=[1, 2])
    with pytest.raises(ValueError, match=r"moments\['m'\]: expected finite numbers"):
        ftforce.plot.arm(puma, np.zeros(6), moments={"m": [np.nan, 0, 0]})
    with pytest.raises(ValueError, match=r"q: expected shape \(6,\)"):
        ftforce.plot.arm(puma, np.zeros(5))
    with pytest.raises(ValueError, match=r"locked: joint index 6 is out of range 0..5"):
        ftforce.plot.arm(puma, np.zeros(6), locked=[6])
    with pytest.raises(TypeError, match="locked: expected 0-based joint indices"):
        ftforce.plot.arm(puma, np.zeros(6), locked=[True])
    with pytest.raises(ValueError, match="scale: expected None or a number > 0"):
        ftforce.plot.arm(puma, np.zeros(6), forces=[1, 0, 0], scale=-1)
    plt.close("all")
    solver = ftforce.Solver(puma)
    with pytest.raises(ValueError, match="no state"):
        ftforce.plot.task_forces(solver, None)


# --- the examples: each runs and writes exactly its pictures -----------------------------------

# The picture each example writes into the folder it is given (examples without one: none).
EXAMPLE_PNGS = {
    "03_fault_map.py": ["fault_map_puma560_case2.png"],
    "04_arm_drawing.py": ["arm_puma560_case2.png"],
    "05_distributed_sweep.py": ["sweep_profile.png"],
    "06_simulation_timeline.py": ["simulation_case2.png"],
    "07_fault_ranking.py": ["fault_ranking_puma560_case2.png"],
    "08_path_profile.py": ["path_profile_puma560_case2.png"],
    "09_cartesian_line.py": ["cartesian_line_ur5e.png"],
}


@pytest.mark.parametrize("script", sorted(p.name for p in EXAMPLES.glob("*.py")))
def test_examples_run(tmp_path, script):
    """Every example in examples/python runs from the project folder and writes its pictures
    into a temporary folder (and nothing else there but its pictures)."""
    out = subprocess.run([sys.executable, str(EXAMPLES / script), str(tmp_path)], cwd=SOURCE_DIR,
                         capture_output=True, text=True, timeout=180, env=_env())
    assert out.returncode == 0, out.stderr
    assert out.stdout
    pngs = EXAMPLE_PNGS.get(script, [])
    for name in pngs:
        check_png(tmp_path / name)
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(pngs)


def test_every_example_is_listed_and_in_the_gallery():
    names = {p.name for p in EXAMPLES.glob("*.py")}
    assert set(EXAMPLE_PNGS) <= names
    assert {"01_quickstart.py", "02_paper_case2.py", "03_fault_map.py", "04_arm_drawing.py",
            "05_distributed_sweep.py"} <= names
    gallery = (SOURCE_DIR / "docs" / "gallery.md").read_text()
    for script, pngs in EXAMPLE_PNGS.items():
        assert f"examples/python/{script}" in gallery
        for png in pngs:
            assert f"images/{png}" in gallery


def _env():
    env = dict(os.environ)
    env["MPLBACKEND"] = "Agg"
    env["PYTHONPATH"] = os.pathsep.join(sys.path)
    return env


# --- the analysis plots of real outputs -----------------------------------------------------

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
    assert df.attrs["ftforce"]["angle_unit"] == "deg"
    ax = ftforce.plot.fault_map(df, value="optimal_recoverable", scenario=sc)
    assert colourbar_of(ax).cmap.N == 4 and ax.get_xlabel() == "joint 2 angle q2 (deg)"
    save(ax, tmp_path / "map.png")
    poses = tmp_path / "path.csv"
    poses.write_text("t,q1,q2,q3,q4,q5,q6\n" + "".join(f"{k / 4},25,{50 + 2 * k},10,0,0,0\n" for k in range(10)))
    ax = ftforce.plot.path_profile(ftforce.sweep(sc, path=poses))
    assert ax.child_axes[0].get_xlabel() == "time t (s)"
    save(ax, tmp_path / "profile.png")


def test_every_plot_name_has_a_stub_and_a_docstring():
    import ast

    tree = ast.parse((Path(ftforce.plot.__file__).parent / "plot.pyi").read_text())
    names = {n.name for n in tree.body if isinstance(n, ast.FunctionDef)}
    names |= {n.target.id for n in tree.body if isinstance(n, ast.AnnAssign)}
    for name in ftforce.plot.__all__:
        assert name in names, f"plot.pyi lacks {name}"
        value = getattr(ftforce.plot, name)
        if callable(value):
            assert (value.__doc__ or "").strip(), f"ftforce.plot.{name} has no docstring"

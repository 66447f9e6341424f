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


@pytest.mark.parametrize("script", ["01_quickstart.py", "02_paper_case2.py", "04_arm_drawing.py"])
def test_examples_run(tmp_path, script):
    out = subprocess.run([sys.executable, str(EXAMPLES / script), str(tmp_path)], cwd=SOURCE_DIR,
                         capture_output=True, text=True, timeout=120, env=_env())
    assert out.returncode == 0, out.stderr
    assert out.stdout
    if script == "04_arm_drawing.py":
        check_png(tmp_path / "arm_puma560_case2.png")


def _env():
    import os
    env = dict(os.environ)
    env["MPLBACKEND"] = "Agg"
    env["PYTHONPATH"] = os.pathsep.join(sys.path)
    return env

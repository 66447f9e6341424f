"""ftforce.simulate against the CLI: the same time series and summary as `ftforce simulate`
(the same C++ run; MuJoCo is deterministic), plot.timeline drawn (force and moment apart, the
zoom, the human's limits), the error paths, and Ctrl-C."""
import csv
import io
import json
import math
import subprocess

import pytest

import ftforce
import ftforce.plot
from conftest import CLI, SCENARIOS
from test_plot import check_png


@pytest.mark.parametrize("name", ["simulate_case2.yaml", "simulate_case2_brake.yaml"])
def test_simulate_equals_the_cli(name):
    path = SCENARIOS / name
    series, summary = ftforce.simulate(path)
    out = subprocess.run([str(CLI), "simulate", str(path)], check=True, capture_output=True, text=True).stdout
    rows = list(csv.reader(io.StringIO(out)))
    assert list(series.columns) == rows[0]
    assert len(series) == len(rows) - 1
    for i in (0, len(series) // 2, len(series) - 1):
        for j, cell in enumerate(rows[i + 1]):
            assert series.iat[i, j] == float(cell), (i, rows[0][j])
    cli_summary = json.loads(subprocess.run([str(CLI), "simulate", str(path), "--summary", "--format", "json"],
                                            check=True, capture_output=True, text=True).stdout)
    assert summary == cli_summary
    # The summary's jump at the fault is the series' force jump at the step it names.
    assert len(summary["jump_at_fault"]) == len([c for c in series.columns if c.startswith("f_")])


def test_simulate_jump_matches_the_static_model_on_case2():
    series, summary = ftforce.simulate(SCENARIOS / "simulate_case2.yaml")
    jump = math.dist(summary["jump_at_fault"], [0.0] * 3)
    static = math.dist(summary["static_jump_at_fault"], [0.0] * 3)
    assert abs(jump - static) < 0.02 * static
    diff = math.dist(summary["final_jump"], summary["static_final_jump"])
    assert diff < 0.02 * static


def test_timeline_draws_force_and_moment_apart_with_a_zoom_and_the_limits(tmp_path):
    import matplotlib.pyplot as plt
    import numpy as np

    series, summary = ftforce.simulate(SCENARIOS / "simulate_case2.yaml")
    axes = ftforce.plot.timeline(series, summary=summary)
    assert axes.shape == (1, 2)  # a force task: one panel, and its zoom
    full, zoom = axes[0]
    assert full.get_ylabel() == "force [N]"
    assert len([l for l in full.get_lines() if l.get_label().startswith("F ")]) == 3
    # The human's limits: +-20 N dotted, once per component.
    limits = [l for l in full.get_lines() if l.get_linestyle() == ":" and np.allclose(np.ptp(l.get_ydata()), 0)]
    assert sorted({round(float(l.get_ydata()[0]), 6) for l in limits}) == [-20.0, 20.0]
    at, delay = summary["fault_at"], summary["detection_delay"]
    lo, hi = zoom.get_xlim()
    assert abs(lo - (at - 0.02)) < 1e-9 and abs(hi - (at + delay + 0.08)) < 1e-9
    full.figure.savefig(tmp_path / "t.png")
    check_png(tmp_path / "t.png")
    plt.close("all")
    # A wrench task: force and moment in their own panels, never one axis for N and N m.
    wrench = SCENARIOS / "panda_wrench.yaml"
    text = wrench.read_text() + "simulation:\n  duration: 0.8\n  fault: {joints: [4], at: 0.5}\n"
    sc = ftforce._core.load_scenario_text(text, str(wrench), str(SCENARIOS))
    w_series, w_summary = ftforce.simulate(sc)
    assert "peak_moment_jump" in w_summary and "peak_force_jump" in w_summary
    w_axes = ftforce.plot.timeline(w_series, summary=w_summary, zoom=(0.49, 0.56))
    assert w_axes.shape == (2, 2)
    assert w_axes[0, 0].get_ylabel() == "force [N]" and w_axes[1, 0].get_ylabel() == "moment [N m]"
    assert {l.get_label() for l in w_axes[1, 0].get_lines() if l.get_label().startswith("F ")} == {"F mx", "F my", "F mz"}
    assert w_axes[1, 1].get_xlim() == (0.49, 0.56)
    w_axes[0, 0].figure.savefig(tmp_path / "w.png")
    check_png(tmp_path / "w.png")
    plt.close("all")
    # Without a summary: no zoom; into given axes; bad arguments are one ValueError each.
    assert ftforce.plot.timeline(series).shape == (1, 1)
    fig, given = plt.subplots(1, 2)
    assert ftforce.plot.timeline(series, given, summary=summary)[0, 1] is given[1]
    plt.close("all")
    with pytest.raises(ValueError, match="simulation DataFrame"):
        ftforce.plot.timeline(series.drop(columns="t"))
    with pytest.raises(ValueError, match="simulation DataFrame"):
        ftforce.plot.timeline([1, 2, 3])
    with pytest.raises(ValueError, match="zoom must have t0 < t1"):
        ftforce.plot.timeline(series, summary=summary, zoom=(0.6, 0.5))
    with pytest.raises(ValueError, match="zoom must be"):
        ftforce.plot.timeline(series, summary=summary, zoom="near")
    with pytest.raises(ValueError, match="summary must be the dict"):
        ftforce.plot.timeline(series, summary="examples/scenarios/simulate_case2.yaml")
    with pytest.raises(ValueError, match="axes must have shape"):
        ftforce.plot.timeline(series, plt.subplots(1, 3)[1], summary=summary)
    plt.close("all")


def test_settings_that_cannot_run_are_simulation_errors():
    case2 = SCENARIOS / "simulate_case2.yaml"
    text = case2.read_text()
    short = text.replace("duration: 2.0", "duration: 0.001").replace("timestep: 0.001", "timestep: 0.01")
    short = short.replace("at: 0.5,", "at: 0.0005,")
    late = text.replace("detection_delay: 0.01", "detection_delay: 5")
    for changed, message in [(short, "shorter than two timesteps"), (late, "never compensates")]:
        assert changed != text
        sc = ftforce._core.load_scenario_text(changed, str(case2), str(SCENARIOS))
        with pytest.raises(ftforce.SimulationError, match=message):
            ftforce.simulate(sc)


def test_ctrl_c_stops_a_simulation():
    """SIGINT to a process in a long simulation: KeyboardInterrupt within seconds, not at the end."""
    import os
    import signal
    import sys
    import time

    case2 = SCENARIOS / "simulate_case2.yaml"
    code = ("import sys, ftforce; from pathlib import Path; p = Path(sys.argv[1]); "
            "sc = ftforce._core.load_scenario_text(p.read_text().replace('duration: 2.0', 'duration: 1000'), "
            "str(p), str(p.parent)); print('started', flush=True); ftforce.simulate(sc)")
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(p for p in sys.path if p))
    child = subprocess.Popen([sys.executable, "-c", code, str(case2)], stdout=subprocess.PIPE,
                             stderr=subprocess.PIPE, text=True, env=env)
    try:
        assert child.stdout.readline().strip() == "started"
        time.sleep(1.0)  # into the run
        child.send_signal(signal.SIGINT)
        sent = time.monotonic()
        _, err = child.communicate(timeout=30)
        assert time.monotonic() - sent < 10
    finally:
        if child.poll() is None:
            child.kill()
            child.communicate()
    assert child.returncode != 0
    assert "KeyboardInterrupt" in err


def test_a_scenario_without_a_simulation_section_is_a_simulation_error():
    with pytest.raises(ftforce.SimulationError) as error:
        ftforce.simulate(SCENARIOS / "paper_case2.yaml")
    assert isinstance(error.value, ValueError)
    out = subprocess.run([str(CLI), "simulate", str(SCENARIOS / "paper_case2.yaml")], capture_output=True, text=True)
    assert "paper_case2.yaml" in str(error.value) and "'simulation:' section" in str(error.value)
    assert out.returncode == 2 and "simulation: missing section" in out.stderr


def _anchors(markdown: str) -> set:
    """The anchors a Markdown file defines: explicit <a id="..."> and GitHub's heading slugs
    (lower case, punctuation but '-' and '_' dropped, spaces to '-')."""
    import re

    found = set(re.findall(r'<a id="([^"]+)"', markdown))
    for heading in re.findall(r"^#+ (.*)$", markdown, flags=re.M):
        slug = re.sub(r"[^\w\- ]", "", heading.strip().lower()).replace(" ", "-")
        found.add(slug)
    return found


def test_the_simulation_docs_links_resolve():
    # Issue 27 row 7: simulation.md linked python.md#simulate, an anchor that did not exist.
    # Every relative link of simulation.md names a file of docs/ and, with '#', one of its anchors.
    import re

    from conftest import SOURCE_DIR

    docs = SOURCE_DIR / "docs"
    text = (docs / "simulation.md").read_text()
    links = re.findall(r"\]\(([^)#:\s]*)(?:#([^)\s]+))?\)", text)
    assert ("python.md", "simulate") in links
    for target, anchor in links:
        path = docs / target if target else docs / "simulation.md"
        assert path.exists(), target
        if anchor:
            assert anchor in _anchors(path.read_text()), f"{target}#{anchor}"


def test_timeline_names_an_event_in_the_panel_of_its_component():
    # A moment component's event (the human's mx at a limit) is named in the moment panel, a
    # force component's in the force panel, one of no component (a joint) in the first.
    import pandas as pd

    t = [0.0, 0.1, 0.2, 0.3]
    df = pd.DataFrame({"t": t, "f_fx": [1.0, 1.0, 2.0, 2.0], "h_fx": [0.5] * 4,
                       "f_mx": [0.1, 0.1, 0.3, 0.3], "h_mx": [0.0] * 4})
    events = [{"time": 0.25, "kind": "human_at_limit", "detail": "the human's mx is at its lower limit -2 N m"},
              {"time": 0.26, "kind": "human_at_limit", "detail": "the human's fx is at its upper limit 10 N"},
              {"time": 0.27, "kind": "joint_at_limit", "detail": "joint 4 is at its position limit"}]
    summary = {"components": ["fx", "mx"], "fault_at": 0.1, "detection_delay": 0.01, "events": events}
    axes = ftforce.plot.timeline(df, summary=summary, zoom=False)
    assert axes.shape == (2, 1)

    def named(ax):
        return sorted((round(a.xy[0], 3), a.get_text()) for a in ax.texts if a.get_text() != "fault")

    assert named(axes[1, 0]) == [(0.25, "human_at_limit")]
    assert named(axes[0, 0]) == [(0.26, "human_at_limit"), (0.27, "joint_at_limit")]

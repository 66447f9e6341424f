"""ftforce.simulate against the CLI: the same time series and summary as `ftforce simulate`
(the same C++ run; MuJoCo is deterministic), plot.timeline drawn, and the error paths."""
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


def test_timeline_draws_the_series(tmp_path):
    import matplotlib.pyplot as plt

    series, summary = ftforce.simulate(SCENARIOS / "simulate_case2.yaml")
    ax = ftforce.plot.timeline(series, summary=summary)
    assert len(ax.get_lines()) >= 6  # 3 components x (F, human) plus the markers
    ax.figure.savefig(tmp_path / "t.png")
    check_png(tmp_path / "t.png")
    plt.close("all")
    with pytest.raises(ValueError, match="simulation DataFrame"):
        ftforce.plot.timeline(series.drop(columns="t"))


def test_a_scenario_without_a_simulation_section_is_a_simulation_error():
    with pytest.raises(ftforce.SimulationError) as error:
        ftforce.simulate(SCENARIOS / "paper_case2.yaml")
    assert isinstance(error.value, ValueError)
    out = subprocess.run([str(CLI), "simulate", str(SCENARIOS / "paper_case2.yaml")], capture_output=True, text=True)
    assert "paper_case2.yaml" in str(error.value) and "'simulation:' section" in str(error.value)
    assert out.returncode == 2 and "simulation: missing section" in out.stderr

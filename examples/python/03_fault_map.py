"""examples/python/03_fault_map.py: a fault map of the PUMA 560 around the paper's Case II.

A grid over joints 2 and 3 around Case II's pose (q2 = 60 deg, q3 = 10 deg), every single
fault of the arm joints at each pose, the three strategies (ftforce.sweep: the C++
sweep, the same rows as `ftforce sweep --grid 2:30:90:25,3:-20:40:25`). The map shows the
optimal strategy's worst final jump over the fault sets (N), the scenario's pose marked; a second
panel how many fault sets it recovers fully (one colour per count).

Writes fault_map_puma560_case2.png into the folder given as the first argument (default: the
current folder). Run from the project folder:
    PYTHONPATH=build/python /usr/bin/python3 examples/python/03_fault_map.py
"""
import sys
import tempfile
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # files only, no display needed

import matplotlib.pyplot as plt  # noqa: E402

import ftforce  # noqa: E402
import ftforce.plot  # noqa: E402

folder = Path(sys.argv[1]) if len(sys.argv) > 1 else Path.cwd()
folder.mkdir(parents=True, exist_ok=True)

# Case II with every single fault of the arm joints (1, 2 or 3 locks) instead of joint 2 alone.
case2 = Path(__file__).resolve().parents[1] / "scenarios" / "paper_case2.yaml"
with tempfile.TemporaryDirectory() as scratch:
    path = Path(scratch) / "case2_single_faults.yaml"
    path.write_text(case2.read_text().replace("faults:\n  - [2]\n", "faults: all\n"))
    scenario = ftforce.load_scenario(path)
    df = ftforce.sweep(scenario, grid="2:30:90:25,3:-20:40:25")  # 625 poses, 3 fault sets each

# ftforce's style for the figure too (its axes' ticks), and constrained layout: the colour bars
# and their labels keep clear of the next panel.
with ftforce.plot.style():
    fig, (left, right) = plt.subplots(1, 2, figsize=(11, 4.4), layout="constrained")
ftforce.plot.fault_map(df, x="q2", y="q3", value="optimal_worst_final_jump", ax=left, scenario=scenario,
                       title="Optimal: worst final jump over the 3 single faults")
ftforce.plot.fault_map(df, x="q2", y="q3", value="optimal_recoverable", ax=right, scenario=scenario,
                       title="Optimal: single faults recovered fully")
out = folder / "fault_map_puma560_case2.png"
fig.savefig(out, dpi=90)
plt.close(fig)
answered = df[df["status"] == "ok"]
best = int(answered["optimal_recoverable"].max())
print(f"wrote {out}: {len(df)} poses, {len(answered)} answered; worst optimal final jump "
      f"{answered['optimal_worst_final_jump'].max():.3g} N; at most {best} of 3 single faults recovered "
      f"fully ({(answered['optimal_recoverable'] == best).sum()} poses)")

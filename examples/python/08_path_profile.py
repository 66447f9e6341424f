"""examples/python/08_path_profile.py: fault tolerance along a path of the paper's Case II.

The PUMA 560 bends its elbow (q3 from 0 to 80 deg, the shoulder at q2 = 60 deg) in 4 s,
holding the Case II task force, with motor torque limits of 13, 20 and 40 N m on joints 1-3;
at each of 81 poses Case II's fault (joint 2 locks) is solved by the three strategies
(ftforce.sweep with path=, the same rows as `ftforce sweep --path`). The profile shows each
strategy's final jump, dotted with triangles where its torques leave their limits, and below,
per strategy, how its answer ended at each pose.

Writes path_profile_puma560_case2.png into the folder given as the first argument (default:
the current folder). Run from the project folder:
    PYTHONPATH=build/python /usr/bin/python3 examples/python/08_path_profile.py docs/images
"""
import sys
import tempfile
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # files only, no display needed

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import ftforce  # noqa: E402
import ftforce.plot  # noqa: E402

folder = Path(sys.argv[1]) if len(sys.argv) > 1 else Path.cwd()
folder.mkdir(parents=True, exist_ok=True)

case2 = Path(__file__).resolve().parents[1] / "scenarios" / "paper_case2.yaml"
text = case2.read_text().replace("  force: [45, 70, 5]\n", "  force: [45, 70, 5]\n  torque_limit: [13, 20, 40]\n")
t = np.linspace(0.0, 4.0, 81)
q2, q3 = np.full_like(t, 60.0), 20 * t
with tempfile.TemporaryDirectory() as scratch:
    scenario = Path(scratch) / "case2_path.yaml"
    scenario.write_text(text)
    poses = Path(scratch) / "path.csv"
    poses.write_text("t,q1,q2,q3,q4,q5,q6\n" + "".join(f"{a:.3f},25,{b:.3f},{c:.3f},0,0,0\n"
                                                      for a, b, c in zip(t, q2, q3)))
    df = ftforce.sweep(scenario, path=poses)
    ax = ftforce.plot.path_profile(df, scenario=scenario,
                                   title="PUMA 560, Case II along a path (joint 2 locks), motor limits 13, 20, 40 N m")
out = folder / "path_profile_puma560_case2.png"
ax.figure.savefig(out, dpi=90)
plt.close(ax.figure)
answered = df[df["status"] == "ok"]
print(f"wrote {out}: {len(df)} poses, {len(answered)} answered; the optimum recovers the jump at "
      f"{(answered['optimal_recoverable'] == answered['fault_sets']).sum()} poses, robot first at "
      f"{(answered['robot_first_recoverable'] == answered['fault_sets']).sum()}")

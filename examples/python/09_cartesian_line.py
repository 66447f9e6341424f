"""examples/python/09_cartesian_line.py: fault tolerance along a straight Cartesian line.

The UR5e of examples/scenarios/ur5e_push_line.yaml (a 15 cm, 1.2 kg pusher as its tool, the
scenario given by the tool tip's pose) pushes along the base's -x axis from 0.25 m to 0.85 m
in front of its base (examples/paths/ur5e_push_line.csv: t,x,y,z). ftforce.sweep turns each
pose into q by inverse kinematics seeded by the previous answer (the same rows as `ftforce
sweep --path`) and solves every single-joint fault there. The profile shows each strategy's
worst final jump along the line; the last pose is beyond the arm's reach (status
unreachable), and the step before it is flagged (over_max_step: a joint moved more than
10 deg between two poses 2 cm apart, the elbow straightening).

Writes cartesian_line_ur5e.png into the folder given as the first argument (default: the
current folder). Run from the project folder:
    PYTHONPATH=build/python /usr/bin/python3 examples/python/09_cartesian_line.py docs/images
"""
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # files only, no display needed

import matplotlib.pyplot as plt  # noqa: E402

import ftforce  # noqa: E402
import ftforce.plot  # noqa: E402

folder = Path(sys.argv[1]) if len(sys.argv) > 1 else Path.cwd()
folder.mkdir(parents=True, exist_ok=True)

examples = Path(__file__).resolve().parents[1]
scenario = ftforce.load_scenario(examples / "scenarios" / "ur5e_push_line.yaml")
df = ftforce.sweep(scenario, path=examples / "paths" / "ur5e_push_line.csv")
ax = ftforce.plot.path_profile(df, scenario=scenario,
                               title="UR5e pushing along x (every single-joint fault), by Cartesian pose")
out = folder / "cartesian_line_ur5e.png"
ax.figure.savefig(out, dpi=90)
plt.close(ax.figure)
reached = df[df["status"] != "unreachable"]
print(f"wrote {out}: {len(df)} poses, {len(reached)} reached by inverse kinematics, "
      f"{int(reached['over_max_step'].sum())} flagged steps (largest {reached['joint_step'].max():.1f} deg); "
      f"the optimum recovers every fault at {(reached['optimal_recoverable'] == reached['fault_sets']).sum()} poses")

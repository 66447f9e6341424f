"""examples/python/04_arm_drawing.py: the PUMA 560 of the paper's Case II, drawn in 3-D with
the task force before the fault, at the fault (joint 2 locked, nothing compensated) and after
the optimal compensation, as arrows at the tool.

Writes arm_puma560_case2.png into the folder given as the first argument (default: the
current folder). Run from the project folder:
    PYTHONPATH=build/python /usr/bin/python3 examples/python/04_arm_drawing.py docs/images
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

scenario = ftforce.load_scenario(Path(__file__).resolve().parents[1] / "scenarios" / "paper_case2.yaml")
solver = scenario.solver()
result = solver.solve(**scenario.state(), faults=scenario.faults[0], strategy="optimal")
forces = ftforce.plot.task_forces(solver, result)  # (3,) vectors in the task (tool) frame, N

ax = ftforce.plot.arm(scenario.chain, scenario.q, forces=forces, frame=solver.frame,
                      title="PUMA 560, paper Case II: joint 2 locks")
ax.view_init(elev=20, azim=-60)
out = folder / "arm_puma560_case2.png"
ax.figure.savefig(out, dpi=80, bbox_inches="tight")
plt.close(ax.figure)
print(f"wrote {out} (final jump {result.final_jump_norm:.2e} N, {result.status_name})")

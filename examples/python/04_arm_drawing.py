"""examples/python/04_arm_drawing.py: the PUMA 560 of the paper's Case II, drawn in 3-D with
joint 2 marked as locked and the task force as arrows at the tool: before the fault, at the
fault (nothing compensated yet) and after each strategy (robot first, human first, optimal).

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
fault = scenario.faults[0]  # [1]: 0-based, the paper's "joint 2"
results = [solver.solve(**scenario.state(), faults=fault, strategy=s) for s in scenario.strategies]
forces = ftforce.plot.task_forces(solver, results)  # (3,) vectors in the task (tool) frame, N

ax = ftforce.plot.arm(scenario.chain, scenario.q, forces=forces, frame=solver.frame, locked=fault,
                      title="PUMA 560, paper Case II: joint 2 locks")
ax.view_init(elev=20, azim=-60)
out = folder / "arm_puma560_case2.png"
ax.figure.savefig(out, dpi=80)
plt.close(ax.figure)
print(f"wrote {out}: " + "; ".join(f"{r.strategy} final jump {r.final_jump_norm:.2e} N ({r.status_name})"
                                   for r in results))

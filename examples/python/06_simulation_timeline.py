"""examples/python/06_simulation_timeline.py: the fault in time (docs/simulation.md).

The paper's Case II on the PUMA 560, simulated in MuJoCo by ``ftforce.simulate``: joint 2
fails at 0.5 s, the controller compensates 10 ms later (robot first), the human reacts after
0.2 s. Top: the task force and the human's share for the paper's task torque loss
(``ftforce.plot.timeline``). Bottom: the jump |F(t) - F before the fault| for the three fault
kinds (the scenario's, then its text with ``kind: torque_loss`` and the brake scenario).

Run from the project folder (no display needed; writes simulation_case2.png into FOLDER):
    PYTHONPATH=build/python /usr/bin/python3 examples/python/06_simulation_timeline.py [FOLDER]
"""
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # files only

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import ftforce  # noqa: E402
import ftforce.plot  # noqa: E402

out = Path(sys.argv[1] if len(sys.argv) > 1 else ".")
scenarios = Path("examples/scenarios")
case2 = scenarios / "simulate_case2.yaml"

text = case2.read_text()
assert "kind: task_torque_loss" in text
torque_loss = ftforce._core.load_scenario_text(text.replace("kind: task_torque_loss", "kind: torque_loss"),
                                               str(case2), str(scenarios))
runs = [("task torque loss (the paper's model)", ftforce.simulate(case2)),
        ("torque loss (the motor gives nothing)", ftforce.simulate(torque_loss)),
        ("brake", ftforce.simulate(scenarios / "simulate_case2_brake.yaml"))]

fig, (top, bottom) = plt.subplots(2, 1, figsize=(8, 6.5), sharex=True)
series, summary = runs[0][1]
ftforce.plot.timeline(series, top, summary=summary,
                      title="Case II, joint 2 fails: F (solid), the human's share (dashed)")
for label, (df, s) in runs:
    components = [c for c in df.columns if c.startswith("f_")]
    force = df[components].to_numpy()
    before = force[np.searchsorted(df["t"].to_numpy(), s["fault_at"]) - 1]
    bottom.plot(df["t"], np.linalg.norm(force - before, axis=1), label=label)
    print(f"{label}: jump at the fault {np.linalg.norm(s['jump_at_fault']):.2f} N "
          f"(static {np.linalg.norm(s['static_jump_at_fault']):.2f} N), "
          f"final {np.linalg.norm(s['final_jump']):.2f} N")
bottom.set_ylabel("|F(t) - F before| [N]")
bottom.set_xlabel("t [s]")
bottom.legend(fontsize=8)
for ax in (top, bottom):
    ax.grid(alpha=0.3)
fig.tight_layout()
out.mkdir(parents=True, exist_ok=True)
fig.savefig(out / "simulation_case2.png", dpi=110)
print(f"wrote {out / 'simulation_case2.png'}")

"""examples/python/06_simulation_timeline.py: the fault in time (docs/simulation.md).

The paper's Case II on the PUMA 560, simulated in MuJoCo by ``ftforce.simulate``: joint 2
fails at 0.5 s, the controller compensates 10 ms later (robot first), the human reacts after
0.2 s. Top: the task force and the human's share for the paper's task torque loss, with the
human's limits and a zoom on the fault (``ftforce.plot.timeline``). Bottom: the jump
|F(t) - F before the fault| (N) for the three fault kinds (the scenario's, then its text with
``kind: torque_loss`` and the brake scenario), over the run and around the fault.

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

fig, axes = plt.subplots(2, 2, figsize=(9.5, 6.5), gridspec_kw={"width_ratios": [2.2, 1.0]})
series, summary = runs[0][1]
ftforce.plot.timeline(series, axes[:1], summary=summary,
                      title="Case II, joint 2 fails: F (solid), the human's share (dashed), their limits (dotted)")
window = axes[0, 1].get_xlim()
for label, (df, s) in runs:
    components = [c for c in df.columns if c.startswith("f_")]
    force = df[components].to_numpy()
    before = force[np.searchsorted(df["t"].to_numpy(), s["fault_at"]) - 1]
    for ax in axes[1]:
        ax.plot(df["t"], np.linalg.norm(force - before, axis=1), label=label)
    print(f"{label}: jump at the fault {np.linalg.norm(s['jump_at_fault']):.2f} N "
          f"(static {np.linalg.norm(s['static_jump_at_fault']):.2f} N), "
          f"peak {s['peak_force_jump']:.2f} N, final {s['final_force_jump_norm']:.2f} N")
axes[1, 0].set_ylabel("|F(t) - F before| [N]")
axes[1, 0].legend(fontsize=8)
axes[1, 1].set_xlim(*window)
for ax in axes[1]:
    ax.set_xlabel("t [s]")
    ax.grid(alpha=0.3)
fig.tight_layout()
out.mkdir(parents=True, exist_ok=True)
fig.savefig(out / "simulation_case2.png", dpi=110)
print(f"wrote {out / 'simulation_case2.png'}")

"""examples/python/06_simulation_timeline.py: the force over time from `ftforce simulate`'s CSV
(docs/simulation.md). Top: the task force components of the first run (solid) and the human's
share (dashed). Bottom: the force jump |F(t) - F before the fault| of every run given.

Usage (from the project folder; matplotlib only, no display needed):
    build/ftforce simulate examples/scenarios/simulate_case2.yaml --output case2.csv
    build/ftforce simulate examples/scenarios/simulate_case2_brake.yaml --output brake.csv
    /usr/bin/python3 examples/python/06_simulation_timeline.py docs/images/simulation_case2.png \
        "task torque loss=case2.csv" "brake=brake.csv" --fault 0.5 --detect 0.51 --react 0.7
Each run is LABEL=FILE.csv. --fault, --detect and --react draw the fault, the detection and
the start of the human's reaction (s).
"""
import argparse
import csv
import math
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # files only

import matplotlib.pyplot as plt  # noqa: E402


def read(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header, data = rows[0], [[float(x) for x in r] for r in rows[1:]]
    return {name: [r[i] for r in data] for i, name in enumerate(header)}


parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("png")
parser.add_argument("runs", nargs="+", help="LABEL=FILE.csv")
parser.add_argument("--fault", type=float)
parser.add_argument("--detect", type=float)
parser.add_argument("--react", type=float)
args = parser.parse_args()

runs = []
for item in args.runs:
    label, _, file = item.partition("=")
    runs.append((label, read(file)))

fig, (top, bottom) = plt.subplots(2, 1, figsize=(8, 6.5), sharex=True)
label0, first = runs[0]
components = [c[2:] for c in first if c.startswith("f_")]
colours = ["tab:blue", "tab:orange", "tab:green", "tab:red", "tab:purple", "tab:brown"]
for c, colour in zip(components, colours):
    top.plot(first["t"], first["f_" + c], color=colour, label=f"F {c}")
    top.plot(first["t"], first["h_" + c], color=colour, linestyle="--", linewidth=1, label=f"human {c}")
top.set_ylabel("force (N)")
top.set_title(f"{label0}: F (solid), the human's share (dashed)", fontsize=10)
top.legend(ncol=3, fontsize=8)

for (label, run), colour in zip(runs, colours):
    t = run["t"]
    fault = args.fault if args.fault is not None else t[0]
    before = next(i for i, x in enumerate(t) if x >= fault) - 1
    before = max(before, 0)
    f0 = [run["f_" + c][before] for c in components]
    jump = [math.sqrt(sum((run["f_" + c][i] - f0[k]) ** 2 for k, c in enumerate(components))) for i in range(len(t))]
    bottom.plot(t, jump, color=colour, label=label)
bottom.set_ylabel("|F(t) - F before| (N)")
bottom.set_xlabel("t (s)")
bottom.legend(fontsize=8)
for ax in (top, bottom):
    for x, name in ((args.fault, "fault"), (args.detect, "detected"), (args.react, "human reacts")):
        if x is not None:
            ax.axvline(x, color="grey", linewidth=0.8, linestyle=":")
            if ax is bottom:
                ax.annotate(name, (x, ax.get_ylim()[1]), rotation=90, va="top", ha="right", fontsize=7, color="grey")
    ax.grid(alpha=0.3)
fig.tight_layout()
Path(args.png).parent.mkdir(parents=True, exist_ok=True)
fig.savefig(args.png, dpi=110)
print(f"wrote {args.png}")

"""examples/python/07_fault_ranking.py: every fault set of up to two locked arm joints of the
paper's Case II, ranked worst first (ftforce.fault_table, the document of `ftforce faults
--up-to 2`), with motor torque limits of 13, 20 and 40 N m on joints 1-3: the paper's strategies answer some fault
sets with a torque beyond that limit (hatched bars), the optimum obeys it, and a recovered
jump is a dot at zero. The same ranking as a Markdown table (ftforce.to_markdown) is printed.

Writes fault_ranking_puma560_case2.png into the folder given as the first argument (default:
the current folder). Run from the project folder:
    PYTHONPATH=build/python /usr/bin/python3 examples/python/07_fault_ranking.py docs/images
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

case2 = Path(__file__).resolve().parents[1] / "scenarios" / "paper_case2.yaml"
text = case2.read_text().replace("  force: [45, 70, 5]\n", "  force: [45, 70, 5]\n  torque_limit: [13, 20, 40]\n")
with tempfile.TemporaryDirectory() as scratch:
    path = Path(scratch) / "case2_limited.yaml"
    path.write_text(text)
    table = ftforce.fault_table(path, up_to=2)  # 6 fault sets: {1}, {2}, {3}, {1, 2}, {1, 3}, {2, 3}

ax = ftforce.plot.fault_ranking(table, title="PUMA 560, Case II with motor limits 13, 20, 40 N m: fault sets worst first")
out = folder / "fault_ranking_puma560_case2.png"
ax.figure.savefig(out, dpi=90)
plt.close(ax.figure)
print(f"wrote {out}: {table['summary']['fault_sets']} fault sets")
print(ftforce.to_markdown(table))

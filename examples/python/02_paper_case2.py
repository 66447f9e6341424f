"""examples/python/02_paper_case2.py: the paper's Case II from its scenario file.

Loads examples/scenarios/paper_case2.yaml, solves it exactly as `ftforce solve --format json`
does (solve_scenario returns that JSON document: joints are 1-based there), and prints one
line per strategy, then the same solve through a Solver built from the scenario (0-based).
Run from the project folder:
    PYTHONPATH=build/python /usr/bin/python3 examples/python/02_paper_case2.py
"""
from pathlib import Path

import ftforce

path = Path(__file__).resolve().parents[1] / "scenarios" / "paper_case2.yaml"
scenario = ftforce.load_scenario(path)
report = ftforce.solve_scenario(scenario)

print(f"{report['robot']}: task force F = {report['task_force']} N ({report['frame']} frame)")
for fault in report["faults"]:
    print(f"joints {fault['locked']} locked (1-based): jump at the fault dF0 = "
          f"[{', '.join(f'{v:.4f}' for v in fault['jump_at_fault'])}] N")
    for name, s in fault["strategies"].items():
        print(f"  {name:<12} {s['status']:<9} |dF| = {s['final_jump_norm']:.4f} N  "
              f"human force = [{', '.join(f'{v:.4f}' for v in s['human_force'])}] N")

# The same through the Solver API (0-based joints, numpy arrays).
solver = scenario.solver()
for faults in scenario.faults:
    r = solver.solve(**scenario.state(), faults=faults, strategy="optimal")
    print(f"Solver, faults {faults} (0-based), optimal: torque change U = {r.torque_change.round(4)} N m")

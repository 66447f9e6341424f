"""examples/python/01_quickstart.py: the C++ quickstart (examples/01_quickstart.cpp) in Python.

The paper's Case II: a PUMA 560 and a human hold [50, 80, 10] N; joint 2 (index 1) locks.
Run from the project folder after `make build`:
    PYTHONPATH=build/python /usr/bin/python3 examples/python/01_quickstart.py
"""
import sys

import numpy as np

import ftforce

# Set-up: may raise ValueError naming the bad argument.
solver = ftforce.Solver(ftforce.robot("puma560"), components=("fx", "fy", "fz"),
                        joints=(0, 1, 2), frame="tool")   # 0-based: the arm joints produce the force

q = np.radians([25, 60, 10, 0, 0, 0])
state = dict(manipulator_force=[45, 70, 5],                # N; torques = J^T F
             human_force=[5, 10, 5], human_min=[-20] * 3, human_max=[20] * 3)

for strategy in ("robot_first", "human_first", "optimal"):
    r = solver.solve(q, **state, faults=1, strategy=strategy)  # joint index 1 = "joint 2"
    print(f"{strategy:<12} {r.status_name:<9} |dF| = {r.final_jump_norm:.4f} N   "
          f"torque = [{r.torque[0]:.3f}, locked, {r.torque[2]:.3f}] N m")

sys.exit(0 if r.final_jump_norm < 1e-9 else 1)  # the optimum recovers the force exactly

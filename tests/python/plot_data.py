"""Fixed data for the figure tests (tests/python/test_plot.py) and their baseline images: a
grid sweep, a Cartesian grid sweep, a path sweep and a fault table, laid out in the columns
of the CLI's `sweep` and `faults` outputs, with every outcome an answer can have (recovered,
a jump remains, a motor torque beyond its limit, no answer). The numbers are made by simple
formulas here, not solved: the figures, not the solver, are under test, and a change of the
solver must not move a baseline image."""
import numpy as np
import pandas as pd

STRATEGIES = ("robot_first", "human_first", "optimal")
UNITS = {"angle_unit": "deg", "joint_types": ["revolute"] * 6, "components": ["fx", "fy", "fz"],
         "weights": [1.0, 1.0, 1.0]}


def _summary_columns(row, jumps, finals, sets=3):
    """The per-pose summary columns of `ftforce sweep` from the jump at the fault and each
    strategy's final jumps (a list per fault set; None: no answer; (value, True): over a torque
    limit)."""
    row.update({"rank": 3, "status": "ok", "fault_sets": sets, "worst_jump_at_fault": max(jumps),
                "worst_jump_at_fault_locked": str(1 + int(np.argmax(jumps)))})
    for s in STRATEGIES:
        values = finals[s]
        answered = [(v[0] if isinstance(v, tuple) else v) for v in values if v is not None]
        over = sum(1 for v in values if isinstance(v, tuple))
        row[f"{s}_worst_final_jump"] = max(answered) if answered else np.nan
        row[f"{s}_worst_locked"] = "1" if answered else ""
        row[f"{s}_recoverable"] = sum(1 for v in values if v is not None and not isinstance(v, tuple) and v == 0.0)
        row[f"{s}_failed"] = sum(1 for v in values if v is None)
        row[f"{s}_over_torque_limit"] = over
    return row


def _no_answer(row):
    row["status"] = "infeasible_before_fault"
    row["rank"] = np.nan
    for key in list(row):
        if key.endswith(("_worst_final_jump", "worst_jump_at_fault")):
            row[key] = np.nan
        if key.endswith(("_recoverable", "_over_torque_limit")):
            row[key] = 0
        if key.endswith("_failed"):
            row[key] = 3
        if key.endswith("_locked"):
            row[key] = ""
    return row


def grid_sweep():
    """A 7 x 5 grid over q2 (30..90 deg) and q3 (-20..20 deg) of the PUMA 560's Case II task."""
    rows = []
    q2s, q3s = np.linspace(30, 90, 7), np.linspace(-20, 20, 5)
    for i, q2 in enumerate(q2s):
        for k, q3 in enumerate(q3s):
            a = abs(q2 - 60) / 30 + abs(q3) / 40  # 0 at the scenario's pose, 1.5 at the corners
            jumps = [40 * (1 + a), 25 + 10 * a, 30 - 5 * a]
            optimal = [0.0 if a * f < 0.6 else round(20 * (a * f - 0.6), 3) for f in (0.5, 1.0, 1.5)]
            robot = [round(10 + 8 * a, 3), (round(5 * a, 3), True) if a > 0.8 else round(5 * a, 3), 0.0]
            human = [round(15 * a, 3), round(12 * a, 3), None if a > 1.2 else round(3 * a, 3)]
            row = {"pose": i * len(q3s) + k, "q1": 25.0, "q2": q2, "q3": q3, "q4": 0.0, "q5": 0.0, "q6": 0.0}
            rows.append(_summary_columns(row, jumps, {"robot_first": robot, "human_first": human,
                                                     "optimal": optimal}))
    rows[3] = _no_answer(rows[3])
    df = pd.DataFrame(rows)
    df.attrs["ftforce"] = dict(UNITS)
    return df


def cartesian_sweep():
    """A 6 x 4 grid of TCP positions (x, y at z = 0.4 m, one orientation), as ik's Cartesian
    sweeps write them: x, y, z, qx..qw before q1..q6; one pose unreachable."""
    rows = []
    xs, ys = np.linspace(0.3, 0.55, 6), np.linspace(-0.15, 0.15, 4)
    for i, x in enumerate(xs):
        for k, y in enumerate(ys):
            r = np.hypot(x, y)
            row = {"pose": i * len(ys) + k, "x": x, "y": y, "z": 0.4, "qx": 0.0, "qy": 1.0, "qz": 0.0, "qw": 0.0,
                   "q1": float(np.degrees(np.arctan2(y, x))), "q2": 40 + 60 * (r - 0.3), "q3": 10 - 30 * (r - 0.3),
                   "q4": 0.0, "q5": 0.0, "q6": 0.0}
            over = r > 0.5
            finals = {"robot_first": [round(30 * (r - 0.3), 3), 0.0, 0.0],
                      "human_first": [round(20 * (r - 0.3), 3), 0.0, 0.0],
                      "optimal": [(round(40 * (r - 0.45), 3), True) if over else (0.0 if r < 0.45 else round(40 * (r - 0.45), 3)),
                                  0.0, 0.0]}
            rows.append(_summary_columns(row, [50 * r, 20 * r, 10.0], finals))
    rows[-1] = _no_answer(rows[-1])
    rows[-1]["status"] = "unreachable"
    df = pd.DataFrame(rows)
    df.attrs["ftforce"] = dict(UNITS)
    return df


def path_sweep():
    """40 poses along a path with t: the optimum recovers most of the way, robot first breaks a
    torque limit in the middle, human first degrades, one pose has no answer."""
    rows = []
    for k in range(40):
        t = 0.05 * k
        phase = np.sin(np.pi * k / 39)
        jumps = [30 + 20 * phase, 20 + 10 * phase, 10.0]
        robot = [(round(4 + 6 * phase, 3), True) if 12 <= k <= 24 else round(2 * phase, 3), 0.0, 0.0]
        human = [round(8 * phase, 3), round(3 * phase, 3), 0.0]
        optimal = [0.0 if phase < 0.8 else round(10 * (phase - 0.8), 3), 0.0, 0.0]
        row = {"pose": k, "t": t, "q1": 25.0, "q2": 40 + k, "q3": 10.0, "q4": 0.0, "q5": 0.0, "q6": 0.0}
        rows.append(_summary_columns(row, jumps, {"robot_first": robot, "human_first": human, "optimal": optimal}))
    rows[33] = _no_answer(rows[33])
    df = pd.DataFrame(rows)
    df.attrs["ftforce"] = dict(UNITS)
    return df


def _answer(final, status, violation=(False, False, False)):
    if status in ("infeasible_before_fault", "invalid_input", "no_state"):
        return {"status": status, "message": f"{status}: made up for the test"}
    return {"final_jump_norm": final, "final_jump": [final, 0.0, 0.0], "status": status,
            "torque_violation": list(violation)}


def fault_document():
    """A fault table (the JSON of `ftforce faults`) of five fault sets, worst first."""
    faults = [
        ([2, 3], 61.2, {"robot_first": _answer(18.4, "degraded"), "human_first": _answer(22.0, "degraded"),
                        "optimal": _answer(12.5, "degraded")}),
        ([1, 2], 48.0, {"robot_first": _answer(6.1, "over_torque_limit", (False, False, True)),
                        "human_first": _answer(9.3, "degraded"), "optimal": _answer(7.9, "degraded")}),
        ([2], 40.5, {"robot_first": _answer(0.1446, "degraded"), "human_first": _answer(0.46, "degraded"),
                     "optimal": _answer(0.0, "ok")}),
        ([1], 22.7, {"robot_first": _answer(0.0, "over_torque_limit", (True, False, False)),
                     "human_first": _answer(0.0, "ok"), "optimal": _answer(0.0, "ok")}),
        ([3], 12.0, {"robot_first": _answer(0.0, "ok"), "human_first": _answer(None, "infeasible_before_fault"),
                     "optimal": _answer(0.0, "ok")}),
    ]
    out = {"robot": "puma560", "source": "made-up.yaml", "frame": "tool", "components": ["fx", "fy", "fz"],
           "joints": [1, 2, 3], "weights": [1, 1, 1], "status": "ok", "faults": []}
    for locked, jump, strategies in faults:
        out["faults"].append({"locked": locked, "rank": 2, "jump_at_fault": [jump, 0.0, 0.0],
                              "jump_at_fault_norm": jump, "strategies": strategies})
    return out

"""Drawings of ftforce results with matplotlib, as a paper needs them.

Every function takes an optional ``ax`` (a new figure in constrained layout when it is None)
and returns the axes it drew on, under one style (``STYLE``: Okabe-Ito colours, viridis maps,
9 pt text). Labels are words with units (N, N m, rad or deg as the data says, "weighted
norm" where the task has weights); joints are numbered from 1 as in files and on the
command line; counts get one colour each. Nothing here computes kinematics or forces: the
frames come from ``Chain.frames`` and the forces from a ``Solver``/``Result``, both in C++.
Wrong arguments raise ``TypeError`` or ``ValueError`` naming the argument.
"""
from __future__ import annotations

import functools
from typing import Mapping, Optional

import numpy as np

__all__ = ["arm", "task_forces", "task_moments", "fault_map", "fault_ranking", "path_profile", "timeline", "style",
           "PALETTE", "STYLE"]

# --- one style for every figure ----------------------------------------------------------------
# Okabe & Ito's palette ("Color Universal Design", 2008): eight colours that stay apart under
# the common colour-vision deficiencies (and in greyscale by their lightness), in the order the
# series take them. Maps use viridis (perceptually uniform, colour-blind safe).
PALETTE = ("#0072B2", "#E69F00", "#009E73", "#D55E00", "#CC79A7", "#56B4E9", "#F0E442", "#000000")

# matplotlib rcParams every ftforce.plot function draws under (``style()``): a paper's sizes
# (9 pt text on a 6.4 in figure), the palette as the colour cycle, light grids, no top and
# right spines. Plain values, so that ``import ftforce.plot`` needs no matplotlib.
STYLE = {
    "axes.prop_cycle": "cycler('color', [" + ", ".join(repr(c) for c in PALETTE) + "])",
    "image.cmap": "viridis",
    "font.family": "DejaVu Sans",
    "mathtext.fontset": "dejavusans",
    "font.size": 9.0,
    "axes.titlesize": 10.0,
    "axes.labelsize": 9.0,
    "legend.fontsize": 8.0,
    "xtick.labelsize": 8.0,
    "ytick.labelsize": 8.0,
    "axes.grid": True,
    "grid.color": "0.88",
    "grid.linewidth": 0.6,
    "axes.spines.top": False,
    "axes.spines.right": False,
    "axes.axisbelow": True,
    "legend.frameon": True,
    "legend.framealpha": 0.85,
    "legend.edgecolor": "0.8",
    "lines.linewidth": 1.6,
    "hatch.linewidth": 0.8,
    "figure.dpi": 100.0,
}

# The palette as the old name (plot.timeline and callers of earlier versions read it).
_COLOURS = PALETTE


def style():
    """A context manager: matplotlib drawing under ftforce's style (``STYLE``), for figures of
    one's own that should match ``ftforce.plot``'s (every function here draws under it)::

        with ftforce.plot.style():
            fig, ax = plt.subplots(layout="constrained")
    """
    import matplotlib

    return matplotlib.rc_context(STYLE)


def _styled(function):
    """Runs a plot function under ``style()`` (fonts, colours and line widths are fixed when an
    artist is made, so the figure keeps them after the context ends)."""
    @functools.wraps(function)
    def wrapper(*args, **kwargs):
        with style():
            return function(*args, **kwargs)
    return wrapper


# --- argument checks: every wrong input a clear ValueError or TypeError naming the argument ----

def _shown(value) -> str:
    """A value as messages echo it: its repr cut at 80 characters."""
    text = repr(value)
    return text if len(text) <= 80 else text[:77] + "..."


def _new_axes(figsize, projection=None):
    """Axes on a new figure in constrained layout (colour bars and labels keep clear of each other)."""
    import matplotlib.pyplot as plt

    fig = plt.figure(figsize=figsize, layout="constrained")
    return fig.add_subplot(projection=projection) if projection else fig.add_subplot()


def _check_ax(ax, function, three_d=False):
    from matplotlib.axes import Axes

    if ax is None:
        return
    if not isinstance(ax, Axes):
        raise TypeError(f"{function}: ax: expected a matplotlib Axes or None, got {type(ax).__name__}")
    if three_d and getattr(ax, "name", "") != "3d":
        raise ValueError(f"{function}: ax: expected a 3-D Axes (add_subplot(projection='3d'))")
    if not three_d and getattr(ax, "name", "") == "3d":
        raise ValueError(f"{function}: ax: expected 2-D Axes, got a 3-D one")


def _check_title(title, function):
    if title is not None and not isinstance(title, str):
        raise TypeError(f"{function}: title: expected a str or None, got {type(title).__name__}")


def _check_frame(df, function):
    import pandas as pd

    if not isinstance(df, pd.DataFrame):
        raise TypeError(f"{function}: df: expected a pandas DataFrame (ftforce.sweep, or pandas.read_csv of "
                        f"ftforce sweep's CSV), got {type(df).__name__}")
    if len(df) == 0:
        raise ValueError(f"{function}: df: the DataFrame has no rows")


def _columns_text(df) -> str:
    text = ", ".join(map(str, df.columns))
    return text if len(text) <= 200 else text[:197] + "..."


def _numeric(df, name, argument, function) -> np.ndarray:
    """Column ``name`` of ``df`` as floats; ``argument`` names it in the errors."""
    import pandas as pd

    if not isinstance(name, str):
        raise TypeError(f"{function}: {argument}: expected a column name (str), got {_shown(name)}")
    if name not in df.columns:
        raise ValueError(f"{function}: {argument}: no column {_shown(name)} (columns: {_columns_text(df)})")
    column = df[name]
    if isinstance(column, pd.DataFrame):
        raise ValueError(f"{function}: {argument}: the DataFrame has several columns named {_shown(name)}")
    if pd.api.types.is_bool_dtype(column) or not pd.api.types.is_numeric_dtype(column):
        raise TypeError(f"{function}: {argument}: column {_shown(name)} holds text, not numbers")
    return column.to_numpy(dtype=float)


def _scenario_arg(scenario, function):
    """``None``, a ``Scenario``, or the path of a scenario file (read as ``ftforce.load_scenario``)."""
    import os

    from . import Scenario, load_scenario

    if scenario is None or isinstance(scenario, Scenario):
        return scenario
    if isinstance(scenario, (str, os.PathLike)):
        return load_scenario(scenario)
    raise TypeError(f"{function}: scenario: expected an ftforce.Scenario, a scenario file's path or None, "
                    f"got {type(scenario).__name__}")


# --- what the numbers are in: units and words -------------------------------------------------

_STRATEGY_WORDS = {"robot_first": "robot first", "human_first": "human first", "optimal": "optimal"}
# One colour per strategy in every figure; the jump at the fault is grey.
_STRATEGY_COLOURS = {"robot_first": PALETTE[0], "human_first": PALETTE[1], "optimal": PALETTE[2]}
_JUMP_COLOUR = "0.55"
# How each answer of a strategy ended: recovered (status ok), a jump remains, a motor torque
# beyond its limit (over_torque_limit), no answer (a status below zero).
_OUTCOMES = ("recovered", "degraded", "over torque limit", "no answer")
_OUTCOME_COLOURS = {"recovered": PALETTE[2], "degraded": PALETTE[6], "over torque limit": PALETTE[3],
                    "no answer": "0.15"}
_OVER_HATCH = "////"


def _words(strategy: str) -> str:
    return _STRATEGY_WORDS.get(strategy, strategy.replace("_", " "))


def _strategy_colour(strategy: str, index: int) -> str:
    return _STRATEGY_COLOURS.get(strategy, PALETTE[(3 + index) % len(PALETTE)])


def _meta(df, scenario) -> dict:
    """The units the numbers are in: from ``scenario`` when given, else what ``ftforce.sweep``
    left in ``df.attrs["ftforce"]``; empty when neither says (a CSV read with pandas)."""
    if scenario is not None:
        return {"angle_unit": scenario.angle_unit, "joint_types": list(scenario.chain.joint_types),
                "components": list(scenario.components), "weights": [float(w) for w in scenario.weights]}
    meta = getattr(df, "attrs", {}).get("ftforce") if df is not None else None
    return dict(meta) if isinstance(meta, Mapping) else {}


def _norm_unit(meta) -> Optional[str]:
    """The unit of a jump norm ||W dF||: "N", "N m", "N and N m added", "weighted", or None (unknown)."""
    components = meta.get("components")
    if not components:
        return None
    weights = meta.get("weights") or []
    if any(float(w) != 1.0 for w in weights):
        return "weighted"
    force = any(str(c).startswith("f") for c in components)
    moment = any(str(c).startswith("m") for c in components)
    return "N and N m added" if force and moment else ("N" if force else "N m")


def _with_unit(text: str, unit: Optional[str], kind: str = "") -> str:
    if kind == "norm":
        if unit is None:
            return f"{text} (N or N m: pass scenario=)"
        if unit == "weighted":
            return f"{text}, weighted norm"
        return f"{text} ({unit})"
    return f"{text} ({unit})" if unit else text


def _describe(column: str, meta) -> tuple:
    """(words, unit, kind) of a sweep column; kind: "pose", "norm", "count" or ""."""
    import re

    norm = _norm_unit(meta)
    match = re.fullmatch(r"q(\d+)", column)
    if match:
        j = int(match.group(1))
        types = meta.get("joint_types") or []
        if 1 <= j <= len(types) and types[j - 1] == "prismatic":
            return f"joint {j} position q{j}", "m", "pose"
        unit = meta.get("angle_unit")
        return f"joint {j} angle q{j}", unit if unit else "rad or deg: pass scenario=", "pose"
    if column in ("x", "y", "z"):
        return f"TCP {column} in the base frame", "m", "pose"
    if column in ("qx", "qy", "qz", "qw"):
        return f"TCP orientation {column} (quaternion)", None, "pose"
    if column == "t":
        return "time t", "s", "pose"
    if column == "pose":
        return "pose (index in the sweep)", None, "pose"
    if column == "worst_jump_at_fault":
        return "worst jump at the fault", norm, "norm"
    if column == "jump_at_fault_norm":
        return "jump at the fault", norm, "norm"
    if column == "fault_sets":
        return "fault sets per pose", None, "count"
    if column == "rank":
        return "rank of J_task", None, "count"
    for suffix, text, kind in (("_worst_final_jump", "worst final jump", "norm"),
                               ("_final_jump_norm", "final jump", "norm"),
                               ("_recoverable", "fault sets recovered", "count"),
                               ("_degraded", "fault sets degraded", "count"),
                               ("_over_torque_limit", "fault sets over a torque limit", "count"),
                               ("_failed", "fault sets without an answer", "count")):
        if column.endswith(suffix) and len(column) > len(suffix):
            return f"{_words(column[: -len(suffix)])}: {text}", norm if kind == "norm" else None, kind
    return column, None, ""


def _label(column: str, meta) -> str:
    text, unit, kind = _describe(column, meta)
    return _with_unit(text, unit, kind)


def _strategies_of(df) -> list:
    """The strategies a sweep DataFrame has columns for, in column order."""
    for suffix in ("_worst_final_jump", "_final_jump_norm"):
        found = [c[: -len(suffix)] for c in df.columns if isinstance(c, str) and c.endswith(suffix)]
        if found:
            return found
    return []


_POSE_COLUMNS = ("x", "y", "z", "qx", "qy", "qz", "qw")


def _pose_columns(df) -> list:
    """The pose's columns: x, y, z (and qx..qw) of a Cartesian sweep, then q1..qn."""
    import re

    cartesian = [c for c in _POSE_COLUMNS if c in df.columns]
    joints = [c for c in df.columns if isinstance(c, str) and re.fullmatch(r"q\d+", c)]
    return cartesian + joints


def _quaternion(rotation) -> np.ndarray:
    """The unit quaternion (qx, qy, qz, qw), qw >= 0, of a rotation matrix."""
    r = np.asarray(rotation, dtype=float)
    w = np.sqrt(max(0.0, 1.0 + r[0, 0] + r[1, 1] + r[2, 2])) / 2
    x = np.sqrt(max(0.0, 1.0 + r[0, 0] - r[1, 1] - r[2, 2])) / 2
    y = np.sqrt(max(0.0, 1.0 - r[0, 0] + r[1, 1] - r[2, 2])) / 2
    z = np.sqrt(max(0.0, 1.0 - r[0, 0] - r[1, 1] + r[2, 2])) / 2
    x = np.copysign(x, r[2, 1] - r[1, 2])
    y = np.copysign(y, r[0, 2] - r[2, 0])
    z = np.copysign(z, r[1, 0] - r[0, 1])
    return np.array([x, y, z, w])


def _scenario_pose(scenario, x: str, y: str, function: str):
    """The scenario's values of columns ``x`` and ``y``: q1..qn in its angle unit, or the
    TCP's x, y, z (m) and qx..qw at its q for a Cartesian sweep."""
    import re

    q = np.asarray(scenario.q, dtype=float)
    tool = None
    out = []
    for argument, name in (("x", x), ("y", y)):
        match = re.fullmatch(r"q(\d+)", name)
        if match and 1 <= int(match.group(1)) <= len(q):
            j = int(match.group(1)) - 1
            revolute = scenario.chain.joint_types[j] == "revolute"
            out.append(float(np.degrees(q[j]) if scenario.angle_unit == "deg" and revolute else q[j]))
        elif name in _POSE_COLUMNS:
            if tool is None:
                tool = np.asarray(scenario.chain.forward_kinematics(q), dtype=float)
            k = _POSE_COLUMNS.index(name)
            out.append(float(tool[k, 3]) if k < 3 else float(_quaternion(tool[:3, :3])[k - 3]))
        else:
            raise ValueError(f"{function}: scenario: cannot mark its pose on {argument} = {_shown(name)} "
                             f"(a pose column: q1..q{len(q)}, or x, y, z, qx..qw of a Cartesian sweep)")
    return tuple(out)


def _mark_arg(mark, function):
    if mark is None:
        return None
    try:
        values = [float(v) for v in mark]
    except (TypeError, ValueError):
        raise TypeError(f"{function}: mark: expected a pair (x, y) of numbers, got {_shown(mark)}") from None
    if len(values) != 2:
        raise ValueError(f"{function}: mark: expected a pair (x, y) of numbers, got {len(values)} values: "
                         f"{_shown(mark)}")
    if not all(np.isfinite(values)):
        raise ValueError(f"{function}: mark: expected finite numbers, got {_shown(mark)}")
    return tuple(values)


def _wrapped(text: str, width: int = 34) -> str:
    """A long label on two or more lines, so that it stays beside what it labels."""
    import textwrap

    return "\n".join(textwrap.wrap(text, width)) if len(text) > width else text


# --- the arm in 3-D -----------------------------------------------------------------------------

def _task_results(results, function):
    """A Result, a sequence of Results or a dict label -> Result as a dict label -> Result."""
    from . import Result

    if isinstance(results, Result):
        return {f"after {_words(results.strategy)}": results}
    if isinstance(results, Mapping):
        items = list(results.items())
    elif isinstance(results, (list, tuple)):
        items = [(f"after {_words(r.strategy)}" if isinstance(r, Result) else None, r) for r in results]
    else:
        raise TypeError(f"{function}: result: expected an ftforce.Result, a sequence of them or a dict "
                        f"label -> Result, got {type(results).__name__}")
    if not items:
        raise ValueError(f"{function}: result: no results")
    out = {}
    for label, r in items:
        if not isinstance(r, Result):
            raise TypeError(f"{function}: result: expected ftforce.Result values, got {type(r).__name__}")
        out[str(label)] = r
    faults = {tuple(r.faults) for r in out.values()}
    if len(faults) > 1:
        raise ValueError(f"{function}: result: the results are of different fault sets "
                         f"({', '.join(str([j + 1 for j in f]) for f in sorted(faults))}, 1-based)")
    return out


def _task_vectors(solver, result, names, function):
    comps = list(solver.components)
    if not any(c in comps for c in names):
        raise ValueError(f"{function}: the task has none of {', '.join(names)} (it has {', '.join(comps)})")
    if solver.task_force is None:
        raise ValueError(f"{function}: the solver has no state (solve first)")
    results = _task_results(result, function)

    def pick(vector):
        v = np.asarray(vector, dtype=float)
        return np.array([v[comps.index(c)] if c in comps else 0.0 for c in names])

    before = pick(solver.task_force)
    first = next(iter(results.values()))
    out = {"before the fault": before, "at the fault": before + pick(first.jump_at_fault)}
    for label, r in results.items():
        if r.final_jump is None or r.status_name in ("invalid_input", "infeasible_before_fault", "no_state") \
                or int(r.status) < 0:
            continue  # no answer: nothing to draw after compensation
        out[label] = before + pick(r.final_jump)
    return out


def task_forces(solver, result) -> dict:
    """The task force at the tool before the fault, at the fault and after each strategy.

    ``solver`` is the ``Solver`` that produced ``result`` (its last state is the one solved);
    ``result`` a ``Result``, a sequence of them (one per strategy, of the same fault set) or a
    dict ``label -> Result``. Returns ``{"before the fault": F, "at the fault": F +
    jump_at_fault, "after <strategy>": F + final_jump, ...}``, each of shape (3,) in N, in the
    solver's task frame: the ``forces`` that ``arm(..., frame=solver.frame)`` draws. A task
    component the task does not have (fz of a planar task) is 0; a result without an answer
    (status below zero) has no "after" entry.
    """
    return _task_vectors(solver, result, ("fx", "fy", "fz"), "task_forces")


def task_moments(solver, result) -> dict:
    """``task_forces`` for the moments: mx, my, mz in N m (0 for those the task does not have);
    the ``moments`` that ``arm`` draws. ValueError when the task has no moment component."""
    return _task_vectors(solver, result, ("mx", "my", "mz"), "task_moments")


def _vectors_dict(vectors, argument, function) -> dict:
    if vectors is None:
        return {}
    if isinstance(vectors, Mapping):
        items = list(vectors.items())
    else:
        try:
            arr = np.asarray(vectors, dtype=float)
        except (TypeError, ValueError):
            raise TypeError(f"{function}: {argument}: expected (3,) vectors of numbers, got {_shown(vectors)}") from None
        if arr.shape == (3,):
            items = [("force" if argument == "forces" else "moment", arr)]
        elif arr.ndim == 2 and arr.shape[1] == 3:
            names = (["before the fault", "after the fault"] if arr.shape[0] == 2
                     else [f"{argument[:-1]} {i + 1}" for i in range(arr.shape[0])])
            items = list(zip(names, arr))
        else:
            raise ValueError(f"{function}: {argument}: expected a (3,) vector, a sequence of them or a dict of "
                             f"them, got shape {arr.shape}")
    out = {}
    for name, value in items:
        try:
            v = np.asarray(value, dtype=float)
        except (TypeError, ValueError):
            raise TypeError(f"{function}: {argument}[{name!r}]: expected a (3,) vector of numbers") from None
        if v.shape != (3,):
            raise ValueError(f"{function}: {argument}[{name!r}]: expected shape (3,), got {v.shape}")
        if not np.all(np.isfinite(v)):
            raise ValueError(f"{function}: {argument}[{name!r}]: expected finite numbers, got {v.tolist()}")
        out[str(name)] = v
    return out


def _locked_arg(locked, dof, function) -> list:
    """0-based joint indices (an int, a sequence of them, or None)."""
    import numbers

    if locked is None:
        return []
    values = [locked] if isinstance(locked, numbers.Integral) and not isinstance(locked, bool) else locked
    try:
        values = list(values)
    except TypeError:
        raise TypeError(f"{function}: locked: expected 0-based joint indices (an int or a sequence of them), "
                        f"got {_shown(locked)}") from None
    out = []
    for v in values:
        if isinstance(v, bool) or not isinstance(v, numbers.Integral):
            raise TypeError(f"{function}: locked: expected 0-based joint indices (int), got {_shown(v)}")
        if not 0 <= int(v) < dof:
            raise ValueError(f"{function}: locked: joint index {int(v)} is out of range 0..{dof - 1} (0-based: "
                             f"joint {int(v) + 1} of the files is index {int(v)})")
        if int(v) not in out:
            out.append(int(v))
    return sorted(out)


def _arrow(ax, origin, d, colour, width, label, double=False, linestyle="-"):
    """A 3-D arrow from origin along d; ``double``: two heads, the engineering sign of a moment."""
    length = float(np.linalg.norm(d))
    if length == 0.0:
        ax.scatter(*origin, color=colour, s=30, marker="o", depthshade=False, label=label)
        return
    ratio = 0.15
    ax.quiver(*origin, *d, color=colour, linewidth=width, arrow_length_ratio=ratio, linestyle=linestyle,
              label=label)
    if double:
        # The second head a head's length behind the first.
        inner = (1.0 - ratio) * np.asarray(d)
        ax.quiver(*origin, *inner, color=colour, linewidth=width, arrow_length_ratio=ratio / (1.0 - ratio),
                  linestyle=linestyle)


@_styled
def arm(chain, q, forces=None, ax=None, *, frame: str = "tool", scale: Optional[float] = None,
        title: Optional[str] = None, locked=None, moments=None, moment_scale: Optional[float] = None):
    """A 3-D stick drawing of ``chain`` at joint values ``q`` ((n,), rad / m), in the base frame.

    The links are drawn through every joint's motion frame and link frame to the tool; joints
    are dots numbered from 1 (as in files and the CLI), with a short line along each joint
    axis. ``locked``: the joints that fail, 0-based chain indices as everywhere in the API (an
    int or a sequence, e.g. ``result.faults``), marked with a red cross and labelled "joint k
    locked" (k from 1). ``forces`` are arrows at the tool: ``None``, a (3,) vector, a pair
    ``(before, after)``, a (k, 3) array, or a dict ``label -> (3,) vector`` (e.g.
    ``task_forces(solver, results)``: before the fault, at the fault and after each strategy),
    in N. ``moments``: the same in N m (``task_moments``), drawn dashed with two heads. Both
    are expressed in ``frame``: ``"tool"`` (the tool axes at q, as the paper's tasks) or
    ``"base"``, and rotated into the base frame to be drawn. ``scale`` (m per N) and
    ``moment_scale`` (m per N m) default to the longest arrow at 40 % of the drawing's size;
    each arrow is drawn thinner than the one before, so equal ones stay visible. The axes have
    equal scales. Returns ``ax`` (a new 3-D axes when None).
    """
    function = "arm"
    if frame not in ("tool", "base"):
        raise ValueError(f"{function}: frame: {_shown(frame)} is not one of: tool, base")
    _check_ax(ax, function, three_d=True)
    _check_title(title, function)
    for name, value in (("scale", scale), ("moment_scale", moment_scale)):
        if value is not None and (isinstance(value, bool) or not isinstance(value, (int, float))
                                  or not np.isfinite(value) or value <= 0):
            raise ValueError(f"{function}: {name}: expected None or a number > 0, got {_shown(value)}")
    fr = chain.frames(q)  # ValueError for a q of the wrong shape, from the C++ side
    locked = _locked_arg(locked, chain.dof, function)
    force_arrows = _vectors_dict(forces, "forces", function)
    moment_arrows = _vectors_dict(moments, "moments", function)
    if ax is None:
        ax = _new_axes((6.4, 6.0), projection="3d")

    points = [fr["base"][:3, 3]]
    for motion, link in zip(fr["motion"], fr["link"]):
        points += [motion[:3, 3], link[:3, 3]]
    tool = fr["tool"]
    points.append(tool[:3, 3])
    pts = np.array(points)
    size = max(float(np.ptp(pts, axis=0).max()), 0.1)

    ax.plot(pts[:, 0], pts[:, 1], pts[:, 2], "-", color="0.3", linewidth=3, solid_capstyle="round")
    axis_len = 0.06 * size
    groups = []  # joints at one point (a wrist's three axes) share one label: "4, 5, 6"
    for i, motion in enumerate(fr["motion"]):
        o, z = motion[:3, 3], motion[:3, 2]
        ax.plot(*np.array([o - axis_len * z, o + axis_len * z]).T, color="0.55", linewidth=2)
        ax.scatter(*o, color="black", s=22, depthshade=False)
        for group in groups:
            if np.linalg.norm(group[0] - o) < 0.01 * size:
                group[1].append(i)
                break
        else:
            groups.append((o, [i]))
    for o, joints in groups:
        hit = any(i in locked for i in joints)
        ax.text(*(o + 0.03 * size), ", ".join(str(i + 1) for i in joints), fontsize=8,
                color=PALETTE[3] if hit else "black", fontweight="bold" if hit else "normal")
    for i in locked:
        o = fr["motion"][i][:3, 3]
        ax.scatter(*o, color=PALETTE[3], s=160, marker="X", edgecolors="white", linewidths=0.8, depthshade=False,
                   label=f"joint {i + 1} locked", zorder=5)
    ax.scatter(*tool[:3, 3], color="black", s=30, marker="s", depthshade=False, label="tool")

    ends = [pts]
    rotation = tool[:3, :3] if frame == "tool" else np.eye(3)
    origin = tool[:3, 3]
    series = [PALETTE[k] for k in (4, 7, 0, 1, 2)]  # arrows that are none of the named stages
    for kind, arrows, given, unit in (("force", force_arrows, scale, "N"), ("moment", moment_arrows, moment_scale, "N m")):
        if not arrows:
            continue
        base_arrows = {k: rotation @ v for k, v in arrows.items()}
        longest = max(float(np.linalg.norm(v)) for v in base_arrows.values())
        s = given if given is not None else (0.4 * size / longest if longest > 0 else 1.0)
        for i, (name, v) in enumerate(base_arrows.items()):
            colour = _arrow_colour(name, i, series)
            d = s * v
            symbol = "F" if kind == "force" else "M"
            _arrow(ax, origin, d, colour, max(4.5 - 1.2 * i, 1.0),
                   f"{name}: |{symbol}| = {np.linalg.norm(v):.1f} {unit}", double=kind == "moment",
                   linestyle="-" if kind == "force" else "--")
            ends.append((origin + d)[None, :])
    allp = np.vstack(ends)
    centre = 0.5 * (allp.min(axis=0) + allp.max(axis=0))
    half = 0.55 * max(float(np.ptp(allp, axis=0).max()), 0.1)
    ax.set_xlim(centre[0] - half, centre[0] + half)
    ax.set_ylim(centre[1] - half, centre[1] + half)
    ax.set_zlim(centre[2] - half, centre[2] + half)
    ax.set_box_aspect((1, 1, 1), zoom=0.85)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_zlabel("z (m)")
    if title is None:
        title = f"{chain.name} (base frame)"
        if locked:
            title = f"{chain.name}: {_joints_words(locked)} locked"
    ax.set_title(title)
    ax.legend(loc="upper left", fontsize=7)
    return ax


def _joints_words(locked) -> str:
    numbers_ = [str(j + 1) for j in locked]
    return ("joint " if len(numbers_) == 1 else "joints ") + ", ".join(numbers_)


# The arrows' colours by what they show: before the fault sky blue, at the fault vermillion,
# after a strategy that strategy's colour; others the palette in turn.
def _arrow_colour(name: str, index: int, series) -> str:
    if name == "before the fault":
        return PALETTE[5]
    if name in ("at the fault", "after the fault"):
        return PALETTE[3]
    for strategy, colour in _STRATEGY_COLOURS.items():
        if name == f"after {_words(strategy)}" or name == f"after {strategy}":
            return colour
    return series[index % len(series)]


# --- analysis plots: the fault table and sweeps (the CLI's `faults` and `sweep` outputs) -------

def _count_range(df, value, values):
    """The integers a count column's colour bar shows: 0 .. the most fault sets of a pose for
    a count of fault sets, else the values' own range."""
    finite = values[np.isfinite(values)]
    lo, hi = int(np.min(finite)), int(np.max(finite))
    if value.endswith(("_recoverable", "_degraded", "_over_torque_limit", "_failed")):
        lo = 0
        if "fault_sets" in df.columns:
            sets = df["fault_sets"].to_numpy(dtype=float)
            sets = sets[np.isfinite(sets)]
            if sets.size:
                hi = max(hi, int(sets.max()))
    return lo, hi


def _default_axes(df, function):
    """The two pose columns a grid varies: of x, y, z (qx..qw) in a Cartesian sweep, whose
    q1..qn follow from them by IK; else of q1..qn."""
    candidates = [c for c in _POSE_COLUMNS if c in df.columns] or _pose_columns(df)
    varying = [c for c in candidates if df[c].nunique(dropna=True) > 1]
    if len(varying) == 2:
        return varying[0], varying[1]
    if len(varying) < 2:
        return None
    raise ValueError(f"{function}: x, y: the sweep varies {len(varying)} pose columns ({', '.join(varying)}); "
                     "name the two to draw with x= and y=")


@_styled
def fault_map(df, x: Optional[str] = None, y: Optional[str] = None, value: str = "optimal_worst_final_jump",
              ax=None, *, scenario=None, mark=None, title: Optional[str] = None):
    """A heat map of a grid sweep: ``value`` over the ``x`` and ``y`` columns.

    ``df`` is the DataFrame of a sweep over a grid (``ftforce.sweep(..., grid=...)`` or
    ``pandas.read_csv`` of ``ftforce sweep --format csv``): one row per pose. ``x`` and ``y``
    name two pose columns (``q1``..``qn`` in the scenario's angle unit, or ``x``, ``y``, ``z``
    in m of a Cartesian sweep); by default the two the grid varies. ``value`` is the column
    coloured: a jump norm (N, N m, or a weighted norm where the task has weights; the colour
    bar starts at 0) or a count (``optimal_recoverable``, ``fault_sets``, ``rank``: one colour
    per count on a discrete colour bar). Poses without an answer (``status`` other than ``ok``)
    are grey. ``scenario`` (an ``ftforce.Scenario`` or a file path) names the units and marks
    its own pose with a star; ``mark=(x0, y0)`` marks another point instead. Without a
    scenario, the units come from ``df.attrs`` (set by ``ftforce.sweep``). A samples or path
    sweep is not a grid: ``ValueError`` (``path_profile`` draws those). Returns ``ax`` (on a
    new figure in constrained layout when None; in a figure of several panels, use
    ``layout="constrained"`` too, so that the colour bar's label keeps clear of the next).
    """
    import matplotlib
    from matplotlib.colors import BoundaryNorm, ListedColormap, Normalize
    from matplotlib.patches import Patch
    from matplotlib.ticker import MaxNLocator

    function = "fault_map"
    _check_frame(df, function)
    _check_ax(ax, function)
    _check_title(title, function)
    for argument, name in (("x", x), ("y", y)):
        if name is not None and not isinstance(name, str):
            raise TypeError(f"{function}: {argument}: expected a column name (str) or None, got {_shown(name)}")
    if scenario is not None and mark is not None:
        raise ValueError(f"{function}: scenario and mark: give one (the scenario marks its own pose)")
    scenario = _scenario_arg(scenario, function)
    mark = _mark_arg(mark, function)
    if x is None or y is None:
        found = _default_axes(df, function)
        if found is None:
            raise ValueError(f"{function}: x, y: the sweep does not vary two pose columns (a map needs a 2-D grid; "
                             "path_profile draws one along its poses)")
        if x is None and y is None:
            x, y = found
        elif x is None:
            x = found[0] if found[0] != y else found[1]
        else:
            y = found[1] if found[1] != x else found[0]
    if x == y:
        raise ValueError(f"{function}: x and y: both are {_shown(x)}; a map needs two different columns")
    xs_all = _numeric(df, x, "x", function)
    ys_all = _numeric(df, y, "y", function)
    values = _numeric(df, value, "value", function)
    if "locked" in df.columns and df["locked"].nunique() > 1:
        raise ValueError(f"{function}: df: one row per pose and fault set (per_fault=True); select one fault set "
                         "first (df[df['locked'] == '2']) or sweep without per_fault")
    if not (np.all(np.isfinite(xs_all)) and np.all(np.isfinite(ys_all))):
        raise ValueError(f"{function}: x, y: columns {_shown(x)} and {_shown(y)} must be finite at every pose")
    pairs = set(zip(xs_all.tolist(), ys_all.tolist()))
    if len(pairs) < len(df):
        others = [c for c in _pose_columns(df) if c not in (x, y) and df[c].nunique(dropna=True) > 1]
        raise ValueError(f"{function}: df: {len(df) - len(pairs)} rows repeat an ({x}, {y}) pair: the sweep varies "
                         f"other columns too ({', '.join(others) or 'not a pose column'}); select one slice first")
    xs, ys = np.unique(xs_all), np.unique(ys_all)
    if len(xs) < 2 or len(ys) < 2 or len(pairs) < 0.5 * len(xs) * len(ys):
        raise ValueError(f"{function}: df: the poses are not a grid over {x} and {y} ({len(df)} poses at {len(xs)} "
                         f"values of {x} and {len(ys)} of {y}; a samples or path sweep is not a map): sweep with "
                         "grid=, or draw the poses with path_profile")
    answered = np.isfinite(values)
    if "status" in df.columns:
        answered &= (df["status"] == "ok").to_numpy()
    if not answered.any():
        raise ValueError(f"{function}: value: no pose has an answer for {_shown(value)} (status ok)")
    grid = np.full((len(ys), len(xs)), np.nan)
    grid[np.searchsorted(ys, ys_all[answered]), np.searchsorted(xs, xs_all[answered])] = values[answered]

    meta = _meta(df, scenario)
    text, unit, kind = _describe(value, meta)
    integral = np.all(np.equal(np.mod(values[answered], 1), 0))
    if ax is None:
        ax = _new_axes((6.4, 4.8))
    ax.grid(False)
    ax.set_facecolor("0.82")  # no answer
    viridis = matplotlib.colormaps["viridis"]
    if kind == "count" and integral:
        lo, hi = _count_range(df, value, values[answered])
        n = hi - lo + 1
        cmap = ListedColormap(viridis(np.linspace(0.0, 1.0, n)) if n > 1 else viridis([0.5]))
        norm = BoundaryNorm(np.arange(lo - 0.5, hi + 1.0, 1.0), n)
        mesh = ax.pcolormesh(xs, ys, np.ma.masked_invalid(grid), shading="nearest", cmap=cmap, norm=norm)
        ticks = list(range(lo, hi + 1))
        cbar = ax.figure.colorbar(mesh, ax=ax, ticks=ticks if n <= 12 else None)
        if n > 12:
            cbar.ax.yaxis.set_major_locator(MaxNLocator(integer=True))
        cbar.ax.minorticks_off()
    else:
        top = float(np.nanmax(grid))
        norm = Normalize(vmin=0.0 if kind == "norm" else float(np.nanmin(grid)),
                         vmax=top if top > 0 or kind != "norm" else 1.0)
        mesh = ax.pcolormesh(xs, ys, np.ma.masked_invalid(grid), shading="nearest", cmap=viridis, norm=norm)
        cbar = ax.figure.colorbar(mesh, ax=ax)
    cbar.set_label(_wrapped(_with_unit(text, unit, kind)))
    handles = []
    if scenario is not None:
        mark = _scenario_pose(scenario, x, y, function)
    if mark is not None:
        handles += ax.plot([mark[0]], [mark[1]], marker="*", markersize=15, markerfacecolor="white",
                           markeredgecolor="black", markeredgewidth=1.2, linestyle="none",
                           label="the scenario's pose" if scenario is not None else "marked pose")
    if not answered.all():
        handles.append(Patch(facecolor="0.82", edgecolor="0.6", label="no answer"))
    if handles:
        ax.legend(handles=handles, loc="upper right", fontsize=7)
    ax.set_xlabel(_label(x, meta))
    ax.set_ylabel(_label(y, meta))
    if title is None:
        title = text[0].upper() + text[1:]
        if "fault_sets" in df.columns and kind in ("norm", "count") and value not in ("fault_sets", "rank"):
            sets = df["fault_sets"].to_numpy(dtype=float)
            sets = np.unique(sets[np.isfinite(sets)])
            if len(sets) == 1:
                n = int(sets[0])
                title += f" ({'of' if kind == 'count' else 'over'} {n} fault set{'s' if n != 1 else ''})"
    ax.set_title(title)
    return ax


def _answer_outcome(answer) -> Optional[str]:
    """How one answer of the fault table ended (one of _OUTCOMES)."""
    if not isinstance(answer, Mapping) or answer.get("final_jump_norm") is None:
        return "no answer"
    status = answer.get("status")
    violation = answer.get("torque_violation") or []
    if status == "over_torque_limit" or any(bool(v) for v in violation):
        return "over torque limit"
    if status == "ok":
        return "recovered"
    return "degraded"


def _document_meta(table) -> dict:
    weights = table.get("weights")
    return {"components": table.get("components"), "weights": weights if isinstance(weights, list) else None}


@_styled
def fault_ranking(table, ax=None, *, title: Optional[str] = None):
    """Bars per fault set, worst first: the jump at the fault and each strategy's final jump.

    ``table`` is the fault table document (``ftforce.fault_table(...)``, or ``json.load`` of
    ``ftforce faults --format json``): its ``faults`` are already sorted worst first. Each
    group of bars is one fault set, labelled by its locked joints (1-based, as in files); bars
    are norms in N (N m, or a weighted norm, as the task's components and weights say). How
    each answer ended is drawn, so that none hides: a final jump recovered (status ``ok``) is
    a dot at zero; an answer whose motor torque leaves a limit (``over_torque_limit``, or any
    ``torque_violation``) a hatched bar with a triangle on top (at zero too); no answer
    (status below zero) an ``x`` at zero. Returns ``ax``.
    """
    from matplotlib.legend_handler import HandlerTuple
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    function = "fault_ranking"
    _check_ax(ax, function)
    _check_title(title, function)
    if not isinstance(table, Mapping):
        raise TypeError(f"{function}: table: expected the fault table document (a dict: ftforce.fault_table, or "
                        f"json.load of ftforce faults --format json), got {type(table).__name__}")
    faults = table.get("faults")
    if not isinstance(faults, list) or not faults:
        raise ValueError(f"{function}: table: expected a fault table with a non-empty 'faults' list")
    for k, f in enumerate(faults):
        if not isinstance(f, Mapping) or not isinstance(f.get("locked"), list) or \
                not isinstance(f.get("strategies"), Mapping):
            raise ValueError(f"{function}: table['faults'][{k}]: expected an object with 'locked' (a list of "
                             "joint numbers) and 'strategies'")
    strategies = list(faults[0]["strategies"].keys())
    labels = ["+".join(str(j) for j in f["locked"]) for f in faults]

    def jump_norm(f):
        if f.get("jump_at_fault_norm") is not None:
            return float(f["jump_at_fault_norm"])
        return float(np.linalg.norm(f["jump_at_fault"])) if f.get("jump_at_fault") is not None else np.nan

    jumps = [jump_norm(f) for f in faults]
    finals = {s: [] for s in strategies}
    outcomes = {s: [] for s in strategies}
    for f in faults:
        for s in strategies:
            answer = f["strategies"].get(s)
            outcome = _answer_outcome(answer)
            outcomes[s].append(outcome)
            finals[s].append(np.nan if outcome == "no answer" else float(answer["final_jump_norm"]))
    groups = 1 + len(strategies)
    if ax is None:
        ax = _new_axes((min(max(6.4, 0.32 * len(faults) * (groups + 1)), 16.0), 4.2))
    width = 0.8 / groups
    xs = np.arange(len(faults))
    top = np.nanmax([np.nanmax(jumps) if np.isfinite(jumps).any() else 0.0] +
                    [np.nanmax(v) if np.isfinite(v).any() else 0.0 for v in finals.values()])
    top = top if top > 0 else 1.0
    ax.bar(xs - (groups - 1) / 2 * width, np.nan_to_num(jumps), width, color=_JUMP_COLOUR, label="jump at the fault")
    for k, s in enumerate(strategies, start=1):
        colour = _strategy_colour(s, k - 1)
        at = xs + (k - (groups - 1) / 2) * width
        heights = np.nan_to_num(finals[s])
        over = np.array([o == "over torque limit" for o in outcomes[s]])
        bars = ax.bar(at, heights, width, color=colour, label=f"{_words(s)}: final jump")
        for bar, is_over in zip(bars, over):
            if is_over:
                bar.set_hatch(_OVER_HATCH)
                bar.set_edgecolor("black")
                bar.set_linewidth(0.6)
        for i, o in enumerate(outcomes[s]):
            if o == "recovered":
                ax.plot([at[i]], [0], marker="o", markersize=6, color=colour, markeredgecolor="black",
                        markeredgewidth=0.7, linestyle="none", clip_on=False, zorder=4)
            elif o == "over torque limit":
                ax.plot([at[i]], [heights[i] + 0.015 * top], marker="v", markersize=6, color=_OUTCOME_COLOURS[o],
                        markeredgecolor="black", markeredgewidth=0.5, linestyle="none", clip_on=False, zorder=4)
            elif o == "no answer":
                ax.plot([at[i]], [0], marker="x", markersize=7, markeredgewidth=1.6, color="black",
                        linestyle="none", clip_on=False, zorder=4)
    present = {o for s in strategies for o in outcomes[s]}
    handles, names = ax.get_legend_handles_labels()
    if "recovered" in present:
        handles.append(Line2D([], [], marker="o", color="0.6", markeredgecolor="black", linestyle="none"))
        names.append("final jump 0: recovered")
    if "over torque limit" in present:
        handles.append((Patch(facecolor="white", edgecolor="black", hatch=_OVER_HATCH),
                        Line2D([], [], marker="v", color=_OUTCOME_COLOURS["over torque limit"], markeredgecolor="black",
                               markeredgewidth=0.5, linestyle="none")))
        names.append("a motor torque beyond its limit")
    if "no answer" in present:
        handles.append(Line2D([], [], marker="x", color="black", markeredgewidth=1.6, linestyle="none"))
        names.append("no answer")
    ax.set_xticks(xs)
    ax.set_xticklabels(labels)
    ax.set_xlim(-0.6, len(faults) - 0.4)
    ax.set_ylim(0, 1.12 * top)
    ax.grid(axis="x", visible=False)
    ax.set_xlabel("locked joints (fault sets, worst first)")
    ax.set_ylabel(_with_unit("jump", _norm_unit(_document_meta(table)), "norm"))
    ax.set_title(title if title is not None else "Fault sets ranked by their final jump")
    ax.legend(handles, names, fontsize=7, loc="upper right", ncol=2 if len(handles) > 4 else 1,
              handler_map={tuple: HandlerTuple(ndivide=None)})
    return ax


def _pose_outcomes(df, s, ok) -> list:
    """How the answers of strategy ``s`` ended at each pose (one of _OUTCOMES): a summary row's
    counts (the worst over its fault sets), or a per-fault row's ``S_status``."""
    status_column = f"{s}_status"
    if status_column in df.columns:
        out = []
        for good, status in zip(ok, df[status_column].astype(str)):
            if not good or status in ("", "nan") or status not in ("ok", "degraded", "iteration_limit",
                                                                     "over_torque_limit"):
                out.append("no answer")
            else:
                out.append({"ok": "recovered", "over_torque_limit": "over torque limit"}.get(status, "degraded"))
        return out

    def counts(name):
        return df[name].to_numpy(dtype=float) if name in df.columns else np.zeros(len(df))

    failed, over = counts(f"{s}_failed"), counts(f"{s}_over_torque_limit")
    recovered = counts(f"{s}_recoverable")
    sets = counts("fault_sets") if "fault_sets" in df.columns else np.full(len(df), np.nan)
    out = []
    for i in range(len(df)):
        if not ok[i]:
            out.append("no answer")
        elif failed[i] > 0:
            out.append("no answer")
        elif over[i] > 0:
            out.append("over torque limit")
        elif np.isfinite(sets[i]) and recovered[i] >= sets[i]:
            out.append("recovered")
        else:
            out.append("degraded")
    return out


@_styled
def path_profile(df, ax=None, *, scenario=None, title: Optional[str] = None):
    """The worst final jump of each strategy along a path sweep, against ``t`` or the pose index.

    ``df`` is the DataFrame of ``ftforce.sweep(..., path=...)`` (or ``pandas.read_csv`` of
    ``ftforce sweep --path ... --format csv``): one row per pose, with the optional ``t``
    column of the path file; or a ``per_fault=True`` sweep of one fault set
    (``df[df["locked"] == "2"]``). The worst jump at the fault is drawn dashed grey; each
    strategy a line in its colour, dotted with triangles where a motor torque leaves its limit
    (``S_over_torque_limit`` > 0, or ``S_status`` ``over_torque_limit``). Below, one strip per
    strategy says at each pose how its answers ended: recovered (every fault set, status
    ``ok``), a jump remains, a torque beyond its limit, or no answer (poses without one are
    also gaps in the lines). Jumps in N (N m, or a weighted norm; from ``scenario``, a
    Scenario or its path, or ``df.attrs``). Returns ``ax``, the axes of the lines; the strips
    are its child axes.
    """
    from matplotlib.colors import ListedColormap
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    function = "path_profile"
    _check_frame(df, function)
    _check_ax(ax, function)
    _check_title(title, function)
    scenario = _scenario_arg(scenario, function)
    strategies = _strategies_of(df)
    jump_column = "worst_jump_at_fault" if "worst_jump_at_fault" in df.columns else "jump_at_fault_norm"
    if not strategies or jump_column not in df.columns:
        raise ValueError(f"{function}: df: expected a sweep DataFrame (columns worst_jump_at_fault and "
                         f"<strategy>_worst_final_jump; columns: {_columns_text(df)})")
    per_fault = "locked" in df.columns
    if per_fault and df["locked"].nunique() > 1:
        raise ValueError(f"{function}: df: one row per pose and fault set (per_fault=True) of "
                         f"{df['locked'].nunique()} fault sets; select one first (df[df['locked'] == "
                         f"{df['locked'].iloc[0]!r}])")
    along = "t" if "t" in df.columns else "pose"
    xs = _numeric(df, along, along, function) if along in df.columns else np.arange(len(df), dtype=float)
    if not np.all(np.isfinite(xs)) or np.any(np.diff(xs) < 0):
        raise ValueError(f"{function}: df: column {along!r} must be finite and increase along the path")
    ok = (df["status"] == "ok").to_numpy() if "status" in df.columns else np.ones(len(df), bool)
    meta = _meta(df, scenario)
    norm = _norm_unit(meta)
    if ax is None:
        ax = _new_axes((8.4, 4.4))
    jump = np.where(ok, _numeric(df, jump_column, "df", function), np.nan)
    ax.plot(xs, jump, "--", color=_JUMP_COLOUR, linewidth=1.4,
            label="jump at the fault" if per_fault else "worst jump at the fault")
    suffix = "_final_jump_norm" if per_fault else "_worst_final_jump"
    outcomes = {}
    for k, s in enumerate(strategies):
        colour = _strategy_colour(s, k)
        ys = np.where(ok, _numeric(df, s + suffix, "df", function), np.nan)
        outcomes[s] = _pose_outcomes(df, s, ok)
        over = np.array([o == "over torque limit" for o in outcomes[s]])
        ys = np.where(np.array([o == "no answer" for o in outcomes[s]]) & ~np.isfinite(ys), np.nan, ys)
        width = max(2.6 - 0.7 * k, 1.0)  # each line thinner than the one before: equal ones stay visible
        name = f"{_words(s)}: {'final jump' if per_fault else 'worst final jump'}"
        if over.any():
            ax.plot(xs, ys, ":", color=colour, linewidth=width)
            ax.plot(xs, np.where(over, np.nan, ys), "-", color=colour, linewidth=width, label=name)
            ax.plot(xs[over], ys[over], "^", color=colour, markeredgecolor="black", markeredgewidth=0.5,
                    markersize=5, linestyle="none")
        else:
            ax.plot(xs, ys, "-", color=colour, linewidth=width, label=name)
    handles, _ = ax.get_legend_handles_labels()
    if any("over torque limit" in o for o in outcomes.values()):
        handles.append(Line2D([], [], linestyle=":", marker="^", color="0.3", markeredgecolor="black",
                              label="dotted, triangles: a motor torque beyond its limit"))
    ax.set_ylim(bottom=0)
    ax.set_ylabel(_with_unit("jump", norm, "norm"))
    ax.set_title(title if title is not None else "Fault tolerance along the path")
    # Beside the axes, not over the lines.
    ax.legend(handles=handles, fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0)
    ax.tick_params(labelbottom=False)

    # The strips: one row per strategy, a colour per pose for how its answers ended.
    rows = len(strategies)
    height = 0.07 * rows
    strip = ax.inset_axes([0.0, -0.04 - height, 1.0, height], sharex=ax)
    codes = np.array([[_OUTCOMES.index(o) for o in outcomes[s]] for s in strategies], dtype=float)
    edges = _cell_edges(xs)
    strip.pcolormesh(edges, np.arange(rows + 1), codes, cmap=ListedColormap([_OUTCOME_COLOURS[o] for o in _OUTCOMES]),
                     vmin=-0.5, vmax=len(_OUTCOMES) - 0.5, shading="flat")
    strip.set_ylim(rows, 0)
    strip.set_yticks(np.arange(rows) + 0.5)
    strip.set_yticklabels([_words(s) for s in strategies], fontsize=7)
    strip.tick_params(axis="y", length=0)
    strip.grid(False)
    for side in ("top", "right", "left"):
        strip.spines[side].set_visible(False)
    strip.set_xlabel(_label(along, meta))
    present = [o for o in _OUTCOMES if any(o in v for v in outcomes.values())]
    strip.legend(handles=[Patch(facecolor=_OUTCOME_COLOURS[o], label=o) for o in present], loc="upper left",
                 bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0, fontsize=7, title="answers at each pose",
                 title_fontsize=7, frameon=False)
    return ax


def _cell_edges(xs) -> np.ndarray:
    """Edges of cells centred on the (increasing) positions xs."""
    xs = np.asarray(xs, dtype=float)
    if len(xs) == 1:
        return np.array([xs[0] - 0.5, xs[0] + 0.5])
    mid = 0.5 * (xs[1:] + xs[:-1])
    return np.concatenate([[xs[0] - (mid[0] - xs[0])], mid, [xs[-1] + (xs[-1] - mid[-1])]])


@_styled
def timeline(df, axes=None, *, summary: Optional[dict] = None, title: Optional[str] = None, zoom=None):
    """The task force over time from a simulation, force and moment apart (N and N m are
    never on one axis): each component of ``f_<c>`` solid, the human's share ``h_<c>`` dashed,
    the human's limits dotted in the component's colour.

    ``df`` is the series of ``ftforce.simulate`` (or ``pandas.read_csv`` of ``ftforce
    simulate``'s CSV). With ``summary`` (the dict ``ftforce.simulate`` returns beside it) the
    fault and its detection are marked, the human's limits drawn, the events named, and a
    second column zooms on the fault: ``zoom=(t0, t1)`` chooses its window (default from 20 ms
    before the fault to 80 ms after the detection), ``zoom=False`` leaves it out.

    Returns the axes as a 2-D numpy array: one row per unit present (force, then moment),
    one column for the whole run and one for the zoom. ``axes`` may give them (the same
    shape) to draw into; by default a new figure is made.
    """
    import matplotlib.pyplot as plt

    if not hasattr(df, "columns"):
        raise ValueError("timeline: expected a simulation DataFrame (columns t, f_<component>, h_<component>)")
    components = [c[2:] for c in df.columns if isinstance(c, str) and c.startswith("f_")]
    if "t" not in df.columns or not components:
        raise ValueError("timeline: expected a simulation DataFrame (columns t, f_<component>, h_<component>)")
    if len(df) == 0:
        raise ValueError("timeline: the DataFrame has no rows")
    if summary is not None and not isinstance(summary, Mapping):
        raise ValueError(f"timeline: summary must be the dict ftforce.simulate returns, got {type(summary).__name__}")
    rows = [("force", "N", [c for c in components if not c.startswith("m")]),
            ("moment", "N m", [c for c in components if c.startswith("m")])]
    rows = [r for r in rows if r[2]]
    at = float(summary["fault_at"]) if summary is not None and "fault_at" in summary else None
    delay = float(summary.get("detection_delay", 0.0)) if summary is not None else 0.0
    t = df["t"].to_numpy(dtype=float)
    window = None
    if zoom is not False and at is not None:
        if zoom is None:
            window = (max(t[0], at - 0.02), min(t[-1], at + delay + 0.08))
        else:
            try:
                window = (float(zoom[0]), float(zoom[1]))
            except (TypeError, ValueError, IndexError):
                raise ValueError(f"timeline: zoom must be (t0, t1) in s, None or False, got {zoom!r}") from None
            if not window[0] < window[1]:
                raise ValueError(f"timeline: zoom must have t0 < t1, got {zoom!r}")
    columns = 2 if window is not None else 1
    made = axes is None
    if axes is None:
        fig, axes = plt.subplots(len(rows), columns, figsize=(4.2 * columns + 1.6, 3.0 * len(rows) + 0.6),
                                 squeeze=False, gridspec_kw={"width_ratios": [2.2, 1.0][:columns]})
        if title is not None:
            fig.suptitle(title)
    else:
        given = np.asarray(axes, dtype=object)
        want = (len(rows), columns)
        if given.ndim < 2 and given.size == want[0] * want[1]:
            given = given.reshape(want)
        if given.shape != want:
            raise ValueError(f"timeline: axes must have shape {want} for this series (rows: force, moment; "
                             f"columns: the run, the zoom), got {given.shape}")
        axes = given
        if title is not None:
            axes[0, 0].set_title(title)
    names = list(summary.get("components", components)) if summary is not None else components
    lows = summary.get("human_min") if summary is not None else None
    highs = summary.get("human_max") if summary is not None else None
    events = summary.get("events", []) if summary is not None else []
    for r, (label, unit, comps) in enumerate(rows):
        for col in range(columns):
            ax = axes[r, col]
            for colour, c in zip(_COLOURS * 4, comps):
                ax.plot(t, df[f"f_{c}"].to_numpy(dtype=float), "-", color=colour, lw=1.4,
                        label=f"F {c}" if col == 0 else None)
                if f"h_{c}" in df.columns:
                    ax.plot(t, df[f"h_{c}"].to_numpy(dtype=float), "--", color=colour, lw=1.0,
                            label=f"human {c}" if col == 0 else None)
            # The human's limits, dotted: in the component's colour, or grey where the
            # components of the panel share a value (one line, not one over another).
            limits = {}
            for colour, c in zip(_COLOURS * 4, comps):
                i = names.index(c) if c in names else None
                for bounds in (lows, highs):
                    if bounds is None or i is None or i >= len(bounds) or bounds[i] is None:
                        continue
                    value = float(bounds[i])
                    if np.isfinite(value):
                        limits.setdefault(value, []).append(colour)
            for k, (value, colours) in enumerate(sorted(limits.items())):
                ax.axhline(value, color=colours[0] if len(colours) == 1 else "0.35", lw=0.9, ls=":",
                           label="human limits" if col == 0 and k == 0 else None)
            if at is not None:
                ax.axvline(at, color="0.3", lw=0.8, ls=":")
                ax.axvline(at + delay, color="0.6", lw=0.8, ls=":")
            ax.set_ylabel(f"{label} [{unit}]")
            ax.grid(alpha=0.3)
            if col == 1:
                ax.set_xlim(*window)
                inside = (t >= window[0]) & (t <= window[1])
                if inside.any():
                    values = [df[f"f_{c}"].to_numpy(dtype=float)[inside] for c in comps]
                    values += [df[f"h_{c}"].to_numpy(dtype=float)[inside] for c in comps if f"h_{c}" in df.columns]
                    lo, hi = float(np.min(values)), float(np.max(values))
                    pad = 0.08 * (hi - lo) + 1e-9
                    ax.set_ylim(lo - pad, hi + pad)
                ax.set_title("zoom on the fault" if r == 0 else "", fontsize=9)
        if at is not None:
            axes[r, 0].annotate("fault", (at, 1.0), xycoords=("data", "axes fraction"), fontsize=8, va="top",
                                ha="right")
        axes[r, 0].legend(fontsize=7, ncol=2, loc="best")
    # The events, named once each where they happen (docs/simulation.md, "Events"): in the
    # panel of the component their detail names (the human's mx at a limit: the moment panel),
    # else the first.
    import re

    for k, event in enumerate(events[:8]):
        detail = str(event.get("detail", ""))
        row = next((r for r, (_, _, comps) in enumerate(rows)
                    if any(re.search(rf"\b{re.escape(c)}\b", detail) for c in comps)), 0)
        ax = axes[row, 0]
        ax.axvline(float(event["time"]), color="tab:gray", lw=0.6, ls="-.")
        ax.annotate(str(event["kind"]), (float(event["time"]), 0.02 + 0.07 * (k % 4)),
                    xycoords=("data", "axes fraction"), fontsize=7, rotation=0, color="tab:gray")
    for col in range(columns):
        axes[-1, col].set_xlabel("t [s]")
    if made:
        axes[0, 0].figure.tight_layout()
    return axes


_OBJECTIVE_WORDS = {"worst_final_jump": "worst final jump", "worst_jump_at_fault": "worst jump at the fault",
                    "mean_final_jump": "mean final jump"}


@_styled
def self_motion(document, ax=None, *, title: Optional[str] = None):
    """The objective over the configurations ``ftforce.optimize`` searched, given and chosen marked.

    ``document`` is ``ftforce.optimize``'s document (or ``json.load`` of ``ftforce optimize
    --format json``). For a redundant arm each configuration evaluated (``search.points``) is a
    dot at the value of the search's parameter joint (``search.parameter_joint``, numbered from
    1, in the document's angle unit), refinements as smaller dots; the given configuration is a
    star, the chosen one a ring. For a 6-joint arm (no parameter joint) the x axis is the branch
    number (``branches``). The objective is a norm in N, N m or a weighted norm, as the task's
    components and weights say; infinite values (no answer) are left out. Returns ``ax``.
    """
    function = "self_motion"
    _check_ax(ax, function)
    _check_title(title, function)
    if not isinstance(document, Mapping) or not all(k in document for k in ("given", "chosen", "search", "faults")):
        raise TypeError(f"{function}: document: expected the document of ftforce.optimize (a dict with given, chosen, "
                        f"search and faults), got {_shown(document)}")
    search = document["search"]
    faults = document["faults"]
    meta = {"components": faults.get("components"), "weights": faults.get("weights")}
    unit = _norm_unit(meta)
    objective = str(document.get("objective", "worst_final_jump"))
    words = _OBJECTIVE_WORDS.get(objective, objective.replace("_", " "))
    strategy = _words(str(document.get("strategy", "optimal")))
    angle = "deg" if document.get("angle_unit") == "deg" else "rad"
    if ax is None:
        ax = _new_axes((6.4, 4.2))
    joint = search.get("parameter_joint")

    def value(entry):
        v = entry.get("objective")
        return np.nan if v is None else float(v)

    if joint is not None:
        index = int(joint) - 1
        kind = (faults.get("joint_types") or ["revolute"] * (index + 1))
        prismatic = index < len(kind) and kind[index] == "prismatic"
        points = search.get("points") or []
        for refined, size, label in ((False, 18, "sampled"), (True, 8, "refined")):
            xs = [p["q"][index] for p in points if bool(p.get("refined")) == refined]
            ys = [value(p) for p in points if bool(p.get("refined")) == refined]
            if xs:
                ax.scatter(xs, ys, s=size, color=PALETTE[4] if not refined else PALETTE[0], alpha=0.8, label=label,
                           zorder=2)
        gx, cx = document["given"]["q"][index], document["chosen"]["q"][index]
        ax.set_xlabel(f"joint {int(joint)} ({'m' if prismatic else angle}), the self-motion's parameter")
    else:
        branches = document.get("branches") or []
        xs = list(range(1, len(branches) + 1))
        ax.bar(xs, [value(b) for b in branches], color=PALETTE[4], width=0.6, label="branches", zorder=2)
        ax.set_xticks(xs)
        given_q = np.asarray(document["given"]["q"], dtype=float)
        gx = next((k + 1 for k, b in enumerate(branches)
                   if np.allclose(np.asarray(b.get("q"), dtype=float), given_q, rtol=0, atol=1e-6)), None)
        cx = int(document["chosen"].get("branch", 1))
        ax.set_xlabel("IK branch (numbered by joint values)")
    if gx is not None:
        ax.scatter([gx], [value(document["given"])], marker="*", s=220, color=PALETTE[5], edgecolors="black",
                   linewidths=0.6, label="given", zorder=4)
    else:
        ax.axhline(value(document["given"]), color=PALETTE[5], linestyle="--", label="given", zorder=1)
    ax.scatter([cx], [value(document["chosen"])], marker="o", s=140, facecolors="none", edgecolors=PALETTE[3],
               linewidths=2.0, label="chosen", zorder=5)
    ax.set_ylabel(_with_unit(f"{words} over the fault sets", unit, "norm"))
    ax.set_ylim(bottom=0)
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0)  # beside the axes: no bar hidden
    ax.set_title(title if title is not None else f"{words.capitalize()} by {strategy}, {faults.get('robot', '')}")
    return ax

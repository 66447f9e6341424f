"""Drawings of ftforce results with matplotlib.

Every function takes an optional ``ax`` (a new figure is made when it is None) and returns
the axes it drew on. Nothing here computes kinematics or forces: the frames come from
``Chain.frames`` and the forces from a ``Solver``/``Result``, both in C++.
"""
from __future__ import annotations

from typing import Mapping, Optional, Sequence

import numpy as np

__all__ = ["arm", "task_forces", "fault_map", "fault_ranking", "path_profile", "timeline"]

_COLOURS = ("tab:blue", "tab:orange", "tab:green", "tab:red", "tab:purple", "tab:brown")


def task_forces(solver, result) -> dict:
    """The task force at the tool before the fault, at the fault and after compensation.

    ``solver`` is the ``Solver`` that produced ``result`` (its last state is the one solved).
    Returns ``{"before the fault": F, "at the fault": F + jump_at_fault, "after compensation":
    F + final_jump}``, each of shape (3,) in N, in the solver's task frame: the input
    ``arm(..., forces=..., frame=solver.frame)`` expects. The task must contain fx, fy and fz.
    """
    comps = list(solver.components)
    if not all(c in comps for c in ("fx", "fy", "fz")):
        raise ValueError("task_forces: the task must contain fx, fy and fz, it has " + ", ".join(comps))
    if solver.task_force is None:
        raise ValueError("task_forces: the solver has no state (solve first)")
    rows = [comps.index(c) for c in ("fx", "fy", "fz")]
    before = np.asarray(solver.task_force)[rows]
    return {
        "before the fault": before,
        "at the fault": before + np.asarray(result.jump_at_fault)[rows],
        "after compensation": before + np.asarray(result.final_jump)[rows],
    }


def _forces_dict(forces) -> dict:
    if forces is None:
        return {}
    if isinstance(forces, Mapping):
        items = list(forces.items())
    else:
        arr = np.asarray(forces, dtype=float)
        if arr.shape == (3,):
            items = [("force", arr)]
        elif arr.ndim == 2 and arr.shape[1] == 3:
            names = ["before the fault", "after the fault"] if arr.shape[0] == 2 else [f"force {i}" for i in range(arr.shape[0])]
            items = list(zip(names, arr))
        else:
            raise ValueError(f"forces: expected a (3,) vector, a sequence of them or a dict of them, got shape {arr.shape}")
    out = {}
    for name, value in items:
        v = np.asarray(value, dtype=float)
        if v.shape != (3,):
            raise ValueError(f"forces[{name!r}]: expected shape (3,), got {v.shape}")
        out[str(name)] = v
    return out


def arm(chain, q, forces=None, ax=None, *, frame: str = "tool", scale: Optional[float] = None,
        title: Optional[str] = None):
    """A 3-D stick drawing of ``chain`` at joint values ``q`` ((n,), rad / m), in the base frame.

    The links are drawn through every joint's motion frame and link frame to the tool; joints
    are dots, with a short line along each joint axis. ``forces`` are arrows at the tool:
    ``None``, a (3,) vector, a pair ``(before, after)`` (the task force before and after the
    fault, labelled so), a (k, 3) array, or a dict ``label -> (3,) vector`` (e.g.
    ``task_forces(solver, result)``). Forces are in N, expressed in ``frame``: ``"tool"`` (the
    tool axes at q, as the paper's tasks) or ``"base"``; they are rotated into the base frame
    to be drawn. ``scale`` is metres per newton (default: the longest arrow is 40 % of the
    drawing's size); each arrow is drawn thinner than the one before, so equal forces stay
    visible. The axes have equal scales. Returns ``ax`` (a new 3-D axes when None).
    """
    import matplotlib.pyplot as plt

    if frame not in ("tool", "base"):
        raise ValueError(f"frame: '{frame}' is not one of: tool, base")
    if ax is None:
        ax = plt.figure(figsize=(6, 6)).add_subplot(projection="3d")
    elif getattr(ax, "name", "") != "3d":
        raise ValueError("ax: expected a 3-D Axes (add_subplot(projection='3d'))")
    fr = chain.frames(q)  # ValueError for a q of the wrong shape, from the C++ side
    points = [fr["base"][:3, 3]]
    for motion, link in zip(fr["motion"], fr["link"]):
        points += [motion[:3, 3], link[:3, 3]]
    tool = fr["tool"]
    points.append(tool[:3, 3])
    pts = np.array(points)
    size = max(float(np.ptp(pts, axis=0).max()), 0.1)

    ax.plot(pts[:, 0], pts[:, 1], pts[:, 2], "-", color="0.25", linewidth=3, solid_capstyle="round")
    axis_len = 0.06 * size
    for i, motion in enumerate(fr["motion"]):
        o, z = motion[:3, 3], motion[:3, 2]
        ax.plot(*np.array([o - axis_len * z, o + axis_len * z]).T, color="0.55", linewidth=2)
        ax.scatter(*o, color="black", s=25, depthshade=False)
        ax.text(*(o + 0.02 * size), f"{i}", fontsize=8)
    ax.scatter(*tool[:3, 3], color="tab:red", s=40, marker="s", depthshade=False, label="tool")

    arrows = _forces_dict(forces)
    ends = [pts]
    if arrows:
        rotation = tool[:3, :3] if frame == "tool" else np.eye(3)
        base_arrows = {k: rotation @ v for k, v in arrows.items()}
        longest = max(float(np.linalg.norm(v)) for v in base_arrows.values())
        s = scale if scale is not None else (0.4 * size / longest if longest > 0 else 1.0)
        origin = tool[:3, 3]
        for i, (colour, (name, v)) in enumerate(zip(_COLOURS * 4, base_arrows.items())):
            d = s * v
            # Each arrow thinner than the one before, so that equal forces stay visible.
            ax.quiver(*origin, *d, color=colour, linewidth=max(5.0 - 1.5 * i, 1.0), arrow_length_ratio=0.15,
                      label=f"{name}: |F| = {np.linalg.norm(v):.1f} N")
            ends.append((origin + d)[None, :])
    allp = np.vstack(ends)
    centre = 0.5 * (allp.min(axis=0) + allp.max(axis=0))
    half = 0.55 * max(float(np.ptp(allp, axis=0).max()), 0.1)
    ax.set_xlim(centre[0] - half, centre[0] + half)
    ax.set_ylim(centre[1] - half, centre[1] + half)
    ax.set_zlim(centre[2] - half, centre[2] + half)
    ax.set_box_aspect((1, 1, 1), zoom=0.85)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_zlabel("z [m]")
    ax.set_title(title if title is not None else f"{chain.name} (base frame)")
    ax.legend(loc="upper left", fontsize=8)
    return ax


# --- analysis plots: the fault table and sweeps (the CLI's `faults` and `sweep` outputs) -------

# Jump norms are in N (weighted norms where the scenario gives task weights: docs/analysis.md).
_JUMP_UNIT = "N"


def _strategies_of(df) -> list:
    """The strategies a sweep DataFrame has columns for, in column order."""
    return [c[: -len("_worst_final_jump")] for c in df.columns if c.endswith("_worst_final_jump")]


def _scenario_pose(scenario, x: str, y: str):
    """The scenario's values of columns ``x`` and ``y`` (``q1``..``qn``), in its angle unit."""
    q = np.asarray(scenario.q, dtype=float)
    chain = scenario.chain
    out = []
    for name in (x, y):
        if not (name.startswith("q") and name[1:].isdigit() and 1 <= int(name[1:]) <= len(q)):
            raise ValueError(f"scenario: cannot mark the pose on column '{name}' (not q1..q{len(q)})")
        j = int(name[1:]) - 1
        revolute = chain.joint_types[j] == "revolute"
        out.append(np.degrees(q[j]) if scenario.angle_unit == "deg" and revolute else q[j])
    return tuple(out)


def fault_map(df, x: str = "q2", y: str = "q3", value: str = "optimal_worst_final_jump", ax=None, *,
              scenario=None, mark=None, title: Optional[str] = None):
    """A heat map of a grid sweep: ``value`` over the ``x`` and ``y`` columns.

    ``df`` is the DataFrame of a sweep over a 2-D grid (``ftforce.sweep(..., grid=...)`` or
    ``pandas.read_csv`` of ``ftforce sweep --format csv``): one row per pose. ``x`` and ``y``
    name two columns (``q1``..``qn``, in the scenario's angle unit), ``value`` the column
    coloured (a jump norm in N, or a count such as ``optimal_recoverable``). Poses without an
    answer (``status`` other than ``ok``) are left blank. The colour bar is labelled with the
    value and its unit. The scenario's own pose is marked with a white cross: give
    ``scenario`` (an ``ftforce.Scenario``) or ``mark=(x0, y0)``. Returns ``ax``.
    """
    import matplotlib.pyplot as plt

    for column in (x, y, value):
        if column not in df.columns:
            raise ValueError(f"fault_map: no column '{column}' (columns: {', '.join(map(str, df.columns))})")
    data = df[[x, y, value]].astype(float).copy()
    if "status" in df.columns:
        data.loc[df["status"] != "ok", value] = np.nan
    grid = data.pivot_table(index=y, columns=x, values=value, aggfunc="first", dropna=False)
    if grid.shape[0] < 1 or grid.shape[1] < 1:
        raise ValueError("fault_map: the DataFrame has no rows")
    if ax is None:
        ax = plt.figure(figsize=(6.4, 4.8)).add_subplot()
    xs, ys = grid.columns.to_numpy(dtype=float), grid.index.to_numpy(dtype=float)
    mesh = ax.pcolormesh(xs, ys, np.ma.masked_invalid(grid.to_numpy(dtype=float)), shading="nearest",
                         cmap="viridis")
    unit = "" if value.endswith(("_recoverable", "_failed", "fault_sets")) else f" [{_JUMP_UNIT}]"
    ax.figure.colorbar(mesh, ax=ax, label=value + unit)
    if scenario is not None:
        mark = _scenario_pose(scenario, x, y)
    if mark is not None:
        ax.plot([mark[0]], [mark[1]], marker="x", color="white", markersize=12, markeredgewidth=3,
                linestyle="none", label="the scenario's pose")
        ax.plot([mark[0]], [mark[1]], marker="x", color="black", markersize=12, markeredgewidth=1,
                linestyle="none")
        ax.legend(loc="upper right", fontsize=8)
    ax.set_xlabel(x)
    ax.set_ylabel(y)
    ax.set_title(title if title is not None else value)
    return ax


def fault_ranking(table, ax=None, *, title: Optional[str] = None):
    """Bars per fault set, worst first: the jump at the fault and each strategy's final jump.

    ``table`` is the fault table document (``ftforce.fault_table(...)``, or ``json.load`` of
    ``ftforce faults --format json``): its ``faults`` are already sorted worst first. Each
    group of bars is one fault set, labelled by its locked joints (1-based, as in files); bars
    are norms in N. A strategy without an answer for a fault set (status below zero) gets no
    bar and an ``x`` on the axis. Returns ``ax``.
    """
    import matplotlib.pyplot as plt

    faults = table.get("faults") if isinstance(table, Mapping) else None
    if not faults:
        raise ValueError("fault_ranking: expected a fault table with a non-empty 'faults' list")
    strategies = list(faults[0]["strategies"].keys())
    labels = ["+".join(str(j) for j in f["locked"]) for f in faults]
    series = {"jump at fault": [float(np.linalg.norm(f["jump_at_fault"])) if f.get("jump_at_fault_norm") is None
                                else float(f["jump_at_fault_norm"]) for f in faults]}
    failed = {}
    for s in strategies:
        values, misses = [], []
        for i, f in enumerate(faults):
            r = f["strategies"].get(s, {})
            v = r.get("final_jump_norm")
            if v is None:
                values.append(np.nan)
                misses.append(i)
            else:
                values.append(float(v))
        series[f"{s} final jump"] = values
        failed[s] = misses
    if ax is None:
        ax = plt.figure(figsize=(max(6.4, 0.6 * len(faults) * (len(series) + 1)), 4.8)).add_subplot()
    width = 0.8 / len(series)
    xs = np.arange(len(faults))
    for k, (colour, (name, values)) in enumerate(zip(_COLOURS * 4, series.items())):
        ax.bar(xs + (k - (len(series) - 1) / 2) * width, values, width, color=colour, label=name)
        strategy = name[: -len(" final jump")] if name.endswith(" final jump") else None
        for i in failed.get(strategy, []):
            ax.plot([xs[i] + (k - (len(series) - 1) / 2) * width], [0], marker="x", color=colour, markersize=8)
    ax.set_xticks(xs)
    ax.set_xticklabels(labels)
    ax.set_xlabel("locked joints (worst first)")
    ax.set_ylabel(f"jump norm [{_JUMP_UNIT}]")
    ax.set_title(title if title is not None else "fault sets ranked by their final jump")
    ax.legend(fontsize=8)
    return ax


def path_profile(df, ax=None, *, title: Optional[str] = None):
    """The worst final jump of each strategy along a path sweep, against ``t`` or the pose index.

    ``df`` is the DataFrame of ``ftforce.sweep(..., path=...)`` (or ``pandas.read_csv`` of
    ``ftforce sweep --path ... --format csv``): one row per pose, with the optional ``t``
    column of the path file. The worst jump at the fault is drawn dashed; poses without an
    answer are gaps. Jumps in N. Returns ``ax``.
    """
    import matplotlib.pyplot as plt

    strategies = _strategies_of(df)
    if not strategies or "worst_jump_at_fault" not in df.columns:
        raise ValueError("path_profile: expected a sweep DataFrame (columns worst_jump_at_fault, "
                         "<strategy>_worst_final_jump)")
    if len(df) == 0:
        raise ValueError("path_profile: the DataFrame has no rows")
    along = "t" if "t" in df.columns else "pose"
    xs = df[along].to_numpy(dtype=float)
    ok = (df["status"] == "ok").to_numpy() if "status" in df.columns else np.ones(len(df), bool)
    if ax is None:
        ax = plt.figure(figsize=(7.2, 4.0)).add_subplot()
    jump = np.where(ok, df["worst_jump_at_fault"].to_numpy(dtype=float), np.nan)
    ax.plot(xs, jump, "--", color="0.4", label="worst jump at fault")
    for colour, s in zip(_COLOURS * 4, strategies):
        ax.plot(xs, np.where(ok, df[f"{s}_worst_final_jump"].to_numpy(dtype=float), np.nan), "-",
                color=colour, label=f"{s}: worst final jump")
    ax.set_xlabel("t [s]" if along == "t" else "pose")
    ax.set_ylabel(f"jump norm [{_JUMP_UNIT}]")
    ax.set_title(title if title is not None else "fault tolerance along the path")
    ax.legend(fontsize=8)
    return ax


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
    # The events, named once each where they happen (docs/simulation.md, "Events").
    for k, event in enumerate(events[:8]):
        ax = axes[0, 0]
        ax.axvline(float(event["time"]), color="tab:gray", lw=0.6, ls="-.")
        ax.annotate(str(event["kind"]), (float(event["time"]), 0.02 + 0.07 * (k % 4)),
                    xycoords=("data", "axes fraction"), fontsize=7, rotation=0, color="tab:gray")
    for col in range(columns):
        axes[-1, col].set_xlabel("t [s]")
    if made:
        axes[0, 0].figure.tight_layout()
    return axes

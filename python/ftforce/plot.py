"""Drawings of ftforce results with matplotlib.

Every function takes an optional ``ax`` (a new figure is made when it is None) and returns
the axes it drew on. Nothing here computes kinematics or forces: the frames come from
``Chain.frames`` and the forces from a ``Solver``/``Result``, both in C++.
"""
from __future__ import annotations

from typing import Mapping, Optional, Sequence

import numpy as np

__all__ = ["arm", "task_forces"]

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

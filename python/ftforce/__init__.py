"""ftforce in Python: fault-tolerant force in human-robot cooperation.

When a joint of a robot arm locks while the arm and a human hold a force together, ftforce
computes how the healthy joints and the human should change their effort so that the force
jump is as small as possible. Everything is computed by the C++ library (the extension
``ftforce._core``); this package only converts arguments and results.

Conventions (as the C++ API):

* joints are 0-based chain indices (files, the CLI and ``solve_scenario``'s JSON are 1-based);
* arrays are numpy float64; angles in rad, lengths in m, forces in N, moments and torques
  in N m;
* jumps are ``dF = F~ - F`` (after minus before);
* a Jacobian is (6, n) with rows ``[vx vy vz wx wy wz]``, in the tool or base frame.

See docs/python.md for the whole API with examples; ``ftforce.plot`` draws;
``ftforce.distributed`` runs sweeps on a Dask cluster.
"""
from __future__ import annotations

import os as _os

from ._core import (  # noqa: F401  (re-exported API)
    MAX_DOF,
    MAX_TASK,
    Chain,
    IkSolver,
    IkStatus,
    Result,
    Scenario,
    ScenarioError,
    SimulationError,
    Solver,
    Status,
    __version__,
    Tool,
    dh,
    fault_table as _fault_table,
    _optimize,
    ik,
    load_scenario as _load_scenario,
    load_urdf as _load_urdf,
    max_threads,
    robot,
    robot_names,
    solve_scenario as _solve_scenario,
)

__all__ = [
    "MAX_DOF", "MAX_TASK", "Chain", "Result", "Scenario", "ScenarioError", "Solver",
    "Status", "__version__", "dh", "load_scenario", "load_urdf", "robot", "robot_names",
    "solve_scenario", "fault_table", "sweep", "simulate", "SimulationError", "to_markdown", "to_latex",
    "max_threads",
    "Tool", "IkSolver", "IkStatus", "ik", "optimize",
]


def load_urdf(path, base=None, tip=None) -> Chain:
    """A Chain from a URDF file (``str`` or path-like).

    The serial path from link ``base`` (default: the root link) to link ``tip`` (default: the
    unique tip below the base). Loader warnings are issued as ``UserWarning``.
    Raises ``FileNotFoundError`` for a missing file and ``ValueError`` for a file or a request
    that cannot be used (unknown link, unparsable XML, ambiguous tip, ...).

    >>> arm = ftforce.load_urdf("ur5e.urdf", base="base", tip="tool0")
    """
    return _load_urdf(_os.fspath(path), base, tip)


def load_scenario(path) -> Scenario:
    """Read and validate a scenario file (YAML, docs/scenario-format.md).

    Returns a ``Scenario`` in library units (0-based joints, rad, N, N m). Raises
    ``ScenarioError`` (a ``ValueError``) naming the file, line and key, and
    ``FileNotFoundError`` for a missing file.

    >>> sc = ftforce.load_scenario("examples/scenarios/paper_case2.yaml")
    """
    return _load_scenario(_os.fspath(path))


def _scenario_from_text(text, source, base_dir) -> Scenario:
    """How a pickled Scenario comes back: its text parsed again (``Scenario.__reduce__``)."""
    from . import _core

    return _core.load_scenario_text(text, source, base_dir)


def solve_scenario(scenario, strict=False) -> dict:
    """Run a scenario (a ``Scenario`` or a path) like ``ftforce solve --format json``.

    Returns that JSON document as a dict, produced by the same C++ function
    (``report::to_json``): joints are **1-based** there, as in every output of the CLI, and
    infinite limits are ``None``. The document is complete even where answers failed: a
    result with no answer (status below zero) carries its ``status`` and ``message``, and a
    state before the fault that has none gives the top-level ``status`` and ``message``.
    The scenario's policies apply as in the CLI (the C++ ``analysis::run`` applies them): with
    ``on_unreachable: error`` in the file, or ``strict=True`` (``--strict``), a
    ``manipulator.force`` the arm cannot make raises ``ScenarioError``, as does a state whose
    numbers overflow; otherwise the document's ``warnings`` name it.

    >>> out = ftforce.solve_scenario("examples/scenarios/paper_case2.yaml")
    >>> out["faults"][0]["strategies"]["optimal"]["final_jump_norm"]
    """
    if not isinstance(scenario, Scenario):
        scenario = load_scenario(scenario)
    return _solve_scenario(scenario, strict=bool(strict))


def fault_table(scenario, up_to=None, strict=False) -> dict:
    """Every fault set of a scenario at its pose, ranked worst first (``ftforce faults --format json``).

    ``scenario`` is a ``Scenario`` or a path. ``up_to``: every set of 1..K locked task joints
    instead of the scenario's fault sets (as ``--up-to K``). Returns the document of
    ``solve_scenario`` (1-based joints) with ``faults[]`` sorted worst first (by the optimal
    strategy's ``final_jump_norm`` where the scenario has it, else the first strategy's; ties
    by ``jump_at_fault_norm``, then joint numbers; final jumps equal within the tie tolerance
    count as tied) and a ``summary``: ``fault_sets``, ``worst_jump_at_fault`` ``{locked, norm}``
    and ``strategies``: per strategy ``recoverable`` (status ok: recovered within every
    limit), ``degraded``, ``over_torque_limit``, ``failed``, ``worst`` ``{locked,
    final_jump_norm}``. The same C++ functions make the CLI's document (analysis::run with the
    scenario's policies, analysis::rank_faults, report::to_json); ``strict`` as in
    ``solve_scenario``. ``ValueError`` for a bad ``up_to``.

    >>> table = ftforce.fault_table("examples/scenarios/paper_case2.yaml", up_to=2)
    >>> table["summary"]["strategies"]["optimal"]["recoverable"], table["faults"][0]["locked"]
    """
    if not isinstance(scenario, Scenario):
        scenario = load_scenario(scenario)
    return _fault_table(scenario, up_to, strict=bool(strict))


def optimize(scenario, objective="worst_final_jump", strategy="optimal", up_to=None):
    """The configuration holding the scenario's TCP pose whose faults hurt least (``ftforce optimize``).

    ``scenario`` is a ``Scenario`` or a path. Searches the self-motion of a redundant arm (or the
    IK branches of a 6-joint arm) within the joint limits for the least ``objective``
    (``"worst_final_jump"``, ``"worst_jump_at_fault"`` or ``"mean_final_jump"``) over the
    scenario's fault sets by ``strategy``, then the other jump measure, then the nearest to the
    scenario's q; an answer over the torque limits counts as no recovery. ``up_to=K``: every set
    of 1..K locked task joints. Returns ``(document, q)``: the document of ``ftforce optimize
    --format json`` as a dict (q there in the scenario's angle unit, joints 1-based) and the
    chosen q as a numpy array in library units (rad, m), made by the same C++ function.

    >>> doc, q = ftforce.optimize("examples/scenarios/panda_wrench.yaml")
    >>> doc["given"]["objective"], doc["chosen"]["objective"]
    """
    if not isinstance(scenario, Scenario):
        scenario = load_scenario(scenario)
    return _optimize(scenario, objective=str(objective), strategy=str(strategy), up_to=up_to)


def _document_table(document, fmt: str, function: str) -> str:
    import json
    from collections.abc import Mapping

    from . import _core

    if not isinstance(document, Mapping):
        raise TypeError(f"{function}: document: expected the dict of ftforce.solve_scenario or ftforce.fault_table "
                        f"(or json.load of ftforce solve/faults --format json), got {type(document).__name__}")
    try:
        text = json.dumps(document, allow_nan=False)
    except ValueError:
        raise ValueError(f"{function}: document: holds NaN or an infinite number (the documents write null "
                         "for no bound)") from None
    except TypeError as error:
        raise TypeError(f"{function}: document: not JSON data ({error})") from None
    return _core._document_table(text, fmt)


def to_markdown(document) -> str:
    """A document of ``solve_scenario`` or ``fault_table`` as Markdown tables (GitHub pipe tables).

    The text of ``ftforce solve --format markdown`` (or ``faults``, for a document with a
    ``summary``), by the same C++ function (``report::document_to_markdown``): for ``solve`` the
    forces per task component and the torques per task joint, before the fault and per fault
    set and strategy; for ``faults`` the ranking (one row per fault set, worst first) and the
    summary per strategy. Units in every header; joints 1-based. ``ValueError`` naming the key
    for a dict that is not such a document.

    >>> print(ftforce.to_markdown(ftforce.fault_table("examples/scenarios/paper_case2.yaml", up_to=2)))
    """
    return _document_table(document, "markdown", "to_markdown")


def to_latex(document) -> str:
    """A document of ``solve_scenario`` or ``fault_table`` as LaTeX tabulars in booktabs style.

    The text of ``ftforce solve --format latex`` (or ``faults``), by the same C++ function
    (``report::document_to_latex``): the tables of ``to_markdown`` with ``\\toprule``,
    ``\\midrule`` and ``\\bottomrule`` (defined as ``\\hline`` where the paper does not load
    booktabs), units in the headers, the scenario and its warnings as ``%`` comments. The body is
    ASCII, so it compiles with LaTeX's base packages; ``\\input`` it inside a ``table``.

    >>> open("case2.tex", "w").write(ftforce.to_latex(ftforce.solve_scenario("examples/scenarios/paper_case2.yaml")))
    """
    return _document_table(document, "latex", "to_latex")


def simulate(scenario):
    """The fault in time: the scenario's ``simulation:`` section run in MuJoCo, as ``ftforce simulate``.

    ``scenario`` is a ``Scenario`` or a path. Returns ``(series, summary)``: ``series`` a pandas
    DataFrame with the CLI's CSV columns, one row per physics step: ``t`` (s), ``f_<c>`` the
    task force and ``h_<c>`` the human's share per task component (task frame, N or N m),
    ``tau_<j>`` the motor torques, ``q_<j>`` the positions and ``lock_<j>`` the brake reaction
    torques per joint (1-based); ``summary`` the dict of ``ftforce simulate --summary --format
    json`` (``jump_at_fault`` beside ``static_jump_at_fault`` and ``paper_jump_at_fault``,
    ``final_jump`` beside ``static_final_jump``, ``peak_force_jump`` in N and, for tasks with
    moments, ``peak_moment_jump`` in N m, ``settling_time``, ``human_peak`` per component,
    ``events``, ``fault_at``, ... ; jumps ``dF = F~ - F``). The GIL is released while it runs
    and Ctrl-C stops it (``KeyboardInterrupt``). ``SimulationError`` (a ValueError) when it
    cannot run or goes unstable; see docs/simulation.md.

    >>> series, summary = ftforce.simulate("examples/scenarios/simulate_case2.yaml")
    >>> summary["jump_at_fault"], summary["static_jump_at_fault"]
    """
    import io
    import json

    import pandas as pd

    from . import _core

    if not isinstance(scenario, Scenario):
        scenario = load_scenario(scenario)
    csv_text, summary = _core._simulate_text(scenario)
    return pd.read_csv(io.StringIO(csv_text), float_precision="round_trip"), json.loads(summary)


def _pose_spec(grid=None, samples=None, seed=None, path=None, cartesian_grid=None, max_step=None) -> dict:
    """The sweep's pose options as the C++ side takes them: the CLI's texts ("" = not given).

    Numbers are passed as their decimal text so that the library's reader (the CLI's) accepts
    and refuses exactly what ``ftforce sweep`` does, with the same message.
    """
    def text(value, name):
        if value is None:
            return ""
        if isinstance(value, bool):
            raise ValueError(f"{name}: expected a whole number, got {value!r}")
        if isinstance(value, str):
            return value
        try:
            return str(_operator_index(value))
        except TypeError:
            raise ValueError(f"{name}: expected a whole number, got {value!r}") from None

    if grid is not None and not isinstance(grid, str):
        # A sequence of (joint, from, to, count) tuples, joints 1-based as in the CLI. A bool is
        # not a number here (True would be joint 1).
        def field(k, v):
            if isinstance(v, bool) or isinstance(v, str):
                raise TypeError
            return repr(float(v)) if k in (1, 2) else str(_operator_index(v))

        try:
            grid = ",".join(":".join(field(k, v) for k, v in enumerate(axis)) for axis in grid)
        except (TypeError, ValueError):
            raise ValueError("grid: expected a text 'J:FROM:TO:COUNT[,...]' or a sequence of "
                             "(joint, from, to, count) with 1-based joints") from None
    return {"grid": grid or "", "samples": text(samples, "samples"), "seed": text(seed, "seed"),
            "path": "" if path is None else _os.fspath(path), "path_text": None,
            "cartesian_grid": _cartesian_grid_text(cartesian_grid),
            "max_step": "" if max_step is None else repr(float(max_step)) if not isinstance(max_step, str) else max_step}


def _cartesian_grid_text(grid) -> str:
    """``cartesian_grid`` as the CLI's ``--cartesian-grid`` text: a text, or a sequence of
    ``(axis, from, to, count)`` with the axis ``"x"``, ``"y"`` or ``"z"``."""
    if grid is None:
        return ""
    if isinstance(grid, str):
        return grid
    try:
        return ",".join(f"{str(a)}:{float(f)!r}:{float(t)!r}:{_operator_index(c)}" for a, f, t, c in grid)
    except (TypeError, ValueError):
        raise ValueError("cartesian_grid: expected a text 'x:FROM:TO:COUNT[,...]' or a sequence of "
                         "(axis, from, to, count) with the axis x, y or z") from None


def _threads(threads) -> int:
    """``threads=`` as the C++ front ends take it: None (0, the machine's cores) or a whole
    number within ``max_threads()`` (4 per core); ``ValueError`` with their message otherwise."""
    from . import _core

    if isinstance(threads, bool) or not (threads is None or isinstance(threads, int) or hasattr(threads, "__index__")):
        raise ValueError(f"threads: expected None or a number >= 1, got {threads!r}")
    return _core._threads_arg(None if threads is None else _operator_index(threads))


def _warn(plan: dict) -> None:
    """The sweep's warnings (poses outside the joint limits), as the CLI prints them."""
    import warnings

    for message in plan.get("warnings", []):
        warnings.warn(message, UserWarning, stacklevel=3)


def _frame(text: str, plan: dict):
    """The CLI's CSV text as a DataFrame: its columns in order, numbers read back exactly
    (``round_trip``), the text columns (status, locked joints such as ``2+4``) as str with
    ``""`` where the CSV cell is empty; empty numeric cells are NaN."""
    import io

    import pandas as pd

    text_columns = set(plan["text_columns"])
    numeric = [c for c in plan["columns"] if c not in text_columns]
    df = pd.read_csv(io.StringIO(text), dtype={c: str for c in text_columns}, keep_default_na=False,
                     na_values={c: [""] for c in numeric}, float_precision="round_trip")
    # What the numbers are in (angle unit, joint types, task components, weights): ftforce.plot
    # labels its axes from it. Plain data, so that the DataFrame still pickles.
    df.attrs["ftforce"] = dict(plan.get("units", {}))
    return df


def sweep(scenario, grid=None, samples=None, seed=None, path=None, threads=None, per_fault=False, strict=False,
          cartesian_grid=None, max_step=None):
    """The scenario's fault table at many poses, as ``ftforce sweep`` (a pandas DataFrame).

    Exactly one of:

    * ``grid``: ``"J:FROM:TO:COUNT[,J:FROM:TO:COUNT...]"`` as the CLI's ``--grid`` (joints
      **1-based** as in files, values in the scenario's angle unit, inclusive ends, the last
      joint fastest), or a sequence of ``(J, FROM, TO, COUNT)``;
    * ``samples`` (with an optional ``seed``, default 0): N poses uniform within the joint
      limits, the same poses as ``--samples N --seed S`` on every machine;
    * ``path``: a CSV file with the header ``q1,...,qn`` (optionally ``t`` first), or TCP
      poses ``x,y,z[,qx,qy,qz,qw]`` (m, base frame; the scenario's orientation when absent),
      each turned into q by inverse kinematics seeded by the previous answer: the rows then
      carry ``x, y, z[, qx, qy, qz, qw]`` before ``q1..qn`` and ``joint_step``,
      ``over_max_step`` after (1 when a revolute joint moved more than ``max_step``, the
      scenario's angle unit, default 10 deg, from the previous pose); a pose inverse kinematics
      does not reach is a row with the status ``unreachable``;
    * ``cartesian_grid``: ``"x:FROM:TO:COUNT[,y:...][,z:...]"`` as the CLI's
      ``--cartesian-grid``, or a sequence of ``(axis, from, to, count)``: TCP positions (m)
      at the scenario's TCP orientation, the axes not given at the scenario's TCP position.

    The other joints keep the scenario's q; each pose runs the scenario's fault sets and
    strategies with the torques ``J_task^T F``. The columns and values are the CLI's CSV, row
    for row: ``pose`` (0-based), [``t``], ``q1..qn`` (the scenario's unit), ``rank``,
    ``status``, ``fault_sets``, ``worst_jump_at_fault``, ``worst_jump_at_fault_locked`` and per
    strategy S ``S_worst_final_jump``, ``S_worst_locked``, ``S_recoverable`` (status ok only:
    recovered within every limit), ``S_over_torque_limit``, ``S_failed``; with
    ``per_fault=True`` one row per (pose, fault set): ``pose``, [``t``], ``q1..qn``, ``locked``,
    ``jump_at_fault_norm``, ``S_final_jump_norm``, ``S_status``. Poses where the arm cannot
    make the scenario's ``manipulator.force`` give a ``UserWarning``; with ``on_unreachable:
    error`` (or ``strict=True``, the CLI's ``--strict``) they are rows with the status
    ``force_unreachable`` and no answers. Locked joints are text
    (``"2+4"``, 1-based); a cell the CSV leaves empty is NaN (numbers) or ``""`` (text), so an
    integer column with a pose without an answer (``rank``) is float.

    Solved in C++ threads (``threads``: default the machine's cores, at most
    ``max_threads()``, 4 per core; the rows do not depend on it) with the GIL released;
    Ctrl-C stops it (``KeyboardInterrupt``). The path file is read under the input cap of
    every file ftforce reads (16 MiB, ``FTFORCE_MAX_INPUT_BYTES``); poses outside the joint
    limits are solved as given, with a ``UserWarning`` (the CLI's warning). Bad options raise
    ``ValueError`` with the CLI's message (``--grid entry 1 '2:0:1' is not J:FROM:TO:COUNT``).

    >>> df = ftforce.sweep("examples/scenarios/paper_case2.yaml", grid="2:40:80:9,3:-10:30:9")
    >>> df[["q2", "q3", "optimal_worst_final_jump"]].head()
    """
    from . import _core

    if not isinstance(scenario, Scenario):
        scenario = load_scenario(scenario)
    spec = _pose_spec(grid, samples, seed, path, cartesian_grid, max_step)
    workers = _threads(threads)
    if spec["path"]:
        spec["path_text"] = _read_path(spec["path"])  # read once, for the plan and the rows alike
    plan = _core._sweep_plan(scenario, per_fault=per_fault, **spec)
    _warn(plan)
    text = _core._sweep_text(scenario, per_fault=per_fault, threads=workers, strict=bool(strict), **spec)
    return _frame(text, plan)


def _read_path(path):
    """The path CSV's bytes through the C++ reader (the input cap of every file ftforce
    reads), or None when it cannot be read: the plan then says why, with the CLI's message."""
    from . import _core

    try:
        return _core._read_input(path)
    except (OSError, ValueError):
        return None


def _operator_index(value):
    import operator

    return operator.index(value)

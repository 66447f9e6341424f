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

See docs/python.md for the whole API with examples; ``ftforce.plot`` draws.
"""
from __future__ import annotations

import os as _os

from ._core import (  # noqa: F401  (re-exported API)
    MAX_DOF,
    MAX_TASK,
    Chain,
    Result,
    Scenario,
    ScenarioError,
    Solver,
    Status,
    __version__,
    dh,
    load_scenario as _load_scenario,
    load_urdf as _load_urdf,
    robot,
    robot_names,
    solve_scenario as _solve_scenario,
)

__all__ = [
    "MAX_DOF", "MAX_TASK", "Chain", "Result", "Scenario", "ScenarioError", "Solver",
    "Status", "__version__", "dh", "load_scenario", "load_urdf", "robot", "robot_names",
    "solve_scenario",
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


def solve_scenario(scenario) -> dict:
    """Run a scenario (a ``Scenario`` or a path) like ``ftforce solve --format json``.

    Returns that JSON document as a dict, produced by the same C++ function
    (``report::to_json``): joints are **1-based** there, as in every output of the CLI, and
    infinite limits are ``None``. The document is complete even where answers failed: a
    result with no answer (status below zero) carries its ``status`` and ``message``, and a
    state before the fault that has none gives the top-level ``status`` and ``message``.

    >>> out = ftforce.solve_scenario("examples/scenarios/paper_case2.yaml")
    >>> out["faults"][0]["strategies"]["optimal"]["final_jump_norm"]
    """
    if not isinstance(scenario, Scenario):
        scenario = load_scenario(scenario)
    return _solve_scenario(scenario)

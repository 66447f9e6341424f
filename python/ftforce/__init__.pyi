from __future__ import annotations

import os
from typing import Any, Dict, Optional, Union

from ._core import (MAX_DOF as MAX_DOF, MAX_TASK as MAX_TASK, Chain as Chain, Result as Result,
                    Scenario as Scenario, ScenarioError as ScenarioError,
                    Solver as Solver, Status as Status, __version__ as __version__, dh as dh,
                    robot as robot, robot_names as robot_names)

PathLike = Union[str, os.PathLike]

def load_urdf(path: PathLike, base: Optional[str] = None, tip: Optional[str] = None) -> Chain: ...
def load_scenario(path: PathLike) -> Scenario: ...
def solve_scenario(scenario: Union[Scenario, PathLike]) -> Dict[str, Any]: ...

from __future__ import annotations

import os
from typing import Any, Dict, Mapping, Optional, Sequence, Tuple, Union

from ._core import (MAX_DOF as MAX_DOF, MAX_TASK as MAX_TASK, Chain as Chain, Result as Result,
                    Scenario as Scenario, ScenarioError as ScenarioError, SimulationError as SimulationError,
                    Solver as Solver, Status as Status, __version__ as __version__, dh as dh,
                    max_threads as max_threads, robot as robot, robot_names as robot_names, Tool as Tool,
                    IkSolver as IkSolver, IkStatus as IkStatus, ik as ik)

PathLike = Union[str, os.PathLike]

def load_urdf(path: PathLike, base: Optional[str] = None, tip: Optional[str] = None) -> Chain: ...
def load_scenario(path: PathLike) -> Scenario: ...
def solve_scenario(scenario: Union[Scenario, PathLike], strict: bool = False) -> Dict[str, Any]: ...

Grid = Union[str, Sequence[Tuple[int, float, float, int]]]

def simulate(scenario: Union[Scenario, PathLike]) -> Tuple[Any, Dict[str, Any]]: ...
def fault_table(scenario: Union[Scenario, PathLike], up_to: Optional[int] = None,
                strict: bool = False) -> Dict[str, Any]: ...
def optimize(scenario: Union[Scenario, PathLike], objective: str = "worst_final_jump", strategy: str = "optimal",
             up_to: Optional[int] = None) -> Tuple[Dict[str, Any], Any]: ...  # (document, numpy q)
def to_markdown(document: Mapping[str, Any]) -> str: ...
def to_latex(document: Mapping[str, Any]) -> str: ...
def sweep(scenario: Union[Scenario, PathLike], grid: Optional[Grid] = None, samples: Optional[int] = None,
          seed: Optional[int] = None, path: Optional[PathLike] = None, threads: Optional[int] = None,
          per_fault: bool = False, strict: bool = False,
          cartesian_grid: Optional[Union[str, Sequence[Tuple[str, float, float, int]]]] = None,
          max_step: Optional[float] = None) -> Any: ...  # a pandas.DataFrame

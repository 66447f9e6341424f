from __future__ import annotations

import os
from typing import Any, ContextManager, Dict, Mapping, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

from ._core import Chain, Result, Scenario, Solver

Forces = Union[None, npt.ArrayLike, Mapping[str, npt.ArrayLike]]

PALETTE: Tuple[str, ...]
STYLE: Dict[str, Any]

def style() -> ContextManager[None]: ...

Results = Union[Result, Sequence[Result], Mapping[str, Result]]
PathLike = Union[str, os.PathLike]

def task_forces(solver: Solver, result: Results) -> Dict[str, npt.NDArray[np.float64]]: ...
def task_moments(solver: Solver, result: Results) -> Dict[str, npt.NDArray[np.float64]]: ...
def arm(chain: Chain, q: npt.ArrayLike, forces: Forces = None, ax: Optional[Any] = None, *,
        frame: str = "tool", scale: Optional[float] = None, title: Optional[str] = None,
        locked: Union[None, int, Sequence[int]] = None, moments: Forces = None,
        moment_scale: Optional[float] = None) -> Any: ...
def fault_map(df: Any, x: Optional[str] = None, y: Optional[str] = None, value: str = "optimal_worst_final_jump",
              ax: Optional[Any] = None, *, scenario: Union[None, Scenario, PathLike] = None,
              mark: Optional[Sequence[float]] = None, title: Optional[str] = None) -> Any: ...
def fault_ranking(table: Mapping[str, Any], ax: Optional[Any] = None, *, title: Optional[str] = None) -> Any: ...
def path_profile(df: Any, ax: Optional[Any] = None, *, scenario: Union[None, Scenario, PathLike] = None,
                 title: Optional[str] = None) -> Any: ...
def timeline(df: Any, axes: Optional[Any] = None, *, summary: Optional[Dict[str, Any]] = None,
             title: Optional[str] = None, zoom: Any = None) -> npt.NDArray[Any]: ...
def self_motion(document: Mapping[str, Any], ax: Optional[Any] = None, *, title: Optional[str] = None) -> Any: ...

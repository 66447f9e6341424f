from __future__ import annotations

from typing import Any, Dict, Mapping, Optional, Sequence, Union

import numpy as np
import numpy.typing as npt

from ._core import Chain, Result, Solver

Forces = Union[None, npt.ArrayLike, Mapping[str, npt.ArrayLike]]

def task_forces(solver: Solver, result: Result) -> Dict[str, npt.NDArray[np.float64]]: ...
def arm(chain: Chain, q: npt.ArrayLike, forces: Forces = None, ax: Optional[Any] = None, *,
        frame: str = "tool", scale: Optional[float] = None, title: Optional[str] = None) -> Any: ...
def fault_map(df: Any, x: str = "q2", y: str = "q3", value: str = "optimal_worst_final_jump",
              ax: Optional[Any] = None, *, scenario: Optional[Any] = None,
              mark: Optional[Sequence[float]] = None, title: Optional[str] = None) -> Any: ...
def fault_ranking(table: Mapping[str, Any], ax: Optional[Any] = None, *, title: Optional[str] = None) -> Any: ...
def path_profile(df: Any, ax: Optional[Any] = None, *, title: Optional[str] = None) -> Any: ...
def timeline(df: Any, axes: Optional[Any] = None, *, summary: Optional[Dict[str, Any]] = None,
             title: Optional[str] = None, zoom: Any = None) -> npt.NDArray[Any]: ...

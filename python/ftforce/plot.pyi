from __future__ import annotations

from typing import Any, Dict, Mapping, Optional, Sequence, Union

import numpy as np
import numpy.typing as npt

from ._core import Chain, Result, Solver

Forces = Union[None, npt.ArrayLike, Mapping[str, npt.ArrayLike]]

def task_forces(solver: Solver, result: Result) -> Dict[str, npt.NDArray[np.float64]]: ...
def arm(chain: Chain, q: npt.ArrayLike, forces: Forces = None, ax: Optional[Any] = None, *,
        frame: str = "tool", scale: Optional[float] = None, title: Optional[str] = None) -> Any: ...

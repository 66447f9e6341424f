from __future__ import annotations

import os
from typing import Any, Optional, Sequence, Tuple, Union

from ._core import Scenario

PathLike = Union[str, os.PathLike]
Grid = Union[str, Sequence[Tuple[int, float, float, int]]]

MAX_TASKS: int

def sweep(client: Any, scenario: Union[Scenario, PathLike], grid: Optional[Grid] = None,
          samples: Optional[int] = None, seed: Optional[int] = None, path: Optional[PathLike] = None,
          per_fault: bool = False, *, chunk_size: Optional[int] = None, threads: int = 1,
          progress: bool = False) -> Any: ...

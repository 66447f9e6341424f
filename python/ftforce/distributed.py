"""ftforce.distributed: the sweep of ``ftforce.sweep`` on a Dask cluster (``dask.distributed``).

The poses are split by index into chunks; each worker runs the C++ sweep on its chunk (the
same library call as ``ftforce.sweep``, in the worker's process) and returns the chunk's CSV
rows; the client joins them in pose order and reads them once, so the DataFrame equals
``ftforce.sweep``'s row for row, whatever the chunks and the workers.

What travels to the workers is plain text, which pickles: the scenario's text as it was read
(a ``Scenario`` object's own, never the file again; with its name and folder, for messages
and relative URDF paths) and, for ``path``, the path CSV's contents, read by the same C++
reader as every file ftforce reads (the input cap, bytes that are not UTF-8 kept as they are). Each worker needs the ``ftforce`` package importable (the .deb, or ``PYTHONPATH``);
a scenario whose URDF is a relative path needs that file at the same place on every worker
(bundled robot files and inline DH tables need nothing). See docs/python.md.
"""
from __future__ import annotations

import functools
import math
import operator
import os

from . import Scenario, _core, _frame, _pose_spec, _read_path, _threads, _warn, load_scenario

__all__ = ["sweep", "MAX_TASKS"]

# The most tasks one sweep submits: each is a future and a key on the scheduler, so 10^8 of
# them (a 10^12-pose grid in chunks of 10^4) would exhaust the client's memory before any ran.
MAX_TASKS = 100_000


@functools.lru_cache(maxsize=8)
def _scenario(text: bytes, source: str, base_dir: str):
    """The worker's parsed scenario, kept for the chunks that follow (parsing is per process)."""
    return _core.load_scenario_text(text, source, base_dir)


def _run_chunk(text: bytes, source: str, base_dir: str, spec: dict, per_fault: bool, begin: int, end: int,
               threads: int) -> str:
    """Runs on a worker: poses [begin, end) as the CLI's CSV text (header and rows)."""
    scenario = _scenario(text, source, base_dir)
    return _core._sweep_text(scenario, per_fault=per_fault, begin=begin, end=end, threads=threads, **spec)


def _chunk_rows(text: str) -> str:
    """The rows of a chunk's CSV text, without its header line."""
    return text[text.index("\n") + 1:]


def sweep(client, scenario, grid=None, samples=None, seed=None, path=None, per_fault=False, *,
          chunk_size=None, threads=1, progress=False):
    """``ftforce.sweep`` on the workers of a ``dask.distributed.Client``; the same DataFrame.

    ``scenario``, ``grid``, ``samples``, ``seed``, ``path`` and ``per_fault`` are those of
    ``ftforce.sweep`` (and are checked here, on the client, with the same ``ValueError``
    messages, before any task is submitted). ``chunk_size``: poses per task (default: the
    poses split into about four tasks per worker thread, at most 10 000 poses each);
    ``chunk_size`` is a whole number (numpy integers too), and the poses may make at most
    ``MAX_TASKS`` (100 000) tasks: a larger sweep is a ``ValueError`` before anything is
    submitted. ``threads``: C++ threads per task (default 1: Dask's worker threads are the
    parallelism; at most ``ftforce.max_threads()``). A closed ``client`` is a ``ValueError``.
    ``progress=True`` shows ``dask.distributed.progress`` while the tasks run (a bar in a
    terminal, a widget in a notebook). The tasks are cancelled when this call is interrupted
    or a task fails.

    >>> from dask.distributed import Client, LocalCluster
    >>> client = Client(LocalCluster(n_workers=2, threads_per_worker=1))
    >>> df = ftforce.distributed.sweep(client, "examples/scenarios/paper_case2.yaml",
    ...                                samples=10000, seed=1, chunk_size=500)
    """
    from dask.distributed import progress as show_progress

    if not isinstance(scenario, Scenario):
        scenario = load_scenario(os.fspath(scenario))  # the client's check: a bad file fails here, once
    # The text this Scenario was parsed from (a file edited since is not read again).
    text, source = scenario._text, scenario.source
    base_dir = os.path.abspath(scenario._base_dir)
    spec = _pose_spec(grid, samples, seed, path)
    if spec["path"]:
        spec["path_text"] = _read_path(spec["path"])  # None: the plan below says why, as the CLI
    workers = _threads(threads)
    plan = _core._sweep_plan(scenario, per_fault=per_fault, **spec)
    _warn(plan)
    total = plan["size"]
    if chunk_size is not None:
        if isinstance(chunk_size, bool) or not hasattr(chunk_size, "__index__") or operator.index(chunk_size) < 1:
            raise ValueError(f"chunk_size: expected None or a whole number >= 1, got {chunk_size!r}")
        chunk_size = operator.index(chunk_size)  # numpy integers too
    if getattr(client, "status", "running") in ("closing", "closed"):
        raise ValueError(f"client: the Dask client is {client.status}; give one that is connected")
    if chunk_size is None:
        slots = max(1, sum(client.nthreads().values()))
        chunk_size = min(10000, max(1, math.ceil(total / (4 * slots))))
    tasks = math.ceil(total / chunk_size)
    if tasks > MAX_TASKS:
        raise ValueError(f"the sweep has {total} poses: {tasks} tasks of {chunk_size} poses, more than "
                         f"{MAX_TASKS} (give a larger chunk_size, or fewer poses)")

    bounds = [(b, min(total, b + chunk_size)) for b in range(0, total, chunk_size)]
    futures = [client.submit(_run_chunk, text, source, base_dir, spec, per_fault, b, e, workers,
                             key=f"ftforce-sweep-{_token(text, spec, per_fault)}-{b}-{e}", pure=False)
               for b, e in bounds]
    try:
        if progress:
            show_progress(futures)
        texts = client.gather(futures)
    except BaseException:
        client.cancel(futures)
        raise
    joined = texts[0] + "".join(_chunk_rows(t) for t in texts[1:])
    return _frame(joined, plan)


def _token(text: bytes, spec: dict, per_fault: bool) -> str:
    """A short name for the sweep's tasks on the dashboard (not a cache key: pure=False)."""
    import hashlib

    digest = hashlib.sha1(repr((text, sorted(spec.items()), per_fault)).encode()).hexdigest()
    return digest[:10]

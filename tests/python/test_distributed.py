"""ftforce.distributed.sweep on a LocalCluster of 2 worker processes equals ftforce.sweep row
for row (grid, seeded samples, a path, per fault set), for chunk sizes that do and do not
divide the poses; bad options fail on the client with the CLI's message, before any task.
The cluster's files (worker spaces) stay in pytest's tmp folder."""
import os

import pytest

import ftforce
import ftforce.distributed
from conftest import SCENARIOS

CASE2 = SCENARIOS / "paper_case2.yaml"


@pytest.fixture(scope="module")
def client(tmp_path_factory):
    distributed = pytest.importorskip("dask.distributed")
    space = tmp_path_factory.mktemp("dask")
    # The worker processes (spawned: a fresh interpreter each) find ftforce through the
    # PYTHONPATH they inherit; ctest sets it, and here it names this ftforce's folder first
    # for a run without it. Restored afterwards.
    before = os.environ.get("PYTHONPATH")
    package_root = os.path.dirname(os.path.dirname(os.path.abspath(ftforce.__file__)))
    os.environ["PYTHONPATH"] = os.pathsep.join(p for p in (package_root, before) if p)
    try:
        cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                           dashboard_address=None, local_directory=str(space))
        client = distributed.Client(cluster)
        yield client
        client.close()
        cluster.close()
    finally:
        if before is None:
            del os.environ["PYTHONPATH"]
        else:
            os.environ["PYTHONPATH"] = before


@pytest.fixture(scope="module")
def case(tmp_path_factory):
    path = tmp_path_factory.mktemp("case") / "case.yaml"
    path.write_text(CASE2.read_text().replace("faults:\n  - [2]\n", "faults: {up_to: 2}\n"))
    return path


def test_workers_are_two_processes_that_import_ftforce(client):
    pids = client.run(os.getpid)
    assert len(pids) == 2 and os.getpid() not in pids.values()
    versions = client.run(lambda: __import__("ftforce").__version__)
    assert set(versions.values()) == {ftforce.__version__}


@pytest.mark.parametrize("kwargs, chunk_size", [
    (dict(grid="2:40:80:7,3:-10:30:5"), 4),      # 35 poses: 9 chunks, the last short
    (dict(samples=300, seed=5), 100),
    (dict(samples=301, seed=5), None),           # default chunks
    (dict(grid="1:0:30:5", per_fault=True), 2),
])
def test_distributed_equals_local(client, case, kwargs, chunk_size):
    local = ftforce.sweep(case, **kwargs)
    remote = ftforce.distributed.sweep(client, case, chunk_size=chunk_size, **kwargs)
    assert list(remote.columns) == list(local.columns)
    assert remote.dtypes.tolist() == local.dtypes.tolist()
    assert remote.equals(local)
    poses = remote["pose"].drop_duplicates().tolist()
    assert poses == list(range(len(poses)))  # in pose order, each once


def test_distributed_path_is_shipped_as_text(client, case, tmp_path):
    path = tmp_path / "path.csv"
    path.write_text("t,q1,q2,q3,q4,q5,q6\n" + "".join(f"{k / 10},25,{50 + k},10,0,0,0\n" for k in range(12)))
    local = ftforce.sweep(case, path=path)
    remote = ftforce.distributed.sweep(client, ftforce.load_scenario(case), path=path, chunk_size=5, progress=True)
    assert remote.equals(local)
    assert list(remote["t"]) == [k / 10 for k in range(12)]


def test_distributed_errors_before_any_task(client, case, tmp_path):
    with pytest.raises(ValueError, match="is not J:FROM:TO:COUNT"):
        ftforce.distributed.sweep(client, case, grid="2:0:1")
    with pytest.raises(ValueError, match="cannot read the file"):
        ftforce.distributed.sweep(client, case, path=tmp_path / "missing.csv")
    with pytest.raises(ValueError, match="chunk_size"):
        ftforce.distributed.sweep(client, case, samples=3, chunk_size=0)
    with pytest.raises(FileNotFoundError):
        ftforce.distributed.sweep(client, tmp_path / "missing.yaml", samples=3)


# ---- issue 26, row 11 and row 17's Dask parts ---------------------------------------------------

def test_distributed_sends_the_scenario_it_was_given_not_the_file(client, tmp_path):
    path = tmp_path / "edited.yaml"
    # A byte that is not UTF-8 (in a comment): the CLI and the local sweep accept it.
    path.write_bytes(CASE2.read_bytes() + b"# caf\xe9\n")
    scenario = ftforce.load_scenario(path)
    local = ftforce.sweep(scenario, grid="2:40:80:9")
    path.write_text(CASE2.read_text().replace("force: [45, 70, 5]", "force: [1, 2, 3]"))  # edited since
    remote = ftforce.distributed.sweep(client, scenario, grid="2:40:80:9", chunk_size=4)
    assert remote.equals(local)  # (the workers re-read the edited file: every row failed)
    assert not remote.equals(ftforce.sweep(path, grid="2:40:80:9"))


def test_distributed_takes_numpy_integers_and_refuses_what_cannot_run(client, case):
    import numpy as np

    local = ftforce.sweep(case, samples=30, seed=2)
    assert ftforce.distributed.sweep(client, case, samples=30, seed=2, chunk_size=np.int64(7)).equals(local)
    # "chunk_size: expected None or a number >= 1, got 100" for np.int64(100).
    with pytest.raises(ValueError, match="chunk_size: expected None or a whole number >= 1, got 2.5"):
        ftforce.distributed.sweep(client, case, samples=3, chunk_size=2.5)
    # A 10^6 x 10^6 grid built 10^8 chunk bounds on the client (5.3 GB, then MemoryError).
    import time

    start = time.monotonic()
    with pytest.raises(ValueError, match=r"the sweep has 1000000000000 poses: 100000000 tasks of 10000 poses, "
                                         r"more than 100000 \(give a larger chunk_size"):
        ftforce.distributed.sweep(client, case, grid="2:0:1:1000000,3:0:1:1000000")
    assert time.monotonic() - start < 10


def test_distributed_reads_the_path_through_the_input_cap(client, case, tmp_path, monkeypatch):
    path = tmp_path / "big.csv"
    path.write_text("q1,q2,q3,q4,q5,q6\n" + "25,60,10,0,0,0\n" * 1000)
    monkeypatch.setenv("FTFORCE_MAX_INPUT_BYTES", "4096")
    with pytest.raises(ValueError, match="is larger than the input limit of 4 KiB"):
        ftforce.distributed.sweep(client, case, path=path)


def test_distributed_with_a_closed_client_is_a_value_error(case):
    distributed = pytest.importorskip("dask.distributed")
    cluster = distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=False, dashboard_address=":0")
    closed = distributed.Client(cluster)
    closed.close()
    cluster.close()
    # It raised AttributeError ... 'ncores'.
    with pytest.raises(ValueError, match="client: the Dask client is closed"):
        ftforce.distributed.sweep(closed, case, samples=3)

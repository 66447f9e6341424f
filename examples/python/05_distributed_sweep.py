"""examples/python/05_distributed_sweep.py: a sweep on a Dask cluster (ftforce.distributed).

20 000 seeded random poses of the PUMA 560 in the paper's Case II task, every single fault
of the arm joints, split into chunks that Dask workers solve with the C++ sweep; the result
is the DataFrame `ftforce.sweep` gives, row for row (checked here on the first 2 000 poses).

    PYTHONPATH=build/python /usr/bin/python3 examples/python/05_distributed_sweep.py [FOLDER [tcp://HOST:8786]]

Without an address it starts a LocalCluster of 2 worker processes on this machine; with one,
it connects to that scheduler (`dask scheduler` on one machine, `dask worker tcp://HOST:8786`
on each machine with ftforce installed; docs/python.md). Writes sweep_profile.png (the worst
final jump of each strategy over the first 200 poses) into FOLDER (default: the current folder).
"""
import sys
import tempfile
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # files only, no display needed

import matplotlib.pyplot as plt  # noqa: E402
from dask.distributed import Client, LocalCluster  # noqa: E402

import ftforce  # noqa: E402
import ftforce.distributed  # noqa: E402
import ftforce.plot  # noqa: E402


def main():
    folder = Path(sys.argv[1]) if len(sys.argv) > 1 else Path.cwd()
    folder.mkdir(parents=True, exist_ok=True)
    address = sys.argv[2] if len(sys.argv) > 2 else None
    case2 = Path(__file__).resolve().parents[1] / "scenarios" / "paper_case2.yaml"
    with tempfile.TemporaryDirectory() as scratch:
        scenario = Path(scratch) / "case2_single_faults.yaml"
        scenario.write_text(case2.read_text().replace("faults:\n  - [2]\n", "faults: all\n"))
        if address is None:
            cluster = LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                   dashboard_address=None, local_directory=scratch)
            client = Client(cluster)
        else:
            cluster, client = None, Client(address)
        try:
            df = ftforce.distributed.sweep(client, scenario, samples=20000, seed=1, chunk_size=2000)
        finally:
            client.close()
            if cluster is not None:
                cluster.close()
        local = ftforce.sweep(scenario, samples=2000, seed=1)
    same = df.head(2000).equals(local)
    ax = ftforce.plot.path_profile(df.head(200), title="20 000 random poses on Dask: the first 200")
    out = folder / "sweep_profile.png"
    ax.figure.savefig(out, dpi=80, bbox_inches="tight")
    plt.close(ax.figure)
    print(f"wrote {out}: {len(df)} poses; {(df['status'] == 'ok').sum()} answered; "
          f"optimal recovers every single fault at {(df['optimal_recoverable'] == 3).sum()} poses; "
          f"the first 2000 rows equal ftforce.sweep: {same}")
    return 0 if same else 1


if __name__ == "__main__":  # the worker processes import this file: no work at import
    sys.exit(main())

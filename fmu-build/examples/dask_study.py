"""`fmu-build study` beyond one machine: its plan of independent jobs run on a
dask.distributed cluster, then merged into the study.json a local run gives, byte for byte.

    fmu-build study --plan DIR                # what this script does first
    fmu-build study --job BATCH --results DIR/results   # what each task runs, on a worker
    fmu-build study --merge DIR --out OUT     # what this script does last

Each job is one dask task whose dependencies are the jobs it needs (a search's result that
another search starts from, the replicates a Table 2 run picks its designs from), so the
scheduler runs every job as soon as its needs are done, on any worker. The workers call the same `fmu-build`
binary on the same dist/ and write into the same work folder: on a cluster that means a
shared filesystem (as for dask_tuning.py); on one machine, loopback:

    .venv/bin/dask scheduler --host 127.0.0.1 --port 8786 &
    .venv/bin/dask worker tcp://127.0.0.1:8786 --nworkers 2 --nthreads 1 &
    .venv/bin/python fmu-build/examples/dask_study.py --scheduler tcp://127.0.0.1:8786 --quick

Without --scheduler it starts a LocalCluster of two worker processes.
"""

import argparse
import json
import pathlib
import subprocess
import sys
import time

ROOT = pathlib.Path(__file__).resolve().parents[2]


def run_job(fmu_build, dist, work, job, quick, *_needs):
    """One job on a worker: a batch file of that job alone, `fmu-build study --job`. The needs'
    results are already in work/results (dask ran their tasks first); returns the key and the
    worker's address."""
    from dask.distributed import get_worker

    batches = pathlib.Path(work) / "batches"
    batches.mkdir(parents=True, exist_ok=True)
    batch = batches / (job["key"].replace("/", ".") + ".json")
    batch.write_text(json.dumps({"quick": quick, "jobs": [job]}))
    r = subprocess.run([fmu_build, "study", "--job", str(batch), "--results", str(pathlib.Path(work) / "results"),
                        "--dist", str(dist)], capture_output=True, text=True)
    if r.returncode != 0:
        raise RuntimeError(f"job {job['key']}: {r.stderr.strip()[-2000:]}")
    return job["key"], get_worker().address


def study(client, fmu_build, dist, work, out, quick, progress=sys.stderr):
    """Plans, runs every job on `client`'s cluster, merges; returns the merge's stdout."""
    from dask.distributed import as_completed

    # The scheduler and the workers import this file to run run_job (as dask_tuning.py does).
    client.upload_file(__file__)
    work, out = pathlib.Path(work), pathlib.Path(out)
    plan_cmd = [fmu_build, "study", "--plan", str(work)] + (["--quick"] if quick else [])
    subprocess.run(plan_cmd, check=True, capture_output=True, text=True)
    plan = json.loads((work / "plan.json").read_text())
    futures = {}
    started = time.monotonic()
    # A job that others wait for goes first (the LQI replicates the LQI-AW and LQ-RVI searches start from).
    needed = {n for job in plan["jobs"] for n in job["needs"]}
    for job in plan["jobs"]:  # the plan lists every job after the jobs it needs
        needs = [futures[n] for n in job["needs"]]
        futures[job["key"]] = client.submit(run_job, fmu_build, str(dist), str(work), job, plan["quick"], *needs,
                                            key="study-" + job["key"].replace("/", "-"), pure=False,
                                            priority=1 if job["key"] in needed else 0)
    for done, f in enumerate(as_completed(list(futures.values())), start=1):
        key, worker = f.result()
        print(f"[{done}/{len(futures)}] {key} on {worker} ({time.monotonic() - started:.0f} s)", file=progress,
              flush=True)
    merged = subprocess.run([fmu_build, "study", "--merge", str(work), "--out", str(out), "--dist", str(dist)],
                            check=True, capture_output=True, text=True)
    return merged.stdout


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scheduler", help="a running scheduler's address (default: a LocalCluster of 2 workers)")
    ap.add_argument("--fmu-build", default=str(ROOT / "target" / "release" / "fmu-build"))
    ap.add_argument("--dist", default=str(ROOT / "dist"))
    ap.add_argument("--work", default=str(ROOT / "out" / "study-cluster"), help="the plan and the results")
    ap.add_argument("--out", default=str(ROOT / "out" / "study"))
    ap.add_argument("--quick", action="store_true", help="the small variant (a quick run gives no verdict)")
    a = ap.parse_args()
    from dask.distributed import Client, LocalCluster

    started = time.monotonic()
    if a.scheduler:
        with Client(a.scheduler) as client:
            print(study(client, a.fmu_build, a.dist, a.work, a.out, a.quick).splitlines()[-1])
    else:
        with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster, \
                Client(cluster) as client:
            print(study(client, a.fmu_build, a.dist, a.work, a.out, a.quick).splitlines()[-1])
    print(f"the study took {time.monotonic() - started:.1f} s on the cluster")


if __name__ == "__main__":
    main()

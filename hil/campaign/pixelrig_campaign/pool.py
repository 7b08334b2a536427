"""Many runs of one scenario: seeds seed, seed+1, ... on a pool of workers, aggregated per
criterion: pass count, and the mean and 95 % confidence interval (Student's t) of what it
measured. Each worker has its slot: its own CAN interface vcan<slot>, ROS master port
11311 + 10 slot and DDS domain 60 + slot, so that runs never see each other.

Engines:
- local: a process pool on this machine (concurrent.futures), slot = the pool's free slot;
- dask:  Dask's distributed scheduler. Without --scheduler a LocalCluster on 127.0.0.1 (one
  single-threaded worker process per slot, no dashboard); with --scheduler ADDRESS the runs
  go to that cluster, whose workers must be named 0, 1, ... per node (`dask worker ADDRESS
  --name 0 --nthreads 1`): a worker's name is its slot. Each node needs the repository,
  its build and vcan (run the workers under bus/vcan-run)."""
import json
import math
import os
import subprocess
import sys
from concurrent.futures import ProcessPoolExecutor, as_completed
from pathlib import Path

# Two-sided 95 % Student t quantiles by degrees of freedom (1..30); 1.96 beyond.
T95 = [12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228, 2.201, 2.179, 2.160, 2.145,
       2.131, 2.120, 2.110, 2.101, 2.093, 2.086, 2.080, 2.074, 2.069, 2.064, 2.060, 2.056, 2.052, 2.048,
       2.045, 2.042]


def interval95(values):
    """(mean, half width of the 95 % interval); half width nan for fewer than two values."""
    v = [x for x in values if x is not None and math.isfinite(x)]
    if not v:
        return math.nan, math.nan
    m = sum(v) / len(v)
    if len(v) < 2:
        return m, math.nan
    s = math.sqrt(sum((x - m) ** 2 for x in v) / (len(v) - 1))
    t = T95[len(v) - 2] if len(v) - 1 <= len(T95) else 1.96
    return m, t * s / math.sqrt(len(v))


def ensure_interface(name):
    """vcan-run brings up vcan0 and vcan1; a pool of more workers adds its own (root)."""
    if Path(f"/sys/class/net/{name}").exists():
        return False
    subprocess.run(["ip", "link", "add", "dev", name, "type", "vcan"], check=True)
    subprocess.run(["ip", "link", "set", "up", name], check=True)
    return True


def _worker(args):
    scenario_name, out, short, duration_s, seed, slot, clock = args
    from .run import run_one
    doc = run_one(scenario_name, out, short=short, seed=seed, duration_s=duration_s, interface=f"vcan{slot}",
                  ros_port=11311 + 10 * slot, dds_domain=60 + slot, clock=clock, progress=False)
    return seed, doc


def _dask_worker(args):
    """On a Dask worker: its name is its slot."""
    from distributed import get_worker
    name = get_worker().name
    slot = int(name) if str(name).isdigit() else 0
    scenario_name, out, short, duration_s, seed, clock = args
    ensure_interface(f"vcan{slot}")
    return _worker((scenario_name, out, short, duration_s, seed, slot, clock))


def run_many_dask(scenario_name, out, seeds, workers, short, duration_s, clock, scheduler=None):
    from distributed import Client, LocalCluster, as_completed as dask_completed
    cluster = None
    if scheduler:
        client = Client(scheduler)
    else:
        cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, host="127.0.0.1",
                               dashboard_address=None, worker_dashboard_address=None)
        client = Client(cluster)
    docs = {}
    try:
        futures = [client.submit(_dask_worker, (scenario_name, out / f"seed-{s}", short, duration_s, s, clock),
                                 key=f"{scenario_name}-seed-{s}", pure=False) for s in seeds]
        for f in dask_completed(futures):
            seed, doc = f.result()
            docs[seed] = doc
            print(f"campaign: run {len(docs)} of {len(seeds)} (seed {seed}, dask): "
                  f"{'PASSED' if doc['passed'] else 'FAILED'} in {doc.get('wall_s', 0):.0f} s", file=sys.stderr, flush=True)
    finally:
        client.close()
        if cluster:
            cluster.close()
    return docs


def run_many(scenario_name, out, runs, workers=0, short=False, duration_s=None, base_seed=1, clock="stepped",
             engine="local", scheduler=None):
    out = Path(out).resolve()
    out.mkdir(parents=True, exist_ok=True)
    workers = min(runs, workers or os.cpu_count() or 1)
    seeds = [base_seed + i for i in range(runs)]
    if engine == "dask":
        docs = run_many_dask(scenario_name, out, seeds, workers, short, duration_s, clock, scheduler)
        return aggregate(out, scenario_name, [docs[s] for s in seeds])
    added = [f"vcan{i}" for i in range(workers) if ensure_interface(f"vcan{i}")]
    docs = {}
    try:
        # Slot i of the pool is worker i's interface; a run takes a free slot.
        with ProcessPoolExecutor(max_workers=workers) as pool:
            pending = {}
            free = list(range(workers))
            queue = list(seeds)

            def submit():
                while free and queue:
                    slot, seed = free.pop(0), queue.pop(0)
                    f = pool.submit(_worker, (scenario_name, out / f"seed-{seed}", short, duration_s, seed, slot, clock))
                    pending[f] = slot

            submit()
            while pending:
                for f in as_completed(list(pending)):
                    slot = pending.pop(f)
                    seed, doc = f.result()
                    docs[seed] = doc
                    print(f"campaign: run {len(docs)} of {runs} (seed {seed}): "
                          f"{'PASSED' if doc['passed'] else 'FAILED'} in {doc.get('wall_s', 0):.0f} s", file=sys.stderr,
                          flush=True)
                    free.append(slot)
                    submit()
                    break
    finally:
        for name in added:
            subprocess.run(["ip", "link", "del", name], check=False)
    return aggregate(out, scenario_name, [docs[s] for s in seeds])


def aggregate(out, scenario_name, docs):
    names = [v["name"] for v in docs[0].get("criteria", [])] if docs else []
    rows = []
    for n in names:
        vs = [next((v for v in d.get("criteria", []) if v["name"] == n), None) for d in docs]
        measured = [v["measured"] for v in vs if v is not None]
        mean, half = interval95(measured)
        rows.append({"name": n, "passed_runs": sum(1 for v in vs if v and v["passed"]), "runs": len(docs),
                     "mean": mean, "ci95_half_width": half, "unit": next((v["unit"] for v in vs if v), ""),
                     "expected": next((v["expected"] for v in vs if v), "")})
    doc = {"scenario": scenario_name, "runs": len(docs), "seeds": [d["seed"] for d in docs],
           "passed": all(d["passed"] for d in docs), "criteria": rows,
           "run_folders": [d["run_folder"] for d in docs]}
    (out / "campaign.json").write_text(json.dumps(doc, indent=2, default=lambda x: None) + "\n")
    lines = "".join(f"<tr><td>{r['name']}</td><td>{r['passed_runs']}/{r['runs']}</td><td>{r['mean']:.4g} {r['unit']}</td>"
                    f"<td>+- {r['ci95_half_width']:.3g}</td><td>{r['expected']}</td></tr>" for r in rows)
    links = "".join(f"<li><a href='{Path(f).name}/report.html'>{Path(f).name}</a></li>" for f in doc["run_folders"])
    (out / "campaign.html").write_text(
        f"<!doctype html><html><head><meta charset='utf-8'><title>{scenario_name}: {len(docs)} runs</title></head>"
        f"<body style='font-family:sans-serif'><h1>{scenario_name}: {len(docs)} runs, "
        f"{'PASSED' if doc['passed'] else 'FAILED'}</h1><table border=1 cellpadding=4><tr><th>criterion</th>"
        f"<th>passed</th><th>mean</th><th>95 % interval</th><th>expected (per run)</th></tr>{lines}</table>"
        f"<h2>Runs</h2><ul>{links}</ul></body></html>")
    for r in rows:
        print(f"  {r['name']}: {r['passed_runs']}/{r['runs']} passed; mean {r['mean']:.4g} {r['unit']} "
              f"+- {r['ci95_half_width']:.3g} (95 %)")
    return doc

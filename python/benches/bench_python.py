"""Timing figures of the Python package (BENCHMARKS.md, issue 11).

    python python/benches/bench_python.py

1. stiction.run() of the default case (grid output and profiles handed
   over as numpy arrays), best and median of 200 calls, beside the
   simulation time it reports (wall_time_s); compare with
   `cargo bench --bench run -- default_run_with_outputs` (the same run in
   Rust, outputs kept in memory).
2. Throughput of two Python threads running cases against one thread
   running the same number (GIL released), three repetitions.
3. A Monte Carlo study on a Dask LocalCluster of two worker processes
   (one thread each) against the same study run here on two threads, and
   whether their rows are equal (all but wall_time_s); skipped without
   dask.distributed.
"""

import statistics
import threading
import time

import stiction


def timed_runs(n: int = 200) -> None:
    stiction.run()  # warm up
    calls, sims = [], []
    for _ in range(n):
        t = time.perf_counter()
        r = stiction.run()
        calls.append(time.perf_counter() - t)
        sims.append(r.summary["wall_time_s"])
    print(
        f"stiction.run(): best {1e3 * min(calls):.3f} ms, median {1e3 * statistics.median(calls):.3f} ms; "
        f"its simulation (wall_time_s): best {1e3 * min(sims):.3f} ms, median {1e3 * statistics.median(sims):.3f} ms; "
        f"rows {len(r.timeseries['t_s'])}"
    )


def throughput(per_thread: int = 150) -> None:
    def work(n: int) -> None:
        for _ in range(n):
            stiction.run()

    for _ in range(3):
        t = time.perf_counter()
        work(2 * per_thread)
        one = time.perf_counter() - t
        threads = [threading.Thread(target=work, args=(per_thread,)) for _ in range(2)]
        t = time.perf_counter()
        for th in threads:
            th.start()
        for th in threads:
            th.join()
        two = time.perf_counter() - t
        print(f"{2 * per_thread} runs: one thread {one:.3f} s, two threads {two:.3f} s: {one / two:.2f}x")


def dask_study(samples: int = 2000) -> None:
    try:
        from distributed import Client, LocalCluster
    except ImportError:
        print("dask study: skipped (pip install distributed)")
        return
    dist = {"film.viscosity_cst": "uniform:100:1000", "film.initial_thickness_m": "lognormal:25.4e-6:0.3"}
    t = time.perf_counter()
    local = stiction.montecarlo(dist, samples=samples, seed=1, threads=2)
    here = time.perf_counter() - t
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        with Client(cluster) as client:
            t = time.perf_counter()
            rows = stiction.montecarlo(dist, samples=samples, seed=1, executor=client)
            there = time.perf_counter() - t

    def strip(rs: list) -> list:
        return [{k: v for k, v in r.items() if k != "wall_time_s"} for r in rs]

    print(
        f"montecarlo, {samples} samples: here on 2 threads {here:.3f} s, on 2 Dask workers {there:.3f} s "
        f"({there / here:.2f}x), {len(rows)} rows, equal: {strip(rows) == strip(local)}"
    )


if __name__ == "__main__":
    timed_runs()
    throughput()
    dask_study()

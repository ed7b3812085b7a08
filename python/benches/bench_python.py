"""Timing figures of the Python package (BENCHMARKS.md, issue 11).

    python python/benches/bench_python.py

1. stiction.run() of the default case (grid output and profiles handed
   over as numpy arrays), best and median of 200 calls, beside the
   simulation time it reports (wall_time_s); compare with
   `cargo bench --bench run -- default_run_with_outputs` (the same run in
   Rust, outputs kept in memory).
2. Throughput of two Python threads running cases against one thread
   running the same number (GIL released), three repetitions.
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


if __name__ == "__main__":
    timed_runs()
    throughput()

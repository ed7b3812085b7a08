"""Studies split into shards on an executor: the rows of a local run."""

from __future__ import annotations

from concurrent.futures import ThreadPoolExecutor
from typing import Any, Dict, List

import pytest

import stiction

VARY = {"film.viscosity_cst": [100, 400, 1000], "valve.land_ratio": [1.1, 1.3]}
DIST = {"film.viscosity_cst": "uniform:100:1000", "film.initial_thickness_m": "lognormal:25.4e-6:0.3"}


def without_wall_time(rows: List[Dict[str, Any]]) -> List[Dict[str, Any]]:
    assert rows and all(r["wall_time_s"] > 0 for r in rows)
    return [{k: v for k, v in r.items() if k != "wall_time_s"} for r in rows]


class Recording:
    """An executor that runs each task at once and records it."""

    def __init__(self) -> None:
        self.shards: List[Any] = []

    def submit(self, fn: Any, *args: Any) -> Any:
        self.shards.append(args[-1])
        result = fn(*args)

        class Done:
            def result(self) -> Any:
                return result

        return Done()


def test_a_sharded_study_has_the_rows_of_a_local_one() -> None:
    local = stiction.sweep(VARY, threads=2)
    rec = Recording()
    # Five shards of six cases: shard 0 gets cases 0 and 5, the others one
    # each, so the merge has to put them back in order.
    sharded = stiction.sweep(VARY, executor=rec, shards=5)
    assert rec.shards == [(k, 5) for k in range(5)]
    assert [r["case"] for r in sharded] == list(range(6))
    assert without_wall_time(sharded) == without_wall_time(local)
    with ThreadPoolExecutor(max_workers=2) as pool:
        mc = stiction.montecarlo(DIST, samples=7, seed=3, executor=pool)
    assert without_wall_time(mc) == without_wall_time(stiction.montecarlo(DIST, samples=7, seed=3))


def test_bad_executors_and_cases_are_refused_before_a_task_is_sent() -> None:
    rec = Recording()
    with pytest.raises(ValueError, match="unknown key film.nope"):
        stiction.sweep({"film.nope": [1, 2]}, executor=rec)
    with pytest.raises(ValueError, match="the distribution draws values in"):
        stiction.montecarlo({"film.viscosity_cst": "normal:400:100"}, samples=3, executor=rec)
    assert rec.shards == []
    with pytest.raises(TypeError, match="executor must have a submit"):
        stiction.sweep(VARY, executor=object())  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="shards must be a whole number >= 1, got 0"):
        stiction.sweep(VARY, executor=rec, shards=0)
    with pytest.raises(ValueError, match="give executor= too"):
        stiction.sweep(VARY, shards=2)
    # More shards than cases: one task per case.
    stiction.sweep({"film.viscosity_cst": [100, 400]}, executor=rec, shards=8)
    assert rec.shards == [(0, 2), (1, 2)]


def test_a_dask_cluster_of_two_worker_processes_runs_the_study() -> None:
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
    ) as cluster, distributed.Client(cluster) as client:
        sweep = stiction.sweep(VARY, executor=client)
        mc = stiction.montecarlo(DIST, samples=9, seed=5, executor=client, shards=3)
        # The tasks ran in the worker processes, not here.
        pids = client.run(lambda: __import__("os").getpid())
    assert len(set(pids.values())) == 2
    assert without_wall_time(sweep) == without_wall_time(stiction.sweep(VARY, threads=2))
    assert without_wall_time(mc) == without_wall_time(stiction.montecarlo(DIST, samples=9, seed=5))

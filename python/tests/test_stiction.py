"""The Python package against the command line it shares its code with."""

from __future__ import annotations

import csv
import json
import os
import subprocess
import sys
import threading
import time
from pathlib import Path
from typing import Callable

import numpy as np
import pytest

import stiction

ROOT = Path(__file__).resolve().parents[2]

TIMESERIES_COLUMNS = [
    "t_s", "crank_deg", "lift_m", "velocity_m_s", "film_gap_m", "p_cyl_pa", "m_cyl_kg",
    "f_gas_n", "f_surface_n", "f_viscous_n", "f_spring_n", "mdot_kg_s", "film_intact",
    "cavity_fraction", "tilt_x_rad", "tilt_y_rad", "contact_force_n", "t_cyl_k",
]
PROFILE_COLUMNS = ["crank_deg", "r_m", "xi", "p_pa", "theta_f", "phi_rad"]


@pytest.fixture(scope="session")
def cli() -> str:
    """The command-line program of the same repository (built if missing)."""
    exe = os.environ.get("STICTION_BIN", str(ROOT / "target" / "release" / "stiction"))
    if not Path(exe).exists():
        subprocess.run(["cargo", "build", "--release", "--quiet"], cwd=ROOT, check=True)
    return exe


def read_table(path: Path) -> list[list[str]]:
    with open(path, newline="") as f:
        return list(csv.reader(f))


def test_default_run_equals_the_cli_to_the_last_digit(cli: str, tmp_path: Path) -> None:
    subprocess.run([cli, "run", "--out", str(tmp_path)], check=True, capture_output=True)
    expected = json.loads((tmp_path / "summary.json").read_text())
    r = stiction.run()
    assert set(r.summary) == set(expected)
    for key, value in expected.items():
        if key != "wall_time_s":
            assert r.summary[key] == value, key
    assert r.summary["error"] is None
    # The time series: the CSV's columns and rows; the values are the CSV's
    # but for crank_deg, which the CSV rounds to 1e-6 deg.
    rows = read_table(tmp_path / "timeseries.csv")
    assert list(r.timeseries) == rows[0] == TIMESERIES_COLUMNS
    data = np.array([[float(x) for x in row] for row in rows[1:]])
    for i, name in enumerate(rows[0]):
        a = r.timeseries[name]
        assert isinstance(a, np.ndarray) and a.shape == (len(rows) - 1,), name
        tol = 5e-7 if name == "crank_deg" else 0.0
        assert np.max(np.abs(a.astype(float) - data[:, i])) <= tol, name
    assert r.timeseries["film_intact"].dtype == np.bool_
    prof = read_table(tmp_path / "profiles.csv")
    assert list(r.profiles) == prof[0] == PROFILE_COLUMNS
    assert all(a.shape == (len(prof) - 1,) for a in r.profiles.values())
    assert np.array_equal(r.profiles["p_pa"], [float(x[3]) for x in prof[1:]])


def test_a_tilted_2d_run_equals_the_cli(cli: str, tmp_path: Path) -> None:
    sets = {"film.model": "fem2d", "film.initial_tilt_rad": 1e-4}
    args = [cli, "run", "--out", str(tmp_path)]
    for k, v in sets.items():
        args += ["--set", f"{k}={v}"]
    subprocess.run(args, check=True, capture_output=True)
    expected = json.loads((tmp_path / "summary.json").read_text())
    r = stiction.run(set=sets)
    assert r.summary["film_model"] == "fem2d"
    assert r.summary["tilt_at_rupture_rad"] == expected["tilt_at_rupture_rad"] > 1e-3
    rows = read_table(tmp_path / "timeseries.csv")
    tilt = np.array([float(row[rows[0].index("tilt_x_rad")]) for row in rows[1:]])
    assert np.array_equal(r.timeseries["tilt_x_rad"], tilt)
    # The 2-D profiles hold every node of the 16 x 64 mesh, with its angle.
    n = 17 * 64 * len(set(r.profiles["crank_deg"]))
    assert r.profiles["phi_rad"].shape == (n,) and r.profiles["phi_rad"].max() > 6.0


def test_case_dicts_round_trip_through_toml(tmp_path: Path) -> None:
    case = stiction.default_case()
    assert set(case) == {
        "compressor", "valve", "film", "rupture", "run", "montecarlo", "discharge_valve", "cycle",
        "gas", "reed", "discharge_reed",
    }
    assert case["film"]["viscosity_cst"] == 400.0
    path = tmp_path / "case.toml"
    path.write_text(stiction.case_toml(case))
    assert stiction.load_case(path) == case
    # A dict, a path and set= give the same run.
    case["film"]["viscosity_cst"] = 1000.0
    a = stiction.run(case, set={"run.output": "none"}).summary
    path.write_text(stiction.case_toml(case))
    b = stiction.run(path, set={"run.output": "none"}).summary
    c = stiction.run(set={"film.viscosity_cst": 1000, "run.output": "none"}).summary
    assert a["delay_deg"] == b["delay_deg"] == c["delay_deg"]
    assert a["delay_deg"] > stiction.run(set={"run.output": "none"}).summary["delay_deg"]
    # A partial dict takes the defaults for what it leaves out.
    d = stiction.run({"film": {"model": "closed-form"}}, set={"run.output": "none"})
    assert d.summary["film_model"] == "closed-form"


def test_a_real_refrigerant_through_the_same_keys(cli: str, tmp_path: Path) -> None:
    """gas.model = "coolprop" from Python as from the command line: the same
    summary, the fluid named, the cylinder's temperature in the rows."""
    sets = {"gas.model": "coolprop", "gas.fluid": "R404A"}
    r = stiction.run(set=sets)
    assert r.summary["gas_model"] == "coolprop" and r.summary["gas_fluid"] == "R404A"
    assert r.timeseries["t_cyl_k"][0] > 280.0  # the isentropic discharge state, 282 K
    out = tmp_path / "rg"
    subprocess.run(
        [cli, "run", "--set", "gas.model=coolprop", "--set", "run.output=none", "--out", str(out)],
        check=True,
        capture_output=True,
    )
    expected = json.loads((out / "summary.json").read_text())
    # Not to the bit: a real gas's states come from Newton's method started
    # from the last state, and the output rows add states (1e-16 measured).
    assert abs(r.summary["rupture_deg"] / expected["rupture_deg"] - 1) < 1e-12
    with pytest.raises(ValueError, match="R9999"):
        stiction.run(set={"gas.model": "coolprop", "gas.fluid": "R9999"})
    # Held shut by a viscous film the clearance gas enters the vapour dome:
    # the quality column follows it, the summary gives its lowest and the
    # entry (64.96 deg).
    d = stiction.run(set={**sets, "film.viscosity_cst": 1200})
    x = d.timeseries["quality"]
    assert x.min() < 0.99 and x[0] == 1.0
    assert abs(d.summary["min_quality"] - x.min()) < 1e-3
    assert abs(d.summary["dome_entry_deg"] - 64.96) < 0.01


def test_bad_keys_and_values_raise_value_error_with_the_cli_message(cli: str) -> None:
    out = subprocess.run(
        [cli, "run", "--set", "film.viscosity_cst=-5"], capture_output=True, text=True
    )
    assert out.returncode == 2
    cli_message = out.stderr.strip().removeprefix("error: ")
    with pytest.raises(ValueError) as e:
        stiction.run(set={"film.viscosity_cst": -5})
    assert str(e.value) == cli_message
    assert "film.viscosity_cst" in str(e.value) and "-5" in str(e.value)
    with pytest.raises(ValueError, match="unknown key film.viscosity"):
        stiction.run(set={"film.viscosity": 400})
    with pytest.raises(ValueError, match=r"unknown table \[filmm\]"):
        stiction.run(set={"filmm.viscosity_cst": 400})
    with pytest.raises(ValueError, match="unknown field `viscosity`"):
        stiction.run({"film": {"viscosity": 400}})
    with pytest.raises(ValueError, match="valve.land_ratio must be finite and > 1, got 0.9"):
        stiction.run({"valve": {"land_ratio": 0.9}})
    with pytest.raises(ValueError, match="film.model"):
        stiction.run(set={"film.model": "magic"})
    with pytest.raises(ValueError, match="cannot read case file"):
        stiction.run("no/such/case.toml")
    with pytest.raises(ValueError, match="cannot read case file"):
        stiction.load_case("no/such/case.toml")
    with pytest.raises(TypeError, match="case must be a dict"):
        stiction.run(42)  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="not a case value"):
        stiction.run(set={"film.viscosity_cst": None})


def test_a_failed_run_raises_run_error_with_the_partial_run() -> None:
    with pytest.raises(stiction.RunError) as e:
        stiction.run(set={"run.max_steps": 50})
    run = e.value.run
    assert "run.max_steps = 50" in str(e.value)
    assert run.summary["error"] and "run.max_steps" in run.summary["error"]
    n = len(run.timeseries["t_s"])
    assert 0 < n < len(stiction.run().timeseries["t_s"])
    assert all(len(a) == n for a in run.timeseries.values())


def test_film_equals_the_cli_json(cli: str) -> None:
    for flags, kw in [
        ([], {}),
        (
            ["--h", "3e-5", "--hdot", "-2e-3", "--sigma", "0.03", "--beta", "20", "--inner-meniscus"],
            {"h": 3e-5, "hdot": -2e-3, "sigma": 0.03, "beta": 20, "inner_meniscus": True},
        ),
        (
            ["--cavitation", "reynolds", "--qp", "active-set", "--p-cav", "5e4"],
            {"cavitation": "reynolds", "qp": "active-set", "p_cav": 5e4},
        ),
        (["--order", "p2", "--nodes", "40", "--seat", "cone:0.05"], {"order": "p2", "nodes": 40, "seat": "cone:0.05"}),
    ]:
        out = subprocess.run([cli, "film", "--json", *flags], check=True, capture_output=True, text=True)
        assert stiction.film(**kw) == json.loads(out.stdout), flags
    with pytest.raises(ValueError, match="unknown keyword 'gap'"):
        stiction.film(gap=1e-5)
    with pytest.raises(ValueError, match="must be finite and > 0"):
        stiction.film(h=-1e-6)
    with pytest.raises(ValueError, match="invalid value 'abc' for '--nodes"):
        stiction.film(nodes="abc")
    with pytest.raises(ValueError, match="jfo"):
        stiction.film(cavitation="jfo")


def test_film2d_equals_the_cli_json(cli: str) -> None:
    flags = ["--ax", "1e-3", "--ay", "-5e-4", "--axdot", "0.2", "--nr", "8", "--nphi", "32"]
    out = subprocess.run([cli, "film2d", "--json", *flags], check=True, capture_output=True, text=True)
    expected = json.loads(out.stdout)
    got = stiction.film2d(ax=1e-3, ay=-5e-4, axdot=0.2, nr=8, nphi=32)
    for key in ("setup_s", "solve_s"):
        expected.pop(key)
        got.pop(key)
    assert got == expected
    with pytest.raises(ValueError, match="the valve touches the seat"):
        stiction.film2d(ax=-4e-3)
    with pytest.raises(ValueError, match="unknown keyword 'tilt'"):
        stiction.film2d(tilt=1e-3)


def test_sweep_and_montecarlo_rows_equal_the_cli_tables(cli: str, tmp_path: Path) -> None:
    subprocess.run(
        [cli, "sweep", "--vary", "film.viscosity_cst=100,400,1000", "--vary",
         "valve.land_ratio=1.1,1.3", "--out", str(tmp_path / "sw")],
        check=True, capture_output=True,
    )
    rows = stiction.sweep(
        {"film.viscosity_cst": [100, 400, 1000], "valve.land_ratio": [1.1, 1.3]}, threads=2
    )
    table = read_table(tmp_path / "sw" / "sweep.csv")
    assert len(rows) == 6 and list(rows[0]) == table[0]
    # Numbers compare as numbers (the CSV writes 1e2 where Python has 100.0).
    for r, t in zip(rows, table[1:]):
        for h, field in zip(table[0], t):
            if h == "wall_time_s":
                continue
            v = r[h]
            if v is None:
                assert field == "", h
            elif isinstance(v, str):
                assert v == field, h
            else:
                assert v == float(field), h
    assert [r["delay_deg"] for r in rows[::2]] == sorted(r["delay_deg"] for r in rows[::2])
    # The command line's string forms: a range and a comma list.
    ranged = stiction.sweep(
        {"film.viscosity_cst": "100:1000:3", "valve.land_ratio": "1.1,1.3"}, threads=2
    )
    assert [r["film.viscosity_cst"] for r in ranged] == [100.0, 100.0, 550.0, 550.0, 1000.0, 1000.0]
    assert [r["delay_deg"] for r in ranged[::2]][0::2] == [rows[0]["delay_deg"], rows[4]["delay_deg"]]
    with pytest.raises(ValueError, match="a range has three parts"):
        stiction.sweep({"film.viscosity_cst": "100:1000"})

    dist = {"film.viscosity_cst": "uniform:100:1000", "film.initial_thickness_m": "lognormal:25.4e-6:0.3"}
    subprocess.run(
        [cli, "montecarlo", "--dist", "film.viscosity_cst=uniform:100:1000", "--dist",
         "film.initial_thickness_m=lognormal:25.4e-6:0.3", "--samples", "6", "--seed", "3",
         "--out", str(tmp_path / "mc")],
        check=True, capture_output=True,
    )
    samples = stiction.montecarlo(dist, samples=6, seed=3)
    table = read_table(tmp_path / "mc" / "samples.csv")
    assert [list(s) for s in samples[:1]] == [table[0]]
    for s, t in zip(samples, table[1:]):
        assert s["film.viscosity_cst"] == float(t[table[0].index("film.viscosity_cst")])
        assert s["delay_deg"] == float(t[table[0].index("delay_deg")])
    with pytest.raises(ValueError, match="the distribution draws values in"):
        stiction.montecarlo({"film.viscosity_cst": "normal:400:100"}, samples=3)
    with pytest.raises(ValueError, match="takes LO:HI"):
        stiction.montecarlo({"film.viscosity_cst": "uniform:100"}, samples=3)
    with pytest.raises(ValueError, match="unknown key film.nope"):
        stiction.sweep({"film.nope": [1, 2]})
    with pytest.raises(ValueError, match="expected a list"):
        stiction.sweep({"film.viscosity_cst": 100})  # type: ignore[dict-item]


def ticks_in_the_middle(call: Callable[[], object]) -> tuple[float, int]:
    """The duration of ``call()`` and how often a second Python thread
    ticked in its middle 40 %. Behind a held GIL it could tick only before
    and after the call."""
    done = threading.Event()
    ticks: list[float] = []

    def spin() -> None:
        while not done.is_set():
            ticks.append(time.perf_counter())
            time.sleep(0)

    t = threading.Thread(target=spin)
    t.start()
    time.sleep(0.01)
    start = time.perf_counter()
    call()
    end = time.perf_counter()
    done.set()
    t.join()
    lo, hi = start + 0.3 * (end - start), start + 0.7 * (end - start)
    return end - start, len([x for x in ticks if lo < x < hi])


def test_the_gil_is_released_while_rust_computes() -> None:
    """While one thread is inside a run (about 40 ms of cavitating film
    solves), another keeps executing Python: it ticks in the middle of the
    run."""
    duration, middle = ticks_in_the_middle(
        lambda: stiction.run(
            set={"film.cavitation": "reynolds", "film.qp": "active-set", "run.output": "none"}
        )
    )
    assert duration > 0.01 and middle > 10, (duration, middle)


def test_two_threads_run_two_cases_at_once() -> None:
    """Both threads' calls overlap in time and give the results one thread
    gives (no shared state between runs)."""
    spans: list[tuple[float, float, float]] = []
    lock = threading.Lock()

    def work(nu: float) -> None:
        t0 = time.perf_counter()
        d = stiction.run(set={"film.viscosity_cst": nu, "film.cavitation": "reynolds",
                              "film.qp": "active-set", "run.output": "none"}).summary["delay_deg"]
        with lock:
            spans.append((t0, time.perf_counter(), d))

    threads = [threading.Thread(target=work, args=(nu,)) for nu in (300.0, 700.0)]
    [t.start() for t in threads]
    [t.join() for t in threads]
    (a0, a1, _), (b0, b1, _) = spans
    assert a0 < b1 and b0 < a1, "the two runs did not overlap"
    alone = sorted(
        stiction.run(set={"film.viscosity_cst": nu, "film.cavitation": "reynolds",
                          "film.qp": "active-set", "run.output": "none"}).summary["delay_deg"]
        for nu in (300.0, 700.0)
    )
    assert sorted(s[2] for s in spans) == alone


def test_to_pandas(monkeypatch: pytest.MonkeyPatch) -> None:
    r = stiction.run()
    df = r.to_pandas()
    assert list(df.columns) == TIMESERIES_COLUMNS and len(df) == len(r.timeseries["t_s"])
    assert df["lift_m"].max() == r.timeseries["lift_m"].max()
    monkeypatch.setitem(sys.modules, "pandas", None)
    with pytest.raises(ImportError, match="needs pandas"):
        r.to_pandas()


def test_help_explains_arguments_and_units() -> None:
    doc = stiction.run.__doc__ or ""
    for word in ("case", "set", "cSt", "ValueError", "RunError"):
        assert word in doc, word
    assert "p_cav" in (stiction.film.__doc__ or "")
    assert (Path(stiction.__file__).parent / "py.typed").exists()


def test_cycle_equals_the_cli_and_releases_the_gil(cli: str, tmp_path: Path) -> None:
    subprocess.run([cli, "cycle", "--out", str(tmp_path)], check=True, capture_output=True)
    expected = json.loads((tmp_path / "summary.json").read_text())
    c = stiction.cycle()
    assert list(c.summary) == list(expected)
    for key, value in expected.items():
        if key != "wall_time_s":
            assert c.summary[key] == value, key
    assert c.summary["periodic"] is True
    table = read_table(tmp_path / "cycles.csv")
    assert len(c.cycles) == len(table) - 1 == c.summary["cycles"]
    assert list(c.cycles[0]) == table[0]
    for row, t in zip(c.cycles, table[1:]):
        assert row["indicated_work_j"] == float(t[table[0].index("indicated_work_j")])
    rows = read_table(tmp_path / "timeseries.csv")
    assert list(c.timeseries) == rows[0]
    assert len(c.timeseries["t_s"]) == len(rows) - 1
    p = c.timeseries["p_cyl_pa"]
    assert np.array_equal(p, np.array([float(r[rows[0].index("p_cyl_pa")]) for r in rows[1:]]))
    assert c.timeseries["suction_film_intact"].dtype == bool
    df = c.to_pandas()
    assert len(df) == len(p) and df["crank_deg"].iloc[-1] == pytest.approx(360.0)
    assert set(c.profiles["valve"]) <= {"suction", "discharge"}
    # A cycle study, one row per case with the periodic cycle's keys.
    rows = stiction.sweep({"film.viscosity_cst": [100, 1000]}, command="cycle", threads=2)
    assert [r["periodic"] for r in rows] == ["true", "true"] or all(r["periodic"] for r in rows)
    assert rows[0]["suction_delay_deg"] < rows[1]["suction_delay_deg"]
    with pytest.raises(ValueError, match="cycle.max_cycles"):
        stiction.cycle(set={"cycle.max_cycles": 0})
    with pytest.raises(ValueError, match='command must be "run" or "cycle"'):
        stiction.sweep({"film.viscosity_cst": [100]}, command="stroke")
    # The GIL is released: another thread ticks while the cycle runs.
    duration, middle = ticks_in_the_middle(
        lambda: stiction.cycle(set={"run.output": "none", "cycle.film_reform": "squeeze",
                                    "film.cavitation": "reynolds", "film.qp": "active-set",
                                    "cycle.max_cycles": 1})
    )
    assert middle > 10, (duration, middle)


def test_a_reed_run_returns_its_modes_and_matches_the_command_line(cli, tmp_path):
    r = stiction.run(set={"valve.kind": "reed", "run.output": "steps"})
    f = r.summary["reed_frequencies_hz"]
    assert len(f) == 3 and abs(f[0] - 276.509) < 1e-3
    assert abs(r.summary["rupture_deg"] - 51.94) < 0.005
    for k in ["tip_m", "q_1_m", "q_2_m", "q_3_m"]:
        assert k in r.timeseries
    assert "q_4_m" not in r.timeseries
    out = tmp_path / "reed"
    subprocess.run(
        [cli, "run", "--set", "valve.kind=reed", "--set", "run.output=steps", "--out", str(out)],
        check=True, capture_output=True,
    )
    rows = read_table(out / "timeseries.csv")
    assert rows[0][-4:] == ["tip_m", "q_1_m", "q_2_m", "q_3_m"]
    tip = np.array([float(x[-4]) for x in rows[1:]])
    assert np.array_equal(tip, r.timeseries["tip_m"])
    assert r.summary["rupture_deg"] == json.loads((out / "summary.json").read_text())["rupture_deg"]


def test_a_cycle_with_reeds_and_a_real_gas_has_the_clis_columns(cli, tmp_path):
    """The cycle's series from Python carry what the command line's
    timeseries.csv carries: each reed's tip and modes and a real gas's
    quality, in the same order and to the same numbers."""
    sets = {"valve.kind": "reed", "discharge_valve.kind": "reed", "gas.model": "coolprop",
            "cycle.max_cycles": 2}
    c = stiction.cycle(set=sets)
    args = [cli, "cycle", "--out", str(tmp_path)]
    for k, v in sets.items():
        args += ["--set", f"{k}={v}"]
    subprocess.run(args, check=True, capture_output=True)
    rows = read_table(tmp_path / "timeseries.csv")
    assert list(c.timeseries) == rows[0]
    assert rows[0][-1] == "quality" and "discharge_q_3_m" in rows[0]
    for name in ["suction_tip_m", "discharge_q_1_m", "quality"]:
        col = rows[0].index(name)
        expected = np.array([float(r[col]) for r in rows[1:]])
        assert np.allclose(c.timeseries[name], expected, rtol=1e-9, atol=1e-15), name

"""stiction: suction-valve stiction with the oil film resolved as a PDE.

The valve/seat oil film is solved as an axisymmetric Reynolds problem
(finite elements), coupled to the valve's motion and the filling cylinder
over one suction stroke. This package is a thin layer over the Rust library
that the ``stiction`` command line runs: the same code, the same keys, the
same error messages. Units are SI throughout; pressures are absolute.

Main entry points:

- :func:`run` one suction stroke -> :class:`Run` (summary, time series as
  numpy arrays, film profiles);
- :func:`cycle` the compressor cycle at periodic steady state, both valves
  on their films -> :class:`Cycle` (summary, a row per cycle, the last
  cycle's time series);
- :func:`film` one quasi-static film solve (``stiction film --json``);
- :func:`sweep` and :func:`montecarlo` studies over many strokes, in
  parallel, one row per case (on this machine's cores, or split into shards
  on a cluster through an executor such as a ``dask.distributed.Client``);
- :func:`default_case`, :func:`load_case`, :func:`case_toml` case files as
  nested dicts.

Every computation releases the GIL, so Python threads run cases in
parallel.
"""

from __future__ import annotations

import json
import os
from typing import Any, Callable, Dict, List, Mapping, Optional, Protocol, Sequence, Tuple, Union

import numpy as np

from . import _native

__all__ = [
    "Cycle",
    "CycleError",
    "Executor",
    "Run",
    "RunError",
    "case_toml",
    "cycle",
    "default_case",
    "film",
    "film2d",
    "load_case",
    "montecarlo",
    "run",
    "sweep",
]

CaseLike = Union[Mapping[str, Any], str, "os.PathLike[str]", None]


class RunError(RuntimeError):
    """A stroke that stopped part way (a film solve or the integrator
    failed). ``run`` holds what was computed up to the failure: its
    ``summary`` (with the ``error`` key set) and the time series so far."""

    def __init__(self, message: str, run: "Run") -> None:
        super().__init__(message)
        self.run = run


class Run:
    """The result of :func:`run`.

    Attributes:
        summary: the keys of ``summary.json`` (angles in crank degrees from
            TDC, SI units; ``wall_time_s`` is the simulation's run time).
        timeseries: column name -> numpy array, the columns of
            ``timeseries.csv`` (``t_s``, ``crank_deg``, ``lift_m``,
            ``velocity_m_s``, ``film_gap_m``, ``p_cyl_pa``, ``m_cyl_kg``,
            ``f_gas_n``, ``f_surface_n``, ``f_viscous_n``, ``f_spring_n``,
            ``mdot_kg_s``, ``film_intact`` (bool), ``cavity_fraction``,
            ``tilt_x_rad``, ``tilt_y_rad``, ``contact_force_n``,
            ``t_cyl_k``; a reed, ``valve.kind = "reed"``, adds its tip
            deflection ``tip_m`` and its modal coordinates ``q_1_m`` ...
            ``q_N_m``, with the port's lift and velocity in ``lift_m`` and
            ``velocity_m_s`` and its slope there in ``tilt_x_rad``) at
            full double precision (the CSV rounds ``crank_deg`` to 1e-6).
        profiles: column name -> numpy array, the columns of
            ``profiles.csv`` (``crank_deg``, ``r_m``, ``xi`` = r/R_i,
            ``p_pa``, ``theta_f``, ``phi_rad``), one block of rows per
            profile angle (a 2-D film: a row per node of the annulus).
    """

    def __init__(
        self,
        summary: Dict[str, Any],
        timeseries: Dict[str, np.ndarray],
        profiles: Dict[str, np.ndarray],
    ) -> None:
        self.summary = summary
        self.timeseries = timeseries
        self.profiles = profiles

    def to_pandas(self) -> "Any":
        """The time series as a ``pandas.DataFrame`` (one column per
        time-series column). Raises ImportError if pandas is not installed."""
        try:
            import pandas as pd
        except ImportError as e:  # pragma: no cover - depends on the env
            raise ImportError(
                "Run.to_pandas() needs pandas: pip install pandas "
                "(the time series is also in Run.timeseries as numpy arrays)"
            ) from e
        return pd.DataFrame(self.timeseries)

    def __repr__(self) -> str:
        s = self.summary
        return (
            f"Run(film_model={s.get('film_model')!r}, rupture_deg={s.get('rupture_deg')}, "
            f"delay_deg={s.get('delay_deg')}, rows={len(self.timeseries.get('t_s', []))}, "
            f"error={s.get('error')!r})"
        )


class CycleError(RuntimeError):
    """A cycle that stopped part way (a film solve or the integrator
    failed). ``cycle`` holds the cycles computed up to the failure."""

    def __init__(self, message: str, cycle: "Cycle") -> None:
        super().__init__(message)
        self.cycle = cycle


class Cycle:
    """The result of :func:`cycle`.

    Attributes:
        summary: the keys of the cycle's ``summary.json``: ``cycles``,
            ``periodic``, ``residual``, the last cycle's metrics
            (``volumetric_efficiency``, ``indicated_power_w``,
            ``isentropic_efficiency``, ``energy_balance_error``,
            ``suction_loss_j``, ``discharge_loss_j``, ...) and each valve's
            (prefixed ``suction_`` and ``discharge_``: ``lift_off_deg``,
            ``rupture_deg``, ``delay_deg``, ``closing_deg``, ``impacts``,
            ...), crank angles from the cycle's TDC.
        cycles: one dict per cycle, the rows of ``cycles.csv`` (``cycle``,
            the metrics, ``residual``).
        timeseries: column name -> numpy array, the columns of the cycle's
            ``timeseries.csv`` over the last cycle (``t_s`` and
            ``crank_deg`` from its TDC, ``volume_m3``, ``p_cyl_pa``,
            ``m_cyl_kg``, ``t_cyl_k``, then each valve's columns prefixed
            ``suction_`` and ``discharge_``; ``*_film_intact`` as bool).
        profiles: column name -> array, the columns of the cycle's
            ``profiles.csv`` (``valve``, ``crank_deg``, ``r_m``, ``xi``,
            ``p_pa``, ``theta_f``, ``phi_rad``).
    """

    def __init__(
        self,
        summary: Dict[str, Any],
        cycles: List[Dict[str, Any]],
        timeseries: Dict[str, Any],
        profiles: Dict[str, Any],
    ) -> None:
        self.summary = summary
        self.cycles = cycles
        self.timeseries = timeseries
        self.profiles = profiles

    def to_pandas(self) -> "Any":
        """The last cycle's time series as a ``pandas.DataFrame``. Raises
        ImportError if pandas is not installed."""
        try:
            import pandas as pd
        except ImportError as e:  # pragma: no cover - depends on the env
            raise ImportError(
                "Cycle.to_pandas() needs pandas: pip install pandas "
                "(the time series is also in Cycle.timeseries as numpy arrays)"
            ) from e
        return pd.DataFrame(self.timeseries)

    def __repr__(self) -> str:
        s = self.summary
        return (
            f"Cycle(cycles={s.get('cycles')}, periodic={s.get('periodic')}, "
            f"volumetric_efficiency={s.get('volumetric_efficiency')}, "
            f"indicated_power_w={s.get('indicated_power_w')}, error={s.get('error')!r})"
        )


def _case_args(case: CaseLike, set: Optional[Mapping[str, Any]]) -> Dict[str, Optional[str]]:
    """The native layer's case arguments: a dict as JSON, a path, or None."""
    out: Dict[str, Optional[str]] = {"case_json": None, "case_path": None, "sets_json": None}
    if case is None:
        pass
    elif isinstance(case, Mapping):
        out["case_json"] = json.dumps(case)
    elif isinstance(case, (str, os.PathLike)):
        out["case_path"] = os.fspath(case)
    else:
        raise TypeError(
            f"case must be a dict, a path to a TOML case file, or None; got {type(case).__name__}"
        )
    if set is not None:
        if not isinstance(set, Mapping):
            raise TypeError(f"set must be a dict of 'table.key' to value; got {type(set).__name__}")
        out["sets_json"] = json.dumps(dict(set))
    return out


def default_case() -> Dict[str, Any]:
    """The embedded default case (the representative case of the docs) as a
    nested dict: tables and keys exactly as in the TOML case file."""
    return json.loads(_native.default_case_json())


def load_case(path: Union[str, "os.PathLike[str]"]) -> Dict[str, Any]:
    """A TOML case file as a nested dict (missing keys take their defaults).
    Raises ValueError naming the key for unknown keys or bad values."""
    return json.loads(_native.load_case_json(os.fspath(path)))


def case_toml(case: Mapping[str, Any]) -> str:
    """A case dict as the text of a TOML case file (checked first)."""
    return _native.case_toml(json.dumps(case))


def run(case: CaseLike = None, *, set: Optional[Mapping[str, Any]] = None) -> Run:
    """Simulates one suction stroke from TDC: the valve on its film, film
    rupture, the filling cylinder and the seat impacts (``stiction run``).

    Args:
        case: a case dict (as :func:`default_case` returns, possibly
            partial: missing tables and keys take their defaults), a path to
            a TOML case file, or None for the default case.
        set: overrides as on the command line's ``--set``:
            ``{"film.viscosity_cst": 1000, "film.model": "closed-form"}``
            (kinematic viscosity in cSt, lengths in m, pressures in Pa).

    Returns:
        a :class:`Run`.

    Raises:
        ValueError: an unknown table or key, or a value out of its range;
            the message is the command line's and names key and value.
        RunError: the stroke stopped part way; ``err.run`` holds the partial
            results.
    """
    summary, ts, prof, error = _native.run(**_case_args(case, set))
    result = Run(json.loads(summary), dict(ts), dict(prof))
    if error is not None:
        raise RunError(f"the run stopped: {error}", result)
    return result


def cycle(case: CaseLike = None, *, set: Optional[Mapping[str, Any]] = None) -> Cycle:
    """The compressor cycle at periodic steady state (``stiction cycle``):
    compression, discharge through a second valve on its own film (or the
    ideal discharge), re-expansion and suction, from TDC to TDC until the
    state at TDC repeats to ``cycle.tolerance`` (or ``cycle.max_cycles``:
    then ``summary["periodic"]`` is False).

    Args:
        case: a case dict, a path to a TOML case file, or None for the
            default case (as for :func:`run`; the ``discharge_valve`` and
            ``cycle`` tables set the discharge valve and the settling).
        set: overrides as on the command line's ``--set``:
            ``{"cycle.film_reform": "squeeze", "film.cavitation": "reynolds"}``.

    Returns:
        a :class:`Cycle`.

    Raises:
        ValueError: an unknown key or a value out of its range (the command
            line's message, naming the key).
        CycleError: a cycle stopped part way; ``err.cycle`` holds the cycles
            before it.
    """
    summary, (header, rows), ts, prof, error = _native.cycle(**_case_args(case, set))
    result = Cycle(json.loads(summary), _table(header, rows), dict(ts), dict(prof))
    if error is not None:
        raise CycleError(f"the cycle stopped: {error}", result)
    return result


_FILM_KEYS = (
    "ri", "x", "ro", "h", "hdot", "viscosity", "ps", "pc", "sigma", "beta",
    "inner_meniscus", "nodes", "grading", "order", "seat", "cavitation", "p_cav", "qp",
)


def _flags(name: str, keys: Sequence[str], switches: Sequence[str], kw: Mapping[str, Any]) -> List[str]:
    """Keyword arguments as the command's flags (underscores to dashes)."""
    argv: List[str] = []
    for key, value in kw.items():
        if key not in keys:
            raise ValueError(f"{name}() got an unknown keyword {key!r}; expected one of {', '.join(keys)}")
        flag = "--" + key.replace("_", "-")
        if isinstance(value, bool):
            if key not in switches:
                raise ValueError(f"{name}(): {key} takes a number or a string, got {value!r}")
            if value:
                argv.append(flag)
        else:
            argv.append(f"{flag}={value}")
    return argv


def film(**kw: Any) -> Dict[str, Any]:
    """One quasi-static film solve; the keys of ``stiction film --json``.

    Keyword arguments are the command's flags with underscores (defaults in
    brackets): ``ri`` port radius, m [7e-3]; ``x`` land ratio R_o/R_i [1.2]
    or ``ro`` outer radius, m; ``h`` gap, m [25.4e-6]; ``hdot`` gap rate,
    m/s [1e-3]; ``viscosity`` dynamic, Pa s [0.38]; ``ps``, ``pc`` port and
    cylinder pressures, Pa [2e5]; ``sigma`` surface tension, N/m [0];
    ``beta`` contact angle, deg [0]; ``inner_meniscus`` (bool); ``nodes``
    elements [200]; ``grading`` [1]; ``order`` "p1" | "p2"; ``seat`` "flat"
    | "cone:DEG" | "groove:R1:R2:DEPTH"; ``cavitation`` "none" |
    "reynolds"; ``p_cav`` Pa [30e3]; ``qp`` "active-set" (default) | "clarabel".

    Raises ValueError (the command line's message) for an unknown keyword
    or a bad value.
    """
    argv = _flags("film", _FILM_KEYS, ("inner_meniscus",), kw)
    return json.loads(_native.film(argv))


_FILM2D_KEYS = (
    "ri", "x", "ro", "h", "ax", "ay", "hdot", "axdot", "aydot", "viscosity", "ps", "pc",
    "sigma", "beta", "inner_meniscus", "nr", "nphi", "cavitation",
)


def film2d(**kw: Any) -> Dict[str, Any]:
    """One solve of the film under a tilting valve (flat seat, full film);
    the keys of ``stiction film2d --json``: ``f_film_n``, ``moment_x_n_m``,
    ``moment_y_n_m``, ``damping_matrix`` (rows F, M_x, M_y; columns hdot_v,
    adot_x, adot_y), ``p_min_pa``, ``unknowns``, ``factor_nnz``,
    ``closed_form`` (level valve) and more.

    Keyword arguments are the command's flags with underscores (defaults in
    brackets): ``ri`` [7e-3] and ``x`` [1.2] or ``ro`` (m); ``h`` centre gap,
    m [25.4e-6]; ``ax``, ``ay`` tilt slopes, rad [0] (the gap is
    h + ax x + ay y); ``hdot`` m/s [1e-3]; ``axdot``, ``aydot`` rad/s [0];
    ``viscosity`` Pa s [0.38]; ``ps``, ``pc`` Pa [2e5]; ``sigma`` N/m,
    ``beta`` deg [0]; ``inner_meniscus`` (bool); ``nr``, ``nphi`` cells
    [32, 128]; ``cavitation`` "none".

    Raises ValueError (the command line's message) for an unknown keyword,
    a bad value, or a pose in which the valve touches the seat.
    """
    return json.loads(_native.film2d(_flags("film2d", _FILM2D_KEYS, ("inner_meniscus",), kw)))


def _table(header: Sequence[str], rows: Sequence[Sequence[str]]) -> List[Dict[str, Any]]:
    """CSV-table rows as dicts: whole numbers as int, other numbers as
    float, empty fields as None, text as str."""

    def value(field: str) -> Any:
        if field == "":
            return None
        try:
            return int(field)
        except ValueError:
            pass
        try:
            return float(field)
        except ValueError:
            return field

    return [{h: value(f) for h, f in zip(header, r)} for r in rows]


class Executor(Protocol):
    """What :func:`sweep` and :func:`montecarlo` need of an executor: the
    ``submit`` of ``concurrent.futures`` (a ``dask.distributed.Client``, a
    ``ProcessPoolExecutor``, ...), returning futures with ``result()``."""

    def submit(self, fn: Callable[..., Any], /, *args: Any, **kwargs: Any) -> Any: ...


def _workers(executor: Any) -> int:
    """How many tasks the executor runs at once, as far as it says: a Dask
    client's worker threads, a ``concurrent.futures`` pool's workers, or
    this machine's cores."""
    info = getattr(executor, "scheduler_info", None)
    if callable(info):
        try:
            workers = info().get("workers", {})
            slots = sum(int(w.get("nthreads", 1)) for w in workers.values())
            if slots > 0:
                return slots
        except Exception:  # an executor that only looks like a client
            pass
    slots = getattr(executor, "_max_workers", None)
    if isinstance(slots, int) and slots > 0:
        return slots
    return os.cpu_count() or 1


def _shard_rows(kind: str, args: Dict[str, Any], shard: Tuple[int, int]) -> Tuple[List[str], List[List[str]]]:
    """One shard of a study, on a worker: the rows of its cases."""
    from stiction import _native as native

    return getattr(native, kind)(**args, shard=shard)


def _study(
    kind: str,
    args: Dict[str, Any],
    executor: Optional[Executor],
    shards: Optional[int],
) -> List[Dict[str, Any]]:
    """A study's rows: here, or split into shards on ``executor``'s workers
    and merged in case order."""
    native = getattr(_native, kind)
    if executor is not None and args.get("threads") is None:
        # The executor's slots are the parallelism: one thread a task.
        args = {**args, "threads": 1}
    if executor is None:
        if shards is not None:
            raise ValueError("shards is the number of tasks sent to an executor; give executor= too")
        header, rows = native(**args)
        return _table(header, rows)
    if not callable(getattr(executor, "submit", None)):
        raise TypeError(
            f"executor must have a submit(fn, *args) method returning futures "
            f"(a dask.distributed.Client, a concurrent.futures executor); got {type(executor).__name__}"
        )
    if shards is not None and (isinstance(shards, bool) or not isinstance(shards, int) or shards < 1):
        raise ValueError(f"shards must be a whole number >= 1, got {shards!r}")
    # Every case is checked here, before a task is sent: a bad key is a
    # ValueError at once, not one per worker.
    header, plan = native(**args, plan=True)
    cases = len(plan)
    # A few shards per worker even out cases of unequal cost.
    n = max(1, min(cases, shards if shards is not None else 4 * _workers(executor)))
    futures = [executor.submit(_shard_rows, kind, args, (k, n)) for k in range(n)]
    rows: List[List[str]] = []
    for future in futures:
        shard_header, shard_rows = future.result()
        if list(shard_header) != list(header):  # pragma: no cover - a mixed-version cluster
            raise RuntimeError(
                "a worker returned other columns than this process expects: is the same "
                "stiction version installed on the workers?"
            )
        rows.extend(shard_rows)
    rows.sort(key=lambda r: int(r[0]))
    if len(rows) != cases:  # pragma: no cover - an executor that lost a task
        raise RuntimeError(f"the executor returned {len(rows)} rows for {cases} cases")
    return _table(header, rows)


def sweep(
    vary: Mapping[str, Sequence[Any]],
    case: CaseLike = None,
    *,
    set: Optional[Mapping[str, Any]] = None,
    threads: Optional[int] = None,
    command: str = "run",
    executor: Optional[Executor] = None,
    shards: Optional[int] = None,
) -> List[Dict[str, Any]]:
    """A parameter study: the product of ``vary`` (``{"table.key": [values]}``,
    or the command line's string forms ``"V1,V2,..."`` and
    ``"START:STOP:COUNT"``, COUNT values with both ends: ``{"film.viscosity_cst":
    "100:1000:10"}``; the last key varying fastest), run in parallel on ``threads`` threads
    (default: all cores). One dict per case, the columns of ``sweep.csv``:
    ``case``, the varied keys, every summary metric, ``error`` (None unless
    the case failed). ``command="cycle"`` runs each case's cycle to periodic
    steady state (the keys of the cycle's summary). Every case is checked
    before anything runs.

    With ``executor`` (a ``dask.distributed.Client``, or any object whose
    ``submit(fn, *args)`` returns futures with ``result()``), the cases are
    split into ``shards`` tasks (default: four per worker thread the
    executor reports; case ``i`` goes to shard ``i mod shards``), run on
    the executor's workers and merged in case order: the same rows as a
    local run, but for ``wall_time_s``. Each task then runs its cases on
    ``threads`` threads (default 1: the executor's slots are the
    parallelism). The workers need this package installed, at this
    version."""
    def values(v: Any) -> Any:
        # Lists, tuples, ranges and numpy arrays become lists of plain
        # numbers; anything else goes as it is (and is refused by name).
        if isinstance(v, (str, bytes, Mapping)) or not hasattr(v, "__iter__"):
            return v
        return [x.item() if hasattr(x, "item") else x for x in v]

    args = dict(
        vary_json=json.dumps({k: values(v) for k, v in vary.items()}),
        threads=threads,
        command_name=command,
        **_case_args(case, set),
    )
    return _study("sweep", args, executor, shards)


def montecarlo(
    dist: Mapping[str, str],
    case: CaseLike = None,
    *,
    set: Optional[Mapping[str, Any]] = None,
    samples: int = 1000,
    seed: int = 0,
    threads: Optional[int] = None,
    command: str = "run",
    executor: Optional[Executor] = None,
    shards: Optional[int] = None,
) -> List[Dict[str, Any]]:
    """A Monte Carlo study: ``dist`` maps case keys to distributions,
    ``uniform:LO:HI``, ``normal:MEAN:SD``, ``lognormal:MEDIAN:S`` or
    ``truncnormal:MEAN:SD:LO:HI``. Sample i is drawn from the stream
    (seed, i) alone: the rows equal ``stiction montecarlo``'s samples.csv
    for the same study. One dict per sample: ``sample``, each drawn key,
    every summary metric, ``error``; ``command="cycle"`` as for
    :func:`sweep`. A distribution whose support leaves its key's valid range
    is a ValueError before anything runs. ``executor`` and ``shards`` as
    for :func:`sweep`: the samples drawn on the workers are the samples
    drawn here."""
    args = dict(
        dist_json=json.dumps(dict(dist)),
        samples=samples,
        seed=seed,
        threads=threads,
        command_name=command,
        **_case_args(case, set),
    )
    return _study("montecarlo", args, executor, shards)

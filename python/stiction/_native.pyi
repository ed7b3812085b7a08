"""Type stubs of the native layer (see stiction/__init__.py for the API)."""

from typing import Any, List, Optional, Sequence, Tuple

import numpy as np

def default_case_json() -> str: ...
def load_case_json(path: str) -> str: ...
def case_toml(case_json: str) -> str: ...
def run(
    case_json: Optional[str] = None,
    case_path: Optional[str] = None,
    sets_json: Optional[str] = None,
) -> Tuple[str, List[Tuple[str, np.ndarray]], List[Tuple[str, np.ndarray]], Optional[str]]: ...
def cycle(
    case_json: Optional[str] = None,
    case_path: Optional[str] = None,
    sets_json: Optional[str] = None,
) -> Tuple[
    str,
    Tuple[List[str], List[List[str]]],
    List[Tuple[str, Any]],
    List[Tuple[str, Any]],
    Optional[str],
]: ...
def film(argv: Sequence[str]) -> str: ...
def film2d(argv: Sequence[str]) -> str: ...
def sweep(
    vary_json: str,
    case_json: Optional[str] = None,
    case_path: Optional[str] = None,
    sets_json: Optional[str] = None,
    threads: Optional[int] = None,
    command_name: str = "run",
    shard: Optional[Tuple[int, int]] = None,
    plan: bool = False,
) -> Tuple[List[str], List[List[str]]]: ...
def montecarlo(
    dist_json: str,
    samples: int,
    seed: int,
    case_json: Optional[str] = None,
    case_path: Optional[str] = None,
    sets_json: Optional[str] = None,
    threads: Optional[int] = None,
    command_name: str = "run",
    shard: Optional[Tuple[int, int]] = None,
    plan: bool = False,
) -> Tuple[List[str], List[List[str]]]: ...

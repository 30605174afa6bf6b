# Type stubs of the extension module geardyn._native (crates/geardyn-py/src).
# Users import the package geardyn, whose functions wrap these.
from typing import Any, Callable, Dict, List, Optional, Sequence, Tuple

import numpy as np
import numpy.typing as npt

def version() -> str: ...
def _panic_inside_guard(detach: bool) -> None: ...

class Scenario:
    @staticmethod
    def builtin() -> Scenario: ...
    @staticmethod
    def builtin_toml() -> str: ...
    @staticmethod
    def parse(text: str, origin: str) -> Scenario: ...
    def to_toml(self) -> str: ...
    def field(self, path: str) -> Any: ...
    def field_paths(self) -> List[str]: ...
    def with_fields(self, changes: Sequence[Tuple[str, Any]]) -> Scenario: ...
    def fault_tables(self) -> List[str]: ...
    def __eq__(self, other: object) -> bool: ...

def check_fault(table: str) -> str: ...
def case_columns() -> List[str]: ...
def geometry(scenario: Scenario) -> str: ...
def profile(scenario: Scenario, gear: str, shape: str, points: int) -> Dict[str, Any]: ...
def stiffness(scenario: Scenario, faults: List[str]) -> Dict[str, Any]: ...
def simulate(
    scenario: Scenario, speed_rpm: Optional[float], faults: List[str]
) -> Dict[str, Any]: ...
def speed_grid(from_: float, to: float, step: float) -> npt.NDArray[np.float64]: ...
def bifurcation(
    scenario: Scenario,
    speeds: npt.NDArray[np.float64],
    mode: str,
    faults: List[str],
    clock: Optional[str],
    steps_per_mesh: Optional[int],
    transient_mesh_periods: Optional[int],
    points: Optional[int],
    exponent: bool,
    threads: Optional[int],
    progress: Optional[Callable[[int, int], Any]],
) -> List[Dict[str, Any]]: ...
def evolve(
    scenario: Scenario,
    param: str,
    values: npt.NDArray[np.float64],
    speed_rpm: float,
    mode: str,
    faults: List[str],
    clock: Optional[str],
    steps_per_mesh: Optional[int],
    transient_mesh_periods: Optional[int],
    points: Optional[int],
    exponent: bool,
    threads: Optional[int],
    progress: Optional[Callable[[int, int], Any]],
) -> Dict[str, Any]: ...
def indicators(
    signal: npt.NDArray[np.float64],
    teeth: int,
    points_per_revolution: int,
    sample_rate_hz: Optional[float] = None,
    speed_rpm: Optional[float] = None,
    angle_rad: Optional[npt.NDArray[np.float64]] = None,
    shaft_orders: Optional[str] = None,
    regular_sidebands: Optional[int] = None,
    reference_residual_variance: Optional[float] = None,
    reference_envelope_variance: Optional[float] = None,
) -> Dict[str, Any]: ...
def severity_study(
    scenario: Scenario,
    kind: str,
    speed_rpm: float,
    snr_db: Optional[float],
    seed: int,
    severities: Optional[npt.NDArray[np.float64]],
) -> Dict[str, Any]: ...
def synth(
    scenario: Scenario,
    crack_pct: Optional[float],
    spall_mm: Optional[float],
    tooth: int,
    speed_rpm: float,
    snr_db: Optional[float],
    seed: int,
    duration_s: float,
    sample_rate_hz: float,
    speed_drift_pct: float,
    speed_fluctuation_pct: float,
    fluctuation_period_s: float,
    tacho_ppr: int,
    housing: str,
) -> Dict[str, Any]: ...
def diagnose(
    scenario: Scenario,
    signal: npt.NDArray[np.float64],
    fs_hz: float,
    tacho: Optional[npt.NDArray[np.float64]],
    speed_rpm: Optional[float],
    tacho_ppr: int,
    cache: Optional[str],
    use_cache: bool,
    signal_name: str,
    channel: str,
) -> Dict[str, Any]: ...
def sweep_create(
    store: str,
    grid_toml: str,
    scenario: Scenario,
    resume: bool,
    force: bool,
    shard: Tuple[int, int],
) -> List[int]: ...
def sweep_chunks(store: str, chunks: List[int], threads: Optional[int] = None) -> int: ...
def sweep_status(store: str) -> Dict[str, Any]: ...
def sweep_merge(out: str, stores: List[str]) -> int: ...
def sweep_export(store: str, csv: str) -> Tuple[int, int]: ...
def continuation(
    scenario: Scenario,
    from_: float,
    to: float,
    field: Optional[str],
    speed_rpm: Optional[float],
    faults: List[str],
    switch_depth: int,
    steps_per_mesh: Optional[int],
) -> Dict[str, Any]: ...
def basins(
    scenario: Scenario,
    speed_rpm: float,
    grid: int,
    delta_um: Optional[Tuple[float, float]],
    rate_m_s: Optional[Tuple[float, float]],
    max_periods: int,
    steps_per_mesh: Optional[int],
    faults: List[str],
    threads: Optional[int],
    progress: Optional[Callable[[int, int], Any]],
) -> Dict[str, Any]: ...

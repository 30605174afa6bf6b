"""geardyn: a helical gear pair from its design data and a fault (root crack,
spalling) to its mesh stiffness, nonlinear dynamic response and condition
indicators, from Python.

The computation is the geardyn Rust library, the same code the ``geardyn``
command line runs: the same scenario gives the same numbers to the bit.
Arrays are numpy arrays with the unit in their name; long runs release the
GIL and use every core; Ctrl-C stops them.

Quick start
-----------
>>> import geardyn
>>> s = geardyn.Scenario.builtin()                       # the seed paper's pair
>>> k = geardyn.stiffness(s, faults=[geardyn.Crack(q0_mm=4, lc_mm=75, angle_deg=60)])
>>> r = geardyn.simulate(s, speed_rpm=5000)
>>> b = geardyn.bifurcation(s, geardyn.speed_grid(1000, 10000, 10))

See the package documentation (``docs/python.md`` in the repository) for the
whole API.
"""

from __future__ import annotations

import json
from typing import Any, Callable, Dict, List, Literal, Optional, Sequence, Union

import numpy as np
import numpy.typing as npt

from . import _native
from .errors import ComputationError, GeardynError, GeardynWarning, InputError, InternalError
from .faults import Crack, Fault, Spall, _fault_tables
from .results import (
    BifurcationResult,
    Profile,
    SeverityStudy,
    SignalIndicators,
    SimulationResult,
    StiffnessResult,
    StudyLeg,
)
from .diagnosis import Diagnosis, Recording, diagnose, synth
from .scenario import Scenario
from .sweep import read_sweep, sweep, sweep_export, sweep_merge, sweep_status
from .orbits import BasinMap, ContinuationResult, basins, continuation

__all__ = [
    "Scenario",
    "Crack",
    "Spall",
    "Fault",
    "geometry",
    "profile",
    "stiffness",
    "simulate",
    "speed_grid",
    "bifurcation",
    "evolve",
    "indicators",
    "severity_study",
    "synth",
    "diagnose",
    "Recording",
    "Diagnosis",
    "sweep",
    "sweep_status",
    "sweep_merge",
    "sweep_export",
    "read_sweep",
    "continuation",
    "basins",
    "ContinuationResult",
    "BasinMap",
    "Profile",
    "SeverityStudy",
    "StiffnessResult",
    "SimulationResult",
    "StudyLeg",
    "BifurcationResult",
    "SignalIndicators",
    "GeardynError",
    "InputError",
    "ComputationError",
    "InternalError",
    "GeardynWarning",
    "__version__",
]

__version__: str = _native.version()

Progress = Union[Callable[[int, int], Any], Any, bool, None]
Mode = Literal["independent", "continuation"]
Clock = Literal["mesh", "revolution"]


def _scenario(s: Optional[Scenario]) -> Scenario:
    if s is None:
        return Scenario.builtin()
    if not isinstance(s, Scenario):
        raise InputError(
            f"scenario = {s!r}: must be a geardyn.Scenario (or None for the built-in one)"
        )
    return s


def geometry(scenario: Optional[Scenario] = None) -> dict:  # type: ignore[type-arg]
    """The derived geometry of the pair (ISO 21771): radii, pitches, centre
    distance, contact ratios, tooth thicknesses.

    Returns the dict of ``geardyn geometry --json``: ``contact_ratio``
    (``transverse``, ``overlap``, ``total``, ...), ``center_distance_mm``,
    ``transverse_pressure_angle_deg``, ``base_helix_angle_deg``, ...,
    ``pinion`` and ``gear`` (``pitch_radius_mm``, ``base_radius_mm``,
    ``tip_radius_mm``, ``root_radius_mm``, ``form_radius_mm``, ...).
    """
    s = _scenario(scenario)
    return dict(json.loads(_native.geometry(s._native)))


def profile(
    scenario: Optional[Scenario] = None,
    gear: Literal["pinion", "gear"] = "pinion",
    shape: Literal["tooth", "gear"] = "tooth",
    points: int = 60,
) -> Profile:
    """The exact transverse profile (fillet, involute, tip arc) of one tooth
    (``shape="tooth"``) or the whole gear (``shape="gear"``), ``points``
    points per profile segment, in mm."""
    s = _scenario(scenario)
    d = _native.profile(s._native, gear, shape, int(points))
    return Profile(**d)


def stiffness(
    scenario: Optional[Scenario] = None,
    faults: Sequence[Fault] = (),
    model: Optional[Literal["paper", "coupled"]] = None,
) -> StiffnessResult:
    """The time-varying mesh stiffness over one pinion revolution (the
    scenario's ``stiffness.samples_per_revolution`` samples) with the
    scenario's own faults and ``faults``.

    ``model`` overrides the scenario's ``stiffness.model``: ``"paper"`` (the
    seed paper's uncoupled potential-energy model) or ``"coupled"`` (tooth
    pairs coupled through the gear bodies, load sharing under the scenario's
    torque; agrees with FE within about 1 %). Same numbers as ``geardyn
    stiffness``.
    """
    s = _scenario(scenario)
    if model is not None:
        s = s.replace(**{"stiffness.model": model})
    d = _native.stiffness(s._native, _fault_tables(faults))
    d["summary"] = json.loads(d["summary"])
    d["columns"] = list(d["columns"])
    return StiffnessResult(**d)


def simulate(
    scenario: Optional[Scenario] = None,
    speed_rpm: Optional[float] = None,
    faults: Sequence[Fault] = (),
) -> SimulationResult:
    """The dynamic response of the 6-DOF model at one pinion speed (the
    scenario's ``solver.speed_rpm`` when ``None``) after the transient, with
    the scenario's faults and ``faults``. Same numbers as ``geardyn
    simulate``'s ``timeseries.npy`` and ``summary.json``."""
    s = _scenario(scenario)
    d = _native.simulate(
        s._native, None if speed_rpm is None else float(speed_rpm), _fault_tables(faults)
    )
    d["summary"] = json.loads(d["summary"])
    d["columns"] = list(d["columns"])
    return SimulationResult(**d)


def speed_grid(from_rpm: float, to_rpm: float, step_rpm: float) -> npt.NDArray[np.float64]:
    """The speeds ``from_rpm, from_rpm + step_rpm, ..., to_rpm`` [rpm], exactly
    as ``geardyn bifurcation --from --to --step`` makes them."""
    return _native.speed_grid(float(from_rpm), float(to_rpm), float(step_rpm))


def _progress_callback(progress: Progress, what: str) -> Optional[Callable[[int, int], Any]]:
    """A ``(done, total)`` callable from ``progress``: a callable, a tqdm-like
    object (``update`` and ``total``), ``True`` (a tqdm bar if tqdm is
    installed) or ``None``/``False``."""
    if progress is None or progress is False:
        return None
    if progress is True:
        try:
            from tqdm.auto import tqdm
        except ImportError:
            return None
        progress = tqdm(desc=what, unit="case")
    if hasattr(progress, "update") and hasattr(progress, "total"):
        bar = progress
        state = {"n": 0}

        def update(done: int, total: int) -> None:
            if bar.total != total:
                bar.total = total
                if hasattr(bar, "refresh"):
                    bar.refresh()
            if done > state["n"]:
                bar.update(done - state["n"])
                state["n"] = done
            if done >= total and hasattr(bar, "close"):
                bar.close()

        return update
    if callable(progress):
        return progress
    raise InputError(
        f"progress = {progress!r}: must be a callable(done, total), a tqdm bar, True or None"
    )


def _leg(d: dict, label: Optional[str] = None) -> StudyLeg:  # type: ignore[type-arg]
    d = dict(d)
    d["settings"] = json.loads(d["settings"])
    d["label"] = list(d["label"])
    if label is not None:
        d["parameter_label"] = label
    return StudyLeg(**d)


def bifurcation(
    scenario: Optional[Scenario] = None,
    speeds: Optional[Union[Sequence[float], npt.NDArray[np.float64]]] = None,
    *,
    mode: Mode = "independent",
    faults: Sequence[Fault] = (),
    clock: Optional[Clock] = None,
    steps_per_mesh: Optional[int] = None,
    transient_mesh_periods: Optional[int] = None,
    points: Optional[int] = None,
    exponent: bool = True,
    threads: Optional[int] = None,
    progress: Progress = None,
) -> BifurcationResult:
    """Speed bifurcation: at each speed [rpm] (default ``speed_grid(1000,
    10000, 10)``, the CLI's), the Poincare section of (delta, its rate), the
    motion label, the largest Lyapunov exponent, force and DTE extremes and
    the impact state.

    ``mode="independent"``: every speed from the static equilibrium, in
    parallel (one leg). ``"continuation"``: up the list from each previous
    final state, then down (legs ``up`` and ``down``: hysteresis).

    ``clock`` defaults to the mesh period for a healthy pair and the pinion
    revolution with a fault; ``steps_per_mesh`` (64), ``transient_mesh_periods``
    (600), ``points`` (200) default to the library's sweep settings;
    ``exponent=False`` skips the Lyapunov exponent. ``threads`` sets the
    worker count (default: all cores; the results do not depend on it).
    ``progress``: a ``callable(done, total)``, a tqdm bar, or ``True``.

    The GIL is released while it runs; Ctrl-C (``KeyboardInterrupt``) stops it
    after the running cases. Same numbers as ``geardyn bifurcation``.
    """
    s = _scenario(scenario)
    if speeds is None:
        speeds = speed_grid(1000.0, 10000.0, 10.0)
    arr = np.ascontiguousarray(speeds, dtype=np.float64)
    legs = _native.bifurcation(
        s._native,
        arr,
        mode,
        _fault_tables(faults),
        clock,
        steps_per_mesh,
        transient_mesh_periods,
        points,
        bool(exponent),
        threads,
        _progress_callback(progress, "bifurcation"),
    )
    return BifurcationResult([_leg(d) for d in legs])


def evolve(
    scenario: Optional[Scenario],
    param: str,
    values: Union[Sequence[float], npt.NDArray[np.float64]],
    speed_rpm: float,
    *,
    mode: Mode = "independent",
    faults: Sequence[Fault] = (),
    clock: Optional[Clock] = None,
    steps_per_mesh: Optional[int] = None,
    transient_mesh_periods: Optional[int] = None,
    points: Optional[int] = None,
    exponent: bool = True,
    threads: Optional[int] = None,
    progress: Progress = None,
) -> StudyLeg:
    """The motion at a fixed speed against a parameter: a numeric scenario
    field by dotted path (``"dynamics.mesh_damping_ratio"``), ``"crack"``
    (crack percentage [%]) or ``"spall"`` (spall length [mm]), over
    ``values``. Other arguments as :func:`bifurcation`. Same numbers as
    ``geardyn evolve``."""
    s = _scenario(scenario)
    arr = np.ascontiguousarray(values, dtype=np.float64)
    d = _native.evolve(
        s._native,
        str(param),
        arr,
        float(speed_rpm),
        mode,
        _fault_tables(faults),
        clock,
        steps_per_mesh,
        transient_mesh_periods,
        points,
        bool(exponent),
        threads,
        _progress_callback(progress, "evolve"),
    )
    label = d.pop("parameter_label")
    return _leg(d, label)


def indicators(
    signal: Union[Sequence[float], npt.NDArray[np.float64]],
    *,
    teeth: int,
    sample_rate_hz: Optional[float] = None,
    speed_rpm: Optional[float] = None,
    angle_rad: Optional[Union[Sequence[float], npt.NDArray[np.float64]]] = None,
    points_per_revolution: int = 1024,
    shaft_orders: Optional[Union[int, str]] = None,
    regular_sidebands: Optional[int] = None,
    reference_residual_variance: Optional[float] = None,
    reference_envelope_variance: Optional[float] = None,
) -> SignalIndicators:
    """Every condition indicator of a vibration signal a user brings
    (simulated or measured): the seed paper's five of the signal, and FM0,
    FM4, M6A, M8A, ER, SLF, SI, EO, NA4, NB4, NA4* and NB4* of its
    time-synchronous average over the revolutions of the shaft carrying the
    gear of ``teeth`` teeth.

    The shaft position is either uniform (``sample_rate_hz`` and the shaft's
    ``speed_rpm``) or given per sample (``angle_rad``: unwrapped, increasing;
    a tacho or encoder angle). Each revolution is resampled onto
    ``points_per_revolution`` points (cubic Hermite). The functions are the
    ones the severity studies use.

    ``shaft_orders`` (``K``: orders 1 to K leave the residual and difference
    signals; ``0`` keeps them, geardyn's earlier numbers; ``"below_mesh"``
    every order below the first mesh family) and ``regular_sidebands``
    (sidebands per side that are regular, not difference) take the
    library's defaults when ``None``: 2 and 1, the literature's signals
    (Lebold et al. 2000), the same as a scenario's ``[indicators]`` table.

    NA4* and NB4* (Decker 2002) normalise by the healthy gearbox's residual
    and envelope variance: pass ``reference_residual_variance`` and
    ``reference_envelope_variance`` (the ``residual_variance`` and
    ``envelope_variance`` of the result for a healthy signal, with the same
    settings); without them they normalise by the running average, as NA4
    and NB4 do.
    """
    x = np.ascontiguousarray(signal, dtype=np.float64)
    if x.ndim != 1:
        raise InputError(f"signal has shape {x.shape}: must be one-dimensional")
    a = None if angle_rad is None else np.ascontiguousarray(angle_rad, dtype=np.float64)
    d = _native.indicators(
        x,
        int(teeth),
        int(points_per_revolution),
        None if sample_rate_hz is None else float(sample_rate_hz),
        None if speed_rpm is None else float(speed_rpm),
        a,
        None if shaft_orders is None else str(shaft_orders),
        None if regular_sidebands is None else int(regular_sidebands),
        None if reference_residual_variance is None else float(reference_residual_variance),
        None if reference_envelope_variance is None else float(reference_envelope_variance),
    )
    ind = json.loads(d["indicators"])
    return SignalIndicators(
        paper=ind["paper"],
        tsa_metrics=ind["tsa_metrics"],
        na4=ind["na4"],
        nb4=ind["nb4"],
        na4_star=ind["na4_star"],
        nb4_star=ind["nb4_star"],
        residual_variance=float(ind["residual_variance"]),
        envelope_variance=float(ind["envelope_variance"]),
        tsa=d["tsa"],
        na4_series=d["na4_series"],
        nb4_series=d["nb4_series"],
        na4_star_series=d["na4_star_series"],
        nb4_star_series=d["nb4_star_series"],
        revolutions=int(ind["revolutions"]),
    )


def _severity(d: Dict[str, Any], fault: str, column: str, description: str) -> SeverityStudy:
    return SeverityStudy(
        fault=fault,
        severity_column=column,
        severities=d["severities"],
        columns=list(d["columns"]),
        values=d["values"],
        study=json.loads(d["study"]),
        description=description,
        named=None,
    )


def severity_study(
    scenario: Optional[Scenario],
    fault: Literal["crack", "spall", "synthetic"],
    speed_rpm: float,
    *,
    snr_db: Optional[float] = None,
    seed: int = 1,
    severities: Optional[Union[Sequence[float], npt.NDArray[np.float64]]] = None,
) -> SeverityStudy:
    """Every indicator against the fault's size at ``speed_rpm``: the paper's
    five by Methods 1 and 2, FM0, FM4, M6A, M8A, NA4, NB4, ER, SLF, with
    Spearman scores and the sensitivity rule; the study of ``geardyn
    indicators`` (same numbers).

    ``fault``: ``"crack"`` (severity the crack percentage [%], by default
    0..78 % by 6 %), ``"spall"`` (length [mm], 0..70 mm by 5 mm) or
    ``"synthetic"`` (the stand-in: a fraction of one tooth's stiffness lost).
    The fault's shape is the scenario's own crack or spall if it has one,
    else the paper's. ``snr_db`` adds seeded measurement noise;
    ``severities`` replaces the default sweep (Table 2's cases are then not
    run apart).
    """
    s = _scenario(scenario)
    sev = None if severities is None else np.ascontiguousarray(severities, dtype=np.float64)
    d = _native.severity_study(s._native, str(fault), float(speed_rpm), snr_db, int(seed), sev)
    named = d["named"]
    out = _severity(d, d["fault"], d["severity_column"], d["description"])
    if named is not None:
        out = SeverityStudy(
            **{
                **out.__dict__,
                "named": _severity(named, d["fault"], d["severity_column"], d["description"]),
            }
        )
    return out

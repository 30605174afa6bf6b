"""Synthetic housing recordings and the diagnosis of a vibration signal:
``geardyn synth`` and ``geardyn diagnose`` from Python, the same rules
(``geardyn_scenario``) and the same numbers to the bit.
"""

from __future__ import annotations

import json
import os
from dataclasses import dataclass
from typing import Any, Dict, List, Literal, Optional, Sequence, Union

import numpy as np
import numpy.typing as npt

from . import _native
from .errors import InputError
from .scenario import Scenario

__all__ = ["Recording", "Diagnosis", "synth", "diagnose"]

FloatArray = npt.NDArray[np.float64]


@dataclass(frozen=True)
class Recording:
    """A synthetic housing recording (``geardyn synth``).

    Attributes
    ----------
    time_s, acceleration_m_per_s2, tacho_v
        The channels: the time of each sample, the housing acceleration
        (with the measurement noise) and the 0/5 V tacho (one rising edge per
        ``tacho_pulses_per_revolution`` of the pinion).
    sample_rate_hz
        The sample rate.
    truth
        The true fault and speed (``fault_type``, ``severity``, ``unit``,
        ``faults``, ``speed_rpm``...): ``meta["truth"]``.
    meta
        Everything ``recording.json`` holds.
    """

    time_s: FloatArray
    acceleration_m_per_s2: FloatArray
    tacho_v: FloatArray
    sample_rate_hz: float
    truth: Dict[str, Any]
    meta: Dict[str, Any]


@dataclass(frozen=True)
class Diagnosis:
    """A diagnosis (``geardyn diagnose``).

    Attributes
    ----------
    summary
        The keys of the CLI's ``summary.json``: ``fault_type``
        (``healthy``, ``crack``, ``spall``), ``probabilities``, ``severity``
        (``estimate``, ``low``, ``high`` of the 90 % interval, ``unit``),
        ``severity_if_crack``, ``severity_if_spall``, the speed, the noise
        levels, the model discrepancy, the library and the settings.
    indicators
        Every indicator of the signal and its TSA (``indicators.json``).
    tsa, tsa_bands, best_fit, residual
        The evidence over one pinion revolution (1024 angles): the TSA, the
        TSA limited to the matched mesh-harmonic bands, the best fit there,
        the residual signal [m/s^2].
    fit_fault, fit_severity, fit_log_likelihood, fit_log_likelihood_at_record_noise
        Every candidate of the match (``fits.csv``): the likelihood over
        severity.
    """

    summary: Dict[str, Any]
    indicators: Dict[str, Any]
    tsa: FloatArray
    tsa_bands: FloatArray
    best_fit: FloatArray
    residual: FloatArray
    fit_fault: List[str]
    fit_severity: FloatArray
    fit_log_likelihood: FloatArray
    fit_log_likelihood_at_record_noise: FloatArray

    @property
    def fault_type(self) -> str:
        """``healthy``, ``crack`` or ``spall``."""
        return str(self.summary["fault_type"])


def _scenario(s: Optional[Scenario]) -> Scenario:
    return Scenario.builtin() if s is None else s


def synth(
    scenario: Optional[Scenario] = None,
    *,
    crack: Optional[float] = None,
    spall: Optional[float] = None,
    tooth: int = 0,
    speed_rpm: float = 3000.0,
    snr_db: Optional[float] = 20.0,
    seed: int = 1,
    duration_s: float = 10.0,
    sample_rate_hz: float = 50_000.0,
    speed_drift_pct: float = 0.0,
    speed_fluctuation_pct: float = 0.5,
    fluctuation_period_s: float = 2.0,
    tacho_ppr: int = 1,
    housing: Literal["scenario", "heldout"] = "scenario",
) -> Recording:
    """A synthetic recording of what an accelerometer on the gearbox housing
    measures, with a tacho: ``geardyn synth`` (same defaults, same samples).

    ``crack`` is a crack of the library's family (Table 2's Case 6 shape) of
    that crack percentage [%], ``spall`` a spall of the paper's family of
    that length [mm], on pinion ``tooth``; neither: the healthy pair.
    ``snr_db=None`` leaves the noise out. ``housing="heldout"`` passes the
    signal through the held-out evaluation's housing instead of the
    scenario's.
    """
    s = _scenario(scenario)
    d = _native.synth(
        s._native,
        None if crack is None else float(crack),
        None if spall is None else float(spall),
        int(tooth),
        float(speed_rpm),
        None if snr_db is None else float(snr_db),
        int(seed),
        float(duration_s),
        float(sample_rate_hz),
        float(speed_drift_pct),
        float(speed_fluctuation_pct),
        float(fluctuation_period_s),
        int(tacho_ppr),
        str(housing),
    )
    meta = json.loads(d["meta"])
    return Recording(
        time_s=d["time_s"],
        acceleration_m_per_s2=d["acceleration_m_per_s2"],
        tacho_v=d["tacho_v"],
        sample_rate_hz=float(d["sample_rate_hz"]),
        truth=dict(meta["truth"]),
        meta=meta,
    )


def diagnose(
    signal: Union[Sequence[float], FloatArray],
    fs_hz: float,
    *,
    tacho: Optional[Union[Sequence[float], FloatArray]] = None,
    speed_rpm: Optional[float] = None,
    scenario: Optional[Scenario] = None,
    tacho_ppr: int = 1,
    cache: Optional[Union[str, "os.PathLike[str]"]] = None,
    use_cache: bool = True,
    signal_name: str = "array",
    channel: str = "signal",
) -> Diagnosis:
    """The diagnosis of a housing vibration ``signal`` sampled at ``fs_hz``:
    ``geardyn diagnose`` (same summary to the bit).

    The shaft angle comes from a ``tacho`` channel (sampled with the signal,
    ``tacho_ppr`` pulses per pinion revolution) or a constant ``speed_rpm``
    refined on the mesh line: give one. The signature library is cached in
    ``cache`` (default ``$GEARDYN_CACHE``, ``$XDG_CACHE_HOME/geardyn`` or
    ``~/.cache/geardyn``); ``use_cache=False`` builds it without a cache.
    ``signal_name`` and ``channel`` fill the summary's ``signal`` and
    ``channel`` keys. Bad input (a NaN, a wrong rate, too few revolutions, a
    tacho with missing pulses) raises :class:`geardyn.InputError`.
    """
    x = np.ascontiguousarray(signal, dtype=np.float64)
    if x.ndim != 1:
        raise InputError(f"signal has shape {x.shape}: must be one-dimensional")
    if (tacho is None) == (speed_rpm is None):
        raise InputError("speed source: give either tacho or speed_rpm")
    t = None if tacho is None else np.ascontiguousarray(tacho, dtype=np.float64)
    if t is not None and t.ndim != 1:
        raise InputError(f"tacho has shape {t.shape}: must be one-dimensional")
    s = _scenario(scenario)
    d = _native.diagnose(
        s._native,
        x,
        float(fs_hz),
        t,
        None if speed_rpm is None else float(speed_rpm),
        int(tacho_ppr),
        None if cache is None else os.fspath(cache),
        bool(use_cache),
        str(signal_name),
        str(channel),
    )
    return Diagnosis(
        summary=json.loads(d["summary"]),
        indicators=json.loads(d["indicators"]),
        tsa=d["tsa"],
        tsa_bands=d["tsa_bands"],
        best_fit=d["best_fit"],
        residual=d["residual"],
        fit_fault=[str(f) for f in d["fit_fault"]],
        fit_severity=d["fit_severity"],
        fit_log_likelihood=d["fit_log_likelihood"],
        fit_log_likelihood_at_record_noise=d["fit_log_likelihood_at_record_noise"],
    )

"""geardyn.synth and geardyn.diagnose against the CLI's geardyn synth and
geardyn diagnose: the recording must equal recording.npy and recording.json,
the summary summary.json, to the bit (all but the timings and the cache's
hit flags, which say how the run went, not what it found)."""

from __future__ import annotations

import struct
from pathlib import Path
from typing import Any, Dict, Tuple

import numpy as np
import pytest

import geardyn
from conftest import CliRunner, read_json

SYNTH = {
    "crack": 30.0,
    "tooth": 4,
    "duration_s": 2.0,
    "sample_rate_hz": 20_000.0,
    "snr_db": 20.0,
    "seed": 3,
    "speed_drift_pct": 1.0,
    "housing": "heldout",
}
CLI_SYNTH = [
    "--crack-pct",
    "30",
    "--tooth",
    "4",
    "--duration",
    "2",
    "--fs",
    "20000",
    "--snr-db",
    "20",
    "--seed",
    "3",
    "--speed-drift-pct",
    "1",
    "--housing",
    "heldout",
]


def read_npy(path: Path) -> np.ndarray:  # type: ignore[type-arg]
    return np.load(path)


def bits(a: Any) -> np.ndarray:  # type: ignore[type-arg]
    return np.ascontiguousarray(a, dtype=np.float64).view(np.uint64)


def without_run_facts(s: Dict[str, Any]) -> Dict[str, Any]:
    """The summary less what says how the run went (timings, cache hits)."""
    out = dict(s)
    out.pop("seconds")
    lib = dict(out.pop("library"))
    lib.pop("hit")
    lib.pop("seconds")
    md = dict(out.pop("model_discrepancy"))
    cache = dict(md.pop("cache"))
    cache.pop("hit")
    cache.pop("seconds")
    return {**out, "library": lib, "model_discrepancy": {**md, "cache": cache}}


@pytest.fixture(scope="module")
def cli_run(
    cli: CliRunner, tmp_path_factory: pytest.TempPathFactory
) -> Tuple[Path, Path, Dict[str, Any]]:
    d = tmp_path_factory.mktemp("diag")
    rec = d / "rec"
    cli("synth", *CLI_SYNTH, "--out", str(rec))
    cache = d / "cache"
    # First with an empty cache (the library and the calibration are built
    # and stored), then with the cache, as the Python call below runs: the
    # cache's JSON reads back within an ulp, not always to the bit, so a
    # cold and a warm diagnosis may differ in the last digits.
    for out in (d / "cold", d / "out"):
        cli(
            "diagnose",
            "--signal",
            str(rec / "recording.npy"),
            "--tacho",
            "tacho_v",
            "--cache",
            str(cache),
            "--out",
            str(out),
        )
    return rec, cache, read_json(d / "out" / "summary.json")


def test_synth_is_the_cli_recording(cli_run: Tuple[Path, Path, Dict[str, Any]]) -> None:
    rec_dir, _, _ = cli_run
    r = geardyn.synth(**SYNTH)  # type: ignore[arg-type]
    npy = read_npy(rec_dir / "recording.npy")
    assert npy.shape == (r.acceleration_m_per_s2.size, 3)
    for i, ch in enumerate([r.time_s, r.acceleration_m_per_s2, r.tacho_v]):
        assert np.array_equal(bits(npy[:, i]), bits(ch))
    assert r.meta == read_json(rec_dir / "recording.json")
    assert r.sample_rate_hz == 20_000.0
    assert r.truth["fault_type"] == "crack"
    # The WAV holds the same samples as float32.
    wav = (rec_dir / "recording.wav").read_bytes()
    first = struct.unpack("<ff", wav[44:52])
    assert first == (
        float(np.float32(r.acceleration_m_per_s2[0])),
        float(np.float32(r.tacho_v[0])),
    )


def test_diagnose_is_the_cli_summary_to_the_bit(
    cli_run: Tuple[Path, Path, Dict[str, Any]],
) -> None:
    rec_dir, cache, cli_summary = cli_run
    npy = read_npy(rec_dir / "recording.npy")
    d = geardyn.diagnose(
        npy[:, 1],
        20_000.0,
        tacho=npy[:, 2],
        cache=cache,
        signal_name=str(rec_dir / "recording.npy"),
        channel="acceleration_m_per_s2",
    )
    # The library and the calibration were the CLI's (read from its cache).
    assert d.summary["library"]["hit"] and d.summary["model_discrepancy"]["cache"]["hit"]
    # json.loads gives the same float for the same shortest text: equal dicts
    # are equal bits.
    assert without_run_facts(d.summary) == without_run_facts(cli_summary)
    assert d.fault_type == cli_summary["fault_type"]
    assert d.summary["severity"]["low"] <= d.summary["severity"]["high"]
    assert d.tsa.shape == d.best_fit.shape == d.residual.shape == (1024,)
    # The evidence's likelihoods are those of fits.csv.
    fits = (rec_dir.parent / "out" / "fits.csv").read_text().splitlines()[1:]
    ll = np.array([float(line.split(",")[3]) for line in fits])
    assert np.array_equal(bits(ll), bits(d.fit_log_likelihood))
    assert d.fit_fault[0] == "healthy" and len(d.fit_fault) == ll.size


def test_bad_signals_raise_input_errors(cli_run: Tuple[Path, Path, Dict[str, Any]]) -> None:
    rec_dir, cache, _ = cli_run
    npy = read_npy(rec_dir / "recording.npy")
    x = npy[:, 1].copy()
    x[100] = np.nan
    with pytest.raises(geardyn.InputError, match=r"signal\[100\] = NaN"):
        geardyn.diagnose(x, 20_000.0, tacho=npy[:, 2], cache=cache)
    with pytest.raises(geardyn.InputError, match="too few revolutions"):
        geardyn.diagnose(npy[:4000, 1], 20_000.0, tacho=npy[:4000, 2], cache=cache)
    with pytest.raises(geardyn.InputError, match="give either tacho or speed_rpm"):
        geardyn.diagnose(npy[:, 1], 20_000.0, cache=cache)
    with pytest.raises(geardyn.InputError, match="housing"):
        geardyn.synth(housing="other", duration_s=1.0)  # type: ignore[arg-type]

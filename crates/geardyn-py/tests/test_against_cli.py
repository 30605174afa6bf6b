"""Every API function against the CLI's output on the same scenario: the
numbers must be bit-identical (the CLI writes floats in the shortest text that
reads back to the same f64, and ``.npy`` files exactly)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import geardyn
from conftest import CliRunner, read_csv, read_json


def floats(cells: list) -> np.ndarray:  # type: ignore[type-arg]
    return np.array([float(c) if c != "" else np.nan for c in cells], dtype=np.float64)


def same_bits(a: np.ndarray, b: np.ndarray) -> bool:  # type: ignore[type-arg]
    a = np.asarray(a, dtype=np.float64)
    b = np.asarray(b, dtype=np.float64)
    return a.shape == b.shape and bool(np.all(a.view(np.uint64) == b.view(np.uint64)))


@pytest.fixture(scope="module")
def coupled_file(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The built-in scenario with the coupled model, as a file for --config."""
    s = geardyn.Scenario.builtin().replace(**{"stiffness.model": "coupled"})
    p = tmp_path_factory.mktemp("scen") / "coupled.toml"
    s.to_toml(p)
    return p


def test_builtin_scenario_is_the_cli_init_file(cli: CliRunner, tmp_path: Path) -> None:
    cli("init", str(tmp_path / "s.toml"))
    text = (tmp_path / "s.toml").read_text()
    assert text == geardyn.Scenario.builtin_toml()
    assert geardyn.Scenario.from_toml(tmp_path / "s.toml") == geardyn.Scenario.builtin()


def test_geometry_equals_cli_json(cli: CliRunner) -> None:
    import json

    assert geardyn.geometry() == json.loads(cli("geometry", "--json").stdout)


def test_profile_equals_cli_csv(cli: CliRunner, tmp_path: Path) -> None:
    cli("profile", "--gear", "gear", "--points", "40", "--out", str(tmp_path / "p.csv"))
    c = read_csv(tmp_path / "p.csv")
    p = geardyn.profile(gear="gear", points=40)
    assert same_bits(p.x_mm, floats(c["x_mm"]))
    assert same_bits(p.y_mm, floats(c["y_mm"]))
    assert p.arc_length_mm is not None and same_bits(p.arc_length_mm, floats(c["arc_length_mm"]))
    assert p.segment == c["segment"]


def test_stiffness_paper_model_equals_cli(cli: CliRunner, tmp_path: Path) -> None:
    cli("stiffness", "--out", str(tmp_path))
    c = read_csv(tmp_path / "stiffness.csv")
    k = geardyn.stiffness()
    assert k.model == "paper"
    assert same_bits(k.angle_rad, floats(c["pinion_angle_rad"]))
    assert same_bits(k.stiffness_n_per_m, floats(c["stiffness_n_per_m"]))
    assert k.pairs_in_contact.tolist() == [int(v) for v in c["pairs_in_contact"]]
    assert same_bits(k.tangent_n_per_m, floats(c["tangent_n_per_m"]))
    assert same_bits(k.loaded_ste_um, floats(c["loaded_ste_um"]))
    assert same_bits(k.largest_share, floats(c["largest_share"]))
    assert k.summary == read_json(tmp_path / "summary.json")


def test_stiffness_coupled_model_equals_cli(
    cli: CliRunner, coupled_file: Path, tmp_path: Path
) -> None:
    cli("--config", str(coupled_file), "stiffness", "--out", str(tmp_path))
    c = read_csv(tmp_path / "stiffness.csv")
    k = geardyn.stiffness(model="coupled")
    assert k.model == "coupled"
    assert same_bits(k.stiffness_n_per_m, floats(c["stiffness_n_per_m"]))
    assert same_bits(k.tangent_n_per_m, floats(c["tangent_n_per_m"]))
    assert same_bits(k.loaded_ste_um, floats(c["loaded_ste_um"]))
    assert same_bits(k.paper_n_per_m, floats(c["paper_n_per_m"]))
    assert same_bits(k.largest_share, floats(c["largest_share"]))
    cli_summary = read_json(tmp_path / "summary.json")
    for key, value in k.summary.items():
        assert cli_summary[key] == value, key
    # The summary has the same keys for both models, and the table the
    # same columns with and without faults.
    assert set(k.summary) == set(geardyn.stiffness().summary)
    assert (
        list(c)
        == k.columns
        == geardyn.stiffness(faults=[geardyn.Crack(q0_mm=4, lc_mm=75, angle_deg=60)]).columns
    )


def test_stiffness_with_a_crack_equals_cli(cli: CliRunner, tmp_path: Path) -> None:
    crack = geardyn.Crack(q0_mm=8, qe_mm=0, lc_mm=75, angle_deg=60)
    cli("stiffness", "--crack", "q0_mm=8,qe_mm=0,lc_mm=75,angle_deg=60", "--out", str(tmp_path))
    c = read_csv(tmp_path / "stiffness.csv")
    k = geardyn.stiffness(faults=[crack])
    assert same_bits(k.stiffness_n_per_m, floats(c["stiffness_n_per_m"]))
    assert same_bits(k.reduction_pct, floats(c["reduction_pct"]))
    assert same_bits(k.healthy_n_per_m, floats(c["healthy_n_per_m"]))
    s = read_json(tmp_path / "summary.json")
    assert s["mean_n_per_m"] == k.mean_n_per_m and s["faults"] == 1 == k.summary["faults"]


@pytest.mark.parametrize("speed", [None, 7300.0])
def test_simulate_equals_cli_npy(cli: CliRunner, tmp_path: Path, speed: float) -> None:
    args = ["simulate", "--out", str(tmp_path)]
    if speed is not None:
        args += ["--speed", str(speed)]
    cli(*args)
    table = np.load(tmp_path / "timeseries.npy")
    r = geardyn.simulate(speed_rpm=speed)
    assert same_bits(r.table, table)
    assert r.summary == read_json(tmp_path / "summary.json")
    assert (
        r.columns == read_csv(tmp_path / "timeseries.csv").keys()
        or list(read_csv(tmp_path / "timeseries.csv").keys()) == r.columns
    )
    # The named accessors are the table's columns.
    assert same_bits(r.dte_um, table[:, 2]) and same_bits(r.mesh_force_n, table[:, 4])
    # The SI states give the table's micrometre columns.
    assert same_bits(r.states[:, 0] * 1e6, table[:, 5])


def test_simulate_with_a_spall_equals_cli(cli: CliRunner, tmp_path: Path) -> None:
    cli(
        "simulate",
        "--speed",
        "4000",
        "--spall",
        "length_mm=35,width_mm=4,depth_mm=1.2,start_mm=49.76",
        "--out",
        str(tmp_path),
    )
    r = geardyn.simulate(
        speed_rpm=4000,
        faults=[geardyn.Spall(length_mm=35, width_mm=4, depth_mm=1.2, start_mm=49.76)],
    )
    assert same_bits(r.table, np.load(tmp_path / "timeseries.npy"))
    assert r.summary["label"] == "1 fault(s)"


def _check_leg_against_cli(leg: geardyn.StudyLeg, cases: list, section: dict, name: str) -> None:  # type: ignore[type-arg]
    mine = [c for c in cases if c["leg"] == name]
    assert len(mine) == len(leg)
    for i, c in enumerate(mine):
        assert c["label"] == leg.label[i]
        assert c["impact_state"] == leg.impact_state[i]
        for key in (
            "speed_rpm",
            "mesh_force_min_n",
            "mesh_force_max_n",
            "delta_min_um",
            "delta_max_um",
            "lambda_per_s",
            "lambda_per_period",
        ):
            v = getattr(leg, key)[i]
            if c[key] is None:
                assert np.isnan(v), key
            else:
                assert same_bits(np.array([c[key]]), np.array([v])), key
    rows = [j for j, l in enumerate(section["leg"]) if l == name]
    assert same_bits(leg.section_delta_um, floats([section["delta_um"][j] for j in rows]))
    assert same_bits(
        leg.section_delta_rate_mm_s, floats([section["delta_rate_mm_s"][j] for j in rows])
    )


@pytest.mark.parametrize("mode", ["independent", "continuation"])
def test_bifurcation_equals_cli(cli: CliRunner, tmp_path: Path, mode: str) -> None:
    cli(
        "bifurcation",
        "--from",
        "4000",
        "--to",
        "5200",
        "--step",
        "400",
        "--mode",
        mode,
        "--points",
        "40",
        "--out",
        str(tmp_path),
    )
    cases = read_json(tmp_path / "cases.json")["cases"]
    section = read_csv(tmp_path / "section.csv")
    b = geardyn.bifurcation(speeds=geardyn.speed_grid(4000, 5200, 400), mode=mode, points=40)  # type: ignore[arg-type]
    assert b.complete
    names = [""] if mode == "independent" else ["up", "down"]
    assert [l.leg for l in b.legs] == names
    for leg in b.legs:
        _check_leg_against_cli(leg, cases, section, leg.leg)


def test_bifurcation_with_a_crack_equals_cli(cli: CliRunner, tmp_path: Path) -> None:
    cli(
        "bifurcation",
        "--from",
        "3000",
        "--to",
        "3200",
        "--step",
        "200",
        "--points",
        "20",
        "--no-exponent",
        "--crack",
        "q0_mm=8,lc_mm=75,angle_deg=60",
        "--out",
        str(tmp_path),
    )
    b = geardyn.bifurcation(
        speeds=[3000.0, 3200.0],
        points=20,
        exponent=False,
        faults=[geardyn.Crack(q0_mm=8, lc_mm=75, angle_deg=60)],
    )
    leg = b[""]
    assert leg.settings["clock"] == read_json(tmp_path / "cases.json")["settings"]["clock"]
    _check_leg_against_cli(
        leg, read_json(tmp_path / "cases.json")["cases"], read_csv(tmp_path / "section.csv"), ""
    )
    assert np.all(np.isnan(leg.lambda_per_s))


@pytest.mark.parametrize(
    "param,values",
    [("dynamics.mesh_damping_ratio", [0.04, 0.07]), ("crack", [0.0, 30.0])],
)
def test_evolve_equals_cli(cli: CliRunner, tmp_path: Path, param: str, values: list) -> None:  # type: ignore[type-arg]
    lo, hi = values
    cli(
        "evolve",
        param,
        "--from",
        str(lo),
        "--to",
        str(hi),
        "--step",
        str(hi - lo),
        "--speed",
        "4500",
        "--points",
        "20",
        "--out",
        str(tmp_path),
    )
    leg = geardyn.evolve(None, param, values, 4500, points=20)
    cases = read_json(tmp_path / "cases.json")["cases"]
    _check_leg_against_cli(leg, cases, read_csv(tmp_path / "section.csv"), "")
    assert same_bits(leg.parameter, np.array([c["parameter"] for c in cases]))


def test_cases_csv_has_no_duplicate_columns(cli: CliRunner, tmp_path: Path) -> None:
    cli(
        "bifurcation",
        "--from",
        "3000",
        "--to",
        "3000",
        "--step",
        "10",
        "--points",
        "40",
        "--out",
        str(tmp_path),
    )
    header = (tmp_path / "cases.csv").read_text().splitlines()[0].split(",")
    assert len(header) == len(set(header)), header


@pytest.mark.parametrize("fault,snr", [("spall", None), ("crack", 20.0)])
def test_severity_study_equals_cli(cli: CliRunner, tmp_path: Path, fault: str, snr: float) -> None:
    args = ["indicators", fault, "--speed", "3000", "--out", str(tmp_path)]
    if snr is not None:
        args += ["--snr-db", str(snr), "--seed", "5"]
    cli(*args)
    r = geardyn.severity_study(None, fault, 3000, snr_db=snr, seed=5)  # type: ignore[arg-type]
    for study, folder in ((r, tmp_path), (r.named, tmp_path / "table2")):
        if folder == tmp_path / "table2" and fault == "spall":
            assert study is None
            continue
        assert study is not None
        c = read_csv(folder / "indicators.csv")
        assert same_bits(study.severities, floats(c[study.severity_column]))
        for name in study.columns:
            assert same_bits(study.column(name), floats(c[name])), name
        doc = read_json(folder / "indicators.json")
        assert study.study["scores"] == doc["study"]["scores"]
        assert study.scores()["method1_rms"]["trend"] == doc["study"]["scores"][1]["trend"]

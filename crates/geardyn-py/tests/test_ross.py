"""geardyn.ross: geardyn's mesh stiffness in ROSS multi-rotor models.

The tests without the built geardyn (``geardyn._native``) use a stand-in
result, :class:`FakeStiffness`, and the built-in pair's geometry as
``geardyn geometry --json`` printed it (:data:`GEOMETRY`). The tests marked by
``pytest.importorskip("geardyn._native")`` check those stand-ins against the
real package and run the adapter on its results.

ROSS takes about 7 s to import and compiles (numba) on its first modal and
Newmark runs; the module runs in about a minute.
"""

from __future__ import annotations

import importlib.util
import inspect
import math
import subprocess
import sys
import textwrap
import warnings
from pathlib import Path
from types import ModuleType
from typing import Any

import numpy as np
import pytest

ROSS_PY = Path(__file__).resolve().parents[1] / "python" / "geardyn" / "ross.py"


def _load_adapter() -> ModuleType:
    """geardyn.ross, or the file alone while geardyn is not built."""
    try:
        import geardyn.ross as mod

        return mod
    except ImportError:
        spec = importlib.util.spec_from_file_location("_geardyn_ross_file", ROSS_PY)
        assert spec is not None and spec.loader is not None
        mod = importlib.util.module_from_spec(spec)
        sys.modules[spec.name] = mod
        spec.loader.exec_module(mod)
        return mod


gr = _load_adapter()

# `geardyn geometry --json` of the built-in scenario (the seed paper's pair:
# m_n 7 mm, alpha_n 26 deg, beta 20 deg, 29/69 teeth, no profile shift).
GEOMETRY: dict[str, Any] = {
    "base_helix_angle_deg": 17.90295338383906,
    "center_distance_mm": 365.01297595923785,
    "common_face_width_mm": 70.0,
    "contact_ratio": {
        "overlap": 1.088683928945574,
        "overlap_pinion_width": 1.1664470667274005,
        "total": 2.4507535721629585,
        "total_pinion_width": 2.528516709944785,
        "transverse": 1.3620696432173844,
    },
    "gear": {
        "base_radius_mm": 228.10388066020587,
        "bore_radius_mm": 100.0,
        "eap_radius_mm": 263.9989320529328,
        "face_width_mm": 70.0,
        "form_radius_mm": 249.83893523107062,
        "pitch_radius_mm": 256.9989320529328,
        "pitch_thickness_normal_mm": 10.995574287564278,
        "pitch_thickness_transverse_mm": 11.701245752433566,
        "profile_shift": 0.0,
        "root_above_base_circle": True,
        "root_half_angle_deg": 2.608695652173913,
        "root_radius_mm": 248.2489320529328,
        "sap_radius_mm": 250.94924087751124,
        "teeth": 69,
        "tip_radius_mm": 263.9989320529328,
        "tip_thickness_transverse_mm": 4.199391570200943,
    },
    "gear_ratio": 2.3793103448275863,
    "normal_base_pitch_mm": 19.76551341060595,
    "path_of_contact_mm": 28.29194240417021,
    "pinion": {
        "base_radius_mm": 95.8697469441445,
        "bore_radius_mm": 48.0,
        "eap_radius_mm": 115.01404390630508,
        "face_width_mm": 75.0,
        "form_radius_mm": 101.48449745493164,
        "pitch_radius_mm": 108.01404390630508,
        "pitch_thickness_normal_mm": 10.995574287564278,
        "pitch_thickness_transverse_mm": 11.701245752433566,
        "profile_shift": 0.0,
        "root_above_base_circle": True,
        "root_half_angle_deg": 6.206896551724138,
        "root_radius_mm": 99.26404390630508,
        "sap_radius_mm": 102.14388429150775,
        "teeth": 29,
        "tip_radius_mm": 115.01404390630508,
        "tip_thickness_transverse_mm": 3.9041136679344524,
    },
    "rack_tip_radius_max_mm": 1.9686147033329762,
    "rack_tip_radius_normal_mm": 1.9686147033329762,
    "rack_tip_radius_transverse_mm": 2.1543547322275414,
    "transverse_base_pitch_mm": 20.771289151809437,
    "transverse_module_mm": 7.449244407331385,
    "transverse_pressure_angle_deg": 27.430855348317525,
    "warnings": [],
    "working_pressure_angle_deg": 27.430855348317515,
}

# Mean mesh stiffness of the built-in scenario [N/m], from the CLI
# (`geardyn stiffness`, summary.json): the paper model (the scenario's) and
# the coupled one (`[stiffness] model = "coupled"`; secant and tangent).
PAPER_MEAN = 1342475907.5799637
COUPLED_MEAN = 982642734.0687993
COUPLED_TANGENT_MEAN = 1014620974.1004814
# Material of the built-in scenario.
E_GPA, POISSON, DENSITY = 206.0, 0.3, 7850.0

RB1 = GEOMETRY["pinion"]["base_radius_mm"] * 1e-3
RB2 = GEOMETRY["gear"]["base_radius_mm"] * 1e-3
BETA_B = math.radians(GEOMETRY["base_helix_angle_deg"])
ALPHA_WT = math.radians(GEOMETRY["working_pressure_angle_deg"])
Z1, Z2 = GEOMETRY["pinion"]["teeth"], GEOMETRY["gear"]["teeth"]
FACTOR = {"helical": 1.0 / math.cos(BETA_B) ** 2, "transverse": 1.0}


class FakeStiffness:
    """Stand-in for ``geardyn.stiffness(...)``: the interface geardyn.ross reads.

    A curve over one pinion revolution (3600 samples, as geardyn's default)
    with the given mean: mesh-frequency harmonics and a once-per-revolution
    term (as a fault on one tooth gives), so that a curve wrongly taken as
    one mesh period long shows.
    """

    def __init__(
        self,
        mean: float,
        amplitude: float,
        model: str,
        tangent_mean: float | None = None,
        n: int = 3600,
    ) -> None:
        theta = np.arange(n) * (2.0 * math.pi / n)
        shape = np.cos(Z1 * theta) + 0.3 * np.sin(2 * Z1 * theta) + 0.5 * np.cos(theta)
        self.angle_rad = theta
        self.stiffness_n_per_m = mean * (1.0 + amplitude * shape)
        self.pairs_in_contact = np.where(np.cos(Z1 * theta) > 0, 3, 2).astype(np.uint8)
        self.tangent_n_per_m = (
            None if tangent_mean is None else tangent_mean * (1.0 + 0.8 * amplitude * shape)
        )
        k = self.stiffness_n_per_m
        self.summary = {
            "mean_n_per_m": float(k.mean()),
            "min_n_per_m": float(k.min()),
            "max_n_per_m": float(k.max()),
            "model": model,
        }


@pytest.fixture(scope="module")
def paper() -> FakeStiffness:
    return FakeStiffness(PAPER_MEAN, 0.02, "paper")


@pytest.fixture(scope="module")
def coupled() -> FakeStiffness:
    return FakeStiffness(COUPLED_MEAN, 0.01, "coupled", COUPLED_TANGENT_MEAN)


@pytest.fixture(scope="module")
def rs() -> Any:
    """ROSS 3.0 or later; the tests that need it skip without it."""
    try:
        ross = pytest.importorskip("ross")
    except ValueError as err:  # ROSS 2.3 with plotly 6 fails so on import
        pytest.skip(f"ross fails to import: {type(err).__name__}: {err}"[:300])
    found = str(getattr(ross, "__version__", "0"))
    if gr._version(found) < (3, 0):
        pytest.skip(
            f"ROSS {found} installed; geardyn.ross needs ROSS >= 3.0 (Python >= 3.12; "
            "pip gives 2.x on older Pythons)"
        )
    return ross


# --------------------------------------------------------------------------
# Without ROSS
# --------------------------------------------------------------------------


def test_missing_ross_raises_import_error_naming_the_pip_package(
    monkeypatch: pytest.MonkeyPatch, paper: FakeStiffness
) -> None:
    # None in sys.modules makes `import ross` fail as if it were not installed.
    monkeypatch.setitem(sys.modules, "ross", None)
    calls = [
        lambda: gr.gear_elements(GEOMETRY, 0, 0),
        lambda: gr.multi_rotor(GEOMETRY, paper, object(), object(), 0, 0),
        lambda: gr.ross_native_mesh_stiffness(GEOMETRY, E_GPA, POISSON),
    ]
    for call in calls:
        with pytest.raises(ImportError, match=r"pip install ross-rotordynamics"):
            call()
    # The pure conversions need no ROSS.
    assert gr.ross_mesh_stiffness(paper, GEOMETRY) == pytest.approx(
        PAPER_MEAN * FACTOR["helical"], rel=1e-12
    )


def test_ross_2_is_refused_with_the_version_it_needs(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    old = ModuleType("ross")
    old.__version__ = "2.3.0"  # type: ignore[attr-defined]
    monkeypatch.setitem(sys.modules, "ross", old)
    with pytest.raises(ImportError, match=r"ROSS >= 3\.0.*found 2\.3\.0"):
        gr.gear_elements(GEOMETRY, 0, 0)


def test_the_adapter_does_not_import_ross() -> None:
    code = textwrap.dedent(
        f"""
        import importlib.util, sys
        spec = importlib.util.spec_from_file_location("m", {str(ROSS_PY)!r})
        m = importlib.util.module_from_spec(spec)
        sys.modules["m"] = m
        spec.loader.exec_module(m)
        m.ross_mesh_geometry({{"pinion": {{"teeth": 29, "base_radius_mm": 95.0}},
                              "gear": {{"teeth": 69, "base_radius_mm": 228.0}},
                              "center_distance_mm": 365.0,
                              "working_pressure_angle_deg": 27.4,
                              "base_helix_angle_deg": 17.9}})
        assert "ross" not in sys.modules, "ross imported"
        print("ok")
        """
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=False)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "ok"


def test_geometry_given_to_ross_is_the_scenarios_and_keeps_the_torsional_lever() -> None:
    helical = gr.ross_mesh_geometry(GEOMETRY, "helical")
    # No profile shift: the working pitch circle is the reference one, where
    # the scenario gives beta = 20 deg and alpha_n = 26 deg (paper.toml).
    assert math.degrees(helical.helix_angle_rad) == pytest.approx(20.0, abs=1e-9)
    assert math.degrees(helical.pressure_angle_rad) == pytest.approx(26.0, abs=1e-9)
    for which, rb in (("pinion", RB1), ("gear", RB2)):
        d = helical.pitch_diameter_m(which)
        assert d == pytest.approx(2e-3 * GEOMETRY[which]["pitch_radius_mm"], rel=1e-12)
        # ROSS's torsional lever r cos(a) cos(b) is r_b cos(beta_b).
        lever = d / 2 * math.cos(helical.pressure_angle_rad) * math.cos(helical.helix_angle_rad)
        assert lever == pytest.approx(rb * math.cos(BETA_B), rel=1e-12)
        # ROSS's radial direction cosine sin(alpha_n) is the transverse
        # line of action's radial part sin(alpha_t) cos(beta_b).
        assert math.sin(helical.pressure_angle_rad) == pytest.approx(
            math.sin(ALPHA_WT) * math.cos(BETA_B), rel=1e-12
        )
    total = helical.pinion_pitch_diameter_m + helical.gear_pitch_diameter_m
    assert total / 2 == pytest.approx(GEOMETRY["center_distance_mm"] * 1e-3, rel=1e-14)
    assert helical.stiffness_factor == pytest.approx(1 / math.cos(BETA_B) ** 2)

    transverse = gr.ross_mesh_geometry(GEOMETRY, "transverse")
    assert transverse.helix_angle_rad == 0.0
    assert transverse.stiffness_factor == 1.0
    # ROSS's base radius pitch_diameter cos(pr_angle) / 2 is geardyn's.
    rb = transverse.pinion_pitch_diameter_m / 2 * math.cos(transverse.pressure_angle_rad)
    assert rb == pytest.approx(RB1, rel=1e-12)
    with pytest.raises(ValueError, match="coupling"):
        gr.ross_mesh_geometry(GEOMETRY, "normal")


@pytest.mark.parametrize("coupling", ["helical", "transverse"])
def test_scalar_stiffness_is_geardyns_projected(
    paper: FakeStiffness, coupled: FakeStiffness, coupling: str
) -> None:
    f = FACTOR[coupling]
    for kind in ("mean", "min", "max"):
        got = gr.ross_mesh_stiffness(paper, GEOMETRY, kind, coupling=coupling)
        assert got == f * paper.summary[f"{kind}_n_per_m"]
    # The mean is the mean of the curve over the revolution.
    assert gr.ross_mesh_stiffness(paper, GEOMETRY, coupling=coupling) == pytest.approx(
        f * PAPER_MEAN, rel=1e-12
    )
    tangent = gr.ross_mesh_stiffness(coupled, GEOMETRY, source="tangent", coupling=coupling)
    assert tangent == pytest.approx(f * COUPLED_TANGENT_MEAN, rel=1e-12)
    with pytest.raises(ValueError, match="tangent"):
        gr.ross_mesh_stiffness(paper, GEOMETRY, source="tangent")
    with pytest.raises(ValueError, match="kind"):
        gr.ross_mesh_stiffness(paper, GEOMETRY, "median")


def test_curve_spans_the_driving_rotors_angle_over_a_pinion_revolution(
    paper: FakeStiffness,
) -> None:
    k = paper.stiffness_n_per_m
    f = FACTOR["helical"]
    curve = gr.ross_mesh_stiffness(paper, GEOMETRY, "curve")
    assert curve.period_rad == 2 * math.pi
    assert curve.theta_rad[0] == 0.0 and curve.theta_rad[-1] == 2 * math.pi
    np.testing.assert_allclose(curve.theta_rad[:-1], paper.angle_rad, rtol=1e-14)
    np.testing.assert_allclose(curve.stiffness_n_per_m[:-1], f * k, rtol=1e-15)
    assert curve.stiffness_n_per_m[-1] == curve.stiffness_n_per_m[0]
    assert curve.mean_n_per_m == pytest.approx(f * PAPER_MEAN, rel=1e-12)
    # The gear driving: one pinion revolution is z1/z2 of the gear's.
    by_gear = gr.ross_mesh_stiffness(paper, GEOMETRY, "curve", driving="gear")
    assert by_gear.period_rad == pytest.approx(2 * math.pi * Z1 / Z2, rel=1e-15)
    np.testing.assert_allclose(by_gear.theta_rad[:-1], paper.angle_rad * Z1 / Z2, rtol=1e-13)
    np.testing.assert_array_equal(by_gear.stiffness_n_per_m, curve.stiffness_n_per_m)


def test_gear_inertia_is_a_hollow_cylinder() -> None:
    g = GEOMETRY["pinion"]
    r, ri, b = (g[k] * 1e-3 for k in ("pitch_radius_mm", "bore_radius_mm", "face_width_mm"))
    inertia = gr.GearInertia.hollow_cylinder(GEOMETRY, "pinion", DENSITY)
    # Independent: the annulus's volume and inertia by radial quadrature.
    rr = np.linspace(ri, r, 20001)
    dm = DENSITY * 2 * math.pi * rr * b

    def trapezoid(f: np.ndarray) -> float:
        return float(np.sum(0.5 * (f[1:] + f[:-1]) * np.diff(rr)))

    m = trapezoid(dm)
    ip = trapezoid(dm * rr**2)
    assert inertia.mass_kg == pytest.approx(m, rel=1e-8)
    assert inertia.polar_kg_m2 == pytest.approx(ip, rel=1e-8)
    assert inertia.diametral_kg_m2 == pytest.approx(ip / 2 + m * b**2 / 12, rel=1e-8)
    given = gr.GearInertia.from_mass(GEOMETRY, "pinion", 9.65, 0.07)
    assert (given.mass_kg, given.polar_kg_m2) == (9.65, 0.07)


# --------------------------------------------------------------------------
# With ROSS
# --------------------------------------------------------------------------


def _stiff_rotor(rs: Any) -> Any:
    """One short shaft on two stiff bearings: rigid next to the mesh.

    Shaft: torsion G J / L = 4.9e11 N m/rad against the mesh's
    K r_b2^2 ~ 7e7 N m/rad, polar inertia 6e-6 kg m^2 against the gears'
    ~0.1-2 kg m^2; bearings 1e14 N/m against K ~ 1e9 N/m.
    """
    rigid = rs.Material(name="rigid_light", rho=100.0, E=2e17, G_s=8e16)
    shaft = [rs.ShaftElement(L=0.1, idl=0.0, odl=0.05, material=rigid)]
    bearings = [rs.BearingElement(n=n, kxx=1e14, kyy=1e14, kzz=1e14, cxx=0.0) for n in (0, 1)]
    return rs.Rotor(shaft, [], bearings)


SHAFT_POLAR = 100.0 * math.pi * 0.05**4 / 32 * 0.1  # rho J L of _stiff_rotor [kg m^2]


def _example_rotors(rs: Any) -> tuple[Any, Any]:
    """ROSS's MultiRotor docstring rotors, without their gears.

    Rotor 1 (generator, disk, bearings at nodes 0 and 3; the gear goes to its
    node 4) and rotor 2 (turbine at node 2, bearings at nodes 1 and 3; the
    pinion goes to its node 0), as ``ross.MultiRotor``'s example builds them.
    """
    steel = rs.materials.steel
    shaft1 = [
        rs.ShaftElement(L=L, idl=0.0, odl=d, material=steel)
        for L, d in zip([0.1, 4.24, 1.16, 0.3], [0.3, 0.3, 0.22, 0.22])
    ]
    rotor1 = rs.Rotor(
        shaft1,
        [
            rs.DiskElement(n=1, m=525.7, Id=16.1, Ip=32.2),
            rs.DiskElement(n=2, m=116.04, Id=3.115, Ip=6.23),
        ],
        [
            rs.BearingElement(n=0, kxx=183.9e6, kyy=200.4e6, cxx=3e3),
            rs.BearingElement(n=3, kxx=183.9e6, kyy=200.4e6, cxx=3e3),
        ],
    )
    shaft2 = [rs.ShaftElement(L=L, idl=0.0, odl=0.15, material=steel) for L in [0.3, 5, 0.1]]
    rotor2 = rs.Rotor(
        shaft2,
        [rs.DiskElement(n=2, m=7.45, Id=0.0745, Ip=0.149)],
        [
            rs.BearingElement(n=1, kxx=10.1e6, kyy=41.6e6, cxx=3e3),
            rs.BearingElement(n=3, kxx=10.1e6, kyy=41.6e6, cxx=3e3),
        ],
    )
    return rotor1, rotor2


def _mesh_part(model: Any, matrix: str) -> np.ndarray:
    """The mesh's part of K(0) or C(0): the model's less the two rotors'."""
    full = getattr(model, matrix)(0)
    a = getattr(model.rotors["driving"], matrix)(0)
    b = getattr(model.rotors["driven"], matrix)(0)
    blocks = np.zeros_like(full)
    blocks[: a.shape[0], : a.shape[0]] = a
    blocks[a.shape[0] :, a.shape[0] :] = b
    return np.asarray(full - blocks)


def _dofs(gear: Any) -> list[int]:
    return [int(i) for i in gear.dof_global_index.values()]


@pytest.mark.parametrize("coupling", ["helical", "transverse"])
def test_ross_mesh_stiffness_matrix_is_geardyns(
    rs: Any, coupled: FakeStiffness, coupling: str
) -> None:
    rotor1, rotor2 = _example_rotors(rs)
    model = gr.multi_rotor(
        GEOMETRY,
        coupled,
        rotor2,
        rotor1,
        pinion_node=0,
        gear_node=4,
        coupling=coupling,
        driving="gear",
        position="below",
    )
    k = COUPLED_MEAN
    assert model.mesh.stiffness == pytest.approx(FACTOR[coupling] * k, rel=1e-12)
    # The gear (rotor 1) drives, as in ROSS's example.
    assert model.mesh.driving_gear.n_teeth == Z2
    dk = _mesh_part(model, "K")
    g = _dofs(model.mesh.driving_gear)  # gear: r_b2
    p = _dofs(model.mesh.driven_gear)  # pinion: r_b1
    # Torsion: K on the base-circle arcs, geardyn's r_b from its geometry.
    assert dk[g[5], g[5]] == pytest.approx(k * RB2**2, rel=1e-12)
    assert dk[p[5], p[5]] == pytest.approx(k * RB1**2, rel=1e-12)
    assert abs(dk[g[5], p[5]]) == pytest.approx(k * RB1 * RB2, rel=1e-12)
    # Translation in the transverse plane: K along the transverse line of
    # action u = (sin alpha_wt, cos alpha_wt) (x along the centre line).
    u = np.array([math.sin(ALPHA_WT), math.cos(ALPHA_WT)])
    for dofs in (g, p):
        block = dk[np.ix_(dofs[:2], dofs[:2])]
        np.testing.assert_allclose(np.abs(block), k * np.outer(u, u), rtol=1e-12)
    # The user's rotors are left without gears.
    assert not any(isinstance(d, rs.GearElement) for d in rotor1.disk_elements)
    assert not any(isinstance(d, rs.GearElement) for d in rotor2.disk_elements)


def _torsional_closed_form(k: float, model: Any) -> float:
    """Two inertias on the mesh spring acting on their base-circle arcs.

    ``omega^2 = K (r_b1^2 / J_1 + r_b2^2 / J_2)``: the relative coordinate
    ``r_b1 theta_1 - r_b2 theta_2`` of two free inertias coupled by a spring
    ``K`` (the two-rotor torsional system, e.g. Rao, Mechanical Vibrations,
    5th ed., sec. 6.3; geared: Den Hartog, Mechanical Vibrations, sec. 5.3),
    with ``J_i`` the gear and its (rigid) shaft.
    """
    j1 = model.mesh.driving_gear.Ip + SHAFT_POLAR
    j2 = model.mesh.driven_gear.Ip + SHAFT_POLAR
    return math.sqrt(k * (RB1**2 / j1 + RB2**2 / j2))


def _lowest_mode(model: Any) -> float:
    modal = model.run_modal(speed=0, num_modes=12)
    wn = np.sort(np.asarray(modal.wn))
    return float(wn[wn > 1.0][0])


@pytest.mark.parametrize("coupling", ["helical", "transverse"])
def test_torsional_mode_follows_the_mesh_stiffness(
    rs: Any, paper: FakeStiffness, coupled: FakeStiffness, coupling: str
) -> None:
    got = {}
    for name, result, mean in (("paper", paper, PAPER_MEAN), ("coupled", coupled, COUPLED_MEAN)):
        model = gr.multi_rotor(
            GEOMETRY, result, _stiff_rotor(rs), _stiff_rotor(rs), 0, 0, coupling=coupling
        )
        w = _lowest_mode(model)
        # The rigid shafts and bearings move it by about 1e-5.
        assert w == pytest.approx(_torsional_closed_form(mean, model), rel=1e-4)
        got[name] = w
    assert got["paper"] / got["coupled"] == pytest.approx(
        math.sqrt(PAPER_MEAN / COUPLED_MEAN), rel=1e-4
    )


@pytest.mark.parametrize("coupling", ["helical", "transverse"])
def test_mesh_damping_is_geardyns(rs: Any, coupled: FakeStiffness, coupling: str) -> None:
    zeta = 0.03

    def build() -> Any:
        return gr.multi_rotor(
            GEOMETRY,
            coupled,
            _stiff_rotor(rs),
            _stiff_rotor(rs),
            0,
            0,
            coupling=coupling,
            mesh_damping_ratio=zeta,
        )

    if "mesh_damping_ratio" not in inspect.signature(rs.MultiRotor).parameters:
        # ROSS 3.0: no mesh damping ratio; refused rather than dropped.
        with pytest.raises(ValueError, match=r"ROSS >= 3\.1"):
            build()
        return
    model = build()
    i1, i2 = model.mesh.driving_gear.Ip, model.mesh.driven_gear.Ip
    # geardyn: c_m = 2 zeta sqrt(K m_e), m_e = I1 I2 / (I1 r_b2^2 + I2 r_b1^2).
    m_e = i1 * i2 / (i1 * RB2**2 + i2 * RB1**2)
    c = 2 * zeta * math.sqrt(COUPLED_MEAN * m_e)
    dc = _mesh_part(model, "C")
    p = _dofs(model.mesh.driving_gear)
    assert dc[p[5], p[5]] == pytest.approx(c * RB1**2, rel=1e-12)


@pytest.fixture(scope="module")
def native(rs: Any) -> Any:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return gr.ross_native_mesh_stiffness(GEOMETRY, E_GPA, POISSON, DENSITY)


def test_ross_own_stiffness_differs_and_the_override_takes_effect(
    rs: Any, native: Any, paper: FakeStiffness, coupled: FakeStiffness
) -> None:
    # ROSS's contact ratio of the transverse section is geardyn's.
    eps = GEOMETRY["contact_ratio"]["transverse"]
    assert native.contact_ratio == pytest.approx(eps, rel=1e-9)
    # Its constant: eps_alpha b E1 E2 / (9 (E1 + E2)), ROSS's Mesh.
    e = E_GPA * 1e9
    b = GEOMETRY["common_face_width_mm"] * 1e-3
    assert native.constant_n_per_m == pytest.approx(eps * b * e / 18, rel=1e-12)
    ratio_coupled = native.tvms_mean_n_per_m / COUPLED_MEAN
    ratio_paper = native.tvms_mean_n_per_m / PAPER_MEAN
    print(
        f"\nROSS constant {native.constant_n_per_m:.4e}, TVMS mean "
        f"{native.tvms_mean_n_per_m:.4e} (min {native.tvms_min_n_per_m:.4e}, max "
        f"{native.tvms_max_n_per_m:.4e}) N/m; geardyn paper {PAPER_MEAN:.4e}, "
        f"coupled {COUPLED_MEAN:.4e} N/m; TVMS/coupled {ratio_coupled:.3f}, "
        f"TVMS/paper {ratio_paper:.3f}, constant/coupled "
        f"{native.constant_n_per_m / COUPLED_MEAN:.3f}"
    )
    # ROSS's uncoupled potential-energy curve is stiffer than the coupled
    # model (1.42 for this pair, the size of the potential-energy models'
    # excess over FE) and near the paper's uncoupled one (1.04).
    assert 1.2 < ratio_coupled < 1.7
    assert 0.85 < ratio_paper < 1.25

    # The same gears and rotors, coupled by ROSS on its own and by geardyn:
    # the torsional mode moves by the square root of the stiffness ratio.
    pinion, gear = (
        rs.GearElementTVMS(
            n=0,
            material=rs.Material(name="m", rho=DENSITY, E=e, Poisson=POISSON),
            width=b,
            bore_diameter=2e-3 * GEOMETRY[w]["bore_radius_mm"],
            module=GEOMETRY["transverse_module_mm"] * 1e-3,
            n_teeth=GEOMETRY[w]["teeth"],
            pr_angle=ALPHA_WT,
            # The tip and root radii of the scenario (h_a* m_n = m_t cos beta).
            addendum_coeff=math.cos(math.radians(20.0)),
            tip_clearance_coeff=0.25 * math.cos(math.radians(20.0)),
        )
        for w in ("pinion", "gear")
    )
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        own = rs.MultiRotor(
            _stiff_rotor(rs).add_elements([pinion]),
            _stiff_rotor(rs).add_elements([gear]),
            coupled_nodes=(0, 0),
        )
    inertia = {
        w: gr.GearInertia(el.m, el.Ip, el.Id) for w, el in (("pinion", pinion), ("gear", gear))
    }
    ours = gr.multi_rotor(
        GEOMETRY,
        coupled,
        _stiff_rotor(rs),
        _stiff_rotor(rs),
        0,
        0,
        coupling="transverse",
        pinion_inertia=inertia["pinion"],
        gear_inertia=inertia["gear"],
    )
    assert own.mesh.stiffness == pytest.approx(native.constant_n_per_m, rel=1e-9)
    assert ours.mesh.stiffness == pytest.approx(COUPLED_MEAN, rel=1e-12)
    assert abs(ours.mesh.stiffness / own.mesh.stiffness - 1) > 0.05
    w_own, w_ours = _lowest_mode(own), _lowest_mode(ours)
    assert w_ours / w_own == pytest.approx(
        math.sqrt(COUPLED_MEAN / native.constant_n_per_m), rel=1e-4
    )
    assert w_ours == pytest.approx(_torsional_closed_form(COUPLED_MEAN, ours), rel=1e-4)


@pytest.mark.parametrize("driving", ["pinion", "gear"])
def test_time_response_follows_geardyns_curve(rs: Any, paper: FakeStiffness, driving: str) -> None:
    f = FACTOR["helical"]
    model = gr.multi_rotor(
        GEOMETRY, paper, _stiff_rotor(rs), _stiff_rotor(rs), 0, 0, kind="curve", driving=driving
    )
    assert model.update_mesh_stiffness
    assert model.mesh.stiffness == pytest.approx(f * PAPER_MEAN, rel=1e-12)
    scale = 1.0 if driving == "pinion" else Z1 / Z2
    k = f * paper.stiffness_n_per_m
    theta = paper.angle_rad * scale
    idx = np.arange(0, theta.size - 1, 37)
    at_samples = np.array([model.mesh.interpolate_stiffness(t) for t in theta[idx]])
    np.testing.assert_allclose(at_samples, k[idx], rtol=1e-12)
    mid = 0.5 * (theta[idx] + theta[idx + 1])
    between = np.array([model.mesh.interpolate_stiffness(t) for t in mid])
    np.testing.assert_allclose(between, 0.5 * (k[idx] + k[idx + 1]), rtol=1e-9)
    # Periodic over one pinion revolution (not over a mesh period).
    period = 2 * math.pi * scale
    later = np.array([model.mesh.interpolate_stiffness(t + 3 * period) for t in mid])
    np.testing.assert_allclose(later, between, rtol=1e-9)

    if driving == "pinion":
        # ROSS's Newmark integration sets mesh.stiffness from the curve at
        # each step: after it, the value at the last angle omega t_end.
        omega, t_end = 300.0, 0.002
        t = np.linspace(0.0, t_end, 21)
        force = np.zeros((t.size, model.ndof))
        model.run_time_response(omega, force, t, method="newmark")
        expected = f * np.interp(
            omega * t_end,
            np.append(paper.angle_rad, 2 * math.pi),
            np.append(paper.stiffness_n_per_m, paper.stiffness_n_per_m[0]),
        )
        assert model.mesh.stiffness == pytest.approx(expected, rel=1e-9)


def test_backlash_table_follows_geardyns_curve(rs: Any, paper: FakeStiffness) -> None:
    model = gr.multi_rotor(
        GEOMETRY,
        paper,
        _stiff_rotor(rs),
        _stiff_rotor(rs),
        0,
        0,
        kind="curve",
        backlash={
            "enable": True,
            "initial_value": 40e-6,
            "error_amp": 0.0,
            "smooth_operator": False,
            "sigma": 1e4,
        },
    )
    k = FACTOR["helical"] * paper.stiffness_n_per_m
    idx = np.arange(0, k.size, 113)
    for cr in (1.2, 1.36, 2.0):
        got = [model.mesh.backlash.interpolate_stiffness(paper.angle_rad[i], cr) for i in idx]
        np.testing.assert_allclose(got, k[idx], rtol=1e-12)


def test_refuses_what_it_would_override(rs: Any, paper: FakeStiffness) -> None:
    with pytest.raises(TypeError, match="gear_mesh_stiffness"):
        gr.multi_rotor(
            GEOMETRY, paper, _stiff_rotor(rs), _stiff_rotor(rs), 0, 0, gear_mesh_stiffness=1e8
        )
    pinion, _ = gr.gear_elements(GEOMETRY, 0, 0)
    with pytest.raises(ValueError, match="already has a GearElement"):
        gr.multi_rotor(
            GEOMETRY, paper, _stiff_rotor(rs).add_elements([pinion]), _stiff_rotor(rs), 0, 0
        )
    with pytest.raises(ValueError, match="not a node"):
        gr.multi_rotor(GEOMETRY, paper, _stiff_rotor(rs), _stiff_rotor(rs), 7, 0)


# --------------------------------------------------------------------------
# With the built geardyn
# --------------------------------------------------------------------------


def _num_close(a: Any, b: Any) -> bool:
    if isinstance(a, dict):
        return isinstance(b, dict) and all(_num_close(a[k], b[k]) for k in a)
    if isinstance(a, float):
        return math.isclose(a, float(b), rel_tol=1e-12, abs_tol=1e-12)
    return bool(a == b)


def test_stand_ins_are_geardyns() -> None:
    pytest.importorskip("geardyn._native")
    import geardyn

    s = geardyn.Scenario.builtin()
    assert _num_close(GEOMETRY, geardyn.geometry(s))
    assert (
        s["material.youngs_modulus_gpa"],
        s["material.poisson_ratio"],
        s["material.density_kg_per_m3"],
    ) == (E_GPA, POISSON, DENSITY)
    k = geardyn.stiffness(s)
    assert k.summary["model"] == "paper"
    assert k.summary["mean_n_per_m"] == pytest.approx(PAPER_MEAN, rel=1e-9)
    c = geardyn.stiffness(s, model="coupled")
    assert c.summary["model"] == "coupled"
    assert c.summary["mean_n_per_m"] == pytest.approx(COUPLED_MEAN, rel=1e-9)


def test_geardyn_results_go_into_ross(rs: Any) -> None:
    pytest.importorskip("geardyn._native")
    import geardyn

    s = geardyn.Scenario.builtin()
    geometry = geardyn.geometry(s)
    result = geardyn.stiffness(s, model="coupled")
    mean = float(np.mean(result.stiffness_n_per_m))
    assert gr.ross_mesh_stiffness(result, geometry) == pytest.approx(
        mean / math.cos(BETA_B) ** 2, rel=1e-9
    )
    inertia = {
        w: gr.GearInertia.from_mass(geometry, w, s[f"dynamics.{w}.mass_kg"])
        for w in ("pinion", "gear")
    }
    model = gr.multi_rotor(
        geometry,
        result,
        _stiff_rotor(rs),
        _stiff_rotor(rs),
        0,
        0,
        kind="curve",
        pinion_inertia=inertia["pinion"],
        gear_inertia=inertia["gear"],
    )
    assert _lowest_mode(model) == pytest.approx(_torsional_closed_form(mean, model), rel=1e-4)
    k = np.asarray(result.stiffness_n_per_m) / math.cos(BETA_B) ** 2
    got = [model.mesh.interpolate_stiffness(a) for a in result.angle_rad[::97]]
    np.testing.assert_allclose(got, k[::97], rtol=1e-12)

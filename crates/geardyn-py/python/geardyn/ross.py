"""geardyn's mesh stiffness in a ROSS multi-rotor (gear-rotor-bearing) model.

`ROSS <https://github.com/petrobras/ross>`_ (PyPI ``ross-rotordynamics``)
couples two rotors through a gear mesh in ``ross.MultiRotor``: a
``GearElement`` on each rotor and a ``Mesh`` between them whose stiffness
``k`` multiplies ROSS's lateral-torsional coupling matrix (Stringer 2008).
This module lets ROSS use geardyn's mesh stiffness for ``k``, and geardyn's
geometry for the gears, instead of ROSS's own:

- :func:`ross_mesh_stiffness`: a geardyn stiffness result as the number (or
  the curve) ROSS takes, in N/m, projected to ROSS's mesh direction;
- :func:`gear_elements`: the two ``ross.GearElement`` of the pair at the
  nodes you name, from geardyn's geometry;
- :func:`multi_rotor`: your two ROSS rotors (shafts, bearings, disks; no
  gears) with those gears added and coupled by geardyn's stiffness;
- :func:`set_mesh_stiffness_curve`: geardyn's curve over the pinion
  revolution put into an existing ``MultiRotor`` for ROSS's time responses;
- :func:`ross_native_mesh_stiffness`: what ROSS computes on its own for the
  same pair, for comparison.

ROSS is imported only inside these functions: ``geardyn`` works without it,
and they raise :class:`ImportError` naming ``pip install ross-rotordynamics``
when it is missing. Written against ROSS 3.1.0 (Python >= 3.13) and checked
with 3.0.0 (Python >= 3.12; no mesh damping ratio); ROSS 2.x (what pip gives
on Python 3.11) has another MultiRotor API and is refused.

What ROSS does on its own (ROSS 3.1.0, ``ross/multi_rotor/mesh.py``):

- ``MultiRotor(..., gear_mesh_stiffness=k)`` takes a constant ``k`` [N/m]
  for every analysis (modal, frequency and time responses).
- Without it, ``Mesh`` computes the constant
  ``k = eps_alpha b E1 E2 / (9 (E1 + E2))`` (``eps_alpha b E / 18`` for equal
  moduli; ``eps_alpha`` ROSS's transverse contact ratio, ``b`` the width),
  which is what ``K`` (and so ``run_modal``) uses, also with
  ``GearElementTVMS``.
- With ``GearElementTVMS`` on both rotors it also tabulates a time-varying
  curve over one mesh period (1000 points): the spur potential-energy model
  of Ma et al. (2014) with the fillet foundation of Sainsot et al. (2004) and
  a constant Hertzian stiffness ``pi b E / (4 (1 - nu^2))``, each tooth
  independent of the others (no coupling through the gear bodies, load
  shared by stiffness). ``update_mesh_stiffness=True`` makes ROSS's time
  responses interpolate that curve at the driving rotor's angle at each step
  (in ``run_time_response(..., method="newmark")`` or with a speed array,
  ROSS's own integration; its default method, ``scipy.signal.lsim``, uses
  the constant).
- ``square_varying_stiffness`` gives a square wave about ``k`` instead.
- ROSS takes no user curve through its constructor. The curve geardyn
  supplies goes into the ``Mesh`` attributes that ``update_mesh_stiffness``
  reads (:func:`set_mesh_stiffness_curve`).

Conventions. geardyn's ``stiffness_n_per_m`` is ``K``, the stiffness along
the transverse line of action: the mesh force in the transverse plane over
the approach ``r_b1 theta_1 - r_b2 theta_2 (+ translations)`` along it, so
the torsional mesh stiffness of the pinion is ``K r_b1^2`` (geardyn's 6-DOF
model; ``K = k cos^2(beta_b)`` in the paper's model). ROSS's coupling
(``MultiRotor.compute_coupling_matrix``) uses the direction cosines
``(sin a, cos a cos b, sin a sin b)`` of its ``pr_angle`` ``a`` (normal
pressure angle) and ``helix_angle`` ``b`` and the lever arm
``pitch_diameter / 2``, so its torsional stiffness is
``k (r cos a cos b)^2``. With ``coupling="helical"`` the gears get the
working pitch radii ``r_w``, the normal working pressure angle ``alpha_wn``
and the working helix angle ``beta_w``; then
``r_w cos(alpha_wn) cos(beta_w) = r_b cos(beta_b)`` (the identity
``cos(alpha_n) cos(beta) = cos(alpha_t) cos(beta_b)``, e.g. ISO 21771:2007
eq. 24 with ``r_b = r cos(alpha_t)``), and ROSS gets
``k = K / cos^2(beta_b)``, the normal-direction stiffness. With
``coupling="transverse"`` ROSS sees the transverse section as a spur pair
(``pr_angle = alpha_wt``, ``helix_angle = 0``) and gets ``k = K``. Either
way ROSS's torsional mesh stiffness is ``K r_b1^2``, ``K r_b2^2``,
``-K r_b1 r_b2`` and its transverse-plane lateral one ``K`` along the
transverse line of action, exactly geardyn's. They differ in the axial
coupling: ``"transverse"`` has none; ``"helical"`` has ROSS's, whose axial
direction cosine ``sin(alpha_n) sin(beta)`` is not the unit normal's
``cos(alpha_n) sin(beta) = sin(beta_b)`` (ROSS 3.1.0; for the built-in pair
0.150 against 0.307), so its axial and tilting mesh terms are ROSS's, not
geardyn's.
"""

from __future__ import annotations

import importlib
import inspect
import json
import math
import warnings
from collections.abc import Mapping
from dataclasses import dataclass
from types import ModuleType
from typing import Any, Literal, Protocol, overload

import numpy as np
from numpy.typing import NDArray

__all__ = [
    "GearInertia",
    "RossMeshGeometry",
    "RossNativeStiffness",
    "RossStiffnessCurve",
    "gear_elements",
    "multi_rotor",
    "ross_mesh_geometry",
    "ross_mesh_stiffness",
    "ross_native_mesh_stiffness",
    "set_mesh_stiffness_curve",
]

Coupling = Literal["helical", "transverse"]
"""How the helical mesh enters ROSS (module docstring, "Conventions")."""
Which = Literal["pinion", "gear"]
Source = Literal["secant", "tangent"]
"""Which geardyn curve: ``stiffness_n_per_m`` or the coupled model's tangent."""
ScalarKind = Literal["mean", "min", "max"]
Kind = Literal["mean", "min", "max", "curve"]

_INSTALL_HINT = "geardyn.ross needs ROSS, the rotordynamics package: pip install ross-rotordynamics"
_DEFAULT_DENSITY = 7850.0
_MIN_ROSS = (3, 0)
# The keyword arguments of ross.MultiRotor that this module sets itself.
_OWNED_KWARGS = (
    "coupled_nodes",
    "gear_mesh_stiffness",
    "update_mesh_stiffness",
    "square_varying_stiffness",
    "mesh_damping_ratio",
)


class StiffnessResultLike(Protocol):
    """What this module reads of a ``geardyn.stiffness`` result."""

    @property
    def angle_rad(self) -> NDArray[np.float64]:
        """Pinion angle over one revolution, uniform from 0 [rad]."""

    @property
    def stiffness_n_per_m(self) -> NDArray[np.float64]:
        """Mesh stiffness along the transverse line of action [N/m]."""

    @property
    def summary(self) -> Mapping[str, Any]:
        """At least ``mean_n_per_m``, ``min_n_per_m``, ``max_n_per_m``, ``model``."""


def _version(text: str) -> tuple[int, ...]:
    """The leading numbers of a version string: "3.1.0rc1" -> (3, 1, 0)."""
    parts: list[int] = []
    for piece in text.split("."):
        digits = ""
        for ch in piece:
            if not ch.isdigit():
                break
            digits += ch
        if not digits:
            break
        parts.append(int(digits))
        if len(digits) < len(piece):
            break
    return tuple(parts)


def _ross() -> ModuleType:
    """Import ROSS (3.0 or later), or say how to install it."""
    try:
        rs = importlib.import_module("ross")
    except ImportError as err:
        raise ImportError(_INSTALL_HINT) from err
    found = str(getattr(rs, "__version__", "0"))
    if _version(found) < _MIN_ROSS:
        raise ImportError(
            f"geardyn.ross needs ROSS >= 3.0 (its MultiRotor API; ROSS 3.0 needs "
            f"Python >= 3.12, 3.1 Python >= 3.13), found {found}: "
            "pip install -U ross-rotordynamics"
        )
    return rs


# --------------------------------------------------------------------------
# Geometry
# --------------------------------------------------------------------------


@dataclass(frozen=True)
class RossMeshGeometry:
    """The pair as ROSS's ``GearElement`` and ``Mesh`` take it.

    Attributes
    ----------
    coupling : {"helical", "transverse"}
        How the helical mesh enters ROSS (module docstring).
    pinion_teeth, gear_teeth : int
        Numbers of teeth.
    pinion_pitch_diameter_m, gear_pitch_diameter_m : float
        ROSS's ``pitch_diameter`` [m]: the working pitch diameters
        ``2 a z_i / (z_1 + z_2)`` (``a`` the centre distance), so that ROSS's
        centre distance (sum of the pitch radii) is geardyn's.
    pressure_angle_rad : float
        ROSS's ``pr_angle`` [rad]: the normal working pressure angle
        ``alpha_wn`` (``"helical"``) or the transverse one ``alpha_wt``
        (``"transverse"``).
    helix_angle_rad : float
        ROSS's ``helix_angle`` [rad]: the helix angle at the working pitch
        circle ``beta_w`` (``"helical"``) or 0 (``"transverse"``). Always
        positive; the hand of the helix is not mapped.
    base_helix_angle_rad : float
        geardyn's ``beta_b`` [rad].
    transverse_pressure_angle_rad : float
        geardyn's working transverse pressure angle ``alpha_wt`` [rad].
    pinion_base_radius_m, gear_base_radius_m : float
        geardyn's base radii ``r_b`` [m].
    stiffness_factor : float
        ``k_ROSS = stiffness_factor * K_geardyn``: ``1 / cos^2(beta_b)``
        (``"helical"``) or 1 (``"transverse"``).
    """

    coupling: Coupling
    pinion_teeth: int
    gear_teeth: int
    pinion_pitch_diameter_m: float
    gear_pitch_diameter_m: float
    pressure_angle_rad: float
    helix_angle_rad: float
    base_helix_angle_rad: float
    transverse_pressure_angle_rad: float
    pinion_base_radius_m: float
    gear_base_radius_m: float
    stiffness_factor: float

    def pitch_diameter_m(self, which: Which) -> float:
        """ROSS's ``pitch_diameter`` of ``which`` [m]."""
        return self.pinion_pitch_diameter_m if which == "pinion" else self.gear_pitch_diameter_m

    def teeth(self, which: Which) -> int:
        """Number of teeth of ``which``."""
        return self.pinion_teeth if which == "pinion" else self.gear_teeth

    def base_radius_m(self, which: Which) -> float:
        """geardyn's base radius of ``which`` [m]."""
        return self.pinion_base_radius_m if which == "pinion" else self.gear_base_radius_m


def _check_coupling(coupling: str) -> None:
    if coupling not in ("helical", "transverse"):
        raise ValueError(f"coupling must be 'helical' or 'transverse', not {coupling!r}")


def _check_which(name: str, value: str) -> None:
    if value not in ("pinion", "gear"):
        raise ValueError(f"{name} must be 'pinion' or 'gear', not {value!r}")


def ross_mesh_geometry(
    geometry: Mapping[str, Any], coupling: Coupling = "helical"
) -> RossMeshGeometry:
    """The gear geometry ROSS takes, from geardyn's.

    Parameters
    ----------
    geometry : mapping
        ``geardyn.geometry(scenario)`` (the keys of ``geardyn geometry
        --json``; lengths in mm, angles in degrees).
    coupling : {"helical", "transverse"}, default "helical"
        How the helical mesh enters ROSS (module docstring).

    Returns
    -------
    RossMeshGeometry
        Pitch diameters [m], angles [rad] and the factor from geardyn's
        stiffness to ROSS's.

    Notes
    -----
    Working pitch radius ``r_wi = a z_i / (z_1 + z_2)``; helix angle at the
    working pitch circle ``tan(beta_w) = tan(beta_b) / cos(alpha_wt)``
    (``tan(beta_y) = tan(beta_b) r_y / r_b`` on any circle, with
    ``r_w / r_b = 1 / cos(alpha_wt)``); normal working pressure angle
    ``tan(alpha_wn) = tan(alpha_wt) cos(beta_w)`` (ISO 21771:2007, the
    transverse-normal relations of clause 4, applied on the working pitch
    circle).
    """
    _check_coupling(coupling)
    z1 = int(geometry["pinion"]["teeth"])
    z2 = int(geometry["gear"]["teeth"])
    a = float(geometry["center_distance_mm"]) * 1e-3
    alpha_wt = math.radians(float(geometry["working_pressure_angle_deg"]))
    beta_b = math.radians(float(geometry["base_helix_angle_deg"]))
    rw1 = a * z1 / (z1 + z2)
    rw2 = a * z2 / (z1 + z2)
    if coupling == "helical":
        beta_w = math.atan(math.tan(beta_b) / math.cos(alpha_wt))
        alpha_wn = math.atan(math.tan(alpha_wt) * math.cos(beta_w))
        pressure, helix, factor = alpha_wn, beta_w, 1.0 / math.cos(beta_b) ** 2
    else:
        pressure, helix, factor = alpha_wt, 0.0, 1.0
    return RossMeshGeometry(
        coupling=coupling,
        pinion_teeth=z1,
        gear_teeth=z2,
        pinion_pitch_diameter_m=2.0 * rw1,
        gear_pitch_diameter_m=2.0 * rw2,
        pressure_angle_rad=pressure,
        helix_angle_rad=helix,
        base_helix_angle_rad=beta_b,
        transverse_pressure_angle_rad=alpha_wt,
        pinion_base_radius_m=float(geometry["pinion"]["base_radius_mm"]) * 1e-3,
        gear_base_radius_m=float(geometry["gear"]["base_radius_mm"]) * 1e-3,
        stiffness_factor=factor,
    )


# --------------------------------------------------------------------------
# Stiffness
# --------------------------------------------------------------------------


@dataclass(frozen=True)
class RossStiffnessCurve:
    """A mesh stiffness curve in the form ROSS's ``Mesh`` interpolates.

    Attributes
    ----------
    theta_rad : ndarray
        Angle of the driving rotor [rad], uniform from 0 to ``period_rad``
        inclusive (the last point closes the period).
    stiffness_n_per_m : ndarray
        ROSS's ``k`` at each angle [N/m] (already times
        :attr:`RossMeshGeometry.stiffness_factor`); the last value repeats the
        first.
    period_rad : float
        The driving rotor's angle over one pinion revolution [rad]: ``2 pi``
        when the pinion drives, ``2 pi z_1 / z_2`` when the gear does.
    mean_n_per_m : float
        ROSS's ``k`` for the mean of geardyn's curve [N/m].
    """

    theta_rad: NDArray[np.float64]
    stiffness_n_per_m: NDArray[np.float64]
    period_rad: float
    mean_n_per_m: float


def _summary(result: Any) -> Mapping[str, Any]:
    summary = result.summary
    if isinstance(summary, str):
        parsed: Mapping[str, Any] = json.loads(summary)
        return parsed
    if not isinstance(summary, Mapping):
        raise TypeError(f"stiffness.summary must be a mapping, not {type(summary).__name__}")
    return summary


def _curve_values(result: Any, source: Source) -> NDArray[np.float64]:
    if source == "secant":
        values = result.stiffness_n_per_m
    elif source == "tangent":
        values = getattr(result, "tangent_n_per_m", None)
        if values is None:
            raise ValueError(
                "source='tangent' needs the coupled model's tangent stiffness "
                "(stiffness.model = 'coupled'); this result has none "
                f"(model {_summary(result).get('model')!r})"
            )
    else:
        raise ValueError(f"source must be 'secant' or 'tangent', not {source!r}")
    arr = np.asarray(values, dtype=np.float64)
    if arr.ndim != 1 or arr.size < 2:
        raise ValueError("a stiffness curve needs at least two samples")
    if not np.all(np.isfinite(arr)) or np.any(arr < 0.0):
        raise ValueError("the stiffness curve has negative or non-finite values")
    return arr


@overload
def ross_mesh_stiffness(
    stiffness: StiffnessResultLike,
    geometry: Mapping[str, Any],
    kind: ScalarKind = ...,
    *,
    coupling: Coupling = ...,
    source: Source = ...,
    driving: Which = ...,
) -> float: ...


@overload
def ross_mesh_stiffness(
    stiffness: StiffnessResultLike,
    geometry: Mapping[str, Any],
    kind: Literal["curve"],
    *,
    coupling: Coupling = ...,
    source: Source = ...,
    driving: Which = ...,
) -> RossStiffnessCurve: ...


def ross_mesh_stiffness(
    stiffness: StiffnessResultLike,
    geometry: Mapping[str, Any],
    kind: Kind = "mean",
    *,
    coupling: Coupling = "helical",
    source: Source = "secant",
    driving: Which = "pinion",
) -> float | RossStiffnessCurve:
    """geardyn's mesh stiffness as ROSS's ``Mesh`` stiffness.

    Parameters
    ----------
    stiffness : StiffnessResult
        ``geardyn.stiffness(scenario, ...)``: ``angle_rad`` (pinion angle over
        one revolution, uniform from 0), ``stiffness_n_per_m`` (``K`` along
        the transverse line of action [N/m]) and ``summary``.
    geometry : mapping
        ``geardyn.geometry(scenario)`` of the same scenario.
    kind : {"mean", "min", "max", "curve"}, default "mean"
        ``"mean"``: the mean over the revolution (``summary["mean_n_per_m"]``
        for the secant curve), the constant ROSS takes as
        ``gear_mesh_stiffness``; what ROSS's modal and frequency analyses
        use. ``"min"``/``"max"``: the extremes, same form. ``"curve"``: the
        whole curve over one pinion revolution (faults included), as ROSS's
        time responses interpolate it with ``update_mesh_stiffness=True``
        (:func:`set_mesh_stiffness_curve`); ROSS's constructor takes no user
        curve, and ROSS has no time-varying stiffness in ``run_modal``.
    coupling : {"helical", "transverse"}, default "helical"
        How the helical mesh enters ROSS: ``k = K / cos^2(beta_b)`` or
        ``k = K`` (module docstring).
    source : {"secant", "tangent"}, default "secant"
        ``"secant"``: ``stiffness_n_per_m``. ``"tangent"``: the coupled
        model's tangent stiffness ``tangent_n_per_m`` (the stiffness of small
        vibrations about the loaded mesh), when the result has it.
    driving : {"pinion", "gear"}, default "pinion"
        Which gear is on ROSS's driving rotor; for ``"curve"`` only, whose
        angles are the driving rotor's (``theta_gear = theta_pinion z_1 / z_2``
        when the gear drives).

    Returns
    -------
    float or RossStiffnessCurve
        ROSS's ``k`` [N/m], or the curve (:class:`RossStiffnessCurve`).

    Raises
    ------
    ValueError
        For an unknown ``kind``, ``source``, ``coupling`` or ``driving``, or
        ``source="tangent"`` on a result without a tangent curve.
    """
    _check_which("driving", driving)
    factor = ross_mesh_geometry(geometry, coupling).stiffness_factor
    values = _curve_values(stiffness, source)
    summary = _summary(stiffness)
    if kind in ("mean", "min", "max"):
        if source == "secant":
            return factor * float(summary[f"{kind}_n_per_m"])
        if kind == "mean":
            return factor * float(np.mean(values))
        return factor * float(np.min(values) if kind == "min" else np.max(values))
    if kind != "curve":
        raise ValueError(f"kind must be 'mean', 'min', 'max' or 'curve', not {kind!r}")
    angle = np.asarray(stiffness.angle_rad, dtype=np.float64)
    n = values.size
    if angle.shape != values.shape:
        raise ValueError("angle_rad and the stiffness curve differ in length")
    step = 2.0 * math.pi / n
    if abs(angle[0]) > 1e-12 or not np.allclose(np.diff(angle), step, rtol=1e-9, atol=0.0):
        raise ValueError("angle_rad must be uniform over one revolution from 0 (step 2 pi / n)")
    mean = float(summary["mean_n_per_m"]) if source == "secant" else float(values.mean())
    # Driving rotor's angle: the gear turns z1/z2 of the pinion's angle.
    scale = (
        1.0
        if driving == "pinion"
        else int(geometry["pinion"]["teeth"]) / int(geometry["gear"]["teeth"])
    )
    period = 2.0 * math.pi * scale
    theta = np.arange(n + 1, dtype=np.float64) * (period / n)
    theta[-1] = period
    k = factor * np.append(values, values[0])
    return RossStiffnessCurve(
        theta_rad=theta,
        stiffness_n_per_m=k,
        period_rad=period,
        mean_n_per_m=factor * mean,
    )


# --------------------------------------------------------------------------
# Gear elements
# --------------------------------------------------------------------------


@dataclass(frozen=True)
class GearInertia:
    """Mass and moments of inertia of a gear, as ROSS's ``GearElement`` takes.

    Attributes
    ----------
    mass_kg : float
        Mass ``m`` [kg].
    polar_kg_m2 : float
        Polar moment of inertia ``I_p`` [kg m^2] (about the axis).
    diametral_kg_m2 : float
        Diametral moment of inertia ``I_d`` [kg m^2] (about a diameter).
    """

    mass_kg: float
    polar_kg_m2: float
    diametral_kg_m2: float

    @classmethod
    def hollow_cylinder(
        cls,
        geometry: Mapping[str, Any],
        which: Which,
        density_kg_per_m3: float = _DEFAULT_DENSITY,
    ) -> GearInertia:
        """A hollow cylinder between the bore and the reference pitch radius.

        ``m = rho pi b (r^2 - r_i^2)``, ``I_p = m (r^2 + r_i^2) / 2``,
        ``I_d = I_p / 2 + m b^2 / 12`` (Friswell et al. 2010, appendix 1, as
        ROSS's ``GearElement.from_geometry``; ``r`` the pitch radius, ``r_i``
        the bore radius, ``b`` the gear's face width).

        Parameters
        ----------
        geometry : mapping
            ``geardyn.geometry(scenario)``.
        which : {"pinion", "gear"}
            The gear.
        density_kg_per_m3 : float, default 7850
            Density [kg/m^3] (the scenario's ``material.density_kg_per_m3``).
        """
        _check_which("which", which)
        g = geometry[which]
        r = float(g["pitch_radius_mm"]) * 1e-3
        ri = float(g["bore_radius_mm"]) * 1e-3
        b = float(g["face_width_mm"]) * 1e-3
        m = density_kg_per_m3 * math.pi * b * (r**2 - ri**2)
        return cls.from_mass(geometry, which, m)

    @classmethod
    def from_mass(
        cls,
        geometry: Mapping[str, Any],
        which: Which,
        mass_kg: float,
        polar_kg_m2: float | None = None,
    ) -> GearInertia:
        """A given mass (and polar inertia), the rest from the geometry.

        ``I_p = m (r^2 + r_i^2) / 2`` when not given (geardyn's rule for
        ``dynamics.*.inertia_kg_m2`` left out: a hollow cylinder between the
        bore and the pitch radius), ``I_d = I_p / 2 + m b^2 / 12`` (Friswell
        et al. 2010, appendix 1).

        Parameters
        ----------
        geometry : mapping
            ``geardyn.geometry(scenario)``.
        which : {"pinion", "gear"}
            The gear.
        mass_kg : float
            Mass [kg] (e.g. the scenario's ``dynamics.pinion.mass_kg``).
        polar_kg_m2 : float, optional
            Polar moment of inertia [kg m^2].
        """
        _check_which("which", which)
        if not mass_kg > 0.0:
            raise ValueError(f"mass_kg must be positive, not {mass_kg}")
        g = geometry[which]
        r = float(g["pitch_radius_mm"]) * 1e-3
        ri = float(g["bore_radius_mm"]) * 1e-3
        b = float(g["face_width_mm"]) * 1e-3
        ip = mass_kg * (r**2 + ri**2) / 2.0 if polar_kg_m2 is None else polar_kg_m2
        if not ip > 0.0:
            raise ValueError(f"polar_kg_m2 must be positive, not {ip}")
        return cls(
            mass_kg=float(mass_kg),
            polar_kg_m2=float(ip),
            diametral_kg_m2=float(ip / 2.0 + mass_kg * b**2 / 12.0),
        )


def gear_elements(
    geometry: Mapping[str, Any],
    pinion_node: int,
    gear_node: int,
    *,
    coupling: Coupling = "helical",
    pinion_inertia: GearInertia | None = None,
    gear_inertia: GearInertia | None = None,
    density_kg_per_m3: float = _DEFAULT_DENSITY,
) -> tuple[Any, Any]:
    """ROSS gear elements of a geardyn pair.

    Parameters
    ----------
    geometry : mapping
        ``geardyn.geometry(scenario)``.
    pinion_node, gear_node : int
        Node of the pinion on its rotor, of the gear on its rotor.
    coupling : {"helical", "transverse"}, default "helical"
        How the helical mesh enters ROSS (module docstring).
    pinion_inertia, gear_inertia : GearInertia, optional
        Mass and inertias; by default :meth:`GearInertia.hollow_cylinder`.
    density_kg_per_m3 : float, default 7850
        Density for the default inertias [kg/m^3].

    Returns
    -------
    (ross.GearElement, ross.GearElement)
        Pinion and gear: ``n_teeth``, ``pitch_diameter`` [m], ``pr_angle``
        and ``helix_angle`` [rad] from :func:`ross_mesh_geometry`; ``m``
        [kg], ``Ip``, ``Id`` [kg m^2]. No ``bore_diameter``: ROSS's own
        stiffness formula is not wanted (and would need it).
    """
    rs = _ross()
    geo = ross_mesh_geometry(geometry, coupling)
    elements: list[Any] = []
    for which, node, inertia in (
        ("pinion", pinion_node, pinion_inertia),
        ("gear", gear_node, gear_inertia),
    ):
        w: Which = "pinion" if which == "pinion" else "gear"
        mi = (
            inertia
            if inertia is not None
            else GearInertia.hollow_cylinder(geometry, w, density_kg_per_m3)
        )
        elements.append(
            rs.GearElement(
                n=int(node),
                m=mi.mass_kg,
                Id=mi.diametral_kg_m2,
                Ip=mi.polar_kg_m2,
                n_teeth=geo.teeth(w),
                pitch_diameter=geo.pitch_diameter_m(w),
                pr_angle=geo.pressure_angle_rad,
                helix_angle=geo.helix_angle_rad,
            )
        )
    return elements[0], elements[1]


# --------------------------------------------------------------------------
# Multi-rotor
# --------------------------------------------------------------------------


def _with_gear(rs: ModuleType, rotor: Any, gear: Any, label: str) -> Any:
    if any(isinstance(d, rs.GearElement) and d.n == gear.n for d in rotor.disk_elements):
        raise ValueError(
            f"the {label} rotor already has a GearElement at node {gear.n}: pass "
            "the rotor without it; geardyn adds the gear from its geometry"
        )
    if gear.n not in rotor.nodes:
        raise ValueError(f"node {gear.n} is not a node of the {label} rotor (nodes {rotor.nodes})")
    return rotor.add_elements([gear])


def _mesh_damping_ratio_for_ross(
    zeta: float, geo: RossMeshGeometry, pinion: Any, gear: Any
) -> float:
    """ROSS's damping ratio giving geardyn's mesh damping.

    geardyn: ``c = 2 zeta sqrt(K m_e)`` on the transverse approach,
    ``m_e = I_1 I_2 / (I_1 r_b2^2 + I_2 r_b1^2)``. ROSS:
    ``c_R = 2 zeta_R sqrt(k M_eq)`` on its coupling, ``k = f K``, ``M_eq``
    the same formula with ROSS's base radii ``pitch_diameter cos(pr_angle)
    / 2`` (``Mesh.__init__``). Its coupling scales like ``k`` does, so equal
    damping matrices need ``c_R = f c``:
    ``zeta_R = zeta sqrt(f m_e / M_eq)``.
    """
    if zeta == 0.0:
        return 0.0
    i1, i2 = float(pinion.Ip), float(gear.Ip)
    rb1, rb2 = geo.pinion_base_radius_m, geo.gear_base_radius_m
    m_e = i1 * i2 / (i1 * rb2**2 + i2 * rb1**2)
    rr1, rr2 = float(pinion.base_radius), float(gear.base_radius)
    m_eq = i1 * i2 / (i1 * rr2**2 + i2 * rr1**2)
    return zeta * math.sqrt(geo.stiffness_factor * m_e / m_eq)


def multi_rotor(
    geometry: Mapping[str, Any],
    stiffness: StiffnessResultLike,
    pinion_rotor: Any,
    gear_rotor: Any,
    pinion_node: int,
    gear_node: int,
    *,
    kind: Kind = "mean",
    source: Source = "secant",
    coupling: Coupling = "helical",
    driving: Which = "pinion",
    pinion_inertia: GearInertia | None = None,
    gear_inertia: GearInertia | None = None,
    density_kg_per_m3: float = _DEFAULT_DENSITY,
    mesh_damping_ratio: float = 0.0,
    **multi_rotor_kwargs: Any,
) -> Any:
    """A ROSS ``MultiRotor`` of your two rotors coupled by geardyn's mesh.

    Build each rotor as ROSS's ``MultiRotor`` example does
    (``rs.Rotor(shaft_elements, disk_elements, bearing_elements)``) but
    without the gears: this adds the pinion at ``pinion_node`` of
    ``pinion_rotor`` and the gear at ``gear_node`` of ``gear_rotor``
    (:func:`gear_elements`, through ``Rotor.add_elements``, which returns new
    rotors: yours are not changed) and couples them with geardyn's stiffness
    (:func:`ross_mesh_stiffness`) as ``gear_mesh_stiffness``, overriding
    ROSS's own (module docstring).

    Parameters
    ----------
    geometry : mapping
        ``geardyn.geometry(scenario)``.
    stiffness : StiffnessResult
        ``geardyn.stiffness(scenario, ...)`` of the same scenario.
    pinion_rotor, gear_rotor : ross.Rotor
        The rotors (SI units), with no ``GearElement`` at the gear nodes.
    pinion_node, gear_node : int
        Nodes of the gears on their rotors.
    kind : {"mean", "min", "max", "curve"}, default "mean"
        The constant ROSS uses (``"mean"``, ``"min"``, ``"max"``), or
        ``"curve"``: the mean as the constant (for ``run_modal``,
        ``run_freq_response`` ...) and geardyn's curve over the pinion
        revolution for the time responses (``update_mesh_stiffness=True``,
        :func:`set_mesh_stiffness_curve`).
    source : {"secant", "tangent"}, default "secant"
        See :func:`ross_mesh_stiffness`.
    coupling : {"helical", "transverse"}, default "helical"
        How the helical mesh enters ROSS (module docstring).
    driving : {"pinion", "gear"}, default "pinion"
        Which rotor is ROSS's driving rotor (the first of ``MultiRotor``,
        whose speed the analyses take; the other turns at ``-z_1/z_2`` or
        ``-z_2/z_1`` of it).
    pinion_inertia, gear_inertia : GearInertia, optional
        Mass and inertias of the gears; by default
        :meth:`GearInertia.hollow_cylinder` with ``density_kg_per_m3``.
    density_kg_per_m3 : float, default 7850
        Density for the default inertias [kg/m^3].
    mesh_damping_ratio : float, default 0
        geardyn's mesh damping ratio ``zeta`` (``c = 2 zeta sqrt(K m_e)``,
        ``m_e = I_1 I_2 / (I_1 r_b2^2 + I_2 r_b1^2)``, the gears' inertias and
        base radii; the scenario's ``dynamics.mesh_damping_ratio``). ROSS gets
        the ratio that gives the same damping in its coupling (equal to
        ``zeta`` with ``coupling="transverse"``, ``zeta / cos(beta_w)`` with
        ``"helical"``, whose ROSS base radius is ``r_w cos(alpha_wn)``).
    **multi_rotor_kwargs
        Passed to ``ross.MultiRotor``: ``orientation_angle``, ``position``,
        ``tag``, ``backlash``. Not those this function sets
        (``coupled_nodes``, ``gear_mesh_stiffness``,
        ``update_mesh_stiffness``, ``square_varying_stiffness``,
        ``mesh_damping_ratio``).

    Returns
    -------
    ross.MultiRotor
        Its ``mesh.stiffness`` is ROSS's ``k`` [N/m] from geardyn.

    Notes
    -----
    ``MultiRotor.add_nodes``, ``refine_mesh`` and ``add_elements`` rebuild the
    model with the constant stiffness only: call
    :func:`set_mesh_stiffness_curve` again on the result to keep a curve.
    ROSS's time integration with ``update_mesh_stiffness`` overwrites
    ``mesh.stiffness`` with the last step's value; restore it
    (``mesh.stiffness = curve.mean_n_per_m``) before a modal analysis.
    """
    rs = _ross()
    _check_which("driving", driving)
    clash = sorted(set(multi_rotor_kwargs) & set(_OWNED_KWARGS))
    if clash:
        raise TypeError(
            f"multi_rotor sets {', '.join(clash)} itself; do not pass "
            f"{'it' if len(clash) == 1 else 'them'}"
        )
    if kind not in ("mean", "min", "max", "curve"):
        raise ValueError(f"kind must be 'mean', 'min', 'max' or 'curve', not {kind!r}")
    geo = ross_mesh_geometry(geometry, coupling)
    pinion, gear = gear_elements(
        geometry,
        pinion_node,
        gear_node,
        coupling=coupling,
        pinion_inertia=pinion_inertia,
        gear_inertia=gear_inertia,
        density_kg_per_m3=density_kg_per_m3,
    )
    r1 = _with_gear(rs, pinion_rotor, pinion, "pinion")
    r2 = _with_gear(rs, gear_rotor, gear, "gear")
    curve: RossStiffnessCurve | None = None
    if kind == "curve":
        curve = ross_mesh_stiffness(
            stiffness,
            geometry,
            "curve",
            coupling=coupling,
            source=source,
            driving=driving,
        )
        k = curve.mean_n_per_m
    else:
        scalar: ScalarKind = kind
        k = ross_mesh_stiffness(stiffness, geometry, scalar, coupling=coupling, source=source)
    zeta = _mesh_damping_ratio_for_ross(mesh_damping_ratio, geo, pinion, gear)
    if driving == "pinion":
        rotors, nodes = (r1, r2), (int(pinion_node), int(gear_node))
    else:
        rotors, nodes = (r2, r1), (int(gear_node), int(pinion_node))
    if zeta != 0.0:
        # ROSS >= 3.1; not passed when zero, so that ROSS 3.0 works without it.
        if "mesh_damping_ratio" not in inspect.signature(rs.MultiRotor).parameters:
            raise ValueError(
                f"mesh_damping_ratio needs ROSS >= 3.1 (Python >= 3.13), found {rs.__version__}"
            )
        multi_rotor_kwargs["mesh_damping_ratio"] = zeta
    with warnings.catch_warnings():
        # Mesh warns when the widths differ; the gears get none here.
        warnings.filterwarnings("ignore", message="Gear widths must match")
        model = rs.MultiRotor(
            rotors[0],
            rotors[1],
            coupled_nodes=nodes,
            gear_mesh_stiffness=k,
            update_mesh_stiffness=curve is not None,
            **multi_rotor_kwargs,
        )
    if curve is not None:
        set_mesh_stiffness_curve(model, curve)
    return model


def set_mesh_stiffness_curve(model: Any, curve: RossStiffnessCurve) -> None:
    """Make a ROSS ``MultiRotor``'s time responses follow geardyn's curve.

    Sets ``model.mesh.theta_range`` and ``model.mesh.stiffness_range`` (what
    ``Mesh.interpolate_stiffness`` interpolates linearly, at the driving
    rotor's angle modulo the last angle, at each step of
    ``run_time_response`` when ``model.update_mesh_stiffness`` is true), sets
    ``update_mesh_stiffness``, and ``mesh.stiffness`` to the curve's mean for
    the other analyses. ROSS follows the curve in
    ``run_time_response(speed, F, t, method="newmark")`` (or with a speed
    array); its default method (``scipy.signal.lsim``, a linear
    time-invariant system) uses the constant ``mesh.stiffness``. With backlash enabled, ROSS's backlash force reads
    ``mesh.backlash``'s table instead (angle by contact ratio); it gets the
    same curve at every contact ratio.

    Parameters
    ----------
    model : ross.MultiRotor
        The model (changed in place).
    curve : RossStiffnessCurve
        ``ross_mesh_stiffness(..., kind="curve")`` with the same ``driving``
        as the model.
    """
    theta = np.asarray(curve.theta_rad, dtype=np.float64)
    k = np.asarray(curve.stiffness_n_per_m, dtype=np.float64)
    if theta.shape != k.shape or theta.ndim != 1 or theta.size < 2:
        raise ValueError("curve.theta_rad and curve.stiffness_n_per_m must match")
    if theta[0] != 0.0 or theta[-1] != curve.period_rad or np.any(np.diff(theta) <= 0):
        raise ValueError("curve.theta_rad must rise from 0 to curve.period_rad")
    mesh = model.mesh
    mesh.theta_range = theta.copy()
    mesh.stiffness_range = k.copy()
    mesh.stiffness = float(curve.mean_n_per_m)
    model.update_mesh_stiffness = True
    backlash = getattr(mesh, "backlash", None)
    if backlash is not None:
        n_cr = len(backlash.contact_ratio_range)
        backlash.theta_range = theta.copy()
        backlash.stiffness_table = np.repeat(k[:, None], n_cr, axis=1)


# --------------------------------------------------------------------------
# ROSS's own stiffness
# --------------------------------------------------------------------------


@dataclass(frozen=True)
class RossNativeStiffness:
    """ROSS's own mesh stiffness of a pair (ROSS's formulas, not geardyn's).

    Attributes
    ----------
    constant_n_per_m : float
        ``eps_alpha b E1 E2 / (9 (E1 + E2))`` [N/m]: ROSS's ``Mesh.stiffness``
        without ``gear_mesh_stiffness``, what its ``K`` (``run_modal`` ...)
        uses.
    tvms_mean_n_per_m, tvms_min_n_per_m, tvms_max_n_per_m : float
        Mean, min and max of ROSS's time-varying curve [N/m]
        (``GearElementTVMS``, ``Mesh.stiffness_range``), what its time
        responses use with ``update_mesh_stiffness=True``.
    theta_rad, tvms_n_per_m : ndarray
        That curve over one mesh period of the pinion (ROSS's 1000 points)
        [rad], [N/m].
    contact_ratio : float
        ROSS's transverse contact ratio.
    """

    constant_n_per_m: float
    tvms_mean_n_per_m: float
    tvms_min_n_per_m: float
    tvms_max_n_per_m: float
    theta_rad: NDArray[np.float64]
    tvms_n_per_m: NDArray[np.float64]
    contact_ratio: float


def ross_native_mesh_stiffness(
    geometry: Mapping[str, Any],
    youngs_modulus_gpa: float,
    poisson_ratio: float,
    density_kg_per_m3: float = _DEFAULT_DENSITY,
) -> RossNativeStiffness:
    """What ROSS computes on its own for a geardyn pair's transverse section.

    ROSS's ``GearElementTVMS`` is a spur gear (module, teeth, pressure angle,
    width, bore; no profile shift, no helix in its stiffness). A helical
    pair is given as its transverse section, the spur pair of the transverse
    profile over the common face width: transverse module ``m_t``, pressure
    angle ``alpha_t``, ``addendum_coeff = (r_a - r) / m_t`` and
    ``tip_clearance_coeff = (r - r_f) / m_t - addendum_coeff`` (so the tip
    and root radii are geardyn's), bore diameter ``2 r_i``. Its stiffness is
    then along the transverse line of action, like geardyn's ``K``; by the
    slicing method, each slice of a helical pair has the transverse pair's
    stiffness per unit width shifted in phase, so the mean over a period is
    the transverse pair's and the mean values compare directly.

    Parameters
    ----------
    geometry : mapping
        ``geardyn.geometry(scenario)``; no profile shift.
    youngs_modulus_gpa : float
        ``material.youngs_modulus_gpa`` [GPa].
    poisson_ratio : float
        ``material.poisson_ratio``.
    density_kg_per_m3 : float, default 7850
        Density [kg/m^3] (ROSS's masses only; no effect on the stiffness).

    Returns
    -------
    RossNativeStiffness
        ROSS's constant and time-varying stiffness [N/m].

    Raises
    ------
    ValueError
        When a gear has a profile shift (ROSS has none).

    Notes
    -----
    ROSS's curve takes a few seconds (numerical integrals at each of 1000
    angles). ROSS may warn that it extrapolates Sainsot's gear-body
    coefficients; the warnings are passed on.
    """
    rs = _ross()
    for which in ("pinion", "gear"):
        if abs(float(geometry[which].get("profile_shift", 0.0))) > 1e-12:
            raise ValueError(f"the {which} has a profile shift; ROSS's GearElementTVMS has none")
    material = rs.Material(
        name="geardyn_material",
        rho=float(density_kg_per_m3),
        E=float(youngs_modulus_gpa) * 1e9,
        Poisson=float(poisson_ratio),
    )
    m_t = float(geometry["transverse_module_mm"]) * 1e-3
    alpha_t = math.radians(float(geometry["transverse_pressure_angle_deg"]))
    width = float(geometry["common_face_width_mm"]) * 1e-3
    elements: list[Any] = []
    for node, which in ((0, "pinion"), (1, "gear")):
        g = geometry[which]
        r = float(g["pitch_radius_mm"]) * 1e-3
        ra = float(g["tip_radius_mm"]) * 1e-3
        rf = float(g["root_radius_mm"]) * 1e-3
        addendum = (ra - r) / m_t
        elements.append(
            rs.GearElementTVMS(
                n=node,
                material=material,
                width=width,
                bore_diameter=2.0 * float(g["bore_radius_mm"]) * 1e-3,
                module=m_t,
                n_teeth=int(g["teeth"]),
                pr_angle=alpha_t,
                helix_angle=0.0,
                addendum_coeff=addendum,
                tip_clearance_coeff=(r - rf) / m_t - addendum,
            )
        )
    mesh = rs.Mesh(elements[0], elements[1])
    curve = np.asarray(mesh.stiffness_range, dtype=np.float64)
    return RossNativeStiffness(
        constant_n_per_m=float(mesh.stiffness),
        tvms_mean_n_per_m=float(curve.mean()),
        tvms_min_n_per_m=float(curve.min()),
        tvms_max_n_per_m=float(curve.max()),
        theta_rad=np.asarray(mesh.theta_range, dtype=np.float64),
        tvms_n_per_m=curve,
        contact_ratio=float(mesh.contact_ratio),
    )

"""Faults: a root crack and surface spalling, with the keys of a scenario's
``[[fault]]`` table and of the CLI's ``--crack`` / ``--spall`` flags (field
units: mm, deg).

The keys and the checks are the scenario crate's, shared with the CLI: a
fault is checked when it is made (keys, the values its shape needs) and again
against the gear pair when it is used (depths against the tooth, the spall
against the active flank).
"""

from __future__ import annotations

import json
from dataclasses import asdict, dataclass
from typing import Any, Dict, List, Literal, Optional, Sequence, Union

from . import _native

__all__ = ["Crack", "Spall", "Fault"]

Gear = Literal["pinion", "gear"]


def _table(kind: str, fields: Dict[str, Any]) -> Dict[str, Any]:
    table: Dict[str, Any] = {"kind": kind}
    for k, v in fields.items():
        if v is None:
            continue
        if isinstance(v, (list, tuple)):
            v = [float(x) for x in v]
        table[k] = v
    return table


@dataclass(frozen=True)
class Crack:
    """A root crack (seed paper's crack model).

    Parameters
    ----------
    angle_deg
        Crack angle to the tooth centre line [deg].
    q0_mm
        Depth at the start of the face width [mm].
    qe_mm
        Depth at the end of the face width [mm] (through crack; 0 for a
        non-through crack).
    lc_mm
        Length along the face width of a non-through crack [mm].
    shape
        ``"non_through"`` (``q0 (1 - z / L_c)`` up to ``L_c``), ``"through"``
        (``q0 + (qe - q0) (z / B)^2``) or ``"tabulated"``; default through when
        ``qe_mm > 0``, else non-through.
    z_mm, q_mm
        Tabulated shape: positions along the face width and depths [mm].
    tooth
        Tooth index (0, 1, ...).
    gear
        ``"pinion"`` or ``"gear"``.

    Raises
    ------
    InputError
        A key its shape needs is missing, or a value is not finite.
    """

    angle_deg: float
    q0_mm: Optional[float] = None
    qe_mm: float = 0.0
    lc_mm: Optional[float] = None
    shape: Optional[Literal["non_through", "through", "tabulated"]] = None
    z_mm: Optional[Sequence[float]] = None
    q_mm: Optional[Sequence[float]] = None
    tooth: int = 0
    gear: Gear = "pinion"

    def __post_init__(self) -> None:
        _native.check_fault(json.dumps(self.table()))

    def table(self) -> Dict[str, Any]:
        """The fault as a ``[[fault]]`` table (with ``kind = "crack"``)."""
        return _table("crack", asdict(self))


@dataclass(frozen=True)
class Spall:
    """Rectangular surface spalling (seed paper's spall model).

    Parameters
    ----------
    length_mm
        Along the face width, centred on its centre line [mm].
    width_mm
        Along the involute [mm].
    depth_mm
        Depth [mm].
    start_mm
        Roll distance of the spall's lower edge from the base-circle tangent
        point [mm] (on the seed pinion the active flank runs from 35.2 to
        63.5 mm).
    tooth
        Tooth index (0, 1, ...).
    gear
        ``"pinion"`` or ``"gear"``.

    Raises
    ------
    InputError
        A value is not finite.
    """

    length_mm: float
    width_mm: float
    depth_mm: float
    start_mm: float
    tooth: int = 0
    gear: Gear = "pinion"

    def __post_init__(self) -> None:
        _native.check_fault(json.dumps(self.table()))

    def table(self) -> Dict[str, Any]:
        """The fault as a ``[[fault]]`` table (with ``kind = "spall"``)."""
        return _table("spall", asdict(self))


Fault = Union[Crack, Spall]


def _fault_tables(faults: Optional[Sequence[Fault]]) -> List[str]:
    out: List[str] = []
    for i, f in enumerate(faults or ()):
        if not isinstance(f, (Crack, Spall)):
            from .errors import InputError

            raise InputError(f"faults[{i}] = {f!r}: must be a geardyn.Crack or geardyn.Spall")
        out.append(json.dumps(f.table()))
    return out

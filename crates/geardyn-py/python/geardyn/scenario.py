"""The scenario: a gear pair, its material, load, dynamics, stiffness and
solver settings and faults, exactly as a geardyn TOML scenario file holds
them (units in the key names: mm, deg, rpm, N m, um).

The model, its defaults and its validation are the Rust scenario crate's,
the same code the ``geardyn`` CLI runs: a scenario that the CLI accepts is
accepted here, with the same errors otherwise.
"""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any, Dict, Iterator, List, Mapping, Optional, Union

from . import _native
from .faults import Crack, Fault, Spall

__all__ = ["Scenario"]

_MISSING = object()


class Scenario:
    """An immutable scenario.

    Make one with :meth:`builtin` (the seed paper's pair) or
    :meth:`from_toml`; change fields with :meth:`replace`, which returns a
    checked copy. Fields are read by dotted path: ``s["pair.helix_angle_deg"]``.

    Examples
    --------
    >>> import geardyn
    >>> s = geardyn.Scenario.builtin()
    >>> s["pair.pinion.teeth"]
    29
    >>> t = s.replace(**{"pair.helix_angle_deg": 25.0})
    >>> t["pair.helix_angle_deg"]
    25.0
    """

    __slots__ = ("_native",)

    def __init__(self, native: _native.Scenario) -> None:
        if not isinstance(native, _native.Scenario):
            raise TypeError("use Scenario.builtin() or Scenario.from_toml(...) to make a scenario")
        self._native = native

    # -- construction -------------------------------------------------------

    @classmethod
    def builtin(cls) -> "Scenario":
        """The built-in scenario: the seed paper's gear pair (Tables 1 and 3)."""
        return cls(_native.Scenario.builtin())

    @classmethod
    def from_toml(cls, source: Union[str, "os.PathLike[str]"]) -> "Scenario":
        """A scenario from a TOML file path or TOML text.

        A :class:`os.PathLike`, or a string without a newline that names an
        existing file or ends in ``.toml``, is read as a file; any other string
        is parsed as TOML text.

        Raises
        ------
        InputError
            Unknown keys, wrong types, values out of range (the message names
            the field, the value and what is allowed, and the line).
        FileNotFoundError
            A path that does not exist.
        """
        if isinstance(source, os.PathLike) or (
            isinstance(source, str)
            and "\n" not in source
            and (source.endswith(".toml") or Path(source).is_file())
        ):
            path = Path(source)
            text = path.read_text(encoding="utf-8")
            return cls(_native.Scenario.parse(text, str(path)))
        if not isinstance(source, str):
            raise TypeError(f"from_toml takes a path or TOML text, not {type(source).__name__}")
        return cls(_native.Scenario.parse(source, "scenario text"))

    @staticmethod
    def builtin_toml() -> str:
        """The built-in scenario as commented TOML (what ``geardyn init`` writes)."""
        return _native.Scenario.builtin_toml()

    # -- export -------------------------------------------------------------

    def to_toml(self, path: Optional[Union[str, "os.PathLike[str]"]] = None) -> str:
        """The scenario as TOML text (every field, defaults filled in).

        With ``path``, the text is also written there (through a temporary
        file and a rename, so a failure leaves no half-written file).
        """
        text = self._native.to_toml()
        if path is not None:
            p = Path(path)
            tmp = p.with_name(f".{p.name}.{os.getpid()}.tmp")
            tmp.write_text(text, encoding="utf-8")
            os.replace(tmp, p)
        return text

    def to_dict(self) -> Dict[str, Any]:
        """The scenario as nested dicts (every field, defaults filled in)."""
        out: Dict[str, Any] = {}
        for path in self.fields():
            node = out
            keys = path.split(".")
            for k in keys[:-1]:
                node = node.setdefault(k, {})
            node[keys[-1]] = self[path]
        if self.faults:
            out["fault"] = [f.table() for f in self.faults]
        return out

    # -- fields -------------------------------------------------------------

    def fields(self) -> List[str]:
        """Every field's dotted path, in file order (faults excluded)."""
        return list(self._native.field_paths())

    def __getitem__(self, path: str) -> Any:
        """The value at a dotted path (``"dynamics.pinion.mass_kg"``).

        Raises
        ------
        InputError
            No such field; the message lists the fields that exist there.
        """
        return self._native.field(path)

    def get(self, path: str, default: Any = None) -> Any:
        """The value at ``path``, or ``default`` if the scenario has no such field."""
        from .errors import InputError

        try:
            return self[path]
        except InputError:
            return default

    def __contains__(self, path: object) -> bool:
        return isinstance(path, str) and self.get(path, _MISSING) is not _MISSING

    def __iter__(self) -> Iterator[str]:
        return iter(self.fields())

    def replace(self, changes: Optional[Mapping[str, Any]] = None, /, **fields: Any) -> "Scenario":
        """A copy with fields set, checked as a whole scenario.

        Fields are named by dotted path, as a mapping or as keyword
        arguments (``replace(**{"pair.helix_angle_deg": 25.0})``; in keywords
        ``__`` also stands for a dot: ``replace(load__torque_nm=3000)``).
        ``None`` removes an optional key so that it takes its default.
        An integer is accepted for a float field and a whole float for an
        integer field.

        Raises
        ------
        InputError
            An unknown field, a value of the wrong type or out of range.
        """
        merged: Dict[str, Any] = dict(changes or {})
        for k, v in fields.items():
            merged[k.replace("__", ".")] = v
        return Scenario(self._native.with_fields(list(merged.items())))

    @property
    def faults(self) -> List[Fault]:
        """The scenario's own ``[[fault]]`` tables, as fault objects."""
        out: List[Fault] = []
        for text in self._native.fault_tables():
            table = json.loads(text)
            kind = table.pop("kind")
            out.append(Crack(**table) if kind == "crack" else Spall(**table))
        return out

    # -- protocol -------------------------------------------------------------

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Scenario) and bool(self._native == other._native)

    def __hash__(self) -> int:
        return hash(self._native.to_toml())

    def __repr__(self) -> str:
        return (
            f"Scenario(pinion {self['pair.pinion.teeth']} / gear {self['pair.gear.teeth']} teeth, "
            f"m_n {self['pair.normal_module_mm']} mm, beta {self['pair.helix_angle_deg']} deg, "
            f"{self['load.torque_nm']} N m on the {self['load.torque_on']}, "
            f"stiffness model {self['stiffness.model']!r}, {len(self.faults)} fault(s))"
        )

    def __reduce__(self) -> Any:
        # Pickling (multiprocessing, Dask) goes through the TOML text.
        return (Scenario.from_toml, (self.to_toml(),))

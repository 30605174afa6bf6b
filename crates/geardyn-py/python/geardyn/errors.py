"""Exceptions raised by geardyn.

Every error geardyn raises derives from :class:`GeardynError`:

- :class:`InputError` (also a :class:`ValueError`): a scenario field, a fault
  key or an argument is out of range or malformed. The message names the
  field, the value and what is allowed, as the CLI's exit-2 errors do.
- :class:`ComputationError` (also a :class:`RuntimeError`): the inputs were
  valid but the computation failed (a diverged run, a solver that did not
  converge).
- :class:`InternalError` (also a :class:`RuntimeError`): a bug in geardyn (a
  Rust panic, caught before it reached Python). Please report it with the
  inputs.
"""

from __future__ import annotations

__all__ = ["GeardynError", "InputError", "ComputationError", "InternalError", "GeardynWarning"]


class GeardynError(Exception):
    """Base class of geardyn's errors."""


class InputError(GeardynError, ValueError):
    """An input is out of range or malformed; the message names it."""


class ComputationError(GeardynError, RuntimeError):
    """Valid inputs, but the computation failed."""


class InternalError(GeardynError, RuntimeError):
    """A bug in geardyn (a caught Rust panic)."""


class GeardynWarning(UserWarning):
    """An input that is valid but outside real gears (a pitch-line speed past
    turbo gears', a face width far from the module's proportions): the result
    is computed, and the warning says what the model leaves out there."""

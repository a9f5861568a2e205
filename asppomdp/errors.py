"""The one error type users can cause, its specialisations, and how a message names a key.

The CLI prints the message of any :class:`AspPomdpError` to stderr and exits with status 2
(no traceback). Messages name the file, key or fact at fault.
"""

from __future__ import annotations


class AspPomdpError(Exception):
    """Base class of every error a user can cause with bad input."""


class ScenarioError(AspPomdpError):
    """A scenario file is malformed, names unknown things or describes an impossible world."""

    def __init__(self, source: str, key: str, message: str) -> None:
        self.source = source
        self.key = key
        self.detail = message
        super().__init__(f"{source}: {key}: {message}")

    def __reduce__(self) -> tuple[type, tuple[str, str, str]]:
        # rebuilt from its three parts when it crosses a process boundary (worker pools)
        return (type(self), (self.source, self.key, self.detail))


class FloorPlanError(AspPomdpError):
    """A floor plan's text cannot be parsed; ``key`` is ``grid`` or ``rooms.<letter>`` (the
    scenario names it ``map.grid``, ``map.rooms.<letter>``)."""

    def __init__(self, key: str, message: str) -> None:
        self.key = key
        self.detail = message
        super().__init__(f"{key}: {message}")

    def __reduce__(self) -> tuple[type, tuple[str, str]]:
        return (type(self), (self.key, self.detail))


class KBError(AspPomdpError):
    """A fact or rule file refused by the knowledge base (not an ASP constant, bad syntax...)."""


class CalibrationError(AspPomdpError):
    """A sensing-model JSON file is malformed."""


def dotted_key(loc: tuple[int | str, ...]) -> str:
    """A pydantic error location as the key a message names: ``objects[3].cell``,
    ``sp.operators.colour.tpr``; ``<root>`` for the document itself."""
    out = ""
    for part in loc:
        if isinstance(part, int):
            out += f"[{part}]"
        else:
            out += ("." if out else "") + str(part)
    return out or "<root>"

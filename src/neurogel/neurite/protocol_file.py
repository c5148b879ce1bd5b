"""Protocol files: a :class:`~neurogel.neurite.protocols.Protocol` described in TOML.

Layout (every physical quantity is a string with its unit)::

    name = "blebbistatin wash-in"
    duration = "12 h"
    ramp_steps = 16            # optional: constant sub-intervals per ramp

    [parameters]               # optional: Table I values at the start
    sigma_mu = "9 Pa"

    [tip]                      # optional: towed from the start (growth cone lifted)
    force = "10 pN"

    [run]                      # optional: how to run it
    start = "static"           # or "fresh" (uniform density on l0)
    l0 = "20 um"               # with start = "fresh"
    save_every = "0.1 h"
    n_cells = 200

    [[events]]                 # one table per change: drug, force or parameter
    drug = "blebbistatin"
    dose = 1.0                 # fraction of the maximal effect; 0 washes it out
    at = "2 h"
    over = "30 min"            # optional: a linear ramp instead of a step

    [[events]]
    force = "20 pN"
    at = "4 h"

    [[events]]
    parameter = "chi_cbar"
    value = "50 Pa"
    at = "6 h"

:func:`read_protocol` refuses, before any work and naming the offending entry, unknown
keys, unknown drugs or parameters, quantities without units or with wrong ones, events
outside the run and overlapping events of one target.
"""

from __future__ import annotations

import tomllib
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ..axoplasm import SolverOptions
from ..parameters import ParameterError
from ..physical import TABLE_I, PhysicalParameters
from .protocols import Event, Protocol, magnitude

__all__ = ["ProtocolFile", "read_protocol", "parse_protocol"]

_TOP = ("name", "duration", "ramp_steps", "parameters", "tip", "run", "events")
_RUN = ("start", "l0", "save_every", "n_saves")
_EVENT = {"drug": ("drug", "dose", "at", "over"), "force": ("force", "at", "over"),
          "parameter": ("parameter", "value", "at", "over")}


@dataclass(frozen=True)
class ProtocolFile:
    """A protocol read from a file with how to run it.

    ``run`` holds the keywords of :func:`neurogel.neurite.protocol_run.run_protocol`
    (``start``, ``l0``, ``save_every``, ``n_saves``) and ``options`` the solver options.
    """

    protocol: Protocol
    run: dict[str, Any] = field(default_factory=dict)
    options: SolverOptions = field(default_factory=SolverOptions)


def _unknown(where: str, data: dict[str, Any], allowed: tuple[str, ...]) -> None:
    extra = sorted(set(data) - set(allowed))
    if extra:
        raise ParameterError(f"{where}: unknown key(s) {extra}; allowed keys are "
                             f"{list(allowed)}")


def _table(data: dict[str, Any], key: str) -> dict[str, Any]:
    value = data.get(key, {})
    if not isinstance(value, dict):
        raise ParameterError(f"[{key}] must be a table, got {value!r}")
    return value


def _base(table: dict[str, Any]) -> PhysicalParameters:
    """Table I values of ``[parameters]``; every dimensional value must carry its unit."""
    for name, value in table.items():
        if name in TABLE_I and TABLE_I[name].unit != "dimensionless":
            magnitude(f"[parameters] {name}", value, TABLE_I[name].unit)
    return PhysicalParameters.from_dict(table)


def _event(k: int, entry: Any) -> Event:
    where = f"event {k}"
    if not isinstance(entry, dict):
        raise ParameterError(f"{where} must be a table, got {entry!r}")
    kinds = [kind for kind in _EVENT if kind in entry]
    if len(kinds) != 1:
        raise ParameterError(f"{where} must name exactly one of 'drug', 'force' or "
                             f"'parameter', got keys {sorted(entry)}")
    kind = kinds[0]
    _unknown(f"{where} ({kind})", entry, _EVENT[kind])
    if "at" not in entry:
        raise ParameterError(f"{where} ({kind}) needs a time 'at', e.g. at = \"2 h\"")
    try:
        if kind == "drug":
            if "dose" not in entry:
                raise ParameterError("needs a 'dose' in [0, 1] (0 washes the drug out)")
            return Event.drug(entry["drug"], entry["dose"], entry["at"], entry.get("over"))
        if kind == "force":
            return Event.force(entry["force"], entry["at"], entry.get("over"))
        if "value" not in entry:
            raise ParameterError("needs a 'value' with units")
        return Event.parameter(entry["parameter"], entry["value"], entry["at"],
                               entry.get("over"))
    except ParameterError as exc:
        raise ParameterError(f"{where} ({kind} {entry[kind]!r}): {exc}") from None


def parse_protocol(data: dict[str, Any], source: str = "protocol") -> ProtocolFile:
    """Build a :class:`ProtocolFile` from the mapping of a protocol file (see module)."""
    _unknown(source, data, _TOP)
    if "duration" not in data:
        raise ParameterError(f"{source}: needs a 'duration', e.g. duration = \"24 h\"")
    tip = _table(data, "tip")
    _unknown("[tip]", tip, ("force",))
    run = dict(_table(data, "run"))
    solver = {k: run.pop(k) for k in list(run) if k not in _RUN}
    try:
        options = SolverOptions(**solver)
    except TypeError:
        names = sorted(set(_RUN) | set(SolverOptions.__dataclass_fields__))
        raise ParameterError(f"[run]: unknown key(s) {sorted(solver)}; allowed keys are "
                             f"{names}") from None
    events = data.get("events", [])
    if not isinstance(events, list):
        raise ParameterError("'events' must be an array of tables ([[events]])")
    protocol = Protocol(
        data["duration"], [_event(k + 1, e) for k, e in enumerate(events)],
        base=_base(_table(data, "parameters")),
        initial_force=tip.get("force"), ramp_steps=data.get("ramp_steps", 16),
        name=str(data.get("name", "")))
    return ProtocolFile(protocol, run, options)


def read_toml(path: str | Path, what: str) -> dict[str, Any]:
    """The table of the TOML file ``path``; a missing file or invalid TOML is refused,
    naming ``what`` (``"protocol file"``, ``"mapping file"``) and the path."""
    path = Path(path)
    if not path.is_file():
        raise ParameterError(f"{what} {str(path)!r} does not exist")
    try:
        return tomllib.loads(path.read_text())
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as exc:  # not TOML, not UTF-8
        raise ParameterError(f"{what} {str(path)!r} is not valid TOML: {exc}") from None


def read_protocol(path: str | Path) -> ProtocolFile:
    """Read and validate a TOML protocol file."""
    return parse_protocol(read_toml(path, "protocol file"),
                          f"protocol file {Path(path).name!r}")

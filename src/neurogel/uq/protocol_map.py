"""Which protocol each condition of a trace file runs under: a TOML mapping file.

Layout (paths relative to the folder of the mapping file)::

    [protocols]                      # condition -> protocol file
    control = "fit_control.toml"
    blebbistatin = "fit_blebbistatin.toml"

    [conditions]                     # optional: trace (column) -> condition, for names
    "cell A" = "control"             # that do not follow <condition>_<n>

The conditions of the traces come from :func:`neurogel.uq.trace_data.read_traces`; the
protocol files are :mod:`neurogel.neurite.protocol_file` files.
"""

from __future__ import annotations

import tomllib
from dataclasses import dataclass, field
from pathlib import Path

from ..parameters import ParameterError

__all__ = ["ProtocolMap", "read_protocol_map", "protocol_pairs"]


@dataclass(frozen=True)
class ProtocolMap:
    """Protocol file of each condition, and the condition of traces named otherwise."""

    protocols: dict[str, Path]
    conditions: dict[str, str] = field(default_factory=dict)

    def merged(self, other: ProtocolMap) -> ProtocolMap:
        """Both maps in one; a condition or trace named by both is refused."""
        for mine, theirs, what in ((self.protocols, other.protocols, "protocol"),
                                   (self.conditions, other.conditions, "condition")):
            twice = sorted(set(mine) & set(theirs))
            if twice:
                raise ParameterError(f"a {what} is given twice for {twice} (in the mapping "
                                     "file and on the command line)")
        return ProtocolMap({**self.protocols, **other.protocols},
                           {**self.conditions, **other.conditions})


def _strings(path: Path, table: str, data: object) -> dict[str, str]:
    if not isinstance(data, dict):
        raise ParameterError(f"mapping file {str(path)!r}: [{table}] must be a table, got "
                             f"{data!r}")
    for key, value in data.items():
        if not isinstance(value, str) or not value.strip():
            raise ParameterError(f"mapping file {str(path)!r}: [{table}] {key} must be a "
                                 f"non-empty string, got {value!r}")
    return {str(k): v.strip() for k, v in data.items()}


def read_protocol_map(path: str | Path) -> ProtocolMap:
    """Read a mapping file (module docstring); every protocol file must exist.

    Raises
    ------
    ParameterError
        Missing or invalid file, unknown tables, non-string entries, a protocol file that
        does not exist; the message names the mapping file and the entry.
    """
    path = Path(path)
    if not path.is_file():
        raise ParameterError(f"mapping file {str(path)!r} does not exist")
    try:
        data = tomllib.loads(path.read_text())
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as exc:  # not TOML, not UTF-8
        raise ParameterError(f"mapping file {str(path)!r} is not valid TOML: {exc}") from None
    extra = sorted(set(data) - {"protocols", "conditions"})
    if extra:
        raise ParameterError(f"mapping file {str(path)!r}: unknown key(s) {extra}; allowed "
                             "are [protocols] and [conditions]")
    if "protocols" not in data:
        raise ParameterError(f"mapping file {str(path)!r} needs a [protocols] table "
                             "(condition = \"protocol.toml\")")
    protocols = {}
    for condition, file in _strings(path, "protocols", data["protocols"]).items():
        target = Path(file) if Path(file).is_absolute() else path.parent / file
        if not target.is_file():
            raise ParameterError(f"mapping file {str(path)!r}: [protocols] {condition}: the "
                                 f"protocol file {str(target)!r} does not exist")
        protocols[condition] = target
    return ProtocolMap(protocols, _strings(path, "conditions", data.get("conditions", {})))


def protocol_pairs(pairs: list[str]) -> ProtocolMap:
    """The map of ``NAME=FILE`` texts (``--protocol``): NAME a condition."""
    out: dict[str, Path] = {}
    for pair in pairs:
        name, sep, file = pair.partition("=")
        if not sep or not name.strip() or not file.strip():
            raise ParameterError(f"--protocol must read CONDITION=FILE.toml, got {pair!r} "
                                 "(a mapping file of conditions goes to --protocols)")
        if name.strip() in out:
            raise ParameterError(f"--protocol given twice for {name.strip()!r}")
        out[name.strip()] = Path(file.strip())
    return ProtocolMap(out)

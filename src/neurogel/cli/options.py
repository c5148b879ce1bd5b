"""Reusable typer options (the paper's symbols) and output helpers shared by all commands."""

from __future__ import annotations

import functools
import sys
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any

import typer

from ..jsonable import dumps
from ..parameters import PAPER_DEFAULTS, Dimensionless
from .exits import fail, guarded

if TYPE_CHECKING:
    from rich.console import Console

    from ..physical import PhysicalParameters
    from ..routes import FullModelDifference

__all__ = [
    "AOpt", "EpsOpt", "WOpt", "QOpt", "QcOpt", "QmuOpt", "VpOpt", "ParamsOpt", "JsonOpt",
    "PhysicalOpt", "OverwriteOpt", "build_params", "emit", "emit_answer", "fail",
    "format_value", "guarded", "console",
]



@functools.cache
def console() -> Console:
    """The rich console of the tables (rich loads on the first table printed)."""
    from rich.console import Console

    return Console()

_P = "Parameters (dimensionless, Eq. (15))"


def _group(name: str, text: str) -> Any:
    """Option of one dimensionless group; its help shows the paper's default value."""
    default = getattr(PAPER_DEFAULTS, name)
    return typer.Option(f"--{name}", rich_help_panel=_P,
                        help=f"{text} Default {default:g} (the paper's), or the --params file.")


AOpt = Annotated[float | None, _group("a", "Friction ratio zeta_c/zeta_mu > 0.")]
EpsOpt = Annotated[float | None, _group("eps", "Viscosity ratio eta/(tau E) > 0.")]
WOpt = Annotated[float | None, _group("w", "Cortex width ratio in (0, 1).")]
QOpt = Annotated[float | None, _group("Q", "Tip load sigma(l)/E.")]
QcOpt = Annotated[float | None, _group("Qc", "Contractile load chi c/E >= 0.")]
QmuOpt = Annotated[float | None, _group("Qmu", "Microtubule stall load sigma_mu/E.")]
VpOpt = Annotated[float | None, _group("vp", "Growth-cone polymerisation velocity "
                                             "v_p sqrt(eta zeta_mu)/E >= 0.")]
ParamsOpt = Annotated[Path | None, typer.Option(
    "--params", help="TOML/JSON file with a dimensionless or a physical table.",
    rich_help_panel=_P)]
PhysicalOpt = Annotated[bool, typer.Option(
    "--physical/--no-physical", help="Report physical units too (Table I scales).")]
JsonOpt = Annotated[bool, typer.Option("--json", help="Print machine-readable JSON.")]
OverwriteOpt = Annotated[bool, typer.Option(
    "--overwrite", help="Replace existing output files (never a link's target, never a folder "
    "neurogel did not write).")]


def build_params(
    params: Path | None = None, *, a: float | None = None, eps: float | None = None,
    w: float | None = None, Q: float | None = None, Qc: float | None = None,
    Qmu: float | None = None, vp: float | None = None,
) -> tuple[Dimensionless, PhysicalParameters | None]:
    """Parameters from an optional file (paper defaults otherwise) and explicit overrides.

    Returns the dimensionless groups and, when the file was physical, the physical set.
    """
    physical: PhysicalParameters | None = None
    base = Dimensionless()
    if params is not None:
        from ..parameters import _read_mapping

        data = _read_mapping(params)
        if "physical" in data:
            from ..physical import PhysicalParameters

            physical = PhysicalParameters.from_dict(data["physical"])
            base = physical.to_dimensionless()
        else:
            base = Dimensionless.from_dict(data.get("dimensionless", data))
    overrides = {k: v for k, v in dict(a=a, eps=eps, w=w, Q=Q, Qc=Qc, Qmu=Qmu, vp=vp).items()
                 if v is not None}
    return base.replace(**overrides), physical


def emit(data: dict[str, Any], as_json: bool, title: str = "") -> None:
    """Print ``data`` as JSON (:func:`neurogel.jsonable.dumps`), or as a two-column table of
    plain text (quantity, value; a closed-form command then loads no table library)."""
    if as_json:
        sys.stdout.write(dumps(data) + "\n")
        return
    rows = [(str(key), format_value(value)) for key, value in data.items()]
    width = max([len("quantity"), *(len(k) for k, _ in rows)])
    lines = [title] if title else []
    lines.append(f"  {'quantity':<{width}}  value")
    lines.append(f"  {'-' * width}  {'-' * 5}")
    lines += [f"  {key:<{width}}  {value}" for key, value in rows]
    typer.echo("\n".join(lines))


def emit_answer(data: dict[str, Any], difference: FullModelDifference | None, as_json: bool,
                title: str) -> None:
    """:func:`emit` an answer with, when an approximation gave it, its distance from the full
    model (:func:`neurogel.routes.difference_from_full`): the keys of
    :meth:`~neurogel.routes.FullModelDifference.to_dict` and, under a table, its line."""
    if difference is not None:
        data = {**data, **difference.to_dict()}
    emit(data, as_json, title)
    if difference is not None and not as_json:
        typer.echo(difference.describe())


def format_value(value: Any) -> str:
    """Text of one table cell: numbers to 6 significant digits, ``inf`` and ``nan`` shown."""
    if hasattr(value, "value") and not isinstance(value, int | float | str):
        value = value.value  # an enum
    if isinstance(value, float):
        return f"{value:.6g}"
    return str(value)

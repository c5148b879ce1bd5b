"""Reusable typer options (the paper's symbols) and output helpers shared by all commands."""

from __future__ import annotations

import json
import math
import sys
from pathlib import Path
from typing import Annotated, Any

import typer
from rich.console import Console
from rich.table import Table

from ..parameters import Dimensionless
from ..physical import PhysicalParameters
from .exits import fail, guarded

__all__ = [
    "AOpt", "EpsOpt", "WOpt", "QOpt", "QcOpt", "QmuOpt", "VpOpt", "ParamsOpt", "JsonOpt",
    "PhysicalOpt", "OverwriteOpt", "build_params", "emit", "fail", "guarded", "to_jsonable",
    "console",
]

console = Console()

_P = "Parameters (dimensionless, Eq. non_dim)"
AOpt = Annotated[float | None, typer.Option("--a", help="Friction ratio zeta_c/zeta_mu > 0.",
                                            rich_help_panel=_P)]
EpsOpt = Annotated[float | None, typer.Option("--eps", help="Viscosity ratio eta/(tau E) > 0.",
                                              rich_help_panel=_P)]
WOpt = Annotated[float | None, typer.Option("--w", help="Cortex width ratio in (0, 1).",
                                            rich_help_panel=_P)]
QOpt = Annotated[float | None, typer.Option("--Q", help="Tip load sigma(l)/E.",
                                            rich_help_panel=_P)]
QcOpt = Annotated[float | None, typer.Option("--Qc", help="Contractile load chi c/E >= 0.",
                                             rich_help_panel=_P)]
QmuOpt = Annotated[float | None, typer.Option("--Qmu", help="Microtubule stall load.",
                                              rich_help_panel=_P)]
VpOpt = Annotated[float | None, typer.Option("--vp", help="Growth-cone polymerisation velocity.",
                                             rich_help_panel=_P)]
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
            physical = PhysicalParameters.from_dict(data["physical"])
            base = physical.to_dimensionless()
        else:
            base = Dimensionless.from_dict(data.get("dimensionless", data))
    overrides = {k: v for k, v in dict(a=a, eps=eps, w=w, Q=Q, Qc=Qc, Qmu=Qmu, vp=vp).items()
                 if v is not None}
    return base.replace(**overrides), physical


def to_jsonable(obj: Any) -> Any:
    """Recursively turn floats (inf/nan), enums and numpy scalars into JSON-safe values."""
    if isinstance(obj, dict):
        return {str(k): to_jsonable(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [to_jsonable(v) for v in obj]
    if hasattr(obj, "item") and not isinstance(obj, str):
        obj = obj.item()
    if hasattr(obj, "value") and isinstance(obj.value, str | int):
        return obj.value
    if isinstance(obj, float):
        if math.isnan(obj):
            return None
        if math.isinf(obj):
            return "inf" if obj > 0 else "-inf"
    return obj


def emit(data: dict[str, Any], as_json: bool, title: str = "") -> None:
    """Print ``data`` as JSON, or as a two-column rich table."""
    if as_json:
        sys.stdout.write(json.dumps(to_jsonable(data), indent=2) + "\n")
        return
    table = Table(title=title or None, show_header=True, header_style="bold")
    table.add_column("quantity")
    table.add_column("value")
    for key, value in to_jsonable(data).items():
        if isinstance(value, float):
            value = f"{value:.6g}"
        table.add_row(str(key), str(value))
    console.print(table)

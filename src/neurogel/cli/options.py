"""Reusable typer options (the paper's symbols) and output helpers shared by all commands."""

from __future__ import annotations

import contextlib
import functools
import ipaddress
import math
import sys
from collections.abc import Iterator
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any

import typer

from ..jsonable import dumps
from ..parameters import PAPER_DEFAULTS, Dimensionless, ParameterError
from .exits import fail, guarded

if TYPE_CHECKING:
    from rich.console import Console

    from ..physical import PhysicalParameters
    from ..routes import FullModelDifference

__all__ = [
    "AOpt", "EpsOpt", "WOpt", "QOpt", "QcOpt", "QmuOpt", "VpOpt", "ParamsOpt", "JsonOpt",
    "PhysicalOpt", "OverwriteOpt", "build_params", "emit", "emit_answer", "fail",
    "format_value", "guarded", "console", "is_local", "naming", "split_list", "warn_public",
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


def is_local(host: str) -> bool:
    """True when ``host`` names the loopback interface only (an empty host is every one)."""
    if host == "localhost":
        return True
    try:
        return ipaddress.ip_address(host.strip("[]")).is_loopback
    except ValueError:
        return False


def warn_public(option: str, host: str, what: str, local: str = "127.0.0.1") -> None:
    """Warn on standard error that ``what`` listens beyond this machine when ``host``, given
    by ``option``, is not the loopback (the explorer's page, a Dask dashboard)."""
    if not is_local(host):
        typer.echo(f"warning: {option} {host or '(every interface)'} serves {what} to every "
                   f"machine that can reach this one on the network; use {option} {local} to "
                   "keep it local", err=True)


@contextlib.contextmanager
def naming(option: str) -> Iterator[None]:
    """Prefix the :class:`~neurogel.parameters.ParameterError` of a value with the option
    that gave it (``--diameter: parameter 'diameter' ...``)."""
    try:
        yield
    except ParameterError as exc:
        if option in str(exc):
            raise
        raise ParameterError(f"{option}: {exc}") from None


def split_list(values: list[str] | None, option: str) -> list[str]:
    """The items of a repeatable option whose values may also be comma-separated lists
    (``--force 5pN,10pN --force 20pN``); an empty item is refused by name."""
    items = [item.strip() for value in values or [] for item in value.split(",")]
    if any(not item for item in items):
        raise ValueError(f"{option} has an empty item in {values!r}")
    return items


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
        with naming(f"--params {str(params)!r}"):
            if "physical" in data:
                from ..physical import PhysicalParameters

                physical = PhysicalParameters.from_dict(data["physical"])
                base = physical.to_dimensionless()
                _check_implied(data, parameter_summary(base, physical))
            else:
                base = Dimensionless.from_dict(data.get("dimensionless", data))
    overrides = {k: v for k, v in dict(a=a, eps=eps, w=w, Q=Q, Qc=Qc, Qmu=Qmu, vp=vp).items()
                 if v is not None}
    return base.replace(**overrides), physical


def parameter_summary(p: Dimensionless, physical: PhysicalParameters | None
                      ) -> dict[str, Any]:
    """What ``neurogel params`` reports: the groups, the layer widths, ``Q_gc``, the
    characteristic scales (Eq. (15)) and, under ``physical``, each Table I parameter as a
    ``{"value", "unit"}`` pair (the physical set given, or the one Table I's base implies)."""
    from ..physical import TABLE_I, Scales, si_from_dimensionless

    s = physical.scales if physical is not None else Scales.at(p)
    si = physical.si() if physical is not None else si_from_dimensionless(p)
    out: dict[str, Any] = dict(p.to_dict())
    out.update(
        density_layer_width=p.density_layer_width,
        velocity_layer_width=p.velocity_layer_width,
        Q_gc=p.Q_gc,
        length_scale_um=s.value("length", 1.0),
        hydrodynamic_length_um=s.value("hydrodynamic_length", 1.0),
        time_scale_s=s.si("time"),
        velocity_scale_um_per_h=s.value("velocity", 1.0),
        stress_scale_Pa=s.value("stress", 1.0),
        force_scale_pN=s.value("force", 1.0),
    )
    out["physical"] = {k: {"value": v, "unit": TABLE_I[k].unit} for k, v in si.items()}
    return out


def save_parameters(path: Path, summary: dict[str, Any]) -> None:
    """Write a :func:`parameter_summary` as a file ``--params`` reads back: JSON in the layout
    of ``params --json``, or TOML with the ``[physical]`` table (values with their units) and
    the groups it implies as comments."""
    from ..jsonable import dumps

    if path.suffix.lower() == ".json":
        path.write_text(dumps(summary) + "\n")
        return
    import tomli_w

    physical = {k: q["value"] if q["unit"] == "dimensionless" else f"{q['value']!r} {q['unit']}"
                for k, q in summary["physical"].items()}
    implied = "".join(f"# {k} = {v!r}\n" for k, v in summary.items() if k != "physical")
    path.write_text("# neurogel parameter set: the [physical] table is read; the lines below "
                    "are what it implies (Eq. (15))\n" + implied + "\n"
                    + tomli_w.dumps({"physical": physical}))


def _check_implied(data: dict[str, Any], summary: dict[str, Any]) -> None:
    """Beside a ``physical`` table, a file may repeat what it implies (the layout of
    ``params --json``); each such value must agree with it (relative 1e-9), any other key
    is refused."""
    for key, value in data.items():
        if key == "physical":
            continue
        if key not in summary:
            raise ParameterError(f"unknown key {key!r} beside the [physical] table; the keys "
                                 f"that may repeat what it implies are {sorted(summary)[:-1]}")
        want = summary[key]
        if value is None and not math.isfinite(want):  # JSON writes an infinity as null
            continue
        ok = isinstance(value, int | float) and not isinstance(value, bool) and (
            value == want or abs(value - want) <= 1e-9 * max(abs(want), 1e-300))
        if not ok:
            raise ParameterError(f"{key} = {value!r} does not follow from the [physical] table, "
                                 f"which gives {want!r}: edit the physical values, not the "
                                 "groups they imply")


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

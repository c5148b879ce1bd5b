"""Registry of reproducible figures."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from matplotlib.figure import Figure

__all__ = ["FigureSpec", "FIGURES", "register", "save"]


@dataclass(frozen=True)
class FigureSpec:
    """A figure of the paper: its name, caption and the function that draws it.

    ``make(quick)`` returns a matplotlib Figure; ``quick`` asks for a reduced resolution
    (used by the tests and by ``neurogel reproduce --quick``).  ``cost`` is a rough
    estimate of the seconds of one core it takes at full resolution: ``neurogel reproduce``
    draws the costliest first when no earlier run timed them (:mod:`neurogel.reproduce.run`).
    ``kernels`` marks a figure that runs the compiled time solver
    (:mod:`neurogel.engine.compiled`): on a pool, it is drawn once the calling process has
    compiled the kernels or loaded them from numba's cache (:mod:`neurogel.reproduce.pool`).
    """

    name: str
    caption: str
    make: Callable[[bool], Figure]
    cost: float = 1.0
    kernels: bool = False


FIGURES: dict[str, FigureSpec] = {}


FigureMaker = Callable[[bool], Figure]


def register(name: str, caption: str, cost: float = 1.0, kernels: bool = False
             ) -> Callable[[FigureMaker], FigureMaker]:
    """Decorator adding a figure function to :data:`FIGURES` under ``name`` (``cost`` and
    ``kernels``: see :class:`FigureSpec`)."""

    def deco(func: FigureMaker) -> FigureMaker:
        if name in FIGURES:
            raise ValueError(f"figure {name!r} registered twice")
        FIGURES[name] = FigureSpec(name, caption, func, cost, kernels)
        return func

    return deco


#: Resolution of the PNG files.
PNG_DPI = 150


def save(fig: Figure, outdir: Path, name: str) -> list[Path]:
    """Write ``fig`` as PNG and PDF into ``outdir``; return the paths.

    Both are cropped to the figure's tight bounding box, measured once at the PNG's
    resolution (``bbox_inches="tight"`` would lay the figure out once more for each file);
    the PNG is the same pixels either way.
    """
    import matplotlib
    import matplotlib.pyplot as plt
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    outdir.mkdir(parents=True, exist_ok=True)
    paths = [outdir / f"{name}.png", outdir / f"{name}.pdf"]
    fig.set_dpi(PNG_DPI)
    box = fig.get_tightbbox(FigureCanvasAgg(fig).get_renderer())
    box = box.padded(matplotlib.rcParams["savefig.pad_inches"])
    fig.savefig(paths[0], dpi=PNG_DPI, bbox_inches=box)
    fig.savefig(paths[1], bbox_inches=box)
    plt.close(fig)
    return paths

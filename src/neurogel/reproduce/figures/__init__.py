"""One function per figure of the paper, registered for ``neurogel reproduce``.

Importing this package imports every figure module, which registers itself in
:data:`neurogel.reproduce.figures.registry.FIGURES`.
"""

from . import (  # noqa: F401  (registration by import)
    dose_response,
    fig3,
    fig4,
    fig5a,
    fig5b,
    fig6,
    fig7,
    fig8,
    fig_motors,
    fig_uq,
    steady,
    towing,
)
from .registry import FIGURES, FigureSpec, register

__all__ = ["FIGURES", "FigureSpec", "register"]

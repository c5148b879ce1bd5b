"""neurogel: active-gel mechanics of neurite growth, collapse and stalling.

The model is that of Recho, Jerusalem and Goriely, *Growth, collapse, and stalling in a
mechanical model for neurite motility*: an elastic, growing microtubule core in frictional
contact with a viscous, contractile acto-myosin cortex, with a free tip moved by a Stefan
condition and pulled by a growth cone.
"""

from ._version import __version__
from .parameters import PAPER_DEFAULTS, Dimensionless, ParameterError
from .physical import PAPER_PHYSICAL, PhysicalParameters, Scales
from .results import MESSAGES, State, Status

__all__ = [
    "__version__",
    "Dimensionless",
    "PAPER_DEFAULTS",
    "ParameterError",
    "PhysicalParameters",
    "PAPER_PHYSICAL",
    "Scales",
    "State",
    "Status",
    "MESSAGES",
]

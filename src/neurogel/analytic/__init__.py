"""Closed-form results of the paper, one module per limit or sub-model (imported on use)."""

from .._lazy import lazy_namespace

__all__ = ["fluid", "growth_cone", "large_eps", "metamodel", "neurite", "solid", "static_eps0"]
__getattr__, __dir__ = lazy_namespace(__name__, __all__)

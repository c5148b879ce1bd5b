"""Closed-form results of the paper, one module per limit or sub-model."""

from . import fluid, growth_cone, large_eps, metamodel, neurite, solid, static_eps0

__all__ = ["fluid", "growth_cone", "large_eps", "metamodel", "neurite", "solid", "static_eps0"]

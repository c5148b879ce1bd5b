"""Lazy package namespaces: a package names what it exports and from which submodule, and the
submodule is imported on first access (so that a command imports only what it uses)."""

from __future__ import annotations

import importlib
import sys
import types
from collections.abc import Callable, Iterable, Mapping
from typing import Any

__all__ = ["lazy_namespace"]


class _Namespace(types.ModuleType):
    """A package whose exported object may share its name with the submodule defining it
    (``motors.simulate``): importing that submodule does not replace the export."""

    _shadowed: frozenset[str] = frozenset()

    def __setattr__(self, name: str, value: Any) -> None:
        if name in self._shadowed and isinstance(value, types.ModuleType):
            return
        super().__setattr__(name, value)


def lazy_namespace(
    package: str, submodules: Iterable[str] = (), attributes: Mapping[str, str] | None = None,
) -> tuple[Callable[[str], Any], Callable[[], list[str]]]:
    """``__getattr__`` and ``__dir__`` for ``package``.

    ``submodules`` are returned as modules; ``attributes`` maps an exported name to the
    submodule that defines it.

    Examples
    --------
    >>> getattr_, dir_ = lazy_namespace("neurogel.analytic", ["metamodel"])
    >>> getattr_("metamodel").__name__
    'neurogel.analytic.metamodel'
    """
    modules = frozenset(submodules)
    owners = dict(attributes or {})
    shadowed = frozenset(name for name, owner in owners.items() if name == owner)
    if shadowed:
        module = sys.modules[package]
        module.__class__ = _Namespace
        module._shadowed = shadowed

    def __getattr__(name: str) -> Any:
        if name in modules:
            return importlib.import_module(f"{package}.{name}")
        if name in owners:
            value = getattr(importlib.import_module(f"{package}.{owners[name]}"), name)
            setattr(sys.modules[package], name, value)
            return value
        raise AttributeError(f"module {package!r} has no attribute {name!r}")

    def __dir__() -> list[str]:
        return sorted(modules | set(owners))

    return __getattr__, __dir__

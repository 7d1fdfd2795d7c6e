"""Lazy attributes of a package (PEP 562): a name is imported from its submodule at its
first use, so that ``import lossofload`` (and ``lossofload --help``) does not pay for
xarray, SciPy or the fitting code until something needs them. Every package that uses
this also imports the same names under ``TYPE_CHECKING`` for the type checkers."""
from __future__ import annotations

import importlib
import sys
import types
from collections.abc import Callable, Iterable
from typing import Any


def attach(package: str, names: dict[str, str], shadowed: Iterable[str] = ()
           ) -> tuple[Callable[[str], Any], Callable[[], list[str]]]:
    """``__getattr__`` and ``__dir__`` for ``package``: ``names`` maps each public name to
    the submodule (relative, e.g. ``".fit"``) that defines it; ``"module:"`` + a submodule
    stands for that submodule itself.

    ``shadowed``: names of a subpackage that the package's attribute of the same name
    hides (``lossofload.hydrostatics`` is the function, not the subpackage). Importing
    the subpackage binds its name in the package; for these names the binding is kept
    out, so the attribute stays what ``names`` says."""
    module = sys.modules[package]

    def resolve(name: str) -> Any:
        source = names[name]
        if source.startswith("module:"):
            return importlib.import_module(source[len("module:"):], package)
        return getattr(importlib.import_module(source, package), name)

    def __getattr__(name: str) -> Any:
        if name not in names:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        value = resolve(name)
        setattr(module, name, value)  # later look-ups are ordinary attributes
        return value

    def __dir__() -> list[str]:
        return sorted(set(vars(module)) | set(names))

    hidden = tuple(shadowed)
    if hidden:
        # a data descriptor on the module's class wins over the import system's binding
        # of the subpackage (which goes through __setattr__ and is dropped)
        def kept(name: str) -> property:
            def get(_self: types.ModuleType) -> Any:
                return resolve(name)

            def drop(_self: types.ModuleType, _value: Any) -> None:
                pass

            return property(get, drop)

        attrs: dict[str, Any] = {n: kept(n) for n in hidden}
        module.__class__ = type(f"{type(module).__name__}WithShadowed", (types.ModuleType,), attrs)
    return __getattr__, __dir__

"""The package's namespace holds its documented names only: ``__all__`` and its own
submodules, none of the helpers its ``__init__`` uses (typing's TYPE_CHECKING, the
lazy loader's attach)."""
import importlib
import pkgutil

import lossofload
import pytest


@pytest.mark.parametrize("package", ["lossofload", "lossofload.plot", "lossofload.io", "lossofload.radiation",
                                     "lossofload.waves", "lossofload.hydrostatics", "lossofload.model",
                                     "lossofload.studies", "lossofload.stability",
                                     "lossofload.bem", "lossofload.hulls"])
def test_the_namespace_holds_only_the_documented_names(package):
    module = importlib.import_module(package)
    submodules = {info.name for info in pkgutil.iter_modules(module.__path__)}
    for name in module.__all__:
        getattr(module, name)  # each resolves (lazily imported ones too)
    public = {name for name in dir(module) if not name.startswith("_")}
    assert public - set(module.__all__) - submodules == set()
    assert not hasattr(module, "TYPE_CHECKING") and not hasattr(module, "attach")


def test_every_documented_name_is_listed_in_dir():
    assert set(lossofload.__all__) <= set(dir(lossofload))

"""Hull geometry made from particulars: parametric heavy-lift hulls (`parametric.py`)."""
import typing as _typing

from .. import _lazy

if _typing.TYPE_CHECKING:
    from .parametric import HullParticulars, HullShape, Pontoon, Resolution, make_hull

__all__ = ["HullParticulars", "HullShape", "Pontoon", "Resolution", "make_hull"]
__getattr__, __dir__ = _lazy.attach(__name__, dict.fromkeys(__all__, ".parametric"))

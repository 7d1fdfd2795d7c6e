"""BEM solves inside the package: `capytaine` (radiation and excitation of a hull by
Capytaine, cached; docs/bem.md). Capytaine is an optional extra, ``pip install
"lossofload[bem]"``, imported at the first solve."""
import typing as _typing

from .. import _lazy

if _typing.TYPE_CHECKING:
    from .solver import BEMWarning, capytaine, capytaine_body, capytaine_dataset, default_frequencies, mesh_change

__all__ = ["capytaine", "capytaine_body", "capytaine_dataset", "mesh_change", "default_frequencies", "BEMWarning"]
__getattr__, __dir__ = _lazy.attach(__name__, dict.fromkeys(__all__, ".solver"))

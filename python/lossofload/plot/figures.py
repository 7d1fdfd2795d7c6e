"""What the figure modules of :mod:`lossofload.plot` share: matplotlib's pyplot, imported
when a figure is drawn, and the finishing of a figure. Module-internal API of the
package (used by every figure module), not among its exported names."""
from __future__ import annotations

import os
import sys
from pathlib import Path


def pyplot():
    """``matplotlib.pyplot``, or an ImportError that says how to install the ``plot`` extra.

    The figures are files: where the user has not chosen a backend (pyplot not imported
    yet, no ``MPLBACKEND``), the non-interactive Agg is selected, so that drawing needs
    no display; a user who imported pyplot first keeps the backend chosen."""
    try:
        import matplotlib

        if "matplotlib.pyplot" not in sys.modules and not os.environ.get("MPLBACKEND"):
            matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError as exc:  # pragma: no cover - exercised without the extra
        raise ImportError("plots need matplotlib: pip install 'lossofload[plot]'") from exc
    return plt


def finish(fig, path):
    """``fig`` laid out tightly and, given ``path``, saved there (120 dpi)."""
    fig.tight_layout()
    if path is not None:
        fig.savefig(Path(path), dpi=120)
    return fig

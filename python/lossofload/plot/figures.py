"""What the figure modules of :mod:`lossofload.plot` share: matplotlib's pyplot, imported
when a figure is drawn, and the finishing of a figure. Module-internal API of the
package (used by :mod:`.results` and :mod:`.studies`), not among its exported names."""
from __future__ import annotations

from pathlib import Path


def pyplot():
    """``matplotlib.pyplot`` (the Agg backend unless one is chosen already), or an
    ImportError that says how to install the ``plot`` extra."""
    try:
        import matplotlib

        matplotlib.use("Agg", force=False)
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

"""Reports with figures (the package's matplotlib users besides ``commands``)."""

from __future__ import annotations

from pathlib import Path


def save_figure(fig, path, dpi: int = 100) -> None:
    """Write ``fig`` to ``path`` — its folder made if missing, so ``--plot out/NAME.png`` writes
    ``out/NAME.png`` on a fresh checkout — and close it."""
    import matplotlib.pyplot as plt

    Path(path).parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=dpi)
    plt.close(fig)

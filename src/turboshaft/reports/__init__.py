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


def finish_grid(fig, ax, title: str, path, dpi: int = 110) -> None:
    """The time-history grid's finish, one for every such figure: each panel gridded and its
    legend drawn where it has labels, the bottom row's axis ``t [s]``, the title, then saved
    (:func:`save_figure`)."""
    for a in ax.flat:
        a.grid(alpha=0.3)
        if a.get_legend_handles_labels()[0]:
            a.legend(fontsize=7, loc="best")
    for a in ax[-1]:
        a.set_xlabel("t [s]")
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    save_figure(fig, path, dpi=dpi)

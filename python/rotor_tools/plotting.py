"""matplotlib with the non-interactive Agg backend (the tools only write picture files)."""

from pathlib import Path


def pyplot():
    """matplotlib.pyplot, the Agg backend selected first."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def save_figure(fig, path) -> Path:
    """Lays `fig` out, writes it to `path` (110 dpi, the folder created) and closes it."""
    fig.tight_layout()
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    pyplot().close(fig)
    return path

"""matplotlib with the non-interactive Agg backend (the tools only write picture files)."""


def pyplot():
    """matplotlib.pyplot, the Agg backend selected first."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt

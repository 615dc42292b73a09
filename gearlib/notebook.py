"""The chapter notebooks' glue: numbers, words and figures handed to the book's prose.

Each chapter notebook starts with ``from gearlib.notebook import keep, show``.
Both call myst_nb's ``glue``, imported when they are first called, so that
importing this module costs nothing.  The numerical core never imports it.
"""

from __future__ import annotations

__all__ = ["keep", "show"]


def keep(name: str, value) -> None:
    """Glue a number or a word for the prose (``{glue:text}``), without displaying it.

    Parameters
    ----------
    name : str
        The glue key the notebook's text refers to.
    value : object
        The value; a numpy scalar is glued as the plain Python number it holds.
    """
    import numpy as np
    from myst_nb import glue

    glue(name, value.item() if isinstance(value, np.generic) else value, display=False)


def show(name: str, fig) -> None:
    """Glue a figure for the ``{glue:figure}`` block below the cell, and close it so it is not drawn twice.

    Parameters
    ----------
    name : str
        The glue key of the figure.
    fig : matplotlib.figure.Figure
        The figure.
    """
    import matplotlib.pyplot as plt
    from myst_nb import glue

    glue(name, fig, display=False)
    plt.close(fig)

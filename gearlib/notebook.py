"""The chapter notebooks' glue: numbers, words and figures handed to the book's prose.

Each chapter notebook starts with ``from gearlib.notebook import keep, show``.
Both call myst_nb's ``glue``, imported when they are first called, so that
importing this module costs nothing.  :func:`table` turns a data frame into
the table a reader sees: labelled columns with their units, sensible digits,
no index of row numbers.  The numerical core never imports this module.
"""

from __future__ import annotations

__all__ = ["keep", "show", "table", "column_header", "BRANCH_COLUMNS"]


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


BRANCH_COLUMNS = {
    "found_by": ("found", None, None),
    "speed_min_rpm": ("from", "rpm", 0),
    "speed_max_rpm": ("to", "rpm", 0),
    "peak_dynamic_factor": ("peak DF", None, 2),
    "peak_speed_rpm": ("peak at", "rpm", 0),
    "harmonic": ("harmonic of the mesh stiffness", None, 0),
    "back_side_contact": ("back flanks strike", None, None),
    "contact_losses": ("contact losses per mesh period", None, 0),
}
"""The columns of :func:`gearlib.study.branch_table` as :func:`table` shows them: ``table(branches, BRANCH_COLUMNS)``."""


def column_header(label: str, unit: str | None = None) -> str:
    """A column's header: ``label [unit]``, or the label alone for a number without a unit or a text.

    Parameters
    ----------
    label : str
        What the column holds, in words.
    unit : str or None
        Its unit as the chapter writes it (``"rpm"``, ``"µin"``, ``"lbf"``); ``None`` or ``""`` for none.
    """
    return f"{label} [{unit}]" if unit else label


def _formatter(digits):
    """A cell formatter for ``digits``: decimals (int), a format spec (str) or None (text as it is)."""
    import numbers

    import numpy as np

    if digits is None:
        def text(value):
            if isinstance(value, (bool, np.bool_)):
                return "yes" if value else "no"
            return "—" if value is None or (isinstance(value, float) and np.isnan(value)) else str(value)

        return text
    spec = f".{digits}f" if isinstance(digits, numbers.Integral) else str(digits)

    def format_cell(value):
        if isinstance(value, (numbers.Real, np.number)) and not isinstance(value, bool):
            return "—" if not np.isfinite(value) else format(float(value), spec)
        return "—" if value is None else str(value)

    return format_cell


def table(frame, columns: dict, index: tuple | None = None, caption: str | None = None):
    """The table a reader sees: chosen columns in the chapter's units, labelled, with sensible digits.

    Parameters
    ----------
    frame : pandas.DataFrame
        The data, in the units of the module that made it (SI, rpm, ...).
    columns : dict
        ``{column of frame: (label, unit, digits)}`` or ``(label, unit, digits, per)``, in the order
        the columns are shown.  ``unit`` is written in brackets after the label (``None`` or ``""``:
        a ratio or a text); ``digits`` is the number of decimals (int), a format spec (str, e.g.
        ``".3g"``) or None for a text column (a yes/no column reads "yes" or "no").  ``per`` is the size of the shown unit in the frame's
        (``MICROINCH`` to show metres in µin): the cell shows the value divided by it.  Columns of
        ``frame`` not named are left out.  A missing number (NaN) reads "—".
    index : tuple or None
        ``(label, unit, digits[, per])`` to show the frame's index as the first column (a speed, a
        load); None to leave it out (row numbers mean nothing to a reader).
    caption : str or None
        A line above the table, e.g. what every column's number is.

    Returns
    -------
    pandas.io.formats.style.Styler
        The table, displayed as HTML by Jupyter and the book; ``.to_html()`` gives the markup.

    Raises
    ------
    KeyError
        If a column named in ``columns`` is not in ``frame``.
    ValueError
        If two columns would have the same header (three "at [rpm]" tell a reader nothing).
    """
    missing = [name for name in columns if name not in frame.columns]
    if missing:
        raise KeyError(f"columns {missing} are not in the frame; it has {list(frame.columns)}")
    specs = dict(columns)
    shown = frame[list(specs)].copy()
    if index is not None:
        name = "__index__"
        shown.insert(0, name, frame.index.to_numpy())
        specs = {name: tuple(index)} | specs
    headers, formats = {}, {}
    for name, spec in specs.items():
        label, unit, digits, *per = spec
        if per and per[0] != 1:
            shown[name] = shown[name].to_numpy(dtype=float) / per[0]
        headers[name] = column_header(label, unit)
        formats[headers[name]] = _formatter(digits)
    repeated = sorted({h for h in headers.values() if list(headers.values()).count(h) > 1})
    if repeated:
        raise ValueError(f"two columns would have the same header {repeated}: name each for what it holds")
    shown = shown.rename(columns=headers).reset_index(drop=True)
    styled = shown.style.format(formats).hide(axis="index")
    numbers = [headers[name] for name, spec in specs.items() if spec[2] is not None]
    if numbers:  # numbers right-aligned in figures of equal width, so that their digits line up down a column
        styled = styled.set_properties(subset=numbers, **{"text-align": "right", "font-variant-numeric": "tabular-nums",
                                                          "white-space": "nowrap"})
        positions = [list(shown.columns).index(header) for header in numbers]
        styled = styled.set_table_styles([{"selector": f"th.col_heading.col{k}", "props": "text-align: right;"} for k in positions],
                                         overwrite=False)
    if caption:
        styled = styled.set_caption(caption)
    return styled

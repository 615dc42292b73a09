"""The explorers' controls and their layout: sliders that fill their column, two columns that share the width.

Issue 27: fixed columns of 330 px left a slider's track about 110 px wide
(145 px for its description, the rest for its value), too coarse for fine
control.  Here a control fills its column and the columns grow with the
page.  :mod:`gearlib.explorers.base` re-exports these names.
"""

from __future__ import annotations

import ipywidgets as w

__all__ = ["SLIDER_STYLE", "SLIDER_LAYOUT", "COLUMN_MIN_WIDTH", "RANGE_CLASS", "make_slider", "option_values", "speed_range_slider",
           "two_columns"]

RANGE_CLASS = "gearlib-range"  # the speed range sliders (speed_range_slider); book/_js/book.css styles it too

SLIDER_STYLE = {"description_width": "145px"}
# A control fills its column (two_columns): the columns share the width the explorer has, at least COLUMN_MIN_WIDTH
# each, and wrap onto two rows below that, so a slider's track is as wide as the page allows (about 110 px in a
# column of 330 px, where a 60 px drag moved the stiffness explorer's load from 386 to 1201 lbf; issue 27).
# No side margins: ipywidgets' default 2 px on each side put a slider of the column's whole width 2 px past the
# explorer's right edge (its value cut off in the book's browser test).
SLIDER_LAYOUT = {"width": "100%", "max_width": "100%", "margin": "2px 0px"}
COLUMN_MIN_WIDTH = "330px"


def make_slider(cls, description, value, lo, hi, step, **kw):
    """A slider that redraws when released (``continuous_update=False``)."""
    return cls(
        value=value, min=lo, max=hi, step=step, description=description, style=SLIDER_STYLE,
        layout=w.Layout(**SLIDER_LAYOUT), continuous_update=False, **kw,
    )


def option_values(control) -> list:
    """The values a choice control (a dropdown, toggle buttons) can take, whether its options are plain values or
    ``(label, value)`` pairs (a dropdown that shows "mesh damping ratio" for ``mesh_damping_ratio``)."""
    return [o[1] if isinstance(o, tuple) and len(o) == 2 else o for o in control.options]


def speed_range_slider(value: tuple[float, float]) -> w.FloatRangeSlider:
    """The sweeping explorers' speed range [rpm], 200-25000 rpm in steps of 100, its value shown whole."""
    slider = w.FloatRangeSlider(value=value, min=200.0, max=25000.0, step=100.0, description="speeds [rpm]", readout_format=".0f",
                                style=SLIDER_STYLE, layout=w.Layout(**SLIDER_LAYOUT), continuous_update=False)
    slider.add_class(RANGE_CLASS)
    return slider


def two_columns(explorer, left, right, extra_right=()):
    """The explorer's controls in two columns that share the width and wrap onto two rows where it is narrow.

    Each column takes half the explorer's width, at least
    :data:`COLUMN_MIN_WIDTH`; below twice that the columns stack, each the
    whole width.  The sliders fill their column (:data:`SLIDER_LAYOUT`), so
    their tracks grow with the page (about 110 px at the former fixed 340 px
    columns; 300 px and more in a JupyterLab notebook 1280 px wide).

    Parameters
    ----------
    explorer : Explorer
        The explorer whose :attr:`~Explorer.controls` are laid out.
    left, right : sequence of str
        Names of the controls of each column, top to bottom.
    extra_right : sequence of ipywidgets.Widget
        Widgets below the right column (the readout).

    Returns
    -------
    ipywidgets.HBox
    """
    column = w.Layout(flex="1 1 0", min_width=COLUMN_MIN_WIDTH, max_width="100%")
    c = explorer.controls
    return w.HBox(
        [w.VBox([c[k] for k in left], layout=column), w.VBox([c[k] for k in right] + list(extra_right), layout=column)],
        layout=w.Layout(flex_flow="row wrap"),
    )

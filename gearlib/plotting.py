"""Deprecated: the figures moved to :mod:`gearlib.figures`, one module per chapter.

``import gearlib.plotting`` still gives every public name of
:mod:`gearlib.figures`, and warns (a ``DeprecationWarning``); import
:mod:`gearlib.figures` instead.
"""

import warnings

from .figures import *  # noqa: F401,F403
from .figures import __all__  # noqa: F401

warnings.warn("gearlib.plotting is deprecated: import gearlib.figures instead (the same names, one module per chapter)",
              DeprecationWarning, stacklevel=2)

"""Deprecated: the explorers moved to :mod:`gearlib.explorers`, one module per chapter.

``import gearlib.widgets`` still gives every public name of
:mod:`gearlib.explorers`, and warns (a ``DeprecationWarning``); import
:mod:`gearlib.explorers` instead.
"""

import warnings

from .explorers import *  # noqa: F401,F403
from .explorers import __all__  # noqa: F401

warnings.warn("gearlib.widgets is deprecated: import gearlib.explorers instead (the same names, one module per chapter)",
              DeprecationWarning, stacklevel=2)

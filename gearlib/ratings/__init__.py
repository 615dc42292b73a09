"""Empirical and standard dynamic factors (report §III.4).

The report compares its simulated dynamic load with the empirical formulas
of its time: the AGMA factors of Ross (1927, Eq. III.17) and Wellauer
(1959, Eq. III.18) and Buckingham's dynamic load (Eqs. III.19-III.23).
This module implements those, and, so that the report's numbers can be put
next to what a gear is rated with today, the dynamic factors of
ANSI/AGMA 2001-D04 and of ISO 6336-1 Method B, with the ISO 1328-1
tolerances that Method B takes as input.

Two conventions for ``K_v``
---------------------------
The word "dynamic factor" has meant two reciprocal things:

=========================================  =============================  ===================
factor                                     convention                     dynamic load
=========================================  =============================  ===================
Ross 1927, Wellauer 1959 (Eqs. III.17-18)  divides the load (Kv < 1)      ``W_d = W / K_v``
ANSI/AGMA 2001-D04, ISO 6336-1             multiplies the load (Kv >= 1)  ``W_d = K_v W``
=========================================  =============================  ===================

Every function says which one it returns.  :func:`load_multiplier` turns
either into the ratio dynamic load / static load, the quantity the report
plots (its "dynamic factor", §III.3.1), so that all of them can share one
axis.

Units
-----
Inputs and outputs are SI (m, m/s, N, kg, kg m^2, Pa), as in the rest of
gearlib.  The empirical formulas are defined in other units (ft/min, in,
lb, psi) and convert inside.  Two exceptions follow the ISO standards,
whose numbers are always quoted in these units: the mesh stiffness
``c_gamma_alpha`` and the single stiffness ``c'`` are in N/(mm um) (as in
:mod:`gearlib.stiffness_iso`), the reduced mass per unit face width in
kg/mm, and the ISO 1328 deviations and the tip relief in micrometres.

Its rooms (modules):

The constants below live here, in the package; the functions live in the
rooms of its seams, and every name below is importable from
``gearlib.ratings`` itself:

=================================  ==============================================================
``gearlib.ratings.common``         input checks, the pitch line velocity, the two conventions
``gearlib.ratings.historical``     Ross, Wellauer and Buckingham (Eqs. III.17-III.23)
``gearlib.ratings.agma``           the ANSI/AGMA 2001-D04 and 2101-D04 ``K_v``
``gearlib.ratings.iso_1328``       the ISO 1328-1:1995 pitch and profile tolerances
``gearlib.ratings.iso_6336``       the ISO 6336-1:2006 Method B ``K_v``
``gearlib.ratings.pair``           all of them for one gear pair (:func:`pair_ratings`)
=================================  ==============================================================

Sources
-------
* The report, §III.4, Eqs. (III.17)-(III.23).
* E. Buckingham, *Analytical Mechanics of Gears*, McGraw-Hill 1949 (Dover
  reprint 1988), chapter on dynamic loads: the same formula with its units
  (the report's reference list has it as ref. 2; the text calls it [1]).
* ANSI/AGMA 2001-D04 (inch) and ANSI/AGMA 2101-D04 (metric), clause 8,
  in the quality-number form of R. G. Budynas and J. K. Nisbett,
  *Shigley's Mechanical Engineering Design*, 9th/10th ed., Eqs. (14-27) to
  (14-29) and Example 14-4.
* ISO 6336-1:2006, clause 6, Method B.  The standard's text was not at
  hand; the equations, their numbers and the ``C_v`` coefficients were
  confirmed from two independent public implementations that agree with
  each other (gfsReboucas/Drivetrain, ``ISO_6336.py``/``ISO_6336.m``, and a
  C# ``Iso6336DynamicFactor`` service citing 2006 equation numbers).
* ISO 1328-1:1995, clause 6 and annex B (tolerance formulas of grade 5,
  the step factor ``sqrt 2``, the geometric-mean and rounding rules of
  5.3), confirmed from the same Drivetrain implementation
  (``Gear_Set``: ``f_pt``, ``f_falpha``, ``__round_ISO``).
"""

from __future__ import annotations

from ..geometry import INCH
from ..lubrication import LBF, ValidityWarning  # noqa: F401 (ValidityWarning: what the factors warn with)

# The package's constants, documented here where autodoc reads them; the rooms import them from the package.

FOOT_PER_MINUTE = 0.3048 / 60.0
"""One ft/min in m/s (exact). [m/s]"""

PSI = LBF / INCH**2
"""One lbf/in^2 in pascals. [Pa]"""

LBF_S2_PER_IN = LBF / INCH
"""One lbf s^2/in (the mass unit of the inch-pound-second system) in kilograms. [kg]"""

LBF_PER_IN = LBF / INCH
"""One lbf/in in N/m. [N/m]"""

CONVENTIONS = ("divides", "multiplies")
"""The two meanings of a dynamic factor: ``W_d = W / K_v`` or ``W_d = K_v W``."""

ROSS_CONSTANT = 78.0
"""The constant of the AGMA 1927 (Ross) factor, Eq. (III.17), for v in ft/min. [(ft/min)^0.5]"""

BUCKINGHAM_TOOTH_FORM_CONSTANTS = {
    "14.5 deg full depth": 0.107,
    "20 deg full depth": 0.111,
    "20 deg stub": 0.115,
}
"""Buckingham's constant ``k`` of the deformation factor ``C = k e E1 E2/(E1 + E2)``. [-]

Eq. (III.22) prints 0.111, the value for 20 deg full-depth teeth; the
other two are Buckingham's values for the other tooth forms of his tables
(as reproduced in machine-design texts, e.g. M. F. Spotts, *Design of
Machine Elements*).  Check: 20 deg full depth, steel on steel
(30e6 psi), e = 0.001 in gives C = 0.111 x 0.001 x 15e6 = 1665 lb/in, the
"1660" of the classic C tables.
"""

BUCKINGHAM_ACCELERATION_CONSTANT = 0.00025
"""The constant of Eq. (III.23), for R in in, m in lbf s^2/in, V in ft/min, f1 in lbf."""

AGMA_2001_QUALITY_RANGE = (5.0, 11.0)
"""Range of the quality number ``Q_v`` for which the AGMA 2001 ``K_v`` formula holds. [-]

ANSI/AGMA 2001-D04 writes the formula in the transmission accuracy level
``A_v = 17 - Q_v`` (lower is better) and states it for ``6 <= A_v <= 12``;
Shigley's Figure 14-9 draws ``Q_v = 5 ... 11``.
"""

ISO_1328_GRADES = (0, 12)
"""Lowest and highest accuracy grade of ISO 1328-1:1995. [-]"""

ISO_1328_DIAMETER_BOUNDS_MM = (5.0, 20.0, 50.0, 125.0, 280.0, 560.0, 1000.0, 1600.0, 2500.0, 4000.0, 6000.0, 8000.0, 10000.0)
"""Limits of the reference-diameter ranges of the ISO 1328-1:1995 tables. [mm]"""

ISO_1328_MODULE_BOUNDS_MM = (0.5, 2.0, 3.5, 6.0, 10.0, 16.0, 25.0, 40.0, 70.0)
"""Limits of the normal-module ranges of the ISO 1328-1:1995 tables. [mm]"""

ISO_MAIN_RESONANCE_UPPER = 1.15
"""Upper end of the main resonance range of ISO 6336-1 Method B, ``N = 1.15``. [-]"""

ISO_SUPERCRITICAL_LOWER = 1.5
"""Lower end of the supercritical range of ISO 6336-1 Method B, ``N = 1.5``. [-]"""

ISO_REGIMES = ("subcritical", "main resonance", "intermediate", "supercritical")
"""Speed ranges of ISO 6336-1 Method B, in increasing resonance ratio."""

AGMA_2001_FORMS = ("metric", "inch")
"""The two forms of the AGMA ``K_v``: ANSI/AGMA 2101-D04 (m/s) and 2001-D04 (ft/min)."""

DEFAULT_AGMA_QUALITY = 11
"""Transmission accuracy number used when a case gives none (precision gears). [-]"""

DEFAULT_ISO_GRADE = 5
"""ISO 1328 accuracy grade used when a case gives none (precision gears). [-]"""

DEFAULT_PROFILE_ERROR = 0.0005 * 0.0254
"""Buckingham's effective profile error when a case gives none: 0.0005 in (precision gears). [m]"""

STANDARD_MATERIAL_MODULUS_RANGE = (90e9, 230e9)
"""Young's moduli of the metals AGMA 2001-D04 and ISO 6336 rate: bronze (about
100 GPa), cast and nodular iron (100-175 GPa) and steel (about 206 GPa). [Pa]

Aluminium (70 GPa), magnesium and polymer gears (1-5 GPa; VDI 2736, AGMA
1106) are outside both standards."""

# The rooms, after the constants (they import them from this package).
from .common import load_multiplier, pitch_line_velocity  # noqa: E402
from .historical import (agma_ross_factor, agma_wellauer_factor, buckingham_deformation_factor,  # noqa: E402
                         buckingham_dynamic_load, buckingham_effective_mass)
from .agma import agma_2001_dynamic_factor, agma_2001_max_velocity  # noqa: E402
from .iso_1328 import iso_1328_pitch_deviation, iso_1328_profile_deviation  # noqa: E402
from .iso_6336 import (IsoDynamicFactor, iso_6336_dynamic_factor, iso_dynamic_coefficients,  # noqa: E402
                       iso_reduced_mass, iso_reduced_mass_solid)
from .pair import pair_ratings, standard_material_notes  # noqa: E402

# The public names, in the order of the original single module (autodoc documents them in this order).
__all__ = [
    "FOOT_PER_MINUTE",
    "PSI",
    "LBF_S2_PER_IN",
    "LBF_PER_IN",
    "CONVENTIONS",
    "ROSS_CONSTANT",
    "BUCKINGHAM_TOOTH_FORM_CONSTANTS",
    "BUCKINGHAM_ACCELERATION_CONSTANT",
    "AGMA_2001_QUALITY_RANGE",
    "ISO_1328_GRADES",
    "ISO_1328_DIAMETER_BOUNDS_MM",
    "ISO_1328_MODULE_BOUNDS_MM",
    "ISO_MAIN_RESONANCE_UPPER",
    "ISO_SUPERCRITICAL_LOWER",
    "ISO_REGIMES",
    "pitch_line_velocity",
    "agma_ross_factor",
    "agma_wellauer_factor",
    "load_multiplier",
    "buckingham_effective_mass",
    "buckingham_deformation_factor",
    "buckingham_dynamic_load",
    "AGMA_2001_FORMS",
    "agma_2001_max_velocity",
    "agma_2001_dynamic_factor",
    "iso_1328_pitch_deviation",
    "iso_1328_profile_deviation",
    "iso_reduced_mass",
    "iso_reduced_mass_solid",
    "iso_dynamic_coefficients",
    "IsoDynamicFactor",
    "iso_6336_dynamic_factor",
    "DEFAULT_AGMA_QUALITY",
    "DEFAULT_ISO_GRADE",
    "DEFAULT_PROFILE_ERROR",
    "STANDARD_MATERIAL_MODULUS_RANGE",
    "standard_material_notes",
    "pair_ratings",
]

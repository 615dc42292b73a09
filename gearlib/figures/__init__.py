"""Figures: one function per report figure, each returning a matplotlib Figure.

Every ``figure_*`` function creates a figure; the ``draw_*`` function it
calls draws into a given Axes, so the explorers can redraw one panel in
place.  All geometry comes from :mod:`gearlib.geometry`; nothing is drawn
by hand.  Reproduced report figures show the report's units (inches).

One module per chapter holds its figures: :mod:`~gearlib.figures.geometry`
(§II.2), :mod:`~gearlib.figures.stiffness` (§II.3-II.4),
:mod:`~gearlib.figures.lubrication` (§II.5), :mod:`~gearlib.figures.dynamics`
(§III.1-III.2), :mod:`~gearlib.figures.study` (§III.3),
:mod:`~gearlib.figures.comparison` (§III.4) and :mod:`~gearlib.figures.quiet`
(chapter 8, beyond the report); :mod:`~gearlib.figures.style` holds the
fonts, colours and unit constants they share.  Every public name is
importable from this package::

    import gearlib.figures as gf
    gf.figure_involute()
"""

from .style import FONT_SMALL, LBF, LBF_PER_IN, MICROINCH, ZONE_COLORS, mark_points, PointMarks
from .in_place import (HIDDEN_LABEL, set_curve, joined, refit_limits, autoscale_as_drawn, LegendInPlace, legend_rows,
                       show_legend_entries)
from .geometry import (ZONE_KINDS, POINT_ORDER, involute_from_tangency, line_of_action_frame, draw_involute, figure_involute, draw_roll_angle,
                       figure_roll_angle, draw_involutes_in_action, figure_involutes_in_action, draw_tooth_load, figure_tooth_load,
                       draw_meshing_cycle, MeshingCycleDrawing, draw_contact_zones, ContactZonesDrawing, figure_meshing_cycle,
                       draw_sliding_velocity, SlidingVelocityDrawing, figure_sliding_velocity)
from .stiffness import (COMPONENT_COLORS, draw_segment_model, figure_segment_model, draw_fillet_foundation, figure_fillet_foundation,
                        draw_normalized_deformation, figure_normalized_deformation, figure_stiffness_comparison, mesh_cycles_series,
                        draw_stiffness_and_load_sharing, StiffnessDrawing, figure_stiffness_and_load_sharing)
from .lubrication import (REGIME_COLORS, MODEL_COLORS, along_path, draw_regimes, figure_regimes, draw_friction_along_path,
                          figure_friction_coefficient, draw_friction_torques, figure_friction_torques, draw_film_along_path,
                          FrictionDrawing, FilmDrawing)
from .dynamics import (figure_model_schematic, figure_flow_chart, figure_mode_shapes, draw_dynamic_load, DynamicLoadDrawing, along_path_static,
                       figure_dynamic_load, figure_dynamic_factors)
from .study import (BranchesDrawing, draw_branches, figure_dynamic_factor, figure_response_surface, response_levels, figure_response_contour,
                    LOG_SCALE_RATIO, dynamic_factor_scale, figure_parameter_effect, draw_load_effect, figure_load_effect, JumpBand, jump_band,
                    figure_jump_sketch)
from .comparison import RATING_STYLES, ComparisonDrawing, draw_comparison, figure_comparison, rating_curves
from .quiet import (draw_profile_deviations, draw_pair_separation, figure_quiet_modification, figure_harris_map,
                    figure_relief_dynamic_factor, figure_best_relief, figure_contact_ratio_static, figure_contact_ratio_dynamic,
                    figure_load_effect_with_relief, QuietTransmissionErrorDrawing, draw_quiet_transmission_error, PairLoadsDrawing,
                    draw_pair_loads, plot_bifurcation_diagram)

__all__ = [
    "FONT_SMALL",
    "LBF",
    "LBF_PER_IN",
    "MICROINCH",
    "ZONE_COLORS",
    "mark_points",
    "PointMarks",
    "legend_rows",
    "show_legend_entries",
    "autoscale_as_drawn",
    "HIDDEN_LABEL",
    "set_curve",
    "joined",
    "refit_limits",
    "LegendInPlace",
    "ZONE_KINDS",
    "POINT_ORDER",
    "involute_from_tangency",
    "line_of_action_frame",
    "draw_involute",
    "figure_involute",
    "draw_roll_angle",
    "figure_roll_angle",
    "draw_involutes_in_action",
    "figure_involutes_in_action",
    "draw_tooth_load",
    "figure_tooth_load",
    "draw_meshing_cycle",
    "MeshingCycleDrawing",
    "draw_contact_zones",
    "ContactZonesDrawing",
    "figure_meshing_cycle",
    "draw_sliding_velocity",
    "SlidingVelocityDrawing",
    "figure_sliding_velocity",
    "COMPONENT_COLORS",
    "draw_segment_model",
    "figure_segment_model",
    "draw_fillet_foundation",
    "figure_fillet_foundation",
    "draw_normalized_deformation",
    "figure_normalized_deformation",
    "figure_stiffness_comparison",
    "mesh_cycles_series",
    "draw_stiffness_and_load_sharing",
    "StiffnessDrawing",
    "figure_stiffness_and_load_sharing",
    "REGIME_COLORS",
    "MODEL_COLORS",
    "along_path",
    "draw_regimes",
    "figure_regimes",
    "draw_friction_along_path",
    "figure_friction_coefficient",
    "draw_friction_torques",
    "figure_friction_torques",
    "draw_film_along_path",
    "FrictionDrawing",
    "FilmDrawing",
    "figure_model_schematic",
    "figure_flow_chart",
    "figure_mode_shapes",
    "draw_dynamic_load",
    "DynamicLoadDrawing",
    "along_path_static",
    "figure_dynamic_load",
    "figure_dynamic_factors",
    "BranchesDrawing",
    "draw_branches",
    "figure_dynamic_factor",
    "figure_response_surface",
    "response_levels",
    "figure_response_contour",
    "LOG_SCALE_RATIO",
    "dynamic_factor_scale",
    "figure_parameter_effect",
    "draw_load_effect",
    "figure_load_effect",
    "JumpBand",
    "jump_band",
    "figure_jump_sketch",
    "rating_curves",
    "RATING_STYLES",
    "ComparisonDrawing",
    "draw_comparison",
    "figure_comparison",
    "draw_profile_deviations",
    "draw_pair_separation",
    "figure_quiet_modification",
    "figure_harris_map",
    "figure_relief_dynamic_factor",
    "figure_best_relief",
    "figure_contact_ratio_static",
    "figure_contact_ratio_dynamic",
    "figure_load_effect_with_relief",
    "QuietTransmissionErrorDrawing",
    "draw_quiet_transmission_error",
    "PairLoadsDrawing",
    "draw_pair_loads",
    "plot_bifurcation_diagram",
]

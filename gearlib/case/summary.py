"""The text summary of ``gearlib run``: the case's geometry, mesh stiffness, lubrication, shafts, modes and dynamic
response in the file's unit system and SI, and the peaks of its ``[sweep]``.
"""

from __future__ import annotations

import numpy as np

from .. import units as u
from .model import Case


def format_summary(case: Case, sweep: bool = True) -> str:
    """Readable multi-line summary of a case, in the file's unit system and SI.

    Parameters
    ----------
    case : Case
        The case.
    sweep : bool
        Run the case's ``[sweep]`` (if any) and give its peaks.
    """
    pair = case.pair
    inch = case.unit_system == "US"
    length_unit, scale = ("in", 1 / 0.0254) if inch else ("mm", 1e3)

    def length(value: float) -> str:
        return f"{value * scale:.4f} {length_unit}"

    def micro(value: float) -> str:
        return f"{value / 0.0254 * 1e6:.1f} µin" if inch else f"{value * 1e6:.2f} µm"

    lines = [f"{case.title}  ({case.source})", ""]
    lines.append(f"{'':28s}{'pinion':>16s}{'gear':>16s}")
    rows = [
        ("teeth", lambda g: f"{g.teeth:d}"),
        ("module", lambda g: f"{g.module * 1e3:.4f} mm"),
        ("diametral pitch", lambda g: f"{g.diametral_pitch:.4f} 1/in"),
        ("pressure angle", lambda g: f"{np.degrees(g.pressure_angle):.2f} deg"),
        ("profile shift x", lambda g: f"{g.profile_shift:+.3f}"),
        ("pitch radius (reference)", lambda g: length(g.pitch_radius)),
        ("base radius", lambda g: length(g.base_radius)),
        ("tip radius", lambda g: length(g.tip_radius)),
        ("root radius", lambda g: length(g.root_radius)),
        ("form radius", lambda g: length(g.form_radius)),
        ("tip thickness", lambda g: length(g.tip_thickness)),
    ]
    for label, fmt in rows:
        lines.append(f"{label:28s}{fmt(pair.pinion):>16s}{fmt(pair.gear):>16s}")
    cycle = case.mesh_cycle()
    k = cycle.mesh_stiffness
    contact, kinds = cycle.pairs_in_contact, {1: "single", 2: "double", 3: "triple"}
    let_go = not np.array_equal(cycle.loaded, cycle.in_mesh)  # a pair in mesh that the static load does not close
    static = " (static: the loaded pairs)" if let_go else ""
    stiff_unit, stiff_scale = ("lbf/in", 0.0254 / 4.4482216152605) if inch else ("N/m", 1.0)
    load_text = f"{case.transmitted_load / 4.4482216152605:.1f} lbf" if inch else f"{case.transmitted_load:.1f} N"
    lines += [
        "",
        f"{'centre distance':28s}{length(pair.operating_center_distance)}",
        f"{'operating pitch radii':28s}{length(pair.operating_pitch_radii[0])}, {length(pair.operating_pitch_radii[1])}",
        f"{'operating pressure angle':28s}{np.degrees(pair.operating_pressure_angle):.3f} deg",
        f"{'base pitch':28s}{length(pair.base_pitch)}",
        f"{'path of contact AD':28s}{length(pair.path_of_contact)}",
        f"{'contact ratio':28s}{pair.contact_ratio:.4f}",
        f"{'normal backlash':28s}{length(pair.normal_backlash)}",
        "",
        "line of action (Figure II.13), from A:   position        pinion roll angle",
    ]
    for key, pos in pair.path_points.items():
        lines.append(f"  {key:26s}{length(pos):>16s}{np.degrees(pair.roll_angles[key]):>14.3f} deg")
    lines += [
        "",
        f"mesh stiffness over one cycle ({k.size} positions, transmitted load {load_text}):",
        f"  {'mean (Eq. II.41)':26s}{cycle.mean_mesh_stiffness * stiff_scale:.5g} {stiff_unit}"
        + (f" (every pair in mesh, as in the dynamics; the statically loaded pairs only: "
           f"{cycle.loaded_mean_mesh_stiffness * stiff_scale:.5g} {stiff_unit})" if let_go else ""),
        *([f"  {'[mesh] stiffness scale':26s}x {cycle.stiffness_scale:.5f}: gearlib's computed mean "
           f"{cycle.computed_mean_mesh_stiffness * stiff_scale:.5g} {stiff_unit} scaled to the given "
           f"{cycle.mean_mesh_stiffness * stiff_scale:.5g} {stiff_unit} (same shape)"] if case.mesh_stiffness is not None else []),
        f"  {f'maximum ({kinds[contact[np.argmax(k)]]} contact)':26s}{k.max() * stiff_scale:.5g} {stiff_unit}{static}",
        f"  {f'minimum ({kinds[contact[np.argmin(k)]]} contact)':26s}{k.min() * stiff_scale:.5g} {stiff_unit}{static}",
        f"  {'static transmission error':26s}{micro(cycle.transmission_error.min())} to {micro(cycle.transmission_error.max())}"
        f" (peak to peak {micro(cycle.transmission_error_peak_to_peak)}, loaded, static)",
    ]
    for which, modification in (("pinion", case.pinion_modification), ("gear", case.gear_modification)):
        if modification is not None:
            roll, _, deviation = cycle.deviation_curves()[which]
            lines.append(f"  {which + ' modification':26s}{micro(deviation.min())} to {micro(deviation.max())} over its active profile "
                         f"({np.degrees(roll[0]):.2f} to {np.degrees(roll[-1]):.2f} deg roll)")
    lub = case.lubrication_cycle(cycle)
    on = lub.in_mesh[0]
    lam, f = lub.specific_film[0][on], lub.friction_coefficient[0][on]
    regimes = ", ".join(dict.fromkeys(lub.regime[0][on]))
    lines += [
        "",
        f"lubrication at {case.speed_rpm:g} rpm ({lub.lubricant.name}, friction model {lub.model}):",
        f"  {'minimum film thickness':26s}{micro(lub.film_thickness[0][on].min())} to {micro(lub.film_thickness[0][on].max())}",
        f"  {'lambda (Eq. II.56)':26s}{lam.min():.3g} to {lam.max():.3g}  ({regimes})",
        f"  {'friction coefficient':26s}{f.min():.4f} to {f.max():.4f}",
    ]
    torque_unit, torque_scale = ("lbf in", 1 / (4.4482216152605 * 0.0254)) if inch else ("N m", 1.0)
    kt_unit, kt_scale = ("lbf in/rad", torque_scale) if inch else ("N m/rad", 1.0)
    inertia_unit, inertia_scale = ("lbf in s^2", torque_scale) if inch else ("kg m^2", 1.0)
    shafts = case.shafts_dict()
    lines += [
        "",
        "shafts and inertias (report §II.6):",
        f"  {'input shaft stiffness':26s}{case.input_shaft.stiffness * kt_scale:.5g} {kt_unit}",
        f"  {'output shaft stiffness':26s}{case.output_shaft.stiffness * kt_scale:.5g} {kt_unit}",
        f"  {'pinion body inertia':26s}{shafts['pinion_body']['inertia_kg_m2'] * inertia_scale:.5g} {inertia_unit} ({shafts['pinion_body']['given_by']})",
        f"  {'gear body inertia':26s}{shafts['gear_body']['inertia_kg_m2'] * inertia_scale:.5g} {inertia_unit} ({shafts['gear_body']['given_by']})",
    ]
    from ..study import solutions_at

    system = case.gear_system()
    modal = system.modal()
    solutions = solutions_at(system, case.speed_rpm)
    response = solutions.from_static
    k_modal = system.mesh.mean
    lines += [
        "",
        f"natural frequencies (report §III.2, mesh stiffness {k_modal * stiff_scale:.5g} {stiff_unit}):",
        "  " + ", ".join(f"{f:.2f} Hz" for f in modal.natural_frequencies),
        "  critical speeds: " + ", ".join(f"{n:.1f} rpm" for n in modal.critical_speeds),
        "",
        f"dynamic response at {case.speed_rpm:g} rpm (report §III.1):",
        f"  {'dynamic factor':26s}{response.dynamic_factor:.4f}  (largest dynamic load / static load)" if response.attracting else
        f"  {'dynamic factor':26s}none: no stable motion was found from the static state (its unstable orbit's would be "
        f"{response.dynamic_factor:.4g}; see the motion line)",
        f"  {'tooth separation':26s}{'yes' if response.separated else 'no'}",
        f"  {'motion':26s}{response.motion_summary()}",
        f"  {'solver':26s}{response.method}, {response.iterations} period map(s), residual {response.residual:.1e}"
        + ("" if response.attracting else "  NOT PERIODIC"),
    ]
    for other, how in solutions.others:
        stable = len(solutions.others) + (1 if response.attracting else 0)
        count = "two solutions coexist" if stable == 2 else f"{stable} solutions coexist"
        lines.append(f"  {'another stable solution':26s}{other.dynamic_factor:.4f}  (reached {how}): {count} at this speed; "
                     f"the largest, {solutions.design.dynamic_factor:.4f}, is the design value")
    if case.given_units:
        lines += ["", "values given with their own units, as read (SI):"]
        for location, text, si, unit in case.given_units:
            lines.append(f"  {location:34s}{u.excerpt(text):>22s}  = {si:.6g} {unit}")
    if sweep and case.sweep:
        lines += ["", *_sweep_summary(case)]
    return "\n".join(lines)


def _sweep_summary(case: Case) -> list[str]:
    """The ``[sweep]`` block of the text summary: its peaks, per parameter value if one is swept."""
    spec = case.sweep
    result = case.run_sweep()
    lines = [f"speed sweep (report §III.3), {spec['points']} speeds from {spec['speed_min']:g} to {spec['speed_max']:g} rpm:"]
    runs = result.items() if isinstance(result, dict) else [(None, result)]
    for value, sweep in runs:
        label = "" if value is None else f"{spec['parameter']} = {value:.4g} (SI): "
        def on(peak):
            name = sweep.branch_of(peak)
            return "" if sweep.direction != "both" or name == "both" else f" ({'upper' if name == 'down' else 'lower'} branch, swept {name})"
        peaks = ", ".join(f"{p.kind} peak {p.dynamic_factor:.3f} at {p.speed_rpm:.0f} rpm{on(p)}" for p in sweep.peaks) or "no resonance peak"
        worst = int(np.argmax(sweep.dynamic_factor))
        separated = np.asarray(sweep.separated)
        lines.append(
            f"  {label}largest dynamic factor {sweep.dynamic_factor[worst]:.3f} at {sweep.speed_rpm[worst]:.0f} rpm; {peaks}"
            + (f"; teeth separate at {int(separated.sum())} of {separated.size} speeds" if separated.any() else "")
            + ("" if sweep.complete else "; INCOMPLETE")
        )
        for low, high in sweep.bands:
            lines.append(f"    two stable solutions coexist at {low:.0f}-{high:.0f} rpm (the dynamic factor above is their envelope)")
        for jump in sweep.jumps:
            lines.append(f"    swept {jump.direction}, the response jumps near {jump.speed_rpm:.0f} rpm: dynamic factor "
                         f"{jump.dynamic_factor_before:.3f} -> {jump.dynamic_factor_after:.3f}")
    return lines

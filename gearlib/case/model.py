"""The parsed case, :class:`Case`: the gearlib objects it builds (the gear system, the mesh and lubrication cycles,
the ratings, the sweep) and its results as the JSON object of ``gearlib run --json``.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass, field

import numpy as np

from ..geometry import GearPair
from ..modification import ProfileModification
from ..shafts import Shaft, gear_inertia
from . import DEFAULT_FRICTION_MODEL, DEFAULT_SPEED_RPM, DEFAULT_TRANSMITTED_LOAD, SHAFT_STIFFNESS_DEFAULT


@dataclass(frozen=True)
class Case:
    """A parsed case file.

    Parameters
    ----------
    source : str
        File name or preset name the case came from.
    title : str
        Title of the case.
    unit_system : str
        ``"US"`` or ``"SI"``: the meaning of bare numbers in the file.
    pair : GearPair
        The gear pair, in SI.
    load_key : str
        The ``[operation]`` key the load came from (``"torque"`` or
        ``"transmitted_load"``), for messages.
    given_units : tuple
        ``(location, text, SI value, SI unit)`` of every value the file gave
        with its own unit, so the summary can show how each was read.
    mesh_stiffness : float or None
        ``[mesh] stiffness``: the system's mean mesh stiffness (Eq. II.41),
        every pair in mesh summed whether it touches or not
        (:attr:`gearlib.mesh.MeshCycle.mean_mesh_stiffness`, the mean of the
        dynamics' curve), with or without profile modifications.
        gearlib's computed curve keeps its shape and is multiplied by one
        factor, :attr:`stiffness_scale` ``= mesh_stiffness /``
        :attr:`computed_mean_mesh_stiffness`, for the dynamics, the modal
        analysis, the mesh damping and the study; it holds whatever else
        changes (load, damping, shafts, inertias, backlash, modifications).
        :func:`gearlib.study.vary` says how the study's tooth stiffness scale
        and diametral pitch treat it.  None: the computed curve as it is. [N/m]
    pinion_modification, gear_modification : ProfileModification or None
        ``[pinion.modification]`` and ``[gear.modification]``: each gear's
        profile modification (:mod:`gearlib.modification`); None for a
        perfect involute.
    """

    source: str
    title: str
    unit_system: str
    pair: GearPair
    transmitted_load: float = DEFAULT_TRANSMITTED_LOAD
    stiffness_options: dict = field(default_factory=dict)
    speed_rpm: float = DEFAULT_SPEED_RPM
    lubrication_options: dict = field(default_factory=dict)
    input_shaft: Shaft = field(default_factory=lambda: Shaft(SHAFT_STIFFNESS_DEFAULT))
    output_shaft: Shaft = field(default_factory=lambda: Shaft(SHAFT_STIFFNESS_DEFAULT))
    motor_inertia: float | None = None
    load_inertia: float | None = None
    mesh_damping_ratio: float = 0.10
    shaft_damping_ratio: float = 0.005
    mesh_stiffness: float | None = None
    sweep: dict | None = None
    accuracy: dict = field(default_factory=dict)
    load_key: str = "transmitted_load"
    given_units: tuple = ()
    pinion_modification: ProfileModification | None = None
    gear_modification: ProfileModification | None = None

    def gear_system(self, friction: bool = True):
        """The :class:`gearlib.dynamics.GearSystem` of the case.

        The motor and the load default to three times the adjacent gear's
        inertia (the report's §III.3 ratio, 0.08841 = 3 x 0.02947 lb in s^2);
        the shafts add half their own inertia to each end.  Friction comes
        from ``[lubrication]`` at ``[operation] speed``.  The mesh stiffness is
        gearlib's computed curve, scaled to ``[mesh] stiffness`` when the case
        gives one (:attr:`stiffness_scale`).
        """
        from ..dynamics import GearSystem

        pinion, gear = gear_inertia(self.pair.pinion), gear_inertia(self.pair.gear)
        motor = 3.0 * pinion if self.motor_inertia is None else self.motor_inertia
        load = 3.0 * gear if self.load_inertia is None else self.load_inertia
        lubrication = None
        if friction and self.lubrication_options.get("model", DEFAULT_FRICTION_MODEL) != "none":
            lubrication = {"speed_rpm": self.speed_rpm, **self.lubrication_options}
        return GearSystem.from_pair(
            self.pair,
            self.transmitted_load,
            motor_inertia=motor + self.input_shaft.inertia / 2,
            load_inertia=load + self.output_shaft.inertia / 2,
            pinion_inertia=pinion + self.input_shaft.inertia / 2,
            gear_inertia=gear + self.output_shaft.inertia / 2,
            input_shaft_stiffness=self.input_shaft.stiffness,
            output_shaft_stiffness=self.output_shaft.stiffness,
            lubrication=lubrication,
            mesh_damping_ratio=self.mesh_damping_ratio,
            shaft_damping_ratio=self.shaft_damping_ratio,
            **self.mesh_options,
        )

    @functools.cached_property
    def computed_mean_mesh_stiffness(self) -> float:
        """Mean of gearlib's computed mesh stiffness for the case's gears, load and modifications (Eq. II.41). [N/m]

        :attr:`gearlib.mesh.MeshCycle.mean_mesh_stiffness` of the unscaled
        cycle: every pair in mesh, the mean the dynamics use.
        """
        from ..mesh import mesh_cycle

        return mesh_cycle(self.pair, self.transmitted_load, **self.model_options).mean_mesh_stiffness

    @property
    def model_options(self) -> dict:
        """Options of :func:`gearlib.mesh.mesh_cycle` for the case's own model: ``[stiffness]`` and the modifications."""
        modifications = {"pinion_modification": self.pinion_modification, "gear_modification": self.gear_modification}
        return {**self.stiffness_options, **{k: v for k, v in modifications.items() if v is not None}}

    @property
    def stiffness_scale(self) -> float:
        """Factor on the computed mesh stiffness curve: ``[mesh] stiffness`` over its mean, 1 without one. [-]"""
        if self.mesh_stiffness is None:
            return 1.0
        return self.mesh_stiffness / self.computed_mean_mesh_stiffness

    @property
    def mesh_options(self) -> dict:
        """Options of :func:`gearlib.mesh.mesh_cycle` for the case: ``[stiffness]``, the modifications and the stiffness scale."""
        if self.mesh_stiffness is None:
            return self.model_options
        return {**self.model_options, "stiffness_scale": self.stiffness_scale}

    def mesh_cycle(self):
        """The mesh cycle the case's dynamics uses (:func:`gearlib.mesh.mesh_cycle`), scaled to ``[mesh] stiffness`` if given."""
        from ..mesh import mesh_cycle

        return mesh_cycle(self.pair, self.transmitted_load, **self.mesh_options)

    def lubrication_cycle(self, cycle=None):
        """Film and friction over the mesh cycle (:func:`gearlib.lubrication.lubrication_cycle`)."""
        from ..lubrication import lubrication_cycle

        return lubrication_cycle(cycle or self.mesh_cycle(), self.speed_rpm, **self.lubrication_options)

    def shafts_dict(self) -> dict:
        """Shaft and inertia properties in SI (the JSON ``shafts`` object)."""

        def shaft(s: Shaft) -> dict:
            return {
                "stiffness_N_m_per_rad": s.stiffness,
                "inertia_kg_m2": s.inertia,
                "given_by": "stiffness" if s.length is None else "dimensions",
                **({} if s.length is None else {"outer_diameter_m": s.outer_diameter, "inner_diameter_m": s.inner_diameter, "length_m": s.length}),
            }

        def body(g) -> dict:
            return {"inertia_kg_m2": gear_inertia(g), "given_by": "case" if g.inertia is not None else "pitch-diameter disc"}

        return {"input": shaft(self.input_shaft), "output": shaft(self.output_shaft), "pinion_body": body(self.pair.pinion), "gear_body": body(self.pair.gear)}

    def to_dict(self) -> dict:
        """Case summary in SI; every key carries its unit."""
        from .. import __version__

        from ..study import solutions_at

        cycle = self.mesh_cycle()
        system = self.gear_system()
        solutions = solutions_at(system, self.speed_rpm)
        return {
            "gearlib_version": __version__,
            "case": {"source": self.source, "title": self.title, "units": self.unit_system},
            **self.pair.to_dict(),
            "stiffness": cycle.to_dict(),
            "lubrication": self.lubrication_cycle(cycle).to_dict(),
            "shafts": self.shafts_dict(),
            "modal": {"mesh_stiffness_N_per_m": system.mesh.mean, **system.modal().to_dict()},
            "response": headline_response(solutions),
            "ratings": self.ratings_dict(),
            **({"sweep": self.sweep_dict()} if self.sweep else {}),
        }

    def ratings(self, speed_rpm=None) -> dict:
        """Empirical and standard factors (:func:`gearlib.ratings.pair_ratings`) at the case's speed or given speeds."""
        from ..ratings import pair_ratings

        return pair_ratings(
            self.pair,
            self.speed_rpm if speed_rpm is None else speed_rpm,
            self.transmitted_load,
            pinion_inertia=gear_inertia(self.pair.pinion),
            gear_inertia=gear_inertia(self.pair.gear),
            **self.accuracy,
        )

    def ratings_dict(self) -> dict:
        """The JSON ``ratings`` object at the case's speed; each entry carries the inputs it used."""
        r = self.ratings()

        def plain(value):
            if isinstance(value, dict):
                return {k: plain(v) for k, v in value.items() if k != "result"}
            if isinstance(value, (list, tuple)):
                return [plain(v) for v in value]
            if isinstance(value, np.ndarray) or isinstance(value, np.generic):
                return value.item() if np.ndim(value) == 0 else value.tolist()
            return value

        def entry(key, value_key, name):
            item = plain(r[key])
            return {name: item.pop(value_key), **item}

        return {
            "speed_rpm": self.speed_rpm,
            "agma_ross": entry("agma_ross", "factor", "value"),
            "agma_wellauer": entry("agma_wellauer", "factor", "value"),
            "buckingham_dynamic_load_N": entry("buckingham", "dynamic_load_N", "value"),
            "agma_2001_kv": entry("agma_2001", "kv", "value"),
            "iso_6336_kv": {**entry("iso_6336", "kv", "value"), "regime": r["iso_6336"]["result"].regime,
                            "resonance_speed_rpm": float(r["iso_6336"]["result"].resonance_speed_rpm)},
        }

    def run_sweep(self, progress: bool = False):
        """The ``[sweep]`` of the case: a :class:`gearlib.study.SweepResult`, or a dict of them by parameter value."""
        from ..study import check_speeds, parameter_study, speed_sweep

        spec = self.sweep
        speeds = check_speeds(spec["speed_min"], spec["speed_max"], spec["points"])
        if spec.get("parameter"):
            return parameter_study(self, spec["parameter"], spec["values"], speeds, progress=progress)
        return speed_sweep(self.gear_system(), speeds, progress=progress, label="speed sweep")

    def sweep_dict(self) -> dict:
        """The JSON ``sweep`` object."""
        result = self.run_sweep()
        if isinstance(result, dict):
            return {"parameter": self.sweep["parameter"], "studies": [{"value_SI": value, **sweep.to_dict()} for value, sweep in result.items()]}
        return result.to_dict()


def headline_response(solutions) -> dict:
    """The JSON ``response``: the motion reached from the static state.  Where that is no stable motion (an
    unstable orbit, a motion that does not settle or keeps growing), ``dynamic_factor`` is null and the orbit's
    own is ``unstable_dynamic_factor``: no headline number comes from a solution the gears do not stay on."""
    response = {**solutions.from_static.to_dict(), **solutions.to_dict()}
    if not solutions.from_static.attracting:
        response["unstable_dynamic_factor"] = response["dynamic_factor"]
        response["dynamic_factor"] = None
    return response

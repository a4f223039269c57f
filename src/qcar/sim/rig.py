"""The MuJoCo model of the rig (§4.1, Fig. 4.2), generated from parameters, and named accessors.

The MJCF is text generated here from a :class:`RigConfig`; ``mjcf/quarter_car.xml``
and its siblings are this text written by the ``mjcf_quarter_car`` stage from
``params.yaml``, and a test checks that the committed files equal it, so the
MuJoCo model cannot drift from the state-space model built from the same
numbers.

Modelling choices (each checked against :func:`qcar.science.models.physical_model` by
:func:`linearize`):

* The sprung (body) and unsprung (suspension) masses are children of the world,
  each on a vertical slide joint whose coordinate is the deviation from static
  equilibrium (x_s, x_u of §4.2).  Absolute coordinates keep every spring a
  function of a position difference only.
* Each stage's three parallel springs are three spatial tendons with stiffness
  k/3 between vertically aligned sites, so their length is exactly the
  position difference plus a constant.  Their ``springlength`` carries the
  static preload, so that gravity is on and qpos = 0 is the equilibrium.
* The road plate is a mocap body.  Nothing but the lower springs connects it to
  the masses, and a spring force depends on the plate's position only, so
  setting ``mocap_pos`` gives the model exactly the prescribed x_r (a mocap
  body has no velocity or acceleration, which is why no damper or child body
  may hang on it).  The alternative ``road="servo"`` puts the plate on its own
  slide joint driven by a PD position servo, as the real lower motor makes the
  road.
* Rod friction is the viscous damping c of eq. 4.17 on a fixed tendon
  ``deflection`` = x_s - x_u (the upper motor's rod slides inside its stator,
  so the friction acts on the relative motion).  Coulomb friction
  (``frictionloss``) on the same tendon is available and off by default.
* The upper motor is a force actuator on that tendon (gear 1: positive force
  pushes the body up and the unsprung mass down, as in eq. 4.24), clamped to
  the force limit; the tendon's range is the stroke limit.
* The accelerometer measures proper acceleration (it reads +g at rest); the
  body acceleration of eq. 4.38 is that reading minus g, done in
  :meth:`Rig.body_acceleration` and in :func:`signals_from_sensordata`.

Examples
--------
>>> from qcar.sim import rig
>>> from qcar.science import models
>>> cfg = rig.RigConfig(params=models.QuarterCarParams.tuned())
>>> r = rig.Rig(cfg)
>>> r.set_road(0.01); r.forward()
>>> round(r.body_acceleration(), 9)        # at rest the body does not accelerate yet
0.0
>>> round(r.unsprung_acceleration(), 6)    # k_t x_r / m_u = 100 * 0.01 / 10
0.1
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field, fields
from pathlib import Path
from typing import Any, Iterable, Mapping

import control as ct
import mujoco
import numpy as np

from qcar.science import models, thesis

__all__ = ["RigConfigError", "ServoRoad", "RigConfig", "force_limit", "mjcf", "scene", "model", "RigIndex", "Rig",
           "signals_from_sensordata", "linearize", "relative_mismatch", "write_files"]

STANDARD_GRAVITY_M_S2 = 9.80665  # CGPM 1901 standard gravity (the thesis does not state g)

# Names in the MJCF; code reads the model through these only.
JOINT_SPRUNG = "sprung_slide"
JOINT_UNSPRUNG = "unsprung_slide"
JOINT_ROAD = "road_slide"            # servo road only
BODY_ROAD = "road_plate"
BODY_UNSPRUNG = "unsprung_mass"
BODY_SPRUNG = "sprung_mass"
TENDON_DEFLECTION = "deflection"
ACTUATOR_UPPER = "upper_motor"
ACTUATOR_ROAD = "road_motor"         # servo road only
SENSOR_ROAD = "road_position"
SENSOR_DEFLECTION = "upper_motor_encoder"
SENSOR_ACCELEROMETER = "body_accelerometer"
SENSOR_FORCE = "upper_motor_force"
SENSOR_SPRUNG = "sprung_position"
SENSOR_UNSPRUNG = "unsprung_position"
SENSORS = (SENSOR_ROAD, SENSOR_DEFLECTION, SENSOR_ACCELEROMETER, SENSOR_FORCE, SENSOR_SPRUNG, SENSOR_UNSPRUNG)

# Rest heights of the visual geometry [m] (not in the thesis; chosen to look like Fig. 4.1).
Z_ROAD, Z_UNSPRUNG, Z_SPRUNG = 0.10, 0.42, 0.76
HALF_ROAD, HALF_UNSPRUNG, HALF_SPRUNG = 0.012, 0.03, 0.04
SPRING_RADIUS = 0.085
ROD_RADIUS = 0.15


class RigConfigError(ValueError):
    """A rig configuration field is missing or out of range (the message names it)."""


@dataclass(frozen=True)
class ServoRoad:
    """The lower motor as a PD position servo on a road plate of its own.

    The gains are this replication's choice (the thesis gives none); the default
    makes a ~450 rad/s, ζ ≈ 0.7 servo, well above the 85 rad/s test band.

    Parameters
    ----------
    plate_mass_kg : float
        Mass of the road plate on its slide joint [kg].
    kp_N_m : float
        Position gain of the servo [N/m].
    kv_N_s_m : float
        Velocity gain of the servo [N s/m].
    force_limit_N : float
        Clamp on the road motor force (``forcerange``) [N].

    Raises
    ------
    RigConfigError
        If a field is not a finite number > 0.
    """

    plate_mass_kg: float = 2.0
    kp_N_m: float = 4.0e5
    kv_N_s_m: float = 1250.0
    force_limit_N: float = 1860.0

    def __post_init__(self) -> None:
        for f in fields(self):
            v = getattr(self, f.name)
            if not isinstance(v, (int, float)) or not math.isfinite(v) or v <= 0:
                raise RigConfigError(f"ServoRoad.{f.name} must be a finite number > 0, got {v!r}")


@dataclass(frozen=True)
class RigConfig:
    """Everything the MJCF is generated from.

    Parameters
    ----------
    params : QuarterCarParams
        Masses [kg], stiffnesses [N/m], damping [N s/m].
    force_limit_N : float
        Upper motor force clamp (``ctrlrange``) [N].
    stroke_m : float
        Half-range of the upper motor's travel, x_s - x_u in [-stroke, stroke] [m].
    timestep_s : float
        Physics time step [s]; the experiment sample period must be a multiple.
    integrator : str
        MuJoCo integrator (``RK4`` keeps a zero-order-hold input exact to O(h⁵)).
    gravity_m_s2 : float
        Magnitude of gravity [m/s²].
    frictionloss_N : float
        Coulomb friction on the upper motor rod [N]; 0 disables it.
    road : str
        ``"mocap"`` (exact prescribed x_r) or ``"servo"`` (position servo).
    servo : ServoRoad
        Servo data, used when ``road == "servo"``.

    Raises
    ------
    RigConfigError
        If ``params`` is not a :class:`~qcar.science.models.QuarterCarParams`
        with k_s, k_t > 0, a length, time or force is not finite and > 0
        (gravity and friction: >= 0), or ``integrator`` or ``road`` is unknown.
    """

    params: models.QuarterCarParams
    force_limit_N: float = 137.0
    stroke_m: float = 0.05
    timestep_s: float = 1.0e-3
    integrator: str = "RK4"
    gravity_m_s2: float = STANDARD_GRAVITY_M_S2
    frictionloss_N: float = 0.0
    road: str = "mocap"
    servo: ServoRoad = field(default_factory=ServoRoad)

    def __post_init__(self) -> None:
        if not isinstance(self.params, models.QuarterCarParams):
            raise RigConfigError(f"RigConfig.params must be a QuarterCarParams, got {type(self.params).__name__}")
        for name in ("force_limit_N", "stroke_m", "timestep_s"):
            v = getattr(self, name)
            if not isinstance(v, (int, float)) or not math.isfinite(v) or v <= 0:
                raise RigConfigError(f"RigConfig.{name} must be a finite number > 0, got {v!r}")
        for name in ("gravity_m_s2", "frictionloss_N"):
            v = getattr(self, name)
            if not isinstance(v, (int, float)) or not math.isfinite(v) or v < 0:
                raise RigConfigError(f"RigConfig.{name} must be a finite number >= 0, got {v!r}")
        if self.integrator not in ("Euler", "RK4", "implicit", "implicitfast"):
            raise RigConfigError(f"RigConfig.integrator must be Euler, RK4, implicit or implicitfast, got {self.integrator!r}")
        if self.road not in ("mocap", "servo"):
            raise RigConfigError(f"RigConfig.road must be 'mocap' or 'servo', got {self.road!r}")
        if self.params.k_s <= 0 or self.params.k_t <= 0:
            raise RigConfigError("RigConfig.params: k_s and k_t must be > 0 for a statically supported rig")

    @classmethod
    def from_params(cls, section: dict[str, Any], params: models.QuarterCarParams | None = None) -> "RigConfig":
        """Build from the ``rig`` section of ``params.yaml``.

        ``section['parameters']`` names the parameter set: ``tuned_section_4_3_2``
        (§4.3.2, from the transcription) unless ``params`` is given.

        Parameters
        ----------
        section : dict of str to Any
            The ``rig`` section: ``parameters``, ``force_limit`` (``"continuous"``
            or ``"peak"``, see :func:`force_limit`), ``stroke_m`` [m],
            ``timestep_s`` [s], ``integrator``, ``frictionloss_N`` [N],
            ``servo_road`` (the fields of :class:`ServoRoad`) and optionally
            ``gravity_m_s2`` [m/s²] (standard gravity if absent).
        params : QuarterCarParams, optional
            Parameter set to use instead of the one ``section['parameters']``
            names (then that name is not checked).

        Returns
        -------
        RigConfig
            The configuration, with the mocap road.

        Raises
        ------
        RigConfigError
            If a field is missing, ``parameters`` names an unknown set,
            ``servo_road`` has unknown fields, or a value is out of range.
        """
        required = ("parameters", "force_limit", "stroke_m", "timestep_s", "integrator", "frictionloss_N", "servo_road")
        for key in required:
            if key not in section:
                raise RigConfigError(f"params.yaml rig: missing field {key!r} (expected {list(required)})")
        if params is None:
            if section["parameters"] != "tuned_section_4_3_2":
                raise RigConfigError(f"params.yaml rig.parameters: expected 'tuned_section_4_3_2', got {section['parameters']!r}")
            params = models.QuarterCarParams.tuned()
        servo = section["servo_road"]
        try:
            servo_cfg = ServoRoad(**servo)
        except TypeError as exc:
            raise RigConfigError(f"params.yaml rig.servo_road: {exc}") from None
        return cls(
            params=params,
            force_limit_N=force_limit(section["force_limit"]),
            stroke_m=float(section["stroke_m"]),
            timestep_s=float(section["timestep_s"]),
            integrator=str(section["integrator"]),
            frictionloss_N=float(section["frictionloss_N"]),
            gravity_m_s2=float(section.get("gravity_m_s2", STANDARD_GRAVITY_M_S2)),
            servo=servo_cfg,
        )

    def with_road(self, road: str) -> "RigConfig":
        """The same configuration with another road variant.

        Parameters
        ----------
        road : str
            ``"mocap"`` or ``"servo"``.

        Returns
        -------
        RigConfig
            A copy with ``road`` replaced (validated again).
        """
        values = {f.name: getattr(self, f.name) for f in fields(self)}
        values["road"] = road
        return RigConfig(**values)

    def describe(self) -> dict[str, Any]:
        """The configuration as plain nested dictionaries (for JSON results).

        Returns
        -------
        dict of str to Any
            Every field by name; ``params`` and ``servo`` as dictionaries of their fields.
        """
        d = asdict(self)
        d["params"] = asdict(self.params)
        return d


def force_limit(choice: str) -> float:
    """Upper motor force limit [N] from the XTB38 data of §4.1.1.

    ``"continuous"`` is the lower end of the continuous-force range (137 N):
    the thesis does not say which XTB38 length it used, the road tests run for
    tens of seconds (continuous duty, not a peak), and the smallest figure of
    the range is the one every variant can sustain.  ``"peak"`` is the lower end
    of the peak-force range (744 N), for short transients.

    Parameters
    ----------
    choice : str
        ``"continuous"`` or ``"peak"``.

    Returns
    -------
    float
        The force limit [N], read from the transcription.

    Raises
    ------
    RigConfigError
        If ``choice`` is neither.
    """
    if choice == "continuous":
        return float(min(thesis.value("actuator_xtb38.continuous_force_N")))
    if choice == "peak":
        return float(min(thesis.value("actuator_xtb38.peak_force_N")))
    raise RigConfigError(f"params.yaml rig.force_limit: expected 'continuous' or 'peak', got {choice!r}")


# --------------------------------------------------------------------------
# MJCF text


def _f(x: float) -> str:
    """Shortest round-trip representation, so the MJCF carries the exact double."""
    return repr(float(x))


def _ring(radius: float, angles_deg: Iterable[float]) -> list[tuple[float, float]]:
    return [(round(radius * math.cos(math.radians(a)), 6), round(radius * math.sin(math.radians(a)), 6))
            for a in angles_deg]


SPRING_ANGLES = (90.0, 210.0, 330.0)
ROD_ANGLES = (30.0, 150.0, 270.0)


def mjcf(cfg: RigConfig) -> str:
    """The rig as an MJCF document (2-space indentation, default classes).

    Parameters
    ----------
    cfg : RigConfig
        What the model is generated from.

    Returns
    -------
    str
        The MJCF text, ending in a newline.
    """
    p, g = cfg.params, cfg.gravity_m_s2
    servo = cfg.road == "servo"
    springs = _ring(SPRING_RADIUS, SPRING_ANGLES)
    rods = _ring(ROD_RADIUS, ROD_ANGLES)
    # Rest lengths of the spring tendons between facing plate surfaces.
    len_upper = (Z_SPRUNG - HALF_SPRUNG) - (Z_UNSPRUNG + HALF_UNSPRUNG)
    len_lower = (Z_UNSPRUNG - HALF_UNSPRUNG) - (Z_ROAD + HALF_ROAD)
    # Preload: at qpos = 0 the upper springs carry m_s g, the lower ones (m_s + m_u) g.
    sl_upper = len_upper + p.m_s * g / p.k_s
    sl_lower = len_lower + (p.m_s + p.m_u) * g / p.k_t
    rod_len = Z_SPRUNG + 0.12
    lines: list[str] = []
    add = lines.append
    add('<mujoco model="quarter_car_rig">')
    add("  <!-- Generated by qcar.sim.rig.mjcf from params.yaml (stage mjcf_quarter_car); do not edit. -->")
    add(f"  <!-- m_s={_f(p.m_s)} kg, m_u={_f(p.m_u)} kg, k_s={_f(p.k_s)} N/m, k_t={_f(p.k_t)} N/m, "
        f"c={_f(p.c)} N s/m, road={cfg.road} -->")
    add('  <compiler angle="degree" autolimits="true"/>')
    # No geom collides (the rig's only contacts are its stroke stops, modelled as tendon limits), so
    # collision detection is switched off: 13 % faster steps.
    add(f'  <option timestep="{_f(cfg.timestep_s)}" integrator="{cfg.integrator}" gravity="0 0 {_f(-g)}">')
    add('    <flag contact="disable"/>')
    add("  </option>")
    add("")
    add("  <default>")
    add('    <default class="rig">')
    add('      <geom contype="0" conaffinity="0" group="2"/>')
    add('      <site group="3" size="0.006"/>')
    add('      <default class="frame">')
    add('        <geom type="cylinder" size="0.008" rgba="0.75 0.75 0.78 1"/>')
    add("      </default>")
    add('      <default class="plate">')
    add('        <geom type="box" rgba="0.25 0.35 0.55 1"/>')
    add("      </default>")
    add('      <default class="motor">')
    add('        <geom type="cylinder" rgba="0.12 0.12 0.12 1"/>')
    add("      </default>")
    add('      <default class="spring">')
    add('        <tendon width="0.006" rgba="0.85 0.65 0.15 1"/>')
    add("      </default>")
    add("    </default>")
    add("  </default>")
    add("")
    add("  <worldbody>")
    add('    <body name="frame" childclass="rig">')
    add('      <geom name="base" type="box" size="0.22 0.22 0.01" pos="0 0 0.01" rgba="0.3 0.3 0.3 1"/>')
    for i, (x, y) in enumerate(rods):
        add(f'      <geom name="guide_rod_{i}" class="frame" fromto="{x} {y} 0.02 {x} {y} {_f(rod_len)}"/>')
    add('      <geom name="lower_motor_stator" class="motor" size="0.03 0.025" pos="0 0 0.045"/>')
    add("    </body>")
    road_attr = 'mocap="true" ' if not servo else ""
    add(f'    <body name="{BODY_ROAD}" {road_attr}pos="0 0 {_f(Z_ROAD)}" childclass="rig">')
    if servo:
        m = cfg.servo.plate_mass_kg
        add(f'      <joint name="{JOINT_ROAD}" type="slide" axis="0 0 1" range="-0.05 0.05"/>')
        add(f'      <inertial pos="0 0 0" mass="{_f(m)}" diaginertia="0.01 0.01 0.02"/>')
    add(f'      <geom name="road_plate" class="plate" size="0.19 0.19 {_f(HALF_ROAD)}" rgba="0.35 0.35 0.38 1"/>')
    add(f'      <geom name="lower_motor_rod" class="frame" fromto="0 0 {-0.045} 0 0 0" size="0.012"/>')
    add('      <site name="road_site" pos="0 0 0"/>')
    for i, (x, y) in enumerate(springs):
        add(f'      <site name="road_spring_{i}" pos="{x} {y} {_f(HALF_ROAD)}"/>')
    add("    </body>")
    for body, joint, z, half, mass, label in (
        (BODY_UNSPRUNG, JOINT_UNSPRUNG, Z_UNSPRUNG, HALF_UNSPRUNG, p.m_u, "unsprung"),
        (BODY_SPRUNG, JOINT_SPRUNG, Z_SPRUNG, HALF_SPRUNG, p.m_s, "sprung"),
    ):
        a, h = 0.17, half
        ixx = mass * (a * a + h * h) / 3.0  # solid box of half-sizes a, a, h (inertia is inert on a slide joint)
        izz = mass * (2 * a * a) / 3.0
        add(f'    <body name="{body}" pos="0 0 {_f(z)}" childclass="rig">')
        add(f'      <joint name="{joint}" type="slide" axis="0 0 1"/>')
        add(f'      <inertial pos="0 0 0" mass="{_f(mass)}" diaginertia="{ixx:.6g} {ixx:.6g} {izz:.6g}"/>')
        add(f'      <geom name="{label}_plate" class="plate" size="{a} {a} {_f(half)}"/>')
        for i, (x, y) in enumerate(rods):
            add(f'      <geom name="{label}_bushing_{i}" class="motor" size="0.016 {_f(half + 0.004)}" pos="{x} {y} 0"/>')
        if label == "sprung":
            add(f'      <geom name="upper_motor_stator" class="motor" size="0.026 0.06" pos="0 0 {_f(-half - 0.06)}"/>')
            add(f'      <site name="accelerometer_site" pos="0 0 {_f(half)}"/>')
            for i, (x, y) in enumerate(springs):
                add(f'      <site name="upper_spring_top_{i}" pos="{x} {y} {_f(-half)}"/>')
        else:
            add(f'      <geom name="upper_motor_rod" class="frame" fromto="0 0 {_f(half)} 0 0 {_f(half + 0.17)}" size="0.01"/>')
            for i, (x, y) in enumerate(springs):
                add(f'      <site name="upper_spring_bottom_{i}" pos="{x} {y} {_f(half)}"/>')
                add(f'      <site name="road_spring_top_{i}" pos="{x} {y} {_f(-half)}"/>')
        add("    </body>")
    add("  </worldbody>")
    add("")
    add("  <tendon>")
    add(f'    <fixed name="{TENDON_DEFLECTION}" range="{_f(-cfg.stroke_m)} {_f(cfg.stroke_m)}" '
        f'damping="{_f(p.c)}" frictionloss="{_f(cfg.frictionloss_N)}">')
    add(f'      <joint joint="{JOINT_SPRUNG}" coef="1"/>')
    add(f'      <joint joint="{JOINT_UNSPRUNG}" coef="-1"/>')
    add("    </fixed>")
    for i in range(3):
        add(f'    <spatial name="upper_spring_{i}" class="spring" stiffness="{_f(p.k_s / 3)}" springlength="{_f(sl_upper)}">')
        add(f'      <site site="upper_spring_bottom_{i}"/>')
        add(f'      <site site="upper_spring_top_{i}"/>')
        add("    </spatial>")
    for i in range(3):
        add(f'    <spatial name="road_spring_{i}" class="spring" stiffness="{_f(p.k_t / 3)}" springlength="{_f(sl_lower)}">')
        add(f'      <site site="road_spring_{i}"/>')
        add(f'      <site site="road_spring_top_{i}"/>')
        add("    </spatial>")
    add("  </tendon>")
    add("")
    add("  <actuator>")
    add(f'    <motor name="{ACTUATOR_UPPER}" tendon="{TENDON_DEFLECTION}" gear="1" '
        f'ctrlrange="{_f(-cfg.force_limit_N)} {_f(cfg.force_limit_N)}"/>')
    if servo:
        s = cfg.servo
        # Bias term = static load of the plate, so x_r = command at rest (an integrator in the real drive).
        load = (s.plate_mass_kg + p.m_s + p.m_u) * g
        add(f'    <general name="{ACTUATOR_ROAD}" joint="{JOINT_ROAD}" gainprm="{_f(s.kp_N_m)}" '
            f'biasprm="{_f(load)} {_f(-s.kp_N_m)} {_f(-s.kv_N_s_m)}" biastype="affine" '
            f'ctrlrange="-0.05 0.05" forcerange="{_f(-s.force_limit_N)} {_f(s.force_limit_N)}"/>')
    add("  </actuator>")
    add("")
    add("  <sensor>")
    add(f'    <framepos name="{SENSOR_ROAD}" objtype="site" objname="road_site"/>')
    add(f'    <tendonpos name="{SENSOR_DEFLECTION}" tendon="{TENDON_DEFLECTION}"/>')
    add(f'    <accelerometer name="{SENSOR_ACCELEROMETER}" site="accelerometer_site"/>')
    add(f'    <actuatorfrc name="{SENSOR_FORCE}" actuator="{ACTUATOR_UPPER}"/>')
    add(f'    <jointpos name="{SENSOR_SPRUNG}" joint="{JOINT_SPRUNG}"/>')
    add(f'    <jointpos name="{SENSOR_UNSPRUNG}" joint="{JOINT_UNSPRUNG}"/>')
    add("  </sensor>")
    add("</mujoco>")
    return "\n".join(lines) + "\n"


def scene(model_file: str) -> str:
    """A ``scene.xml`` that includes the rig with floor, light and camera (menagerie layout).

    Parameters
    ----------
    model_file : str
        File name of the rig MJCF, as written into ``<include file=...>``
        (relative to the scene file).

    Returns
    -------
    str
        The scene MJCF text, ending in a newline.
    """
    return "\n".join([
        '<mujoco model="quarter_car_scene">',
        "  <!-- Generated by qcar.sim.rig.scene (stage mjcf_quarter_car); do not edit. -->",
        f'  <include file="{model_file}"/>',
        '  <statistic center="0 0 0.45" extent="1.0"/>',
        "  <visual>",
        '    <headlight diffuse="0.6 0.6 0.6" ambient="0.3 0.3 0.3" specular="0 0 0"/>',
        '    <global azimuth="140" elevation="-15" offwidth="960" offheight="960"/>',
        "  </visual>",
        "  <asset>",
        '    <texture type="skybox" builtin="gradient" rgb1="0.85 0.9 0.95" rgb2="1 1 1" width="256" height="256"/>',
        '    <texture type="2d" name="floor" builtin="checker" mark="edge" rgb1="0.82 0.82 0.82" rgb2="0.9 0.9 0.9" '
        'markrgb="0.7 0.7 0.7" width="300" height="300"/>',
        '    <material name="floor" texture="floor" texuniform="true" texrepeat="4 4" reflectance="0.05"/>',
        "  </asset>",
        "  <worldbody>",
        '    <light pos="0.6 -0.6 2.0" dir="-0.3 0.3 -1" directional="true"/>',
        '    <geom name="floor" type="plane" size="0 0 0.05" material="floor" contype="0" conaffinity="0"/>',
        '    <camera name="front" pos="1.05 -1.25 0.75" xyaxes="0.766 0.643 0 -0.14 0.166 0.976"/>',
        "  </worldbody>",
        "</mujoco>",
        "",
    ])


def model(cfg: RigConfig) -> mujoco.MjModel:
    """Compile the rig (without scene) from a configuration.

    Parameters
    ----------
    cfg : RigConfig
        What the model is generated from.

    Returns
    -------
    mujoco.MjModel
        The compiled :func:`mjcf` text.
    """
    return mujoco.MjModel.from_xml_string(mjcf(cfg))


# --------------------------------------------------------------------------
# Named access


@dataclass(frozen=True)
class RigIndex:
    """Where the rig's quantities sit in MuJoCo's arrays: the public index of a compiled :class:`Rig`.

    Code outside :class:`Rig` that indexes ``MjData`` directly (the runner's
    tight loop, ``mujoco.rollout`` control vectors) reads the addresses from
    here, never from the element names.

    Attributes
    ----------
    qpos_sprung, qpos_unsprung : int
        ``qpos`` addresses of x_s and x_u (joints :data:`JOINT_SPRUNG`, :data:`JOINT_UNSPRUNG`).
    dof_sprung, dof_unsprung : int
        ``qvel``/``qacc`` addresses of v_s and v_u.
    actuator_upper : int
        ``ctrl`` index of the upper motor force (:data:`ACTUATOR_UPPER`).
    actuator_road : int or None
        ``ctrl`` index of the road servo command (:data:`ACTUATOR_ROAD`); servo road only.
    qpos_road : int or None
        ``qpos`` address of the road plate (:data:`JOINT_ROAD`); servo road only.
    mocap_road : int or None
        ``mocap_pos`` row of the road plate (:data:`BODY_ROAD`); mocap road only.
    sensors : mapping of str to slice
        ``sensordata`` slice of each sensor, by sensor name (``SENSOR_*``).
    """

    qpos_sprung: int
    qpos_unsprung: int
    dof_sprung: int
    dof_unsprung: int
    actuator_upper: int
    actuator_road: int | None
    qpos_road: int | None
    mocap_road: int | None
    sensors: Mapping[str, slice]

    @classmethod
    def of(cls, m: mujoco.MjModel, road: str) -> "RigIndex":
        """The index of a compiled rig model.

        Parameters
        ----------
        m : mujoco.MjModel
            A model generated by :func:`mjcf`.
        road : str
            ``"mocap"`` or ``"servo"``, the road variant of ``m``.

        Returns
        -------
        RigIndex
            The addresses, looked up by element name.
        """
        servo = road == "servo"
        return cls(
            qpos_sprung=int(m.jnt_qposadr[m.joint(JOINT_SPRUNG).id]),
            qpos_unsprung=int(m.jnt_qposadr[m.joint(JOINT_UNSPRUNG).id]),
            dof_sprung=int(m.jnt_dofadr[m.joint(JOINT_SPRUNG).id]),
            dof_unsprung=int(m.jnt_dofadr[m.joint(JOINT_UNSPRUNG).id]),
            actuator_upper=int(m.actuator(ACTUATOR_UPPER).id),
            actuator_road=int(m.actuator(ACTUATOR_ROAD).id) if servo else None,
            qpos_road=int(m.jnt_qposadr[m.joint(JOINT_ROAD).id]) if servo else None,
            mocap_road=None if servo else int(m.body_mocapid[m.body(BODY_ROAD).id]),
            sensors={name: slice(int(m.sensor(name).adr[0]), int(m.sensor(name).adr[0] + m.sensor(name).dim[0]))
                     for name in SENSORS})


class Rig:
    """A compiled rig with its data and named accessors (dm_control style).

    Positions are deviations from static equilibrium [m]; the road setter and
    reader work in the same coordinates.

    Parameters
    ----------
    cfg : RigConfig
        What the model is generated from.
    mj_model : mujoco.MjModel, optional
        An already compiled ``model(cfg)`` (compiled here if omitted).

    Attributes
    ----------
    cfg : RigConfig
        The configuration.
    model : mujoco.MjModel
        The compiled model.
    data : mujoco.MjData
        Its data.
    index : RigIndex
        Addresses of the joints, actuators and sensors in MuJoCo's arrays.
    servo : bool
        True for the servo road, False for the mocap road.
    sensor_slices : mapping of str to slice
        ``index.sensors``: the ``sensordata`` slice of each sensor.
    """

    def __init__(self, cfg: RigConfig, mj_model: mujoco.MjModel | None = None) -> None:
        self.cfg = cfg
        self.model = mj_model if mj_model is not None else model(cfg)
        self.data = mujoco.MjData(self.model)
        self.servo = cfg.road == "servo"
        self.index = RigIndex.of(self.model, cfg.road)
        self.sensor_slices = self.index.sensors
        ix = self.index
        self._qs, self._qu, self._vs, self._vu = ix.qpos_sprung, ix.qpos_unsprung, ix.dof_sprung, ix.dof_unsprung

    # inputs
    def set_road(self, x_r_m: float) -> None:
        """Prescribe the road displacement x_r [m] (mocap) or command it (servo).

        Parameters
        ----------
        x_r_m : float
            Road displacement from equilibrium [m]: the plate position (mocap)
            or the servo's position command (servo).
        """
        if self.servo:
            self.data.ctrl[self.index.actuator_road] = x_r_m
        else:
            self.data.mocap_pos[self.index.mocap_road, 2] = Z_ROAD + x_r_m

    def set_force(self, force_N: float) -> None:
        """Command the upper motor force [N] (clamped to the force limit by MuJoCo).

        Parameters
        ----------
        force_N : float
            Force command [N]; positive pushes the body up and the unsprung mass down.
        """
        self.data.ctrl[self.index.actuator_upper] = force_N

    # state
    def road_displacement(self) -> float:
        """The road plate's displacement x_r [m] (the servo plate's joint position, or the mocap position).

        Returns
        -------
        float
            x_r [m], deviation from the rest height.
        """
        if self.servo:
            return float(self.data.qpos[self.index.qpos_road])
        return float(self.data.mocap_pos[self.index.mocap_road, 2] - Z_ROAD)

    def body_displacement(self) -> float:
        """The sprung mass displacement x_s [m] from the current state.

        Returns
        -------
        float
            x_s [m], deviation from static equilibrium.
        """
        return float(self.data.qpos[self._qs])

    def unsprung_displacement(self) -> float:
        """The unsprung mass displacement x_u [m] from the current state.

        Returns
        -------
        float
            x_u [m], deviation from static equilibrium.
        """
        return float(self.data.qpos[self._qu])

    def deflection(self) -> float:
        """x_s - x_u from the current state (no forward pass needed).

        Returns
        -------
        float
            Suspension deflection [m].
        """
        return float(self.data.qpos[self._qs] - self.data.qpos[self._qu])

    def state(self) -> np.ndarray:
        """[x_s, x_u, v_s, v_u] in the order of :data:`qcar.science.models.STATES`.

        Returns
        -------
        numpy.ndarray
            Shape (4,): positions [m] and velocities [m/s] (a copy).
        """
        d = self.data
        return np.array([d.qpos[self._qs], d.qpos[self._qu], d.qvel[self._vs], d.qvel[self._vu]])

    def set_state(self, x: np.ndarray) -> None:
        """Set the state [x_s, x_u, v_s, v_u] (sensors are stale until :meth:`forward`).

        Parameters
        ----------
        x : numpy.ndarray
            Four values: x_s, x_u [m], v_s, v_u [m/s], as returned by :meth:`state`.
        """
        d = self.data
        d.qpos[self._qs], d.qpos[self._qu], d.qvel[self._vs], d.qvel[self._vu] = (float(v) for v in x)

    def forward(self) -> None:
        """Run ``mujoco.mj_forward``: accelerations and sensors for the current state and inputs."""
        mujoco.mj_forward(self.model, self.data)

    # sensors (valid after forward or step)
    def sensor(self, name: str) -> np.ndarray:
        """The reading of one sensor (valid after :meth:`forward` or a step).

        Parameters
        ----------
        name : str
            A sensor name, one of :data:`SENSORS`.

        Returns
        -------
        numpy.ndarray
            A view of its ``sensordata`` slice (SI units of the sensor: m, m/s², N).
        """
        return self.data.sensordata[self.sensor_slices[name]]

    def body_acceleration(self) -> float:
        """Accelerometer z minus g: the body acceleration of eq. 4.38 [m/s²].

        Returns
        -------
        float
            Body acceleration [m/s²] (valid after :meth:`forward` or a step).
        """
        return float(self.sensor(SENSOR_ACCELEROMETER)[2] - self.cfg.gravity_m_s2)

    def unsprung_acceleration(self) -> float:
        """The unsprung mass acceleration from ``qacc`` (valid after :meth:`forward` or a step).

        Returns
        -------
        float
            Unsprung mass acceleration [m/s²].
        """
        return float(self.data.qacc[self._vu])

    def applied_force(self) -> float:
        """The upper motor force actually applied, after the force clamp (valid after :meth:`forward` or a step).

        Returns
        -------
        float
            Actuator force [N].
        """
        return float(self.sensor(SENSOR_FORCE)[0])


def signals_from_sensordata(r: Rig, sensordata: np.ndarray) -> dict[str, np.ndarray]:
    """Named signals from an array of sensor rows (..., nsensordata), gravity removed.

    Parameters
    ----------
    r : Rig
        The rig the rows come from (for the sensor slices and g).
    sensordata : numpy.ndarray
        Sensor rows, shape (..., nsensordata), e.g. from ``mujoco.rollout``.

    Returns
    -------
    dict of str to numpy.ndarray or float
        Road displacement [m], deflection [m], body acceleration [m/s²],
        force [N], body and unsprung displacement [m], keyed by the signal
        names of :mod:`qcar.science.models`; shape (...) each, or floats when
        ``sensordata`` is a single row of shape (1, nsensordata).
    """
    s = r.sensor_slices
    out = {
        # The road site sits at Z_ROAD at rest on either road variant.
        models.ROAD: sensordata[..., s[SENSOR_ROAD]][..., 2] - Z_ROAD,
        models.DEFLECTION: sensordata[..., s[SENSOR_DEFLECTION]][..., 0],
        models.ACCELERATION: sensordata[..., s[SENSOR_ACCELEROMETER]][..., 2] - r.cfg.gravity_m_s2,
        models.FORCE: sensordata[..., s[SENSOR_FORCE]][..., 0],
        models.BODY_DISPLACEMENT: sensordata[..., s[SENSOR_SPRUNG]][..., 0],
        models.UNSPRUNG_DISPLACEMENT: sensordata[..., s[SENSOR_UNSPRUNG]][..., 0],
    }
    if sensordata.ndim == 2 and sensordata.shape[0] == 1:
        return {k: float(v[0]) for k, v in out.items()}  # type: ignore[misc]
    return out


# --------------------------------------------------------------------------
# Independent check: linearization


def linearize(cfg: RigConfig, step: float = 1.0e-5) -> ct.StateSpace:
    """Continuous-time (A, B, C, D) of the MJCF by central differences of ``mj_forward``.

    States [x_s, x_u, v_s, v_u], inputs [x_r, F], outputs [body acceleration,
    suspension deflection], read from the accelerometer (minus g) and the
    encoder: the same layout as :func:`qcar.science.models.physical_model`.  The model
    is linear about equilibrium, so central differences are exact up to
    round-off (≈ 1e-16 · |f| / step).

    Parameters
    ----------
    cfg : RigConfig
        A configuration with the mocap road.
    step : float
        Central-difference step, in the units of each state [m, m/s] and input [m, N].

    Returns
    -------
    control.StateSpace
        The linearized model, named ``mjcf_linearized``, with the signal names
        of :func:`qcar.science.models.physical_model`.

    Raises
    ------
    RigConfigError
        If ``cfg.road`` is not ``"mocap"``.
    """
    if cfg.road != "mocap":
        raise RigConfigError("linearize: needs road='mocap' (a servo road adds states of its own)")
    r = Rig(cfg)

    def evaluate(x: np.ndarray, u: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        mujoco.mj_resetData(r.model, r.data)
        r.set_state(x)
        r.set_road(u[0])
        r.set_force(u[1])
        r.forward()
        d = r.data
        ix = r.index
        xdot = np.array([d.qvel[ix.dof_sprung], d.qvel[ix.dof_unsprung], d.qacc[ix.dof_sprung], d.qacc[ix.dof_unsprung]])
        y = np.array([r.body_acceleration(), float(r.sensor(SENSOR_DEFLECTION)[0])])
        return xdot, y

    x0, u0 = np.zeros(4), np.zeros(2)
    cols_x = [[], []]
    for vec, n, target in ((x0, 4, 0), (u0, 2, 1)):
        for i in range(n):
            e = np.zeros(n)
            e[i] = step
            args_p = (x0 + e, u0) if target == 0 else (x0, u0 + e)
            args_m = (x0 - e, u0) if target == 0 else (x0, u0 - e)
            fp, hp = evaluate(*args_p)
            fm, hm = evaluate(*args_m)
            cols_x[target].append((np.concatenate([fp, hp]) - np.concatenate([fm, hm])) / (2 * step))
    J_x = np.array(cols_x[0]).T
    J_u = np.array(cols_x[1]).T
    A, C = J_x[:4], J_x[4:]
    B, D = J_u[:4], J_u[4:]
    return ct.ss(A, B, C, D, inputs=[models.ROAD, models.FORCE], outputs=[models.ACCELERATION, models.DEFLECTION],
                 states=list(models.STATES), name="mjcf_linearized")


def relative_mismatch(a: np.ndarray, b: np.ndarray) -> float:
    """max |a - b| / max |b| (max |a - b| itself when b is all zero; 0 when b is empty).

    Parameters
    ----------
    a : numpy.ndarray
        Values to compare (same shape as ``b``, or broadcastable to it).
    b : numpy.ndarray
        Reference values.

    Returns
    -------
    float
        The relative mismatch (dimensionless), or the absolute one when ``b`` is zero.
    """
    scale = float(np.max(np.abs(b))) if b.size else 0.0
    diff = float(np.max(np.abs(a - b))) if b.size else 0.0
    return diff / scale if scale > 0 else diff


def write_files(cfg: RigConfig, folder: Path) -> dict[str, Path]:
    """Write the mocap and servo models and their scenes into ``folder``.

    Parameters
    ----------
    cfg : RigConfig
        What the models are generated from (its ``road`` is replaced by each variant).
    folder : pathlib.Path
        Output folder, created if missing.

    Returns
    -------
    dict of str to pathlib.Path
        Path of each written file (``quarter_car.xml``,
        ``quarter_car_servo_road.xml``, ``scene.xml``, ``scene_servo_road.xml``), by file name.
    """
    folder.mkdir(parents=True, exist_ok=True)
    files = {
        "quarter_car.xml": mjcf(cfg.with_road("mocap")),
        "quarter_car_servo_road.xml": mjcf(cfg.with_road("servo")),
        "scene.xml": scene("quarter_car.xml"),
        "scene_servo_road.xml": scene("quarter_car_servo_road.xml"),
    }
    out = {}
    for name, text in files.items():
        path = folder / name
        path.write_text(text, encoding="utf-8")
        out[name] = path
    return out

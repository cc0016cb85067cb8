"""MjSpec generator: baggage tractors towing passive-yaw carts, one vehicle or a fleet scene.

Composition, dm_control style: every vehicle is its own `mujoco.MjSpec` (`vehicle_model`), with its own
default classes filled from its own VehicleSpec and its names without a namespace ("tractor",
"cart0/drawbar", "axle1", "drive"). The scene (`fleet_spec`) holds what is shared and attaches vehicle i
under the namespace "v{i}/", which MuJoCo puts in front of every name and default class of the vehicle:

    scene                         defaults ground, goal; texture grid, material apron
    ├─ ground, light sun, camera overview
    ├─ frame ← vehicle_model(specs[0]) attached with prefix "v0/": bodies v0/..., classes v0/wheel, ...
    ├─ site v0/goal, v0/goal_heading (goal markers, optional)
    ├─ frame ← vehicle_model(specs[1]) with prefix "v1/" ...
    └─ ...

One vehicle, front to back (x forward, y left, z up; every body frame sits at the centre of its axle, at
wheel-centre height, so that a pose "at the rear axle" is the body frame itself). Names as in the
vehicle's own spec; the fleet's are the same with "v{i}/" in front:

    world
    └─ tractor                    freejoint; frame = rear-axle centre; site axle1
       ├─ knuckle_left/right      hinge z (steer_*) at (l0, ±t/2) -> wheel_front_* hinge y; site axle0
       ├─ wheel_rear_left/right   hinge y, driven through tendon differential (0.5/0.5)
       └─ cart0/drawbar           at the tractor hitch (hitch_offset behind the rear axle)
          │                       hinge z cart0/hitch (passive yaw) + hinge y cart0/hitch_pitch
          ├─ dolly_wheel_*        hinge y at the dolly axle, drawbar_length behind the hitch; site axle2
          └─ cart0/body           at the dolly axle: hinge z cart0/turntable (passive yaw)
             ├─ wheel_*           hinge y at the rear axle, wheelbase behind; site axle3
             └─ cart1/drawbar     at the rear hitch (the cart's hitch_offset behind its rear axle) ...

Virtual-axle sites: v{i}/axle0 = tractor front axle, v{i}/axle1 = tractor rear axle (the reference
point), then v{i}/axle{2k+2} = dolly axle of cart k and v{i}/axle{2k+3} = its rear axle: one site per
kinematic axle of pj_core's `axle_positions`, at the midpoint of the two wheel centres. All names come
from `VehicleNames`.

Default classes (`add_defaults`, per vehicle): what is constant per role sits in a class filled from the
vehicle's spec (wheel friction and solref, joint damping, armature and ranges); the parts only name their
class and check that it carries their values. A cart whose passive joints differ from the first cart's
gets its own classes cart{k}/hitch, cart{k}/hitch_pitch and cart{k}/turntable.

Actuators per vehicle: v{i}/drive (velocity servo on the differential tendon, ctrl = rim speed [m/s],
force limited to drive_torque / wheel_radius), v{i}/steer_left and v{i}/steer_right (pid position servos
on the knuckles, input = knuckle angle [rad], slewmax = steering rate x the Ackermann rate ratio), and
with service brakes (`VehicleSpec.brakes`) v{i}/brake_front_left and v{i}/brake_front_right (and _rear_*
where the rear axle is braked; the presets brake the front wheels): one damper per braked tractor wheel,
ctrl = the pedal in [0, 1], filtered by the brake's pressure build-up, torque −act·k·q̇ limited to the
axle's brake torque (the carts have no service brakes). When the pedal goes down is
`pj_mujoco.identify.braking.brake_pedal`'s business. The
controller-side limits (acceleration ramp, steering rate) are in `pj_mujoco.model.ackermann`.

Modelling choices (measured, see docs/physics_model.md and benchmarks/bench_physics.py):
- Wheels collide as spheres (sphere-plane contact, one point under the wheel centre) and look like
  cylinders. Steering a sphere about the vertical through its centre scrubs nothing; a cylinder
  collision wheel scrubs, slips 3-5 % and costs 4-7 solver iterations (docs/physics_model.md).
  `VehicleSpec.wheel_shape` = "cylinder" or "ellipsoid" makes those collision geoms instead (the validity map;
  tests/test_wheel_shapes.py pins what each does open loop).
- Contact filtering: wheels have contype 1 / conaffinity 0 and the ground contype 0 / conaffinity 1, so
  wheels touch the ground only; chassis and bodies are visual only (vehicles pass through each other:
  collisions are the controller's business and are measured, not simulated).
- Hitch = yaw + small pitch DOF, turntable = yaw: the tree then has no loop and no over-constrained
  pitch between the 4 + 4·n wheel contacts. Damping and armature on every passive joint.
- implicitfast integrator, Newton solver (1.0 iteration per step), elliptic friction cones; timestep
  `PhysicsParams.timestep` (10 ms): the steady-state angles are the same at 2, 5 and 10 ms and within 0.02° up to
  50 ms, but speed-step responses stay within their limit only up to 10 ms (benchmarks/bench_physics.py).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import mujoco
import numpy as np

from pj_mujoco.model.ackermann import ackermann_angles, max_ackermann_rate_ratio
from pj_mujoco.model.vehicle_spec import CartSpec, FrictionSpec, TractorSpec, VehicleSpec, kinematic_lengths
from pj_mujoco.params import PhysicsParams

KNUCKLE_MASS = 10.0
"""Mass of one steering knuckle with hub [kg] (ASSUMPTION), taken out of the tractor chassis mass."""

KNUCKLE_INERTIA = 0.1
"""Knuckle rotational inertia about each axis [kg·m²] (ASSUMPTION: a 10 kg part of ~0.15 m radius)."""

WHEEL_DAMPING = 0.3
"""Wheel bearing damping [N·m·s/rad]: a viscous stand-in for rolling resistance, about 25 N per 0.2 m cart
wheel at 3 m/s (ω = 15 rad/s), i.e. C_rr ≈ 0.015 of a loaded cart wheel's share."""

WHEEL_ARMATURE = 0.01
"""Wheel joint armature [kg·m²], small against the wheels' own ~0.25-0.8 kg·m²; it only regularizes."""

STEER_ARMATURE = 0.2
"""Knuckle joint armature [kg·m²] (steering linkage and power-steering ram, ASSUMPTION)."""

GROUND_SIZE_MARGIN = 30.0
"""The ground plane reaches this far [m] beyond the fleet's bounding box."""

COLORS = {
    "tractor": (0.95, 0.65, 0.1, 1.0),
    "trim": (0.15, 0.15, 0.17, 1.0),
    "seat": (0.05, 0.05, 0.05, 1.0),
    "lamp": (1.0, 0.95, 0.7, 1.0),
    "beacon": (1.0, 0.5, 0.0, 1.0),
    "cart": (0.3, 0.45, 0.7, 1.0),
    "deck": (0.2, 0.28, 0.45, 1.0),
    "drawbar": (0.9, 0.78, 0.1, 1.0),
    "wheel": (0.08, 0.08, 0.08, 1.0),
    "hub": (0.75, 0.75, 0.78, 1.0),
    "goal": (0.1, 0.8, 0.2, 0.5),
}
"""Visual colours (RGBA): an orange tractor with a dark frame, blue carts, yellow drawbars, light hubs."""

# A cylinder's axis is its local z; a wheel spins about y: rotate +90° about x. MuJoCo quaternion order
# is (w, x, y, z).
_WHEEL_QUAT = (math.cos(math.pi / 4), math.sin(math.pi / 4), 0.0, 0.0)

_WHEEL_GEOMS = {"sphere": mujoco.mjtGeom.mjGEOM_SPHERE, "cylinder": mujoco.mjtGeom.mjGEOM_CYLINDER,
                "ellipsoid": mujoco.mjtGeom.mjGEOM_ELLIPSOID}
"""The collision geom of each `VehicleSpec.wheel_shape`."""


def yaw_quat(heading: float) -> tuple[float, float, float, float]:
    """MuJoCo (w, x, y, z) quaternion of a rotation by `heading` [rad] about z."""
    return (math.cos(heading / 2), 0.0, 0.0, math.sin(heading / 2))


# --------------------------------------------------------------------------------------------- names


@dataclass(frozen=True)
class VehicleNames:
    """Every MJCF name of one vehicle, built in this one place: ``VehicleNames(3).cart(2, "turntable")``
    is ``"v3/cart2/turntable"``, the name in the compiled fleet.

    index: the vehicle's place in the fleet, whose namespace is ``v{index}/``; None gives the names inside
    the vehicle's own spec (`PART_NAMES`: ``"cart2/turntable"``), to which attaching it adds the namespace.
    """

    index: int | None

    @property
    def prefix(self) -> str:
        return "" if self.index is None else f"v{self.index}/"

    def __call__(self, *parts: str) -> str:
        return self.prefix + "/".join(parts)

    def tractor(self, part: str | None = None) -> str:
        return self("tractor") if part is None else self("tractor", part)

    def cart(self, k: int, part: str) -> str:
        return self(f"cart{k}", part)

    def axle(self, j: int) -> str:
        """Site of virtual axle j (0 = tractor front, 1 = tractor rear, 2k+2 / 2k+3 = cart k)."""
        return self(f"axle{j}")

    def segment_body(self, j: int) -> str:
        """Body of kinematic segment j: 0 = tractor, 2k+1 = cart k's drawbar, 2k+2 = cart k's body."""
        if j == 0:
            return self.tractor()
        k, part = divmod(j - 1, 2)
        return self.cart(k, "drawbar" if part == 0 else "body")

    @property
    def drive(self) -> str:
        return self("drive")

    @property
    def differential(self) -> str:
        return self("differential")

    def steer(self, side: str) -> str:
        return self(f"steer_{side}")

    def brake(self, axle: str, side: str) -> str:
        """Service-brake actuator of the tractor's `axle` ("front" / "rear") wheel on `side` ("left" / "right")."""
        return self(f"brake_{axle}_{side}")

    @property
    def goal(self) -> str:
        return self("goal")

    @property
    def camera(self) -> str:
        """The vehicle's tracking camera (`add_tracking_camera`)."""
        return self("track")


PART_NAMES = VehicleNames(None)
"""The names inside one vehicle's own spec (`vehicle_model`), before `fleet_spec` attaches it under v{i}/."""


# ------------------------------------------------------------------------------------------ defaults

_PASSIVE_JOINTS = ("hitch", "hitch_pitch", "turntable")


def _passive_joint(cart: CartSpec, role: str) -> dict:
    """Axis and the cart's values of its passive joint `role` (one of `_PASSIVE_JOINTS`)."""
    axis, limit = {"hitch": ((0.0, 0.0, 1.0), cart.hitch_yaw_limit),
                   "hitch_pitch": ((0.0, 1.0, 0.0), cart.hitch_pitch_limit),
                   "turntable": ((0.0, 0.0, 1.0), cart.turntable_limit)}[role]
    return dict(axis=axis, damping=(cart.joint_damping, 0.0, 0.0), armature=cart.joint_armature,
                limited=_limited(limit), range=(-limit, limit) if limit else (0.0, 0.0))


def cart_class(classes: dict[str, mujoco.MjsDefault], k: int, role: str) -> mujoco.MjsDefault:
    """The default class of cart k's passive joint `role`: its own ``cart{k}/<role>`` where `add_defaults`
    made one (the cart's joints differ from the first cart's), otherwise the vehicle's ``<role>``."""
    return classes.get(f"cart{k}/{role}", classes[role])


def add_defaults(model: mujoco.MjSpec, spec: VehicleSpec) -> dict[str, mujoco.MjsDefault]:
    """The default classes of one vehicle, grouped by role and filled from `spec`; bodies then only name a
    class. `vehicle_model` calls it on the vehicle's own spec, so in a fleet every vehicle has its own
    classes (v{i}/wheel, v{i}/hitch, ...) with its own friction, damping and ranges.

    visual       geoms drawn only (group 2): no contact, density 0, and every body carries explicit inertia,
                 so they change nothing in the physics (tests/test_mjcf.py strips them and replays)
      tyre, hub, spoke   a wheel: black tyre, light hub, and a spoke that shows the wheel turning
      paint, trim, frame, steering_wheel, seat, lamp, beacon   the tractor: orange panels, dark chassis and
                 roll bar, steering wheel, seat, lamps
      drawbar    capsules of the A-frame drawbar and the dolly beam; deck, bed   the cart's platform and cover
    wheel        the sphere that touches the ground: contype 1 / conaffinity 0, sliding friction only,
                 μ and solref of spec.friction
    wheel_spin   hinge about the axle (y)
    steer        knuckle hinge about z, limited to the inner wheel's angle at φ_max
    hitch        passive yaw about z; hitch_pitch passive pitch about y; turntable passive yaw about z:
                 damping, armature and ±limit of the first cart; cart{k}/<role> (children of <role>) for
                 a cart k whose values differ
    axle         virtual-axle sites; hitch_point  the hitch sites (axle's look, blue)
    brake        service-brake actuator on a wheel hinge (only with spec.brakes): a damper whose pedal
                 ctrl ∈ [0, 1] passes a first-order filter (τ_b), torque = −act·k·q̇, |torque| ≤ T;
      brake_front, brake_rear   the axle's T and k = T·r / fade_speed (only for a braked axle)
    """
    root = model.default
    classes: dict[str, mujoco.MjsDefault] = {}

    def add(name: str, parent: mujoco.MjsDefault = root) -> mujoco.MjsDefault:
        if name in classes:
            raise ValueError(f"add_defaults: class {name!r} exists already")
        classes[name] = model.add_default(name, parent)
        return classes[name]

    visual = add("visual")
    visual.geom.contype, visual.geom.conaffinity = 0, 0
    visual.geom.group = 2
    visual.geom.density = 0.0
    for name, shape, colour in (("tyre", "CYLINDER", "wheel"), ("hub", "CYLINDER", "hub"), ("spoke", "BOX", "hub"),
                                ("drawbar", "CAPSULE", "drawbar"), ("bed", "BOX", "cart"), ("deck", "BOX", "deck"),
                                ("paint", "BOX", "tractor"), ("trim", "BOX", "trim"), ("frame", "CAPSULE", "trim"),
                                ("steering_wheel", "CYLINDER", "trim"),
                                ("seat", "BOX", "seat"), ("lamp", "SPHERE", "lamp"), ("beacon", "SPHERE", "beacon")):
        part = add(name, visual)
        part.geom.type = getattr(mujoco.mjtGeom, f"mjGEOM_{shape}")
        part.geom.rgba = COLORS[colour]

    wheel = add("wheel")
    wheel.geom.type = _WHEEL_GEOMS[spec.wheel_shape]
    wheel.geom.contype, wheel.geom.conaffinity = 1, 0
    wheel.geom.condim = 3
    wheel.geom.group = 3
    wheel.geom.density = 0.0
    wheel.geom.rgba = (0.5, 0.5, 0.5, 0.3)
    wheel.geom.friction = _wheel_friction(spec.friction)
    wheel.geom.solref = _wheel_solref(spec.friction)

    spin = add("wheel_spin")
    spin.joint.type = mujoco.mjtJoint.mjJNT_HINGE
    spin.joint.axis = (0.0, 1.0, 0.0)
    spin.joint.damping = (WHEEL_DAMPING, 0.0, 0.0)
    spin.joint.armature = WHEEL_ARMATURE

    steer = add("steer")
    steer.joint.type = mujoco.mjtJoint.mjJNT_HINGE
    steer.joint.axis = (0.0, 0.0, 1.0)
    steer.joint.limited = mujoco.mjtLimited.mjLIMITED_TRUE
    steer.joint.armature = STEER_ARMATURE
    inner = _inner_wheel_max(spec.tractor)
    steer.joint.range = (-inner, inner)

    first = spec.carts[0]
    for role in _PASSIVE_JOINTS:
        joint = add(role).joint
        joint.type = mujoco.mjtJoint.mjJNT_HINGE
        for name, value in _passive_joint(first, role).items():
            setattr(joint, name, value)
    for k, cart in enumerate(spec.carts[1:], start=1):
        for role in _PASSIVE_JOINTS:
            values = _passive_joint(cart, role)
            if values != _passive_joint(first, role):
                # A child of the first cart's class: it sets the same fields, the XML shows what differs.
                joint = add(f"cart{k}/{role}", classes[role]).joint
                for name, value in values.items():
                    setattr(joint, name, value)

    axle = add("axle")
    axle.site.type = mujoco.mjtGeom.mjGEOM_SPHERE
    axle.site.size = (0.06, 0.0, 0.0)
    axle.site.rgba = (1.0, 0.1, 0.1, 1.0)
    axle.site.group = 4
    hitch_point = add("hitch_point", axle)
    hitch_point.site.rgba = (0.1, 0.1, 1.0, 1.0)

    if spec.brakes is not None:
        brake = add("brake")
        brake.actuator.trntype = mujoco.mjtTrn.mjTRN_JOINT
        brake.actuator.dyntype = mujoco.mjtDyn.mjDYN_FILTEREXACT
        brake.actuator.dynprm[0] = spec.brakes.time_constant
        brake.actuator.ctrllimited = mujoco.mjtLimited.mjLIMITED_TRUE
        brake.actuator.ctrlrange = (0.0, 1.0)
        brake.actuator.forcelimited = mujoco.mjtLimited.mjLIMITED_TRUE
        for axle_name, (torque, gain) in _brake_torques(spec).items():
            actuator = add(f"brake_{axle_name}", brake).actuator
            # gain affine in the joint velocity: force = act · (0 + 0·length − k·velocity), a damper
            actuator.gaintype = mujoco.mjtGain.mjGAIN_AFFINE
            actuator.gainprm[:3] = (0.0, 0.0, -gain)
            actuator.forcerange = (-torque, torque)
    return classes


def _brake_torques(spec: VehicleSpec) -> dict[str, tuple[float, float]]:
    """{"front" / "rear": (T [N·m], k [N·m·s/rad])} of each braked axle: its brake torque limit and damper
    gain, k = T / (fade_speed / r) so that the torque is full above the rim speed fade_speed."""
    brakes, r = spec.brakes, spec.tractor.wheel_radius
    return {axle: (torque, torque * r / brakes.fade_speed) for axle, torque in brakes.axles.items()}


def _wheel_friction(friction: FrictionSpec) -> tuple[float, float, float]:
    return (friction.sliding, 0.0, 0.0)  # condim 3: no torsional or rolling friction


def _wheel_solref(friction: FrictionSpec) -> tuple[float, float]:
    return (friction.contact_timeconst, friction.contact_dampratio)


def _require_class(part: str, default: mujoco.MjsDefault, element: str, **expected) -> None:
    """Raise unless the `element` ("geom" or "joint") defaults of class `default` hold `expected`.

    The parts name their class and set nothing it sets: a class filled from another vehicle's spec would
    otherwise hand them its friction or damping without a word.
    """
    values = getattr(default, element)
    for field, value in expected.items():
        have = getattr(values, field)
        if not np.array_equal(np.atleast_1d(np.asarray(have, dtype=float)), np.atleast_1d(np.asarray(value, float))):
            raise ValueError(f"{part}: default class {default.name!r} has {element} {field}={np.asarray(have)!r}, "
                             f"the part needs {value!r}; fill the classes from this vehicle (add_defaults)")


def _limited(limit: float | None) -> int:
    return mujoco.mjtLimited.mjLIMITED_TRUE if limit else mujoco.mjtLimited.mjLIMITED_FALSE


def _inner_wheel_max(tractor: TractorSpec) -> float:
    """The inner knuckle's angle at full steering φ_max [rad]: the knuckles' joint and servo range."""
    return float(ackermann_angles(tractor.steering_range, wheelbase=tractor.wheelbase, track=tractor.track)[0])


# -------------------------------------------------------------------------------------------- parts


@dataclass(frozen=True)
class Axle:
    """What `add_axle` made: the two wheel spin joints, the knuckle joints (steered axles) and the site."""

    wheel_joints: tuple[str, str]
    steer_joints: tuple[str, str] | None
    site: str


def _box_inertia(mass: float, size: Sequence[float]) -> tuple[float, float, float]:
    """Principal inertia [kg·m²] of a solid box of `size` (x, y, z) [m]."""
    x, y, z = size
    return (mass * (y * y + z * z) / 12, mass * (x * x + z * z) / 12, mass * (x * x + y * y) / 12)


def _wheel_inertia(mass: float, radius: float, width: float) -> tuple[float, float, float]:
    """Solid disc spinning about y: I_y = m r²/2, I_x = I_z = m (3 r² + w²)/12."""
    diametral = mass * (3 * radius * radius + width * width) / 12
    return (diametral, mass * radius * radius / 2, diametral)


def _set_inertia(body: mujoco.MjsBody, mass: float, pos: Sequence[float], inertia: Sequence[float]) -> None:
    body.explicitinertial = True
    body.mass = mass
    body.ipos = tuple(pos)
    body.inertia = tuple(inertia)


def add_axle(
    *,
    parent: mujoco.MjsBody,
    classes: dict[str, mujoco.MjsDefault],
    name: str,
    site: str,
    x: float,
    z: float = 0.0,
    track: float,
    radius: float,
    width: float,
    wheel_mass: float,
    friction: FrictionSpec,
    steer_range: float | None = None,
) -> Axle:
    """Two wheels on hinge joints at (x, ±track/2, z) of `parent`, and the axle's virtual-axle site.

    name: prefix of the wheel names, e.g. "tractor/wheel_rear" -> "..._left" / "..._right".
    friction: the wheels' contact; the class "wheel" carries it (a ValueError if it does not).
    steer_range: if given, each wheel hangs from a knuckle body with a hinge of class "steer" about z,
    whose range must be ±steer_range [rad], named "<name-without-wheel>/knuckle_<side>"; the kingpin
    passes through the wheel centre, so a sphere wheel steers without scrub.
    """
    _require_class(f"add_axle {name}", classes["wheel"], "geom", friction=_wheel_friction(friction),
                   solref=_wheel_solref(friction))
    if steer_range is not None:
        _require_class(f"add_axle {name}", classes["steer"], "joint", range=(-steer_range, steer_range))
    wheel_joints, steer_joints = [], []
    shape = classes["wheel"].geom.type  # the vehicle's wheel_shape (add_defaults)
    for side, sign in (("left", 1.0), ("right", -1.0)):
        pos = (x, sign * track / 2, z)
        carrier = parent
        wheel_pos = pos
        if steer_range is not None:
            knuckle_name = name.replace("wheel_front", "knuckle") + f"_{side}"
            carrier = parent.add_body(name=knuckle_name, pos=pos)
            _set_inertia(carrier, KNUCKLE_MASS, (0, 0, 0), (KNUCKLE_INERTIA,) * 3)
            carrier.add_joint(classes["steer"], name=knuckle_name)
            steer_joints.append(knuckle_name)
            wheel_pos = (0.0, 0.0, 0.0)
        wheel_name = f"{name}_{side}"
        wheel = carrier.add_body(name=wheel_name, pos=wheel_pos)
        _set_inertia(wheel, wheel_mass, (0, 0, 0), _wheel_inertia(wheel_mass, radius, width))
        wheel.add_joint(classes["wheel_spin"], name=wheel_name)
        if shape == mujoco.mjtGeom.mjGEOM_SPHERE:
            wheel.add_geom(classes["wheel"], name=f"{wheel_name}/contact", size=(radius, 0, 0))
        elif shape == mujoco.mjtGeom.mjGEOM_CYLINDER:  # its axis along the axle, like the tyre
            wheel.add_geom(classes["wheel"], name=f"{wheel_name}/contact", size=(radius, width / 2, 0),
                           quat=_WHEEL_QUAT)
        else:  # ellipsoid: semi-axes r in the wheel plane (x, z), half the tyre width along the axle (y)
            wheel.add_geom(classes["wheel"], name=f"{wheel_name}/contact", size=(radius, width / 2, radius))
        wheel.add_geom(classes["tyre"], name=f"{wheel_name}/tyre", size=(radius, width / 2, 0), quat=_WHEEL_QUAT)
        # A light hub 5 mm proud of the tyre and a bar across its outer face: a wheel that turns shows it.
        wheel.add_geom(classes["hub"], name=f"{wheel_name}/hub", size=(0.55 * radius, width / 2 + 0.005, 0),
                       quat=_WHEEL_QUAT)
        wheel.add_geom(classes["spoke"], name=f"{wheel_name}/spoke", size=(0.5 * radius, 0.01, 0.08 * radius),
                       pos=(0.0, sign * (width / 2 + 0.015), 0.0))
        wheel_joints.append(wheel_name)
    parent.add_site(classes["axle"], name=site, pos=(x, 0.0, z))
    return Axle(tuple(wheel_joints), tuple(steer_joints) if steer_joints else None, site)


@dataclass(frozen=True)
class Tractor:
    """What `add_tractor` made."""

    body: mujoco.MjsBody
    front: Axle
    rear: Axle
    hitch_pos: tuple[float, float, float]


def add_tractor(
    *,
    model: mujoco.MjSpec,
    parent: mujoco.MjsBody,
    classes: dict[str, mujoco.MjsDefault],
    names: VehicleNames,
    tractor: TractorSpec,
    friction: FrictionSpec,
    pose: tuple[float, float, float],
) -> Tractor:
    """The tractor body with a freejoint, its rear-axle centre at `pose` = (x, y, heading) [m, m, rad]."""
    x, y, heading = pose
    r = tractor.wheel_radius
    body = parent.add_body(name=names.tractor(), pos=(x, y, r), quat=yaw_quat(heading))
    body.add_freejoint(name=names.tractor("root"))
    chassis_mass = tractor.mass - 2 * KNUCKLE_MASS
    _set_inertia(body, chassis_mass, (tractor.com_ahead, 0.0, tractor.com_height - r),
                 _box_inertia(chassis_mass, tractor.body_size))
    add_tractor_look(body, classes, names, tractor)
    front = add_axle(parent=body, classes=classes, name=names.tractor("wheel_front"), site=names.axle(0),
                     x=tractor.wheelbase, track=tractor.track, radius=r, width=tractor.wheel_width,
                     wheel_mass=tractor.wheel_mass, friction=friction, steer_range=_inner_wheel_max(tractor))
    rear = add_axle(parent=body, classes=classes, name=names.tractor("wheel_rear"), site=names.axle(1),
                    x=0.0, track=tractor.track, radius=r, width=tractor.wheel_width, wheel_mass=tractor.wheel_mass,
                    friction=friction)
    hitch_pos = (-tractor.hitch_offset, 0.0, 0.0)
    body.add_site(classes["hitch_point"], name=names.tractor("hitch"), pos=hitch_pos)
    return Tractor(body, front, rear, hitch_pos)


def _box(body: mujoco.MjsBody, cls: mujoco.MjsDefault, name: str, *, x: tuple[float, float], half_width: float,
         z: tuple[float, float], height: float, y: float = 0.0) -> None:
    """A visual box spanning x = (back, front) and z = (bottom, top) above ground [m] in `body`'s frame, which
    sits `height` [m] above ground; `half_width` [m] across, centred on `y`."""
    body.add_geom(cls, name=name, size=((x[1] - x[0]) / 2, half_width, (z[1] - z[0]) / 2),
                  pos=((x[0] + x[1]) / 2, y, (z[0] + z[1]) / 2 - height))


def add_tractor_look(body: mujoco.MjsBody, classes: dict[str, mujoco.MjsDefault], names: VehicleNames,
                     tractor: TractorSpec) -> None:
    """What a baggage tractor looks like, in visual geoms only (class visual: no contact, no mass).

    Heights above ground, lengths along the tractor from its rear bumper (body_rear behind the rear axle) to
    its front (body_size[0] further on): a dark frame between the wheels up to 0.42 m, an orange deck over
    the wheels (0.52-0.62 m, the tops of 0.5 m wheels stay visible from the side), a hood over the front 45 %
    up to 1.05 m, the driver's seat over the rear axle with a roll bar behind it up to 1.85 m and an amber
    beacon on top, a steering wheel on its column, bumpers and headlamps. The numbers are the look of the
    TUG / TLD class (docs/physics_model.md), not of a data sheet; none of them enters the physics.
    """
    length, width, _ = tractor.body_size
    r = tractor.wheel_radius
    back, front = -tractor.body_rear, length - tractor.body_rear
    frame_half = max((tractor.track - tractor.wheel_width) / 2 - 0.03, 0.1)  # between the wheels
    _box(body, classes["trim"], names.tractor("frame"), x=(back, front), half_width=frame_half, z=(0.12, 0.42),
         height=r)
    deck_bottom = max(2 * r + 0.02, 0.3)
    _box(body, classes["paint"], names.tractor("deck"), x=(back, front), half_width=width / 2,
         z=(deck_bottom, deck_bottom + 0.1), height=r)
    deck_top = deck_bottom + 0.1
    hood_back = front - 0.45 * length
    _box(body, classes["paint"], names.tractor("hood"), x=(hood_back, front), half_width=width / 2 - 0.05,
         z=(deck_top, deck_top + 0.43), height=r)
    _box(body, classes["trim"], names.tractor("bumper_front"), x=(front, front + 0.08), half_width=width / 2,
         z=(0.2, 0.45), height=r)
    _box(body, classes["trim"], names.tractor("bumper_rear"), x=(back - 0.08, back), half_width=width / 2,
         z=(0.2, 0.45), height=r)
    for side, sign in (("left", 1.0), ("right", -1.0)):
        body.add_geom(classes["lamp"], name=names.tractor(f"lamp_{side}"), size=(0.07, 0, 0),
                      pos=(front, sign * (width / 2 - 0.2), deck_top + 0.25 - r))
    # The driver sits over the rear axle, facing forward.
    seat_x = 0.1
    _box(body, classes["trim"], names.tractor("seat_post"), x=(seat_x - 0.15, seat_x + 0.15), half_width=0.2,
         z=(deck_top, deck_top + 0.2), height=r)
    _box(body, classes["seat"], names.tractor("seat"), x=(seat_x - 0.25, seat_x + 0.25), half_width=0.28,
         z=(deck_top + 0.2, deck_top + 0.3), height=r)
    _box(body, classes["seat"], names.tractor("seat_back"), x=(seat_x - 0.3, seat_x - 0.22), half_width=0.28,
         z=(deck_top + 0.3, deck_top + 0.8), height=r)
    column_base = (hood_back + 0.05, 0.0, deck_top + 0.4 - r)
    wheel_centre = (hood_back - 0.25, 0.0, deck_top + 0.65 - r)
    body.add_geom(classes["frame"], name=names.tractor("steering_column"), size=(0.03, 0, 0),
                  fromto=(*column_base, *wheel_centre))
    tilt = -math.radians(35.0)  # the wheel's axis leans back toward the driver, 35° from the vertical
    body.add_geom(classes["steering_wheel"], name=names.tractor("steering_wheel"), size=(0.18, 0.015, 0),
                  pos=wheel_centre, quat=(math.cos(tilt / 2), 0.0, math.sin(tilt / 2), 0.0))
    # Roll bar: two posts behind the seat and a cross bar at 1.85 m, the beacon on it.
    bar_x, bar_top, post_y = back + 0.12, 1.85 - r, width / 2 - 0.1
    for side, sign in (("left", 1.0), ("right", -1.0)):
        body.add_geom(classes["frame"], name=names.tractor(f"roll_bar_{side}"), size=(0.04, 0, 0),
                      fromto=(bar_x, sign * post_y, deck_top - r, bar_x, sign * post_y, bar_top))
    body.add_geom(classes["frame"], name=names.tractor("roll_bar_top"), size=(0.04, 0, 0),
                  fromto=(bar_x, -post_y, bar_top, bar_x, post_y, bar_top))
    body.add_geom(classes["beacon"], name=names.tractor("beacon"), size=(0.08, 0, 0), pos=(bar_x, 0.0, bar_top + 0.1))


def _add_passive_joint(body: mujoco.MjsBody, classes: dict[str, mujoco.MjsDefault], names: VehicleNames, k: int,
                       role: str, cart: CartSpec) -> None:
    """Cart k's passive hinge `role`: its class (`cart_class`) carries the cart's damping, armature and ±limit."""
    joint_class = cart_class(classes, k, role)
    _require_class(f"add_cart {names.cart(k, role)}", joint_class, "joint", **_passive_joint(cart, role))
    body.add_joint(joint_class, name=names.cart(k, role))


@dataclass(frozen=True)
class Cart:
    """What `add_cart` made: the drawbar (segment 2k+1) and the body (segment 2k+2)."""

    drawbar: mujoco.MjsBody
    body: mujoco.MjsBody
    dolly: Axle
    rear: Axle
    hitch_pos: tuple[float, float, float]


def add_cart(
    *,
    parent: mujoco.MjsBody,
    classes: dict[str, mujoco.MjsDefault],
    names: VehicleNames,
    k: int,
    cart: CartSpec,
    friction: FrictionSpec,
    hitch_pos: tuple[float, float, float],
    hitch_height: float,
) -> Cart:
    """Cart k hooked at `hitch_pos` of `parent` (its frame; the hitch is `hitch_height` [m] above ground).

    The drawbar's kinematic length is horizontal: the dolly axle sits drawbar_length behind the hitch and
    (cart wheel radius − hitch_height) lower or higher, so the drawbar is level at hitch_pitch = 0 only
    when the heights match, and the chain is at rest on flat ground at every joint's zero.
    """
    r = cart.wheel_radius
    drop = r - hitch_height
    drawbar = parent.add_body(name=names.cart(k, "drawbar"), pos=hitch_pos)
    _add_passive_joint(drawbar, classes, names, k, "hitch", cart)
    _add_passive_joint(drawbar, classes, names, k, "hitch_pitch", cart)
    dolly_x = -cart.drawbar_length
    # ASSUMPTION: the drawbar's and axle beam's mass sits 80 % of the way back, at the axle.
    _set_inertia(drawbar, cart.dolly_mass, (0.8 * dolly_x, 0.0, 0.8 * drop),
                 _box_inertia(cart.dolly_mass, (cart.drawbar_length, cart.track, 0.2)))
    # A-frame drawbar: the towing eye, a short bar back from it, two arms to the ends of the dolly beam.
    eye = min(0.25, 0.3 * cart.drawbar_length)
    arm = (-eye, 0.0, drop * eye / cart.drawbar_length)
    drawbar.add_geom(classes["drawbar"], name=names.cart(k, "drawbar_bar"), fromto=(0.0, 0.0, 0.0, *arm),
                     size=(0.05, 0, 0))
    for side, sign in (("left", 1.0), ("right", -1.0)):
        drawbar.add_geom(classes["drawbar"], name=names.cart(k, f"drawbar_{side}"), size=(0.035, 0, 0),
                         fromto=(*arm, dolly_x, sign * 0.4 * cart.track, drop))
    drawbar.add_geom(classes["drawbar"], name=names.cart(k, "dolly_beam"),
                     fromto=(dolly_x, -cart.track / 2, drop, dolly_x, cart.track / 2, drop), size=(0.04, 0, 0))
    dolly = add_axle(parent=drawbar, classes=classes, name=names.cart(k, "dolly_wheel"), site=names.axle(2 * k + 2),
                     x=dolly_x, z=drop, track=cart.track, radius=r, width=cart.wheel_width,
                     wheel_mass=cart.wheel_mass, friction=friction)

    body = drawbar.add_body(name=names.cart(k, "body"), pos=(dolly_x, 0.0, drop))
    _add_passive_joint(body, classes, names, k, "turntable", cart)
    mass = cart.body_mass + cart.payload_mass
    _set_inertia(body, mass, (-cart.wheelbase / 2, 0.0, cart.com_height - r), _box_inertia(mass, cart.body_size))
    length, width, height = cart.body_size
    # Visual only: a 0.1 m platform 0.35 m above ground and the cover on it, 5 cm in from the platform's edges.
    deck, centre = 0.35, -cart.wheelbase / 2
    _box(body, classes["deck"], names.cart(k, "deck"), x=(centre - length / 2, centre + length / 2),
         half_width=width / 2, z=(deck, deck + 0.1), height=r)
    _box(body, classes["bed"], names.cart(k, "bed"), x=(centre - length / 2 + 0.05, centre + length / 2 - 0.05),
         half_width=width / 2 - 0.05, z=(deck + 0.1, deck + height), height=r)
    rear = add_axle(parent=body, classes=classes, name=names.cart(k, "wheel"), site=names.axle(2 * k + 3),
                    x=-cart.wheelbase, track=cart.track, radius=r, width=cart.wheel_width, wheel_mass=cart.wheel_mass,
                    friction=friction)
    rear_hitch = (-cart.wheelbase - cart.hitch_offset, 0.0, 0.0)
    body.add_site(classes["hitch_point"], name=names.cart(k, "rear_hitch"), pos=rear_hitch)
    return Cart(drawbar, body, dolly, rear, rear_hitch)


def _knuckle_inertia_about_z(tractor: TractorSpec) -> float:
    """Inertia the steering servo turns [kg·m²]: knuckle + wheel about the vertical + armature."""
    return KNUCKLE_INERTIA + _wheel_inertia(tractor.wheel_mass, tractor.wheel_radius, tractor.wheel_width)[2] \
        + STEER_ARMATURE


def drive_servo(spec: VehicleSpec) -> tuple[float, float]:
    """(kv [N·s/m], F_max [N]) of the drive servo: force = kv·(v_cmd − v_rim), |force| ≤ F_max, with
    kv = (train mass) / τ_v and F_max = drive_torque / wheel radius. It saturates once the rim speed exceeds
    the command by F_max / kv (`braking.brake_pedal` brakes beyond that)."""
    return spec.total_mass / spec.actuators.speed_time_constant, spec.actuators.drive_torque / spec.tractor.wheel_radius


TRACKING_TILT = math.radians(40.0)
"""The tracking camera looks down 40° from the vertical, from the vehicle's right side at the start."""

TRACKING_FOVY = 45.0
"""Vertical field of view of the tracking camera [°]."""


def add_tracking_camera(*, body: mujoco.MjsBody, names: VehicleNames, spec: VehicleSpec) -> None:
    """A camera that follows the vehicle: MuJoCo's "trackcom" mode keeps its start offset from the centre of
    mass of the whole train (the tractor's subtree) and its world orientation, so a turning train stays in the
    picture and the ground does not spin. It frames the straight train at the start with room for it to curl
    into a turn (half its length again across) in a 4:3 image; `body` is the tractor, its frame at the rear
    axle, wheel_radius above ground."""
    tractor = spec.tractor
    front = tractor.body_size[0] - tractor.body_rear
    tail = -sum(kinematic_lengths(spec)[1:]) - max(c.body_size[0] - c.wheelbase for c in spec.carts) / 2
    centre, half_length = (front + tail) / 2, (front - tail) / 2 + 1.5
    aspect = 4 / 3
    half = max(half_length / aspect, 0.5 * half_length, 4.0)
    distance = half / math.tan(math.radians(TRACKING_FOVY / 2))
    tilt = TRACKING_TILT
    body.add_camera(name=names.camera, mode=mujoco.mjtCamLight.mjCAMLIGHT_TRACKCOM, fovy=TRACKING_FOVY,
                    pos=(centre, -distance * math.sin(tilt), distance * math.cos(tilt) - tractor.wheel_radius),
                    xyaxes=(1, 0, 0, 0, math.cos(tilt), math.sin(tilt)))


def add_actuators(*, model: mujoco.MjSpec, classes: dict[str, mujoco.MjsDefault], names: VehicleNames,
                  spec: VehicleSpec, tractor: Tractor) -> None:
    """Open differential + drive servo on the rear wheels, one pid position servo per knuckle, and (with
    spec.brakes) a service brake on each of the four wheels, of class brake_front / brake_rear."""
    limits, t = spec.actuators, spec.tractor
    tendon = model.add_tendon(name=names.differential)
    for joint in tractor.rear.wheel_joints:
        tendon.wrap_joint(joint, 0.5)  # open differential: the tendon is the mean wheel angle

    drive = model.add_actuator(name=names.drive, target=names.differential)
    # Velocity servo; gear = r turns the tendon's mean wheel speed [rad/s] into rim speed [m/s] and the
    # actuator force into the traction force [N], limited to drive_torque / r.
    gain, force = drive_servo(spec)
    drive.set_to_velocity(kv=gain)
    drive.trntype = mujoco.mjtTrn.mjTRN_TENDON
    drive.gear = (t.wheel_radius, 0, 0, 0, 0, 0)
    drive.ctrllimited = mujoco.mjtLimited.mjLIMITED_TRUE
    drive.ctrlrange = (-limits.top_speed, limits.top_speed)
    drive.forcelimited = mujoco.mjtLimited.mjLIMITED_TRUE
    drive.forcerange = (-force, force)

    inner_max = _inner_wheel_max(t)
    ratio = max_ackermann_rate_ratio(t.steering_range, wheelbase=t.wheelbase, track=t.track)
    kp = _knuckle_inertia_about_z(t) * limits.steering_bandwidth ** 2
    for side, joint in zip(("left", "right"), tractor.front.steer_joints, strict=True):
        servo = model.add_actuator(name=names.steer(side), target=joint)
        # pid with slewmax needs the position-only input signature (docs/physics_model.md). The hardware rate limit is
        # the steering rate times the inner wheel's Ackermann ratio, with 10 % headroom, so that it
        # never bites into a φ ramp that the CommandShaper already limited.
        servo.set_to_pid(kp=kp, dampratio=1.0, slewmax=1.1 * ratio * limits.steering_rate,
                         ctrlspec=int(mujoco.mjtCtrlInput.mjINPUT_POS))
        servo.trntype = mujoco.mjtTrn.mjTRN_JOINT
        servo.ctrllimited = mujoco.mjtLimited.mjLIMITED_TRUE
        servo.ctrlrange = (-inner_max, inner_max)
        servo.forcelimited = mujoco.mjtLimited.mjLIMITED_TRUE
        servo.forcerange = (-limits.steering_torque, limits.steering_torque)

    if spec.brakes is None:
        return
    axles = {"front": tractor.front, "rear": tractor.rear}
    for axle_name, (torque, gain) in _brake_torques(spec).items():
        axle = axles[axle_name]
        brake_class = classes[f"brake_{axle_name}"]
        _require_class(f"add_actuators {names.brake(axle_name, 'left')}", brake_class, "actuator",
                       forcerange=(-torque, torque), gainprm=(0.0, 0.0, -gain) + (0.0,) * 7)
        for side, joint in zip(("left", "right"), axle.wheel_joints, strict=True):
            model.add_actuator(brake_class, name=names.brake(axle_name, side), target=joint)


def add_vehicle(
    *,
    model: mujoco.MjSpec,
    classes: dict[str, mujoco.MjsDefault],
    names: VehicleNames,
    spec: VehicleSpec,
    pose: tuple[float, float, float],
) -> None:
    """One tractor with its carts (trailers aligned behind it) and its actuators, rear axle at `pose`.

    classes: made by `add_defaults(model, spec)` from this same `spec` (the parts check it).
    """
    tractor = add_tractor(model=model, parent=model.worldbody, classes=classes, names=names, tractor=spec.tractor,
                          friction=spec.friction, pose=pose)
    parent, hitch_pos, hitch_height = tractor.body, tractor.hitch_pos, spec.tractor.wheel_radius
    for k, cart_spec in enumerate(spec.carts):
        cart = add_cart(parent=parent, classes=classes, names=names, k=k, cart=cart_spec, friction=spec.friction,
                        hitch_pos=hitch_pos, hitch_height=hitch_height)
        parent, hitch_pos, hitch_height = cart.body, cart.hitch_pos, cart_spec.wheel_radius
    add_actuators(model=model, classes=classes, names=names, spec=spec, tractor=tractor)
    add_tracking_camera(body=tractor.body, names=names, spec=spec)


def _declare_units(model: mujoco.MjSpec) -> None:
    """Radians (a fresh MjSpec reads angles as degrees), and limits implied by ranges."""
    model.compiler.degree = False  # every angle in this file is in radians
    model.compiler.autolimits = True


def _pose(owner: str, pose: Sequence[float]) -> tuple[float, float, float]:
    pose = tuple(float(v) for v in pose)
    if len(pose) != 3 or not all(math.isfinite(v) for v in pose):
        raise ValueError(f"{owner} must be three finite numbers (x, y, heading); got {pose!r}")
    return pose


def vehicle_model(spec: VehicleSpec, *, pose: tuple[float, float, float] = (0.0, 0.0, 0.0)) -> mujoco.MjSpec:
    """One vehicle as its own MjSpec, without a scene: its default classes filled from `spec`
    (`add_defaults`), its bodies, differential tendon, actuators and sites, with the names of `PART_NAMES`
    ("tractor", "cart0/drawbar", "axle1", "drive"), the tractor's rear-axle centre at `pose` = (x, y,
    heading) [m, m, rad] of the spec's world frame.

    `fleet_spec` attaches it under "v{i}/", which makes the names `pj_mujoco.sim.state` looks for. On its own
    it has no ground to stand on: `vehicle_spec_model` is one vehicle in a scene.
    """
    model = mujoco.MjSpec()
    model.modelname = "baggage_tractor"
    _declare_units(model)
    classes = add_defaults(model, spec)
    add_vehicle(model=model, classes=classes, names=PART_NAMES, spec=spec, pose=_pose("vehicle_model pose", pose))
    return model


# ---------------------------------------------------------------------------------------- the scene


def add_scene_defaults(model: mujoco.MjSpec, specs: Sequence[VehicleSpec]) -> dict[str, mujoco.MjsDefault]:
    """The scene's default classes; the vehicles bring their own (`add_defaults`).

    ground  the plane: contype 0 / conaffinity 1 (wheels touch the ground, nothing else touches)
    goal    goal markers
    """
    classes = {name: model.add_default(name, model.default) for name in ("ground", "goal")}
    ground = classes["ground"].geom
    ground.type = mujoco.mjtGeom.mjGEOM_PLANE
    ground.contype, ground.conaffinity = 0, 1
    ground.condim = 3
    # Geom frictions combine by max: a ground at the smallest μ lets every wheel keep its own.
    ground.friction = (min(s.friction.sliding for s in specs), 0.0, 0.0)
    # A contact's solref is the mean of its two geoms' (equal solmix): the ground takes the first vehicle's
    # wheels', so a fleet of one FrictionSpec gets exactly its own; another vehicle's gets the mean of the two.
    ground.solref = _wheel_solref(specs[0].friction)
    goal = classes["goal"].site
    goal.rgba = COLORS["goal"]
    goal.group = 1
    return classes


def _vehicle_extent(spec: VehicleSpec, pose: tuple[float, float, float]) -> np.ndarray:
    """(2, 2) [[x_min, y_min], [x_max, y_max]] of a straight vehicle at `pose` [m]."""
    x, y, heading = pose
    direction = np.array([math.cos(heading), math.sin(heading)])
    lengths = kinematic_lengths(spec)
    front = np.array([x, y]) + direction * (lengths[0] + 1.0)
    tail = np.array([x, y]) - direction * (sum(lengths[1:]) + 1.0)
    half_width = 1.0
    points = np.array([front, tail])
    return np.array([points.min(axis=0) - half_width, points.max(axis=0) + half_width])


def _add_camera(model: mujoco.MjSpec, low: np.ndarray, high: np.ndarray) -> None:
    """A fixed camera, tilted 30° from the vertical, that sees the whole box [low, high] (world xy)."""
    centre = (low + high) / 2
    fovy, aspect = 45.0, 4 / 3  # the horizontal field of view of a 4:3 image is `aspect` times wider
    half_x, half_y = (high - low) / 2
    half = max(half_y, half_x / aspect) + 1.0
    tilt = math.radians(30.0)
    # Far enough that the box's half-size fits in half the vertical field of view.
    distance = half / math.tan(math.radians(fovy / 2))
    pos = (centre[0], centre[1] - distance * math.sin(tilt), distance * math.cos(tilt))
    # xyaxes: image x along world x, image y up the slope; the camera looks along −z_cam at the centre.
    model.worldbody.add_camera(name="overview", pos=pos, fovy=fovy,
                               xyaxes=(1, 0, 0, 0, math.cos(tilt), math.sin(tilt)))


def _add_goal(model: mujoco.MjSpec, classes, names: VehicleNames, goal: tuple[float, float, float]) -> None:
    x, y, heading = goal
    model.worldbody.add_site(classes["goal"], name=names.goal, type=mujoco.mjtGeom.mjGEOM_CYLINDER,
                             pos=(x, y, 0.01), size=(0.6, 0.01, 0))
    arrow = (x + 0.6 * math.cos(heading), y + 0.6 * math.sin(heading), 0.03)
    model.worldbody.add_site(classes["goal"], name=names("goal_heading"), type=mujoco.mjtGeom.mjGEOM_BOX,
                             pos=arrow, quat=yaw_quat(heading), size=(0.6, 0.08, 0.02))


def set_options(model: mujoco.MjSpec, timestep: float = PhysicsParams.timestep) -> None:
    """The solver options every model here runs with: implicitfast, Newton, elliptic cones (module docstring)."""
    model.option.timestep = timestep
    model.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    model.option.solver = mujoco.mjtSolver.mjSOL_NEWTON
    model.option.cone = mujoco.mjtCone.mjCONE_ELLIPTIC


def arena_spec(specs: Sequence[VehicleSpec], low: np.ndarray, high: np.ndarray, *,
               name: str) -> tuple[mujoco.MjSpec, dict[str, mujoco.MjsDefault]]:
    """The scene without its vehicles: units, the scene's default classes (`add_scene_defaults`, from `specs`),
    the offscreen buffer, a checkered apron GROUND_SIZE_MARGIN beyond the box [low, high] (world xy [m]), the
    sun and the camera "overview" on the box. `fleet_spec` attaches the vehicles to it; models/*/scene.xml is
    it with an <include> of the vehicle's model.xml."""
    model = mujoco.MjSpec()
    model.modelname = name
    _declare_units(model)
    model.visual.global_.offwidth = 1280
    model.visual.global_.offheight = 960
    classes = add_scene_defaults(model, specs)
    centre, half = (low + high) / 2, (high - low) / 2 + GROUND_SIZE_MARGIN
    texture = model.add_texture(name="grid", type=mujoco.mjtTexture.mjTEXTURE_2D,
                                builtin=mujoco.mjtBuiltin.mjBUILTIN_CHECKER, width=512, height=512,
                                rgb1=(0.42, 0.42, 0.42), rgb2=(0.36, 0.36, 0.36))
    # texuniform: texrepeat counts per metre, so the checker squares are 2 m whatever the plane's size.
    material = model.add_material(name="apron", texrepeat=(0.5, 0.5), texuniform=True, reflectance=0.0)
    material.textures[mujoco.mjtTextureRole.mjTEXROLE_RGB] = texture.name
    model.worldbody.add_geom(classes["ground"], name="ground", pos=(centre[0], centre[1], 0.0),
                             size=(half[0], half[1], 0.1), material="apron")
    model.worldbody.add_light(name="sun", pos=(centre[0], centre[1], 50.0), dir=(0.3, 0.3, -1.0),
                              type=mujoco.mjtLightType.mjLIGHT_DIRECTIONAL, diffuse=(0.8, 0.8, 0.8),
                              ambient=(0.3, 0.3, 0.3), castshadow=False)
    _add_camera(model, low, high)
    return model, classes


def fleet_spec(
    specs: VehicleSpec | Sequence[VehicleSpec],
    poses: Sequence[tuple[float, float, float]],
    goals: Sequence[tuple[float, float, float]] | None = None,
    *,
    timestep: float = PhysicsParams.timestep,
    name: str = "fleet",
) -> mujoco.MjSpec:
    """A scene: ground plane, light, camera "overview" framing the fleet, vehicle i (`vehicle_model`,
    attached under the namespace v{i}/) with its rear-axle centre at poses[i] = (x, y, heading) [m, m, rad]
    and its carts aligned behind it, and optionally a goal marker v{i}/goal at goals[i].

    specs: one VehicleSpec for all, or one per pose; each vehicle's default classes come from its own.
    """
    if not poses:
        raise ValueError("fleet_spec needs at least one pose; got none")
    poses = [_pose(f"fleet_spec poses[{i}]", pose) for i, pose in enumerate(poses)]
    if isinstance(specs, VehicleSpec):
        specs = [specs] * len(poses)
    specs = list(specs)
    if len(specs) != len(poses):
        raise ValueError(f"fleet_spec got {len(specs)} vehicle specs for {len(poses)} poses; give one or one each")
    if goals is not None and len(goals) != len(poses):
        raise ValueError(f"fleet_spec got {len(goals)} goals for {len(poses)} poses; give one each or None")
    if not timestep > 0:
        raise ValueError(f"fleet_spec timestep must be > 0 s; got {timestep!r}")

    boxes = np.array([_vehicle_extent(s, p) for s, p in zip(specs, poses, strict=True)])
    low, high = boxes[:, 0].min(axis=0), boxes[:, 1].max(axis=0)
    if goals is not None:
        goal_xy = np.array([g[:2] for g in goals], dtype=float)
        low, high = np.minimum(low, goal_xy.min(axis=0) - 2), np.maximum(high, goal_xy.max(axis=0) + 2)
    model, classes = arena_spec(specs, low, high, name=name)
    set_options(model, timestep)
    for i, (spec, pose) in enumerate(zip(specs, poses, strict=True)):
        names = VehicleNames(i)
        # The vehicle stands at its pose in its own spec and its frame here is the world's: a frame at the
        # pose would compose the tractor's height r with the yaw and round z by an ulp for some headings.
        model.attach(vehicle_model(spec, pose=pose), prefix=names.prefix, frame=model.worldbody.add_frame())
        if goals is not None:
            _add_goal(model, classes, names, tuple(float(v) for v in goals[i]))
    return model


def is_drawn_only(geom: mujoco.MjsGeom) -> bool:
    """True for a geom that only draws: no contact either way (the visual class; the ground plane has
    conaffinity 1)."""
    return geom.contype == 0 and geom.conaffinity == 0


def drop_drawn_geoms(model: mujoco.MjSpec) -> int:
    """Delete every drawn-only geom (`is_drawn_only`) from `model`; returns how many. The physics is unchanged
    bit for bit (density 0, explicit inertia on every body; tests/test_mjcf.py): a model nobody renders (the
    split physics model, `pj_mujoco.sim.split`) steps without their kinematics."""
    drawn = [geom for geom in model.geoms if is_drawn_only(geom)]
    for geom in drawn:
        model.delete(geom)
    return len(drawn)


def vehicle_spec_model(spec: VehicleSpec, *, timestep: float = PhysicsParams.timestep) -> mujoco.MjSpec:
    """One vehicle, named v0/..., with its rear axle at the origin heading +x, on a ground plane."""
    return fleet_spec(spec, [(0.0, 0.0, 0.0)], timestep=timestep, name="baggage_tractor")


def side_by_side_poses(n: int, spec: VehicleSpec, *, gap: float = 2.0) -> list[tuple[float, float, float]]:
    """n vehicles parked side by side, heading +x, rear axles on the y axis `gap` [m] apart (wheel to wheel,
    counting the widest body), centred on the origin."""
    width = max(spec.tractor.body_size[1], *(c.body_size[1] for c in spec.carts))
    pitch = width + gap
    return [(0.0, (i - (n - 1) / 2) * pitch, 0.0) for i in range(n)]

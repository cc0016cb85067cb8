"""Physical specification of an airport baggage tractor towing baggage carts (paper 5.3).

Everything is in SI units (m, kg, s, N, rad). The specs are frozen dataclasses checked when built: an
impossible number (a negative length, a zero mass, a steering range at or above 90°) raises a
ValueError that names the field, the value and what is allowed.

The physical vehicle, front to back:

    tractor   front axle (steered, Ackermann) --l0-- rear axle (driven, open differential)
              hitch: `hitch_offset` behind the rear axle (0 = the kinematic on-axle assumption)
    cart k    drawbar: hitch eye --drawbar_length-- dolly axle, which sits under the turntable
              body:    turntable / dolly axle --wheelbase-- fixed rear axle
              rear hitch: `hitch_offset` behind the cart's rear axle, where cart k+1's drawbar hooks on

Mapping onto pj_core's kinematic HAV (paper 3 and 5.3): the tractor is the truck (l0 = wheelbase); every
cart is two kinematic trailers, the drawbar (hitch -> dolly axle, a passive yaw joint at the hitch) and
the body (dolly axle -> rear axle, a passive yaw joint at the turntable). So n carts = 2n trailers and

    lengths = (l0, drawbar_1, wheelbase_1, drawbar_2, wheelbase_2, ...)

With every hitch offset 0 that is exactly the on-axle chain of the paper's eq. 1-2. With an offset a > 0
the hitch sits a metres behind the towing segment's rear axle, an off-axle hitch that the on-axle model
does not describe: `kinematic_lengths` then still returns the same lengths (the offset is not folded
into them): in a turn the hitches swing outward and every drawbar articulates further than the on-axle
model says, by about atan(a/R) (`steady_state_articulation`, docs/physics_model.md).

Preset numbers
--------------
The paper gives no dimensions for its Gazebo baggage HAVs. The presets follow the class of small
electric baggage tractors (TUG/Textron MA-series, TLD JET, Charlatte T-series class: 2-3.5 t, 1.5-2 m
wheelbase, 8-10 in wheels, governed to 15-25 km/h) and covered baggage carts of the IATA AHM 970/971
class (bed about 3 m x 1.5 m, tare 500-750 kg, payload up to about 2 t, 8 in wheels, front axle on a
turntable steered by the drawbar). Numbers marked ASSUMPTION are chosen within those ranges, not taken
from a data sheet; the usual ranges (wheelbase 1.5-2 m, cart body 2-3 m, drawbar 1-1.5 m) hold.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field

from pj_core.checks import is_finite_number as _finite_number
from pj_core.checks import is_integer
from pj_core.checks import require as _require
from pj_core.checks import require_non_negative as _non_negative
from pj_core.checks import require_positive as _positive
from pj_core.vehicle import MAX_TRAILERS, HAVGeometry

WHEEL_SHAPES = ("sphere", "cylinder", "ellipsoid")
"""The collision shapes a wheel can have (`VehicleSpec.wheel_shape`; tests/test_wheel_shapes.py: what each does)."""

MAX_CARTS = MAX_TRAILERS // 2
"""Every cart is two kinematic trailers and pj_core allows at most 10 trailers: 5 carts."""


def _yaw_limit(owner: str, name: str, value: float | None) -> None:
    _require(value is None or (_finite_number(value) and 0 < value <= math.pi), owner, name, value,
             "None (no stop) or an angle in (0, π] rad")


@dataclass(frozen=True)
class TractorSpec:
    """The baggage tractor: the truck of the HAV.

    wheelbase       l0      [m]     front axle to rear axle (axle centres)
    track           -       [m]     wheel centre to wheel centre across an axle
    wheel_radius    -       [m]     all four wheels
    wheel_width     -       [m]     tyre width (visual only: the contact geom is a sphere)
    wheel_mass      -       [kg]    one wheel with rim and tyre
    mass            -       [kg]    chassis with battery and ballast, wheels excluded
    com_ahead       -       [m]     centre of mass ahead of the rear axle
    com_height      -       [m]     centre of mass above ground
    body_size       -       [m]     (length, width, height) of the box that gives the chassis inertia and look
    body_rear       -       [m]     rear bumper behind the rear axle (visual)
    hitch_offset    a_0     [m]     tow hitch behind the rear axle, <= wheelbase; 0 = on-axle (kinematic assumption)
    steering_range  φ_max   [rad]   largest bicycle-model steering angle, < π/2
    """

    # ASSUMPTION: 1.8 m, middle of the usual 1.5-2 m of compact 4-wheel baggage tractors.
    wheelbase: float = 1.8
    # ASSUMPTION: 1.15 m track for a tractor about 1.4 m wide.
    track: float = 1.15
    # 6.50-10 / 18x7-8 industrial tyres are 0.46-0.58 m in diameter: r = 0.25 m.
    wheel_radius: float = 0.25
    # 18x7-8 tyre: 7 in = 0.18 m.
    wheel_width: float = 0.18
    # ASSUMPTION: a 6.50-10 solid industrial tyre on a steel rim weighs 20-30 kg.
    wheel_mass: float = 25.0
    # Electric baggage tractors weigh 2-3.5 t in service (ballast gives traction); 2,400 kg with the
    # four 25 kg wheels makes 2.5 t.
    mass: float = 2400.0
    # ASSUMPTION: 45 % of the wheelbase ahead of the rear axle, so the driven rear axle carries 55 %.
    com_ahead: float = 0.8
    # ASSUMPTION: low battery pack and ballast, 0.55 m.
    com_height: float = 0.55
    # ASSUMPTION: a 2.9 m x 1.4 m x 1.3 m tractor (typical outline of this class).
    body_size: tuple[float, float, float] = (2.9, 1.4, 1.3)
    body_rear: float = 0.55
    # The real tow hook sits about 0.5 m behind the rear axle; the preset uses 0 so that the physical
    # and kinematic models describe the same vehicle. Set it to study off-axle hitching.
    hitch_offset: float = 0.0
    # The paper's φ_max = 50°; the inner Ackermann wheel then turns about 62°.
    steering_range: float = math.radians(50.0)

    def __post_init__(self) -> None:
        owner = "TractorSpec"
        object.__setattr__(self, "body_size", tuple(self.body_size))
        _positive(owner, wheelbase=self.wheelbase, track=self.track, wheel_radius=self.wheel_radius,
                  wheel_width=self.wheel_width, wheel_mass=self.wheel_mass, mass=self.mass,
                  com_height=self.com_height, steering_range=self.steering_range)
        _non_negative(owner, hitch_offset=self.hitch_offset, body_rear=self.body_rear)
        _require(self.hitch_offset <= self.wheelbase, owner, "hitch_offset", self.hitch_offset,
                 f"at most the wheelbase, {self.wheelbase:g} m (a hitch behind the body's own length)")
        _require(_finite_number(self.com_ahead) and 0 <= self.com_ahead <= self.wheelbase, owner, "com_ahead",
                 self.com_ahead, f"between the axles, in [0, {self.wheelbase}] m")
        _require(len(self.body_size) == 3 and all(_finite_number(s) and s > 0 for s in self.body_size), owner,
                 "body_size", self.body_size, "three finite lengths > 0 m")
        _require(self.steering_range < math.pi / 2, owner, "steering_range", self.steering_range,
                 "below π/2 rad (90°)")
        # Ackermann: the inner wheel turns atan(l0 / (R − track/2)) with R = l0 / tan φ, which needs
        # R > track/2, i.e. tan φ_max < 2·l0/track.
        limit = math.atan(2 * self.wheelbase / self.track)
        _require(self.steering_range < limit, owner, "steering_range", self.steering_range,
                 f"below atan(2·wheelbase/track) = {limit:.4f} rad, where the inner wheel would reach 90°")


@dataclass(frozen=True)
class CartSpec:
    """One baggage cart: a drawbar steering a dolly axle on a turntable, and the cart body.

    drawbar_length     l_{2k-1}  [m]       hitch eye to dolly (front) axle: the first kinematic trailer
    wheelbase          l_{2k}    [m]       dolly axle to rear axle: the second kinematic trailer
    track              -         [m]       wheel centre to wheel centre
    wheel_radius       -         [m]
    wheel_width        -         [m]       visual only
    wheel_mass         -         [kg]      one wheel
    dolly_mass         -         [kg]      drawbar, front axle and turntable ring, wheels excluded
    body_mass          -         [kg]      empty cart body (tare), wheels and dolly excluded
    payload_mass       -         [kg]      load on the bed, centred
    body_size          -         [m]       (length, width, height) of the bed box (inertia and look)
    com_height         -         [m]       body centre of mass above ground
    hitch_offset       a_k       [m]       rear coupler behind the cart's rear axle, <= wheelbase; 0 = on-axle
    hitch_yaw_limit    -         [rad]     drawbar yaw stop at the hitch, None = no stop
    hitch_pitch_limit  -         [rad]     play of the drawbar eye in pitch (a DOF that avoids over-constraint)
    turntable_limit    -         [rad]     yaw stop of the turntable against the body, None = no stop
    joint_damping      -         [N·m·s/rad]  viscous damping of hitch and turntable
    joint_armature     -         [kg·m²]   armature of hitch and turntable (numerical stability)
    """

    # ASSUMPTION: 1.3 m from eye to dolly axle (a drawbar is 1-1.5 m).
    drawbar_length: float = 1.3
    # ASSUMPTION: 2.4 m axle to axle under a 3 m bed (a cart body is 2-3 m).
    wheelbase: float = 2.4
    # ASSUMPTION: 1.2 m track under a 1.5 m wide bed.
    track: float = 1.2
    # 4.00-8 / 16x6.50-8 cart tyres are about 0.4 m in diameter.
    wheel_radius: float = 0.2
    wheel_width: float = 0.15
    # ASSUMPTION: a 16x6.50-8 wheel with rim weighs 10-15 kg.
    wheel_mass: float = 12.0
    # ASSUMPTION: drawbar, axle beam and turntable ring.
    dolly_mass: float = 90.0
    # Covered baggage carts weigh 500-750 kg empty: 600 kg for the body.
    body_mass: float = 600.0
    # Empty by default; a full cart carries up to about 2,000 kg.
    payload_mass: float = 0.0
    # A 3.0 m x 1.5 m x 1.6 m covered cart.
    body_size: tuple[float, float, float] = (3.0, 1.5, 1.6)
    # ASSUMPTION: bed and cover over low wheels, 0.6 m.
    com_height: float = 0.6
    # The real coupler sits about 0.5 m behind the rear axle; 0 in the presets, like the tractor's.
    hitch_offset: float = 0.0
    # ASSUMPTION: the drawbar meets the towing vehicle's rear corners just past 90°.
    hitch_yaw_limit: float | None = math.radians(100.0)
    # ASSUMPTION: a pintle/eye coupling lets the drawbar swing ±20° in pitch.
    hitch_pitch_limit: float = math.radians(20.0)
    # ASSUMPTION: turntable stops at ±80° where the dolly wheels meet the bed frame.
    turntable_limit: float | None = math.radians(80.0)
    # Bearing and turntable friction as viscous damping; at the ~0.3 rad/s relative yaw rates of a
    # turn it resists with ~3 N·m, against ~1 kN·m of towing moment: negligible, but it damps ringing.
    joint_damping: float = 10.0
    joint_armature: float = 0.5

    def __post_init__(self) -> None:
        owner = "CartSpec"
        object.__setattr__(self, "body_size", tuple(self.body_size))
        _positive(owner, drawbar_length=self.drawbar_length, wheelbase=self.wheelbase, track=self.track,
                  wheel_radius=self.wheel_radius, wheel_width=self.wheel_width, wheel_mass=self.wheel_mass,
                  dolly_mass=self.dolly_mass, body_mass=self.body_mass, com_height=self.com_height,
                  hitch_pitch_limit=self.hitch_pitch_limit, joint_armature=self.joint_armature)
        _non_negative(owner, payload_mass=self.payload_mass, hitch_offset=self.hitch_offset,
                      joint_damping=self.joint_damping)
        _require(self.hitch_offset <= self.wheelbase, owner, "hitch_offset", self.hitch_offset,
                 f"at most the wheelbase, {self.wheelbase:g} m (a hitch behind the body's own length)")
        _require(len(self.body_size) == 3 and all(_finite_number(s) and s > 0 for s in self.body_size), owner,
                 "body_size", self.body_size, "three finite lengths > 0 m")
        _require(self.hitch_pitch_limit < math.pi / 2, owner, "hitch_pitch_limit", self.hitch_pitch_limit,
                 "below π/2 rad")
        _yaw_limit(owner, "hitch_yaw_limit", self.hitch_yaw_limit)
        _yaw_limit(owner, "turntable_limit", self.turntable_limit)


@dataclass(frozen=True)
class ActuatorLimits:
    """Drive and steering limits of the tractor (the paper's physics-side limits, section 5.3).

    drive_torque           -       [N·m]    largest total torque on the driven rear axle
    top_speed              v_max   [m/s]    largest speed command
    acceleration           a_max   [m/s²]   longitudinal acceleration limit of the speed ramp (actuation.py)
    deceleration           a_b     [m/s²]   the ramp's downward limit, what the service brakes are asked for
                                            (None = a_max both ways, as before the brakes existed)
    steering_rate          -       [rad/s]  largest rate of the bicycle steering angle φ
    steering_acceleration  -       [rad/s²] largest rate of change of that rate; inf = none
    speed_time_constant    τ_v     [s]      speed servo: gain kv = (vehicle mass) / τ_v
    steering_bandwidth     ω_s     [rad/s]  steering servo: kp = (knuckle inertia) · ω_s², critically damped
    steering_torque        -       [N·m]    largest torque of one knuckle servo
    """

    # ASSUMPTION: 2,000 N·m at r = 0.25 m is 8 kN at the rim, close to the traction the rear axle can
    # take (0.8 · 55 % · 2.5 t · g ≈ 10.8 kN) and in the 5-10 kN drawbar-pull range of this class.
    drive_torque: float = 2000.0
    # The paper's v_max = 4 m/s (14.4 km/h), below the 15-25 km/h governors of real tractors.
    top_speed: float = 4.0
    # ASSUMPTION: 1 m/s² for a loaded baggage train; the paper's key variable, sweep it.
    acceleration: float = 1.0
    # ASSUMPTION: a firm service stop of 2.5 m/s², below what the brakes deliver from 4 m/s on both presets
    # (identified: 2-cart 4.0, 4-cart 2.9 m/s², pj_mujoco/model/data/identified_braking.json), so that the train
    # follows the ramp; a loaded train's comfortable stop (UNECE R13's type-0 floor for goods vehicles is 5).
    deceleration: float | None = 2.5
    # ASSUMPTION: 35 °/s at the road wheels, a brisk power steering.
    steering_rate: float = math.radians(35.0)
    steering_acceleration: float = math.inf
    # Speed servo lag 0.2 s: fast against the 3 s ramp to 3 m/s. Measured (benchmarks/bench_physics.py):
    # with 0.1 s the tractor's speed rings against the carts at the start of a ramp, peak acceleration
    # 1.02 a_max at dt = 5 ms, 1.2 at 10 ms, 1.9 at 20 ms; with 0.2 s it stays at 1.00 up to 10 ms.
    speed_time_constant: float = 0.2
    # Steering servo at 20 rad/s (3 Hz): ten times faster than the 35 °/s ramps need.
    steering_bandwidth: float = 20.0
    # ASSUMPTION: hydraulic power steering, 1 kN·m per knuckle.
    steering_torque: float = 1000.0

    def __post_init__(self) -> None:
        owner = "ActuatorLimits"
        _positive(owner, drive_torque=self.drive_torque, top_speed=self.top_speed,
                  acceleration=self.acceleration, steering_rate=self.steering_rate,
                  speed_time_constant=self.speed_time_constant, steering_bandwidth=self.steering_bandwidth,
                  steering_torque=self.steering_torque)
        _require(isinstance(self.steering_acceleration, int | float) and self.steering_acceleration > 0,
                 owner, "steering_acceleration", self.steering_acceleration, "a number > 0 (inf = no limit)")
        _require(self.deceleration is None or (isinstance(self.deceleration, int | float) and self.deceleration > 0),
                 owner, "deceleration", self.deceleration, "a number > 0 (inf = no limit) or None")


@dataclass(frozen=True)
class BrakeSpec:
    """Service brakes of the tractor: friction brakes on its wheels, applied by one pedal.

    front_torque       T_f    [N·m]  largest brake torque on one front wheel; 0 = the front axle is unbraked
    rear_torque        T_r    [N·m]  largest brake torque on one rear wheel; 0 = the rear axle is unbraked
    fade_speed         v_f    [m/s]  rim speed below which the torque fades linearly to 0 (a locked brake's
                                     static friction, modelled as a stiff damper: k = T·r / v_f [N·m·s/rad])
    time_constant      τ_b    [s]    first-order build-up of the brake pressure after a pedal change
    full_pedal_excess  Δv_b   [m/s]  the brake controller's span: the pedal goes from 0 to 1 while the excess
                                     of the rim speed over the speed command grows by this much beyond the
                                     excess at which the drive servo saturates (`braking.brake_pedal`)

    Carts have no service brakes (ASSUMPTION: baggage carts of the IATA AHM 970/971 class have a parking
    brake that the drawbar applies when it is raised, none that acts while towed): the tractor stops the
    train, so the train's deceleration falls with the number of carts.

    Sizing. The standards give no one number for this class: ISO 6292:2020, the brake standard of towing
    tractors up to 66.75 kN drawbar pull, and ASME B56.9 §4.3 rate a tow tractor's brakes by stopping distance
    or by brake drawbar drag for a stated towed load on a dry level floor. The road-vehicle figure is UNECE
    Regulation No. 13, Annex 4 (type-0 test): a mean fully developed deceleration (MFDD) of at least
    5.0 m/s² for goods vehicles (category N), stopping distance ≤ 0.15·v + v²/130 (v in km/h). The presets
    size the brakes to the adhesion left on each axle: the rear axle already brakes through the drive servo
    (8 kN, `ActuatorLimits.drive_torque`), about what it can transmit while braking, so the friction brakes
    act on the front wheels, whose load grows while braking. Tractor: 8 kN of front brakes + 8 kN of drive on
    2.5 t is 6.4 m/s², above the R13 figure and below the adhesion limit μ·g = 7.8 m/s²; the train's
    identified MFDD is about 4.0 m/s² with 2 empty carts and 2.9 m/s² with 4 (`braking.identify_braking`,
    pj_mujoco/model/data/identified_braking.json). Measured with 2 carts: rear brakes on top of the drive make
    the rear wheels slip and lower the MFDD (front 750 N·m per wheel: 3.30 m/s² with 250 N·m per rear wheel,
    2.97 with 500; front 1,000 N·m and no rear brakes: 4.01), so the rear axle has none.
    """

    # ASSUMPTION: 1,000 N·m per front wheel, 4 kN at r = 0.25 m. The front wheels carry 45 % of the
    # tractor's weight (5.5 kN each) and about 1.9 kN more each at 4 m/s² of braking with 2 carts pushing
    # (load transfer (m·a·h + F_push·r) / l0 = 3.9 kN): they lock at μ·N·r ≈ 0.8 · 7.4 kN · 0.25 m ≈
    # 1.5 kN·m, so the brake stays below lock-up on dry pavement.
    front_torque: float = 1000.0
    # The rear axle brakes through the drive servo only (see the class docstring).
    rear_torque: float = 0.0
    # ASSUMPTION: 0.1 m/s; a numerical stand-in for static brake friction, small against the 4 m/s a stop
    # starts from (the torque is full above 2.5 % of it).
    fade_speed: float = 0.1
    # ASSUMPTION: 0.1 s pressure build-up of a hydraulic service brake with a power booster.
    time_constant: float = 0.1
    # ASSUMPTION: full pedal 0.5 m/s beyond the drive servo's saturation.
    full_pedal_excess: float = 0.5

    def __post_init__(self) -> None:
        owner = "BrakeSpec"
        _non_negative(owner, front_torque=self.front_torque, rear_torque=self.rear_torque)
        _require(self.front_torque > 0 or self.rear_torque > 0, owner, "front_torque", self.front_torque,
                 "> 0 N·m where rear_torque is 0 (a brake on no wheel is VehicleSpec.brakes = None)")
        _positive(owner, fade_speed=self.fade_speed, time_constant=self.time_constant,
                  full_pedal_excess=self.full_pedal_excess)

    @property
    def axles(self) -> dict[str, float]:
        """{"front" / "rear": T [N·m]} of the braked axles only."""
        return {axle: torque for axle, torque in (("front", self.front_torque), ("rear", self.rear_torque))
                if torque > 0}


@dataclass(frozen=True)
class FrictionSpec:
    """Wheel-ground contact. MuJoCo friction is Coulomb with soft-constraint creep, not a tyre model.

    sliding          μ      [-]   Coulomb friction of rubber on dry concrete/asphalt
    contact_timeconst -     [s]   solref time constant of the wheel contacts (stiffness)
    contact_dampratio -     [-]   solref damping ratio of the wheel contacts
    """

    # Rubber on dry concrete: 0.7-0.9.
    sliding: float = 0.8
    # MuJoCo's default 0.02 s: penetration under a 6 kN wheel load is a few mm; at dt <= 10 ms it is
    # resolved without the timeconst >= 2·dt clamp.
    contact_timeconst: float = 0.02
    contact_dampratio: float = 1.0

    def __post_init__(self) -> None:
        _positive("FrictionSpec", sliding=self.sliding, contact_timeconst=self.contact_timeconst,
                  contact_dampratio=self.contact_dampratio)


@dataclass(frozen=True)
class VehicleSpec:
    """A baggage tractor towing carts front to back.

    carts        (CartSpec, ...)  1..5 carts, the first hooked to the tractor
    brakes       BrakeSpec | None the tractor's service brakes; None = none, the drive servo is the only brake
    wheel_shape  -                the wheels' collision geom (`WHEEL_SHAPES`): "sphere" (the presets': one contact
                                  point under the wheel centre), "cylinder" (the tyre's true shape: several contact
                                  points across its width) or "ellipsoid" (radius r in the wheel plane, half the
                                  tyre width across it); the visual tyre is a cylinder whatever the choice
    """

    tractor: TractorSpec = field(default_factory=TractorSpec)
    carts: tuple[CartSpec, ...] = (CartSpec(), CartSpec())
    actuators: ActuatorLimits = field(default_factory=ActuatorLimits)
    friction: FrictionSpec = field(default_factory=FrictionSpec)
    brakes: BrakeSpec | None = field(default_factory=BrakeSpec)
    wheel_shape: str = "sphere"

    def __post_init__(self) -> None:
        object.__setattr__(self, "carts", tuple(self.carts))
        _require(self.wheel_shape in WHEEL_SHAPES, "VehicleSpec", "wheel_shape", self.wheel_shape,
                 f"one of {', '.join(WHEEL_SHAPES)}")
        _require(1 <= len(self.carts) <= MAX_CARTS, "VehicleSpec", "carts", len(self.carts),
                 f"1..{MAX_CARTS} carts (2 kinematic trailers each, at most {MAX_TRAILERS})")
        for k, cart in enumerate(self.carts):
            _require(isinstance(cart, CartSpec), "VehicleSpec", f"carts[{k}]", cart, "a CartSpec")
        for name, kind in (("tractor", TractorSpec), ("actuators", ActuatorLimits), ("friction", FrictionSpec)):
            _require(isinstance(getattr(self, name), kind), "VehicleSpec", name, getattr(self, name),
                     f"a {kind.__name__}")
        _require(self.brakes is None or isinstance(self.brakes, BrakeSpec), "VehicleSpec", "brakes", self.brakes,
                 "a BrakeSpec or None (no service brakes)")

    @property
    def n_carts(self) -> int:
        return len(self.carts)

    @property
    def total_mass(self) -> float:
        """Mass of the whole train with wheels [kg]."""
        tractor = self.tractor.mass + 4 * self.tractor.wheel_mass
        carts = sum(c.dolly_mass + c.body_mass + c.payload_mass + 4 * c.wheel_mass for c in self.carts)
        return tractor + carts

    def with_hitch_offset(self, offset: float) -> VehicleSpec:
        """A copy with every hitch (tractor's and carts') `offset` metres behind its axle."""
        return dataclasses.replace(
            self,
            tractor=dataclasses.replace(self.tractor, hitch_offset=offset),
            carts=tuple(dataclasses.replace(c, hitch_offset=offset) for c in self.carts),
        )

    def without_brakes(self) -> VehicleSpec:
        """A copy without service brakes: the drive servo is the only brake."""
        return dataclasses.replace(self, brakes=None)

    def with_carts(self, n: int) -> VehicleSpec:
        """A copy with n carts like the first."""
        _require(is_integer(n) and 1 <= n <= MAX_CARTS, "VehicleSpec", "carts", n,
                 f"an integer number of carts in 1..{MAX_CARTS}")
        return dataclasses.replace(self, carts=(self.carts[0],) * n)


PRESETS: dict[str, VehicleSpec] = {
    # The paper's two Gazebo HAVs (section 5.3): a tractor with 2 carts (4 kinematic trailers) and
    # with 4 carts (8 kinematic trailers). Both with on-axle hitches, see TractorSpec.hitch_offset.
    "baggage-2cart": VehicleSpec(carts=(CartSpec(),) * 2),
    "baggage-4cart": VehicleSpec(carts=(CartSpec(),) * 4),
    # The same tractor and carts with 1 and 3 carts, for the validation study's fleets of 1-4 carts.
    "baggage-1cart": VehicleSpec(carts=(CartSpec(),) * 1),
    "baggage-3cart": VehicleSpec(carts=(CartSpec(),) * 3),
}

DEFAULT_PRESET = "baggage-2cart"
"""The vehicle of a scenario HAV that names no `preset` (physics scene, actuated twin)."""


def preset(name: str) -> VehicleSpec:
    """The named vehicle preset; unknown names raise ValueError listing the known ones."""
    try:
        return PRESETS[name]
    except KeyError:
        raise ValueError(f"unknown vehicle preset {name!r}; known presets: {sorted(PRESETS)}") from None


def joint_stops(spec: VehicleSpec) -> list[tuple[str, float]]:
    """(name, stop [rad]) of every yaw joint stop of the vehicle: per cart its hitch and its turntable."""
    stops = []
    for k, cart in enumerate(spec.carts):
        for role, limit in (("hitch", cart.hitch_yaw_limit), ("turntable", cart.turntable_limit)):
            if limit is not None:
                stops.append((f"cart{k}/{role}", limit))
    return stops


def kinematic_lengths(spec: VehicleSpec) -> tuple[float, ...]:
    """(l0, l1, ..., l_2n) [m]: tractor wheelbase, then per cart drawbar and body wheelbase.

    Exact for on-axle hitches (every hitch_offset 0); with offsets the hitch points sit behind the axles
    and the on-axle chain with these lengths is an approximation (module docstring).
    """
    lengths = [spec.tractor.wheelbase]
    for cart in spec.carts:
        lengths += [cart.drawbar_length, cart.wheelbase]
    return tuple(lengths)


def hitch_offsets(spec: VehicleSpec) -> tuple[float, ...]:
    """(a_0, ..., a_{2n-1}) [m]: how far behind each segment's rear axle the next segment hooks on.

    Segment 0 is the tractor (a_0 = its hitch_offset); a drawbar segment carries its turntable exactly
    over its axle (offset 0); a cart body passes on its rear hitch_offset. The last body has no hitch.
    """
    offsets = [spec.tractor.hitch_offset]
    for k, cart in enumerate(spec.carts):
        offsets.append(0.0)
        if k + 1 < spec.n_carts:
            offsets.append(cart.hitch_offset)
    return tuple(offsets)


def to_hav_geometry(spec: VehicleSpec) -> HAVGeometry:
    """The pj_core HAV geometry of this vehicle (2 kinematic trailers per cart)."""
    return HAVGeometry(lengths=kinematic_lengths(spec))


def steady_state_articulation(lengths, offsets, radius: float) -> tuple[float, ...]:
    """δ_1..δ_N [rad] of a chain that has settled on a left turn, the tractor's rear axle on a circle of
    `radius` R_0 [m] (R_0 = l0 / tan φ); negate for a right turn.

    Segment j's rear axle moves along its heading on a circle of radius R_{j}; its hitch, a_j behind the
    axle, moves on R_h = sqrt(R_j² + a_j²) in a direction turned outward by atan(a_j / R_j). Trailer j+1
    of length l trails that direction by asin(l / R_h) and its axle runs on sqrt(R_h² − l²), so

        δ_{j+1} = −(atan(a_j / R_j) + asin(l_{j+1} / R_h))

    which for a_j = 0 is the on-axle −asin(l / R_j) of eq. 2's fixed point. lengths: (l0, ..., lN);
    offsets: (a_0, ..., a_{N−1}) (see `hitch_offsets`). Raises ValueError where no steady state exists
    (the turn is tighter than R_min: some l ≥ R_h).
    """
    angles = []
    r = float(radius)
    for j, length in enumerate(lengths[1:]):
        a = float(offsets[j])
        r_hitch = math.hypot(r, a)
        if not length < r_hitch:
            raise ValueError(f"no steady state: trailer {j + 1} (l = {length} m) is longer than its hitch's "
                             f"turning radius {r_hitch:.3f} m; turn wider than R_min")
        angles.append(-(math.atan2(a, r) + math.asin(length / r_hitch)))
        r = math.sqrt(r_hitch * r_hitch - length * length)
    return tuple(angles)

"""The repository's models/ folder, laid out the way MuJoCo Menagerie lays out a robot.

    models/
    ├─ baggage_2cart/   model.xml   the vehicle alone: compiler, options, its default classes, bodies,
    │                               actuators, tracking camera; names without a namespace ("tractor", "drive")
    │                   scene.xml   the arena: <include file="model.xml"/>, apron, sun, overview camera
    │                   README.md   what it is, where its numbers come from, what was measured on it
    ├─ baggage_4cart/   the same for the 4-cart preset
    └─ fleet_3/         scene.xml   three baggage_2cart vehicles, each ../baggage_2cart/model.xml attached
                                    (MJCF <attach>) under v0/, v1/, v2/: the names pj_mujoco.sim.state reads
                        README.md

Everything here is generated from `pj_mujoco.model.vehicle_spec` and the identified data in `pj_mujoco/model/data/`
(`pj mjcf --regenerate-models models`); tests/test_mjcf.py fails when models/ differs from what this
writes now. MjSpec writes no <include> or <attach>: the arena is written by MjSpec and the two elements
are put into its XML here.
"""

from __future__ import annotations

import math
from pathlib import Path
from xml.etree import ElementTree

import mujoco
import numpy as np

from pj_mujoco.model import mjcf
from pj_mujoco.model.identified import START_SPEED, stored_braking, stored_identifications
from pj_mujoco.model.vehicle_spec import VehicleSpec, kinematic_lengths, preset

VEHICLES = {"baggage_2cart": "baggage-2cart", "baggage_4cart": "baggage-4cart"}
"""models/ folder -> vehicle preset."""

FLEET_FOLDER, FLEET_VEHICLE, FLEET_SIZE = "fleet_3", "baggage_2cart", 3
"""The fleet scene: FLEET_SIZE vehicles of models/FLEET_VEHICLE parked side by side."""


def vehicle_file(spec: VehicleSpec, name: str) -> mujoco.MjSpec:
    """model.xml: the vehicle alone (`mjcf.vehicle_model`) with the solver options it is meant to run with."""
    model = mjcf.vehicle_model(spec)
    model.modelname = name
    mjcf.set_options(model)
    return model


def _xml_with(arena: mujoco.MjSpec, insert) -> str:
    """The arena's XML with `insert(root)` applied to its element tree, indented as MuJoCo indents."""
    root = ElementTree.fromstring(arena.to_xml())
    insert(root)
    ElementTree.indent(root, space="  ")
    return ElementTree.tostring(root, encoding="unicode") + "\n"


def scene_file(spec: VehicleSpec, name: str) -> str:
    """scene.xml: an arena around the straight vehicle at the origin that includes model.xml."""
    box = mjcf._vehicle_extent(spec, (0.0, 0.0, 0.0))
    arena, _ = mjcf.arena_spec([spec], box[0], box[1], name=f"{name} scene")

    def include(root: ElementTree.Element) -> None:
        root.insert(0, ElementTree.Element("include", file="model.xml"))

    return _xml_with(arena, include)


def fleet_scene_file(spec: VehicleSpec, n: int, vehicle_folder: str, name: str) -> str:
    """scene.xml of a fleet: `n` copies of ../`vehicle_folder`/model.xml side by side, attached under v{i}/."""
    poses = mjcf.side_by_side_poses(n, spec)
    boxes = np.array([mjcf._vehicle_extent(spec, pose) for pose in poses])
    arena, _ = mjcf.arena_spec([spec] * n, boxes[:, 0].min(axis=0), boxes[:, 1].max(axis=0), name=name)
    mjcf.set_options(arena)

    def attach(root: ElementTree.Element) -> None:
        asset = root.find("asset")
        if asset is None:
            asset = ElementTree.SubElement(root, "asset")
        ElementTree.SubElement(asset, "model", name=vehicle_folder, file=f"../{vehicle_folder}/model.xml")
        world = root.find("worldbody")
        for i, (x, y, heading) in enumerate(poses):
            if heading != 0.0:
                raise ValueError(f"fleet_scene_file: pose {i} turns ({heading} rad); the fleet stands heading +x")
            frame = ElementTree.SubElement(world, "frame", pos=f"{x:g} {y:g} 0")
            ElementTree.SubElement(frame, "attach", model=vehicle_folder, body="tractor",
                                   prefix=mjcf.VehicleNames(i).prefix)

    return _xml_with(arena, attach)


def _deg(angle: float) -> str:
    return f"{math.degrees(angle):.0f}°"


def _table(header: tuple[str, str], rows: list[tuple[str, str]]) -> str:
    lines = [f"| {header[0]} | {header[1]} |", "|---|---|"]
    return "\n".join(lines + [f"| {label} | {text} |" for label, text in rows])


def vehicle_readme(folder: str, preset_name: str) -> str:
    """README.md of a vehicle folder: files, dimensions, provenance and the identified open-loop numbers."""
    spec = preset(preset_name)
    t, cart, limits = spec.tractor, spec.carts[0], spec.actuators
    servo = stored_identifications()[preset_name]
    braked, drive_only = stored_braking(preset_name), stored_braking(preset_name, brakes=False)
    lengths = ", ".join(f"{v:g}" for v in kinematic_lengths(spec))
    brakes = "none" if spec.brakes is None else \
        f"{spec.brakes.front_torque:,.0f} N·m per front wheel, pressure build-up {spec.brakes.time_constant:g} s"
    vehicle = _table(("part", "numbers"), [
        ("tractor", f"wheelbase l0 = {t.wheelbase:g} m, track {t.track:g} m, wheels r = {t.wheel_radius:g} m, "
                    f"{t.mass + 4 * t.wheel_mass:,.0f} kg with wheels; Ackermann steering up to φ_max = "
                    f"{_deg(t.steering_range)} (bicycle angle); driven rear axle, open differential"),
        ("each cart", f"drawbar {cart.drawbar_length:g} m (hitch eye to the dolly axle on a turntable), wheelbase "
                      f"{cart.wheelbase:g} m, wheels r = {cart.wheel_radius:g} m; {cart.body_mass:g} kg body + "
                      f"{cart.dolly_mass:g} kg dolly + 4 × {cart.wheel_mass:g} kg wheels, payload "
                      f"{cart.payload_mass:g} kg; passive yaw at the hitch (stop ±{_deg(cart.hitch_yaw_limit)}) and "
                      f"the turntable (stop ±{_deg(cart.turntable_limit)}), pitch play at the hitch"),
        ("train", f"{spec.total_mass:,.0f} kg; kinematic lengths (l0, l1, …) = ({lengths}) m; every hitch on its "
                  "axle (the kinematic model's assumption)"),
        ("actuators", f"`drive`: velocity servo on the differential, ctrl = rim speed [m/s], "
                      f"{limits.drive_torque:,.0f} N·m; `steer_left` / `steer_right`: position servos on the "
                      f"knuckles [rad]; service brakes: {brakes}"),
        ("controller-side limits", f"top speed {limits.top_speed:g} m/s, acceleration {limits.acceleration:g} m/s², "
                                   f"deceleration {limits.deceleration:g} m/s², steering rate "
                                   f"{_deg(limits.steering_rate)}/s"),
        ("contact", f"each wheel a sphere (sphere-plane contact, μ = {spec.friction.sliding:g}); everything else "
                    "drawn only (class `visual`, group 2: no contact, no mass; the bodies carry explicit inertia)"),
    ])

    def stop(response) -> str:
        return (f"{response.deceleration:.2f} m/s², {response.stopping_distance:.2f} m, "
                f"{response.stopping_time:.2f} s")

    measured = _table(("response", "value"), [
        ("speed servo: first-order lag τ_v, dead time, gain",
         f"{servo.speed_lag:.3f} s, {servo.speed_delay:.2f} s, {servo.speed_gain:.3f}"),
        ("steering servo: lag, dead time, gain",
         f"{servo.steering_lag:.3f} s, {servo.steering_delay:.2f} s, {servo.steering_gain:.3f}"),
        ("full-drive acceleration (force-limited)", f"{servo.drive_acceleration:.2f} m/s²"),
        (f"stop from {START_SPEED:g} m/s with the service brakes: deceleration, distance, time", stop(braked)),
        (f"stop from {START_SPEED:g} m/s on the drive servo alone", stop(drive_only)),
    ])
    return f"""# Baggage tractor with {spec.n_carts} carts (`{preset_name}`)

An electric airport baggage tractor towing {spec.n_carts} baggage carts, for MuJoCo. Generated by
`pj mjcf --regenerate-models models` from the preset `{preset_name}` in `pj_mujoco/model/vehicle_spec.py`; do not
edit by hand (a test fails when this folder differs from what the generator writes).

| file | what |
|---|---|
| `model.xml` | the vehicle alone: compiler, options, default classes, bodies, actuators, the tracking camera `track` |
| `scene.xml` | `<include file="model.xml"/>` on an apron with a light and the camera `overview` |

```bash
pj view models/{folder}/scene.xml                    # MuJoCo's viewer (needs a display)
pj view models/{folder}/scene.xml --png {folder}.png # offscreen
python -m mujoco.viewer --mjcf=models/{folder}/scene.xml
```

## The vehicle

{vehicle}

## Provenance

The paper (PREVENT-JACK) gives no dimensions for its baggage vehicles. The numbers follow the class of
small electric baggage tractors (TUG/Textron MA-series, TLD JET, Charlatte T-series: 2–3.5 t, 1.5–2 m
wheelbase, 8–10 in wheels, governed to 15–25 km/h) and covered baggage carts of the IATA AHM 970/971
class (bed about 3 × 1.5 m, tare 500–750 kg, 8 in wheels, front axle on a turntable steered by the
drawbar). Each number has its reason beside it in `pj_mujoco/model/vehicle_spec.py`; numbers chosen within
those ranges rather than read off a data sheet are marked ASSUMPTION there. The look (seat, roll bar,
hood) is drawn after the same class and enters no physics. More in `docs/physics_model.md`.

## Measured open loop (MuJoCo, {servo.timestep * 1000:g} ms timestep)

Identified from this model by `pj identify --vehicles {preset_name}` (`pj_mujoco/model/data/identified_actuators.json`)
and `pj mjcf --identify-braking` (`pj_mujoco/model/data/identified_braking.json`):

{measured}

License: MIT (the repository's `LICENSE`).
"""


def fleet_readme(folder: str, vehicle_folder: str, n: int) -> str:
    return f"""# A fleet of {n} baggage tractors

{n} copies of `../{vehicle_folder}/model.xml` (see its README for the vehicle, its sources and its measured
numbers) parked side by side, heading +x, attached with MJCF `<attach>` under the namespaces `v0/` …
`v{n - 1}/`, the names the testbed's `pj_mujoco.sim.state` reads. Generated by `pj mjcf --regenerate-models
models`; do not edit by hand.

```bash
pj view models/{folder}/scene.xml --png {folder}.png
```

License: MIT (the repository's `LICENSE`).
"""


def generated_models() -> dict[str, str]:
    """Every file of the repository's models/ (path relative to it -> text), as generated now."""
    files: dict[str, str] = {}
    for folder, preset_name in VEHICLES.items():
        spec = preset(preset_name)
        files[f"{folder}/model.xml"] = vehicle_file(spec, folder).to_xml()
        files[f"{folder}/scene.xml"] = scene_file(spec, folder)
        files[f"{folder}/README.md"] = vehicle_readme(folder, preset_name)
    files[f"{FLEET_FOLDER}/scene.xml"] = fleet_scene_file(preset(VEHICLES[FLEET_VEHICLE]), FLEET_SIZE, FLEET_VEHICLE,
                                                          FLEET_FOLDER)
    files[f"{FLEET_FOLDER}/README.md"] = fleet_readme(FLEET_FOLDER, FLEET_VEHICLE, FLEET_SIZE)
    return files


def write_models(directory: Path) -> list[Path]:
    """(Re)write every generated file into `directory`; returns the paths written."""
    written = []
    for relative, text in generated_models().items():
        path = Path(directory) / relative
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text, encoding="utf-8")
        written.append(path)
    return written

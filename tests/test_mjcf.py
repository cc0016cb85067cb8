"""The MJCF generator, the vehicle specs and the `pj mjcf` / `pj view` commands."""

from __future__ import annotations

import argparse
import dataclasses
import math
import os
import subprocess
import sys
from pathlib import Path
from xml.etree import ElementTree

import mujoco
import numpy as np
import pytest

from pj_app.commands import mjcf as mjcf_command
from pj_app.commands import view as view_command
from pj_core.actuation import CommandShaper
from pj_core.vehicle import axle_positions
from pj_mujoco.model import files as model_files
from pj_mujoco.model import mjcf
from pj_mujoco.model.ackermann import ackermann_angles, bicycle_angle
from pj_mujoco.model.vehicle_spec import (
    PRESETS,
    ActuatorLimits,
    BrakeSpec,
    CartSpec,
    FrictionSpec,
    TractorSpec,
    VehicleSpec,
    kinematic_lengths,
    preset,
    to_hav_geometry,
)
from pj_mujoco.sim import state

REPO = Path(__file__).resolve().parents[1]


def warnings_of(data: mujoco.MjData) -> dict[str, int]:
    """Every MuJoCo warning that fired, by name."""
    return {mujoco.mjtWarning(i).name: int(w.number) for i, w in enumerate(data.warning) if w.number}


# ------------------------------------------------------------------------------------ every model


MODEL_FILES = model_files.generated_models()
SCENES = sorted(path for path in MODEL_FILES if path.endswith("scene.xml"))
XML_FILES = sorted(path for path in MODEL_FILES if path.endswith(".xml"))


@pytest.fixture(scope="module")
def written_models(tmp_path_factory) -> Path:
    """The generated models/ folder, written into a temporary folder (scene.xml files include model.xml)."""
    folder = tmp_path_factory.mktemp("models")
    model_files.write_models(folder)
    return folder


def _drive_and_steer(model: mujoco.MjModel, data: mujoco.MjData, speed: float, steering: float) -> None:
    """Every vehicle's drive at `speed` [m/s] and both knuckles at `steering` [rad], by actuator name."""
    for i in range(model.nu):
        name = model.actuator(i).name
        if name.endswith("drive"):
            data.ctrl[i] = speed
        elif "steer_" in name:
            data.ctrl[i] = steering


@pytest.mark.parametrize("scene", SCENES)
def test_every_scene_in_models_compiles_and_steps_two_seconds_without_warnings(scene, written_models):
    model = mujoco.MjModel.from_xml_path(str(written_models / scene))
    data = mujoco.MjData(model)
    _drive_and_steer(model, data, 2.0, 0.2)
    while data.time < 2.0:
        mujoco.mj_step(model, data)
    assert warnings_of(data) == {}
    assert np.all(np.isfinite(data.qpos))
    assert data.qpos[0] > 1.0  # the first tractor drove off


def test_models_directory_holds_exactly_what_the_generator_writes_now():
    models = REPO / "models"
    on_disk = sorted(str(p.relative_to(models)) for p in models.rglob("*") if p.is_file())
    assert on_disk == sorted(MODEL_FILES), "run `pj mjcf --regenerate-models models`"
    for relative, text in MODEL_FILES.items():
        assert (models / relative).read_text() == text, \
            f"models/{relative} is stale: run `pj mjcf --regenerate-models models`"


@pytest.mark.parametrize(("scene", "build"), [
    ("baggage_2cart/scene.xml", lambda: mjcf.vehicle_spec_model(preset("baggage-2cart"))),
    ("baggage_4cart/scene.xml", lambda: mjcf.vehicle_spec_model(preset("baggage-4cart"))),
    ("fleet_3/scene.xml", lambda: mjcf.fleet_spec(preset("baggage-2cart"),
                                                  mjcf.side_by_side_poses(3, preset("baggage-2cart")))),
])
def test_a_scene_in_models_drives_as_the_generators_own_model(scene, build, written_models):
    """model.xml + scene.xml (include / attach) hold the physics of the model the testbed builds in memory."""
    models = [mujoco.MjModel.from_xml_path(str(written_models / scene)), build().compile()]
    assert len({(m.nbody, m.njnt, m.nu, m.ntendon, m.ncam) for m in models}) == 1
    np.testing.assert_array_equal(models[0].body_mass, models[1].body_mass)
    np.testing.assert_array_equal(models[0].opt.timestep, models[1].opt.timestep)
    qpos = []
    for model in models:
        data = mujoco.MjData(model)
        _drive_and_steer(model, data, 2.0, 0.3)
        for _ in range(300):
            mujoco.mj_step(model, data)
        qpos.append(data.qpos.copy())
    # MJCF text keeps 6 significant digits (MjSpec.to_xml), so the file's numbers differ from the in-memory ones
    # by ~1e-6 relative: after 3 s of driving that stays below 1 µm and 1 µrad (measured: 0.2 µm).
    np.testing.assert_allclose(qpos[0], qpos[1], rtol=0, atol=1e-6)


def test_a_vehicle_folder_has_a_readme_with_its_identified_numbers():
    from pj_mujoco.model.identified import stored_identifications

    for folder, preset_name in model_files.VEHICLES.items():
        readme = MODEL_FILES[f"{folder}/README.md"]
        lag = stored_identifications()[preset_name].speed_lag
        assert f"`{preset_name}`" in readme and "## Provenance" in readme
        assert f"{lag:.3f} s" in readme


@pytest.mark.parametrize("name", sorted(PRESETS))
def test_every_cart_has_a_hitch_and_a_turntable_joint(name):
    spec = preset(name)
    model = mjcf.fleet_spec(spec, mjcf.side_by_side_poses(2, spec)).compile()
    for i in range(2):
        names = mjcf.VehicleNames(i)
        for k in range(spec.n_carts):
            for joint in ("hitch", "hitch_pitch", "turntable"):
                index = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, names.cart(k, joint))
                assert index >= 0, names.cart(k, joint)
                assert model.jnt_type[index] == mujoco.mjtJoint.mjJNT_HINGE
                # Passive: no actuator drives it, and damping/armature keep it stable.
                assert model.dof_damping[model.jnt_dofadr[index]] > 0
                assert model.dof_armature[model.jnt_dofadr[index]] > 0
    assert mjcf.VehicleNames(3).cart(2, "turntable") == "v3/cart2/turntable"


def test_the_tractor_has_ackermann_knuckles_a_differential_a_drive_two_steering_servos_and_front_brakes():
    model = mjcf.vehicle_spec_model(preset("baggage-2cart")).compile()
    names = mjcf.VehicleNames(0)
    tendon = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_TENDON, names.differential)
    assert tendon >= 0
    adr, num = model.tendon_adr[tendon], model.tendon_num[tendon]
    assert list(model.wrap_prm[adr:adr + num]) == [0.5, 0.5]  # open differential
    actuators = {model.actuator(i).name for i in range(model.nu)}
    brakes = {names.brake("front", "left"), names.brake("front", "right")}  # the presets brake the front axle
    assert actuators == {names.drive, names.steer("left"), names.steer("right"), *brakes}
    steer = model.actuator(names.steer("left"))
    assert model.actuator_ctrlspec[steer.id] == mujoco.mjtCtrlInput.mjINPUT_POS  # pid + slewmax: pos input only
    assert model.actuator(names.drive).forcelimited[0] and steer.forcelimited[0]


def test_each_service_brake_sits_on_its_front_wheel_hinge_in_the_vehicles_own_class():
    spec = preset("baggage-2cart")
    model = mjcf.fleet_spec(spec, [(0, 0, 0), (0, 5, 0)]).compile()
    torque = spec.brakes.front_torque
    gain = torque * spec.tractor.wheel_radius / spec.brakes.fade_speed
    root = ElementTree.fromstring(mjcf.fleet_spec(spec, [(0, 0, 0), (0, 5, 0)]).to_xml())
    for i in (0, 1):
        names = mjcf.VehicleNames(i)
        for side in ("left", "right"):
            brake = model.actuator(names.brake("front", side))
            assert model.joint(int(brake.trnid[0])).name == names.tractor(f"wheel_front_{side}")
            assert list(brake.ctrlrange) == [0.0, 1.0] and list(brake.forcerange) == [-torque, torque]
            assert list(brake.gainprm[:3]) == [0.0, 0.0, -gain]  # force = act · (−k · q̇)
            assert brake.dyntype[0] == mujoco.mjtDyn.mjDYN_FILTEREXACT and brake.dynprm[0] == spec.brakes.time_constant
            element = root.find(f".//general[@name='{names.brake('front', side)}']")
            assert element.get("class") == f"v{i}/brake_front" and set(element.keys()) == {"name", "class", "joint"}
        assert mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_ACTUATOR, names.brake("rear", "left")) < 0
    unbraked = mjcf.vehicle_spec_model(spec.without_brakes()).compile()
    assert not any("brake" in unbraked.actuator(i).name for i in range(unbraked.nu))
    assert state.vehicle_handles(unbraked, 0).brakes == ()


def test_a_full_brake_opposes_the_wheel_spin_up_to_its_torque_and_fades_to_zero_at_standstill():
    spec = preset("baggage-2cart")
    model = mjcf.vehicle_spec_model(spec).compile()
    data = mujoco.MjData(model)
    names = mjcf.VehicleNames(0)
    brake = model.actuator(names.brake("front", "left"))
    dof = model.jnt_dofadr[model.joint(names.tractor("wheel_front_left")).id]
    r, torque = spec.tractor.wheel_radius, spec.brakes.front_torque
    data.act[model.actuator_actadr[brake.id]] = 1.0  # the filtered pedal fully down
    for rim_speed, expected in [(4.0, -torque), (-4.0, torque), (0.0, 0.0),
                                (spec.brakes.fade_speed / 2, -torque / 2)]:
        data.qvel[dof] = rim_speed / r
        mujoco.mj_forward(model, data)
        assert data.actuator_force[brake.id] == pytest.approx(expected, rel=1e-9, abs=1e-9)


def test_contacts_are_only_between_wheels_and_ground():
    model = mjcf.fleet_spec(preset("baggage-2cart"), [(0, 0, 0), (0.5, 0.3, 0.2)]).compile()  # overlapping
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    ground = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, "ground")
    pairs = {(int(c.geom1), int(c.geom2)) for c in data.contact[:data.ncon]}
    assert pairs and all(ground in pair for pair in pairs)
    assert data.ncon == 2 * 4 * 3  # two vehicles, 4 wheels on the tractor and on each of 2 carts


@pytest.mark.parametrize("name", sorted(PRESETS))
def test_every_virtual_axle_site_is_where_pj_core_puts_that_axle(name):
    spec = preset(name)
    pose = (3.0, -2.0, 0.7)
    model = mjcf.fleet_spec(spec, [pose]).compile()
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    handles = state.vehicle_handles(model, 0)
    observed = state.read_state(model, data, handles)
    geometry = to_hav_geometry(spec)
    expected = axle_positions(np.array(pose[:2]), np.full(geometry.n_trailers + 1, pose[2]), geometry.lengths)
    np.testing.assert_allclose(observed.axles, expected, atol=1e-9)  # built from the same numbers
    np.testing.assert_allclose(observed.headings, pose[2], atol=1e-9)
    assert handles.n_trailers == 2 * spec.n_carts
    assert handles.wheelbase == pytest.approx(spec.tractor.wheelbase)
    assert handles.track == pytest.approx(spec.tractor.track)


def test_a_fleet_has_a_camera_a_light_and_goal_markers():
    spec = preset("baggage-2cart")
    poses = mjcf.side_by_side_poses(3, spec)
    model = mjcf.fleet_spec(spec, poses, goals=[(20.0, 0.0, 0.0)] * 3).compile()
    assert state.n_vehicles(model) == 3
    assert mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_CAMERA, "overview") >= 0
    assert model.nlight >= 1
    for i in range(3):
        assert mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, mjcf.VehicleNames(i).goal) >= 0
    ys = sorted(p[1] for p in poses)
    assert min(np.diff(ys)) > spec.tractor.body_size[1]  # side by side, not overlapping


def test_the_visual_geoms_change_nothing_in_the_physics():
    """Replay one seeded command sequence on a mixed fleet with every visual geom and with none: bit for bit."""
    def build() -> mujoco.MjSpec:
        return mjcf.fleet_spec([preset("baggage-2cart"), preset("baggage-4cart")], [(0.0, -5.0, 0.0), (0.0, 5.0, 0.3)],
                               goals=[(30.0, 0.0, 0.0)] * 2)

    drawn, bare = build(), build()
    dropped = mjcf.drop_drawn_geoms(bare)
    assert dropped > 100  # tyres, hubs, the tractor's panels and frame, the carts' decks and covers
    models = [drawn.compile(), bare.compile()]
    assert models[1].ngeom == models[0].ngeom - dropped
    assert not any(mjcf.is_drawn_only(geom) for geom in bare.geoms)
    ranges = models[0].actuator_ctrlrange
    commands = np.random.default_rng(3).uniform(ranges[:, 0], ranges[:, 1], size=(20, models[0].nu))
    trajectories = []
    for model in models:
        data = mujoco.MjData(model)
        qpos = []
        for step in range(600):  # 6 s, a new random command every 0.3 s
            data.ctrl[:] = commands[step // 30]
            mujoco.mj_step(model, data)
            qpos.append(data.qpos.copy())
        trajectories.append(np.array(qpos))
    assert np.abs(trajectories[0][-1] - trajectories[0][0]).max() > 1.0  # the fleet moved
    assert np.array_equal(trajectories[0], trajectories[1])


def test_every_vehicle_has_a_tracking_camera_that_follows_its_train():
    model = mjcf.fleet_spec(preset("baggage-4cart"), [(0.0, 0.0, 0.0), (0.0, 10.0, 0.5)]).compile()
    for i in range(2):
        camera = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_CAMERA, mjcf.VehicleNames(i).camera)
        assert camera >= 0
        assert model.cam_mode[camera] == mujoco.mjtCamLight.mjCAMLIGHT_TRACKCOM
        assert model.cam_bodyid[camera] == mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY,
                                                             mjcf.VehicleNames(i).tractor())


# ---------------------------------------------------------------------------------- default classes


def _mixed_fleet() -> mujoco.MjSpec:
    """A 2-cart vehicle on slippery, softer contact beside a 4-cart vehicle whose carts differ."""
    slippery = dataclasses.replace(preset("baggage-2cart"),
                                   friction=FrictionSpec(sliding=0.6, contact_timeconst=0.03))
    uneven = dataclasses.replace(preset("baggage-4cart"), carts=(
        CartSpec(), CartSpec(joint_damping=20.0, turntable_limit=None), CartSpec(hitch_yaw_limit=1.2), CartSpec()))
    return mjcf.fleet_spec([slippery, uneven], [(0.0, -4.0, 0.0), (0.0, 4.0, 0.3)], goals=[(30.0, 0.0, 0.0)] * 2)


def _xml_defaults(root: ElementTree.Element) -> dict[str, tuple[str | None, ElementTree.Element]]:
    """Every <default class=...> of a saved model: name -> (parent class name, element)."""
    found = {}

    def walk(node, parent):
        for child in node.findall("default"):
            name = child.get("class", "main")
            found[name] = (parent, child)
            walk(child, name)

    for top in root.findall("default"):
        walk(top, None)
    return found


def _class_sets(defaults, name: str | None, tag: str) -> set[str]:
    """The attributes that class `name` or one of its ancestors sets on `tag` elements."""
    attributes = set()
    while name is not None:
        parent, node = defaults[name]
        for element in node.findall(tag):
            attributes |= set(element.keys())
        name = parent
    return attributes


def test_every_vehicle_of_a_fleet_has_its_own_namespaced_default_classes():
    spec = preset("baggage-2cart")
    root = ElementTree.fromstring(mjcf.fleet_spec(spec, mjcf.side_by_side_poses(3, spec)).to_xml())
    defaults = _xml_defaults(root)
    assert {"ground", "goal"} <= set(defaults)  # the scene's
    for i in range(3):
        prefix = mjcf.VehicleNames(i).prefix
        for role in ("wheel", "wheel_spin", "steer", "hitch", "hitch_pitch", "turntable", "visual", "axle"):
            assert prefix + role in defaults, prefix + role
    assert not {"wheel", "hitch", "steer"} & set(defaults)  # no class shared between vehicles
    for element in root.find("worldbody").iter():
        name, cls = element.get("name"), element.get("class")
        if element.tag in ("geom", "joint", "site") and name and name.startswith("v") and cls is not None:
            assert cls.split("/")[0] == name.split("/")[0], (name, cls)  # a vehicle's parts name its own classes


def test_a_mixed_fleet_keeps_each_vehicles_friction_in_its_class():
    fleet = _mixed_fleet()
    model = fleet.compile()
    expected = {0: (0.6, 0.03), 1: (0.8, 0.02)}
    wheels = [model.geom(g) for g in range(model.ngeom) if model.geom(g).name.endswith("/contact")]
    assert len(wheels) == 4 * 3 + 4 * 5
    for geom in wheels:
        sliding, timeconst = expected[int(geom.name.split("/")[0][1:])]
        assert tuple(geom.friction) == (sliding, 0.0, 0.0), geom.name
        assert geom.solref[0] == timeconst, geom.name
    defaults = _xml_defaults(ElementTree.fromstring(fleet.to_xml()))
    for i, (sliding, _) in expected.items():
        assert float(defaults[f"v{i}/wheel"][1].find("geom").get("friction").split()[0]) == sliding
    # The ground takes the smallest μ, so that the max rule of contact friction leaves each wheel its own.
    assert model.geom("ground").friction[0] == 0.6


def test_a_cart_whose_joints_differ_from_the_first_gets_its_own_classes():
    model = _mixed_fleet().compile()
    names = mjcf.VehicleNames(1)
    damping = {k: model.dof_damping[model.joint(names.cart(k, "hitch")).dofadr[0]] for k in range(4)}
    assert damping == {0: 10.0, 1: 20.0, 2: 10.0, 3: 10.0}
    assert not model.jnt_limited[model.joint(names.cart(1, "turntable")).id]
    assert model.jnt_range[model.joint(names.cart(2, "hitch")).id].tolist() == [-1.2, 1.2]
    assert model.jnt_range[model.joint(names.cart(3, "hitch")).id].tolist() == pytest.approx(
        [-math.radians(100.0), math.radians(100.0)])
    defaults = _xml_defaults(ElementTree.fromstring(_mixed_fleet().to_xml()))
    assert {"v1/cart1/hitch", "v1/cart2/hitch", "v1/cart1/turntable"} <= set(defaults)
    assert "v1/cart3/hitch" not in defaults and "v0/cart1/hitch" not in defaults  # like the first cart


@pytest.mark.parametrize("label", ["mixed fleet", *XML_FILES])
def test_no_geom_joint_or_site_repeats_an_attribute_that_its_class_sets(label):
    root = ElementTree.fromstring(_mixed_fleet().to_xml() if label == "mixed fleet" else MODEL_FILES[label])
    defaults = _xml_defaults(root)
    checked = 0
    for element in root.find("worldbody").iter():
        if element.tag in ("geom", "joint", "site") and element.get("class") is not None:
            inline = set(element.keys()) - {"name", "class"}
            assert not inline & _class_sets(defaults, element.get("class"), element.tag), element.get("name")
            checked += 1
        if element.tag == "geom" and element.get("name", "").endswith("/contact"):
            assert not {"friction", "solref", "condim", "contype", "conaffinity"} & set(element.keys())
        if element.tag == "joint" and element.get("type") != "free":
            assert not {"damping", "armature", "range", "limited", "axis"} & set(element.keys()), element.get("name")
    assert checked > 0


def test_a_part_refuses_default_classes_filled_from_another_vehicle():
    model = mujoco.MjSpec()
    model.compiler.degree = False
    spec = preset("baggage-2cart")
    classes = mjcf.add_defaults(model, spec)
    other = dataclasses.replace(spec, friction=FrictionSpec(sliding=0.5))
    with pytest.raises(ValueError, match="class 'wheel' has geom friction"):
        mjcf.add_vehicle(model=model, classes=classes, names=mjcf.PART_NAMES, spec=other, pose=(0.0, 0.0, 0.0))
    damped = dataclasses.replace(spec, carts=(CartSpec(joint_damping=30.0),) * 2)
    with pytest.raises(ValueError, match="class 'hitch' has joint damping"):
        mjcf.add_vehicle(model=mujoco.MjSpec(), classes=mjcf.add_defaults(mujoco.MjSpec(), spec),
                         names=mjcf.PART_NAMES, spec=damped, pose=(0.0, 0.0, 0.0))


def test_a_vehicle_model_is_its_fleet_member_without_the_namespace():
    spec = preset("baggage-4cart")
    pose = (3.0, -2.0, 0.7)
    alone = mjcf.vehicle_model(spec, pose=pose)
    assert alone.body("tractor") is not None and alone.actuator("drive") is not None
    part = {(kind, e.name) for kind in ("bodies", "joints", "geoms", "sites", "actuators", "tendons")
            for e in getattr(alone, kind) if e.name != "world"}
    fleet = mjcf.fleet_spec(spec, [(0.0, 0.0, 0.0), pose])
    member = {(kind, e.name.removeprefix("v1/")) for kind in ("bodies", "joints", "geoms", "sites", "actuators",
                                                              "tendons")
              for e in getattr(fleet, kind) if e.name.startswith("v1/")}
    assert part == member
    model = fleet.compile()
    body = model.body(mjcf.VehicleNames(1).tractor())
    assert model.body_pos[body.id].tolist() == [3.0, -2.0, spec.tractor.wheel_radius]  # exactly the pose
    np.testing.assert_array_equal(model.body_quat[body.id], mjcf.yaw_quat(0.7))


# -------------------------------------------------------------------------------------- the specs


def test_each_cart_is_two_kinematic_trailers():
    spec = preset("baggage-4cart")
    lengths = kinematic_lengths(spec)
    cart = spec.carts[0]
    assert lengths == (spec.tractor.wheelbase,) + (cart.drawbar_length, cart.wheelbase) * 4
    geometry = to_hav_geometry(spec)
    assert geometry.n_trailers == 8
    assert 1.5 <= spec.tractor.wheelbase <= 2.0 and 2.0 <= cart.wheelbase <= 3.0 and 1.0 <= cart.drawbar_length <= 1.5


@pytest.mark.parametrize(
    ("build", "field"),
    [
        (lambda: CartSpec(drawbar_length=-1.0), "CartSpec.drawbar_length"),
        (lambda: TractorSpec(wheelbase=-1.8), "TractorSpec.wheelbase"),
        (lambda: TractorSpec(mass=0.0), "TractorSpec.mass"),
        (lambda: CartSpec(body_mass=0.0), "CartSpec.body_mass"),
        (lambda: TractorSpec(steering_range=math.radians(95.0)), "TractorSpec.steering_range"),
        (lambda: TractorSpec(steering_range=math.radians(80.0)), "TractorSpec.steering_range"),  # inner wheel > 90°
        (lambda: CartSpec(turntable_limit=4.0), "CartSpec.turntable_limit"),
        (lambda: ActuatorLimits(acceleration=0.0), "ActuatorLimits.acceleration"),
        (lambda: FrictionSpec(sliding=-0.1), "FrictionSpec.sliding"),
        (lambda: VehicleSpec(carts=(CartSpec(),) * 6), "VehicleSpec.carts"),
        (lambda: TractorSpec(wheelbase=float("nan")), "TractorSpec.wheelbase"),
        (lambda: BrakeSpec(front_torque=-1.0), "BrakeSpec.front_torque"),
        (lambda: BrakeSpec(front_torque=0.0, rear_torque=0.0), "BrakeSpec.front_torque"),
        (lambda: BrakeSpec(time_constant=0.0), "BrakeSpec.time_constant"),
        (lambda: VehicleSpec(brakes="drum"), "VehicleSpec.brakes"),
    ],
)
def test_impossible_parameters_are_refused_with_a_message_naming_the_field(build, field):
    with pytest.raises(ValueError, match=field.replace(".", r"\.")):
        build()


def test_an_unknown_preset_is_refused_with_the_list_of_known_ones():
    with pytest.raises(ValueError, match="baggage-2cart.*baggage-4cart"):
        preset("baggage-9cart")


# ------------------------------------------------------------------------------------- actuation


def test_ackermann_puts_both_front_wheels_on_circles_about_one_centre():
    wheelbase, track = 1.8, 1.15
    phi = np.radians([-50.0, -20.0, -1e-6, 0.0, 3.0, 30.0, 50.0])
    left, right = ackermann_angles(phi, wheelbase=wheelbase, track=track)
    radius = wheelbase / np.tan(phi[phi != 0])
    # The centre of turn sits on the rear-axle line at y = R: each wheel's normal must point at it.
    np.testing.assert_allclose(np.tan(left[phi != 0]) * (radius - track / 2), wheelbase, rtol=1e-12)
    np.testing.assert_allclose(np.tan(right[phi != 0]) * (radius + track / 2), wheelbase, rtol=1e-12)
    assert np.all(np.abs(np.where(phi > 0, left, right)) >= np.abs(phi))  # the inner wheel turns more
    np.testing.assert_allclose(bicycle_angle(left, right), phi, atol=1e-12)


def test_the_command_shaper_ramps_speed_and_steering_at_their_limits():
    limits = ActuatorLimits(acceleration=1.5, steering_rate=0.5)
    shaper = CommandShaper(limits, phi_max=math.radians(50.0))
    dt = 0.01
    trace = np.array([shaper.step(4.0, 0.6, dt) for _ in range(400)])
    assert np.max(np.diff(trace[:, 0])) == pytest.approx(1.5 * dt)
    assert np.max(np.abs(np.diff(trace[:, 1]))) == pytest.approx(0.5 * dt)
    assert trace[-1, 0] == 4.0 and trace[-1, 1] == pytest.approx(0.6)
    assert trace[:, 0].max() <= limits.top_speed


def test_a_steering_acceleration_limit_makes_the_rate_ramp_and_still_stops_on_target():
    limits = ActuatorLimits(steering_rate=0.6, steering_acceleration=2.0)
    shaper = CommandShaper(limits, phi_max=1.0)
    dt = 0.005
    phi = np.array([shaper.step(0.0, 0.5, dt)[1] for _ in range(1000)])
    rate = np.diff(phi) / dt
    assert np.max(np.abs(np.diff(rate))) <= 2.0 * dt + 1e-12
    assert np.max(np.abs(rate)) <= 0.6 + 1e-12
    assert phi[-1] == pytest.approx(0.5, abs=1e-12)
    # Braking is planned on the discrete grid; what is left is an overshoot below one step's a·dt².
    assert np.max(phi) - 0.5 <= 2.0 * dt * dt


def test_one_fleet_shaper_steps_every_vehicle_as_its_own_shaper_would():
    fleet_limits = [ActuatorLimits(acceleration=1.5, steering_rate=0.5),
                    ActuatorLimits(acceleration=0.8, steering_rate=0.9, steering_acceleration=3.0),
                    ActuatorLimits(top_speed=2.0)]
    fleet = CommandShaper(fleet_limits, phi_max=0.8)
    alone = [CommandShaper(limits, phi_max=0.8) for limits in fleet_limits]
    rng = np.random.default_rng(7)
    for _ in range(300):
        v_ref, phi_ref = rng.uniform(-1.0, 5.0, 3), rng.uniform(-1.0, 1.0, 3)
        speed, phi = fleet.step(v_ref, phi_ref, 0.01)
        for k, shaper in enumerate(alone):
            assert shaper.step(v_ref[k], phi_ref[k], 0.01) == (speed[k], phi[k])  # bit for bit
    assert speed.shape == phi.shape == (3,) and speed[2] <= 2.0


# ------------------------------------------------------------------------------------- commands


def _command(*argv: str) -> int:
    parser = argparse.ArgumentParser(prog="pj")
    sub = parser.add_subparsers(dest="command", required=True)
    mjcf_command.register(sub)
    view_command.register(sub)
    args = parser.parse_args(argv)
    return args.run(args)


def test_pj_mjcf_writes_a_fleet_that_loads(tmp_path):
    out = tmp_path / "fleet.xml"
    argv = ("mjcf", "--vehicle", "baggage-4cart", "--fleet", "2", "--hitch-offset", "0.4", "--out", str(out))
    assert _command(*argv) == 0
    model = mujoco.MjModel.from_xml_path(str(out))
    assert state.n_vehicles(model) == 2
    assert len(state.vehicle_handles(model, 1).segment_bodies) == 9


def test_pj_mjcf_regenerates_models_into_a_folder(tmp_path):
    assert _command("mjcf", "--regenerate-models", str(tmp_path)) == 0
    assert sorted(str(p.relative_to(tmp_path)) for p in tmp_path.rglob("*") if p.is_file()) == sorted(MODEL_FILES)


def test_pj_mjcf_refuses_an_unknown_preset_naming_the_known_ones():
    with pytest.raises(ValueError, match="known presets: \\['baggage-1cart', 'baggage-2cart', 'baggage-3cart', "
                                         "'baggage-4cart'\\]"):
        _command("mjcf", "--vehicle", "tug", "--out", "unused.xml")


def test_pj_view_renders_a_png_offscreen_or_fails_in_one_line(tmp_path):
    out = tmp_path / "fleet.png"
    script = ("import argparse, sys\n"
              "from pj_app.commands import view\n"
              "p = argparse.ArgumentParser(); s = p.add_subparsers(); view.register(s)\n"
              "a = p.parse_args(sys.argv[1:])\n"
              "try:\n    sys.exit(a.run(a))\n"
              "except ValueError as e:\n    print(f'pj view: error: {e}', file=sys.stderr); sys.exit(2)\n")
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY", "MUJOCO_GL")}
    scene = str(REPO / "models" / "fleet_3" / "scene.xml")
    done = subprocess.run([sys.executable, "-c", script, "view", scene, "--png",
                           str(out), "--width", "320", "--height", "240"], env=env, capture_output=True, text=True,
                          timeout=120)
    if done.returncode == 0:
        assert out.read_bytes().startswith(b"\x89PNG\r\n\x1a\n")
    else:
        assert done.returncode == 2 and len(done.stderr.strip().splitlines()) == 1, done.stderr
        pytest.skip(f"no offscreen GL here: {done.stderr.strip()}")


def test_the_fleet_index_senses_and_commands_exactly_what_the_per_vehicle_functions_do():
    two, four = preset("baggage-2cart"), preset("baggage-4cart")
    model = mjcf.fleet_spec([two, four], [(0.0, 0.0, 0.3), (0.0, 20.0, -1.0)]).compile()
    data, fleet = mujoco.MjData(model), mujoco.MjData(model)
    handles = state.fleet_handles(model)
    index = state.FleetIndex.of(handles)
    for vehicle, (speed, steering, pedal) in zip(handles, [(2.0, 0.3, 0.25), (1.5, -0.2, 0.0)], strict=True):
        state.write_command(data, vehicle, speed, steering, pedal)
    index.write(fleet, np.array([2.0, 1.5]), np.array([0.3, -0.2]), np.array([0.25, 0.0]))
    assert np.array_equal(data.ctrl, fleet.ctrl)
    assert sorted(data.ctrl[list(handles[0].brakes)]) == [0.25, 0.25]
    for _ in range(300):
        mujoco.mj_step(model, data)
    mujoco.mj_kinematics(model, data)
    padded = np.full((2, 9), np.nan)
    padded[index.segment_slots] = index.yaws(data)
    for i, vehicle in enumerate(handles):
        truth = state.read_state(model, data, vehicle)
        assert np.array_equal(index.rear_axles(data)[i], truth.rear_axle)
        assert np.array_equal(padded[i, : vehicle.n_trailers + 1], truth.headings)

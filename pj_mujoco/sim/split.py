"""The fleet as one MuJoCo model per vehicle, stepped in C on a thread pool (`mujoco.batch`): `SplitBackend`,
the physics scene's opt-in backend (`pj_mujoco.sim.backend`).

The vehicles of a scene never touch each other (wheels touch only the ground), so each one can be its own
MjModel: the same `fleet_spec` with one vehicle (named v0/, its goal marker included), on its own ground
plane. Vehicles of one layout (the same vehicle preset) share a `mujoco.batch.Batch` with one model per
vehicle (`Batch.set_models`); the batch steps them on `threads` threads with the GIL released, bit for bit
as a loop over one MjData per vehicle would.

One control step is one call per batch, `Batch.rollout` of all `substeps` physics steps with the shaped
commands as a per-substep control sequence (the speed ramp and the steering rate move inside a control
step), recording what the scene reads after each substep:

    actuator_velocity   the drive servo's rim speed, for the brake controller (`braking.brake_pedal`)
    xmat, site_xpos     the segment headings and rear axles, for the 50 Hz samples

A record after substep k holds the derived fields of the state before it (as mj_step leaves them), which is
what the fleet model's loop reads: its brake pedal in substep k comes from the rim speed of the state before
substep k − 1, and its sample after j substeps from mj_kinematics at that state (record j). The state at the
end of the control step is read by `mj_kinematics` on one MjData per vehicle from the batch's qpos rows: the
same xmat and site_xpos a forward pass would give (mj_fwdPosition starts with mj_kinematics), at a quarter of
its cost (it skips collision detection and the constraints; a MuJoCo warning from the end state's contacts
therefore shows in the next control step's rollout).

The brake pedal is feedback inside the control step. The rollout takes the first substep's pedal from the
last reading and assumes 0 after it, then checks that assumption against the recorded rim speeds; a batch
where some pedal would have come on is rewound to the start of the control step (its state rows copied
back) and stepped one substep at a time with the pedal computed from each record, as the fleet model does.
Under the 1 m/s² ramp the pedal never comes on (braking.py), so that path is rare.

Not bit-identical to the fleet model: the fleet model solves each vehicle as its own constraint island, a
vehicle's own model solves it whole (one vehicle, island discovery off), but each vehicle's model takes
MuJoCo's own Jacobian choice for its size (mjJAC_AUTO: dense below 60 dofs, where the fleet model is
sparse), its sums run over other sizes and its iteration counts can differ by one in a step. The
constraint forces differ by ~1e-8 N from the first step, positions by ~1e-14 m; closed loop that grows
chaotically (docs/physics_model.md). Open loop (replayed commands) the split model follows
the fleet model within 1 mm wherever the fleet model is itself reproducible to that (tests/test_split.py,
benchmarks/bench_split.py). The dense Jacobian costs a 4-cart vehicle ~26 % less CPU per step than the sparse
one (benchmarks/bench_split_parts.py).
"""

from __future__ import annotations

from collections.abc import Sequence

import mujoco
import numpy as np
from mujoco import batch as mujoco_batch

from pj_mujoco.model.ackermann import ackermann_angles
from pj_mujoco.model.mjcf import drop_drawn_geoms, fleet_spec
from pj_mujoco.model.vehicle_spec import VehicleSpec
from pj_mujoco.sim.brakes import brake_pedal
from pj_mujoco.sim.state import FleetIndex, fleet_handles


def physics_model(spec: mujoco.MjSpec) -> mujoco.MjModel:
    """One vehicle's model for stepping only: `spec`'s drawn-only geoms deleted (the spec is changed) and
    MuJoCo's island discovery off (a vehicle is one island); the same trajectory bit for bit, ~6 % less CPU per
    step (benchmarks/bench_split_parts.py)."""
    drop_drawn_geoms(spec)
    model = spec.compile()
    model.opt.disableflags |= mujoco.mjtDisableBit.mjDSBL_ISLAND
    return model


class _Group:
    """The vehicles of one layout in one Batch: their fleet indices and where their fields are."""

    def __init__(self, vehicles: list[int], models: list[mujoco.MjModel], threads: int):
        self.vehicles = np.array(vehicles)
        self.batch = mujoco_batch.Batch(models[0], len(models), threads)
        self.batch.set_models(models)
        indices = [FleetIndex.of(fleet_handles(model)) for model in models]
        self.index = indices[0]
        for i, other in zip(vehicles, indices, strict=True):
            if not all(np.array_equal(getattr(self.index, f), getattr(other, f))
                       for f in ("segment_bodies", "rear_axle_sites", "drive", "steer_left", "steer_right", "brakes")):
                raise ValueError(f"vehicle {i}: its model's layout differs from vehicle {vehicles[0]}'s in one batch")
        self.segments = len(self.index.segment_bodies)
        self.ctrl = self.batch.bind("ctrl")
        # Bound before the first call (a field bound later reads zero until the next one); the rollouts record
        # their own fields.
        self.actuator_velocity = self.batch.bind("actuator_velocity")
        self.qpos = self.batch.bind("qpos")
        self.nu = models[0].nu
        self.brakes = self.index.brakes  # the same ids in every model of the group
        self.start = np.empty_like(self.batch.state)
        self.models = models
        self.kinematics = [mujoco.MjData(model) for model in models]
        """One MjData per vehicle for reading the current state (mj_kinematics), never stepped."""

    def read(self) -> tuple[np.ndarray, np.ndarray]:
        """(n, nbody, 9) xmat and (n, nsite, 3) site_xpos at the current state (mj_kinematics of each qpos row)."""
        xmat = np.empty((len(self.models), self.models[0].nbody, 9))
        site_xpos = np.empty((len(self.models), self.models[0].nsite, 3))
        for i, (model, data) in enumerate(zip(self.models, self.kinematics, strict=True)):
            data.qpos[:] = self.qpos[i]
            mujoco.mj_kinematics(model, data)
            xmat[i], site_xpos[i] = data.xmat, data.site_xpos
        return xmat, site_xpos


class SplitBackend:
    """The fleet, one MjModel per vehicle, stepped by `mujoco.batch` (module docstring); a `PhysicsBackend`.

    specs, poses, goals: as `mjcf.fleet_spec`; threads: the batch's threads (each batch uses them all);
    brake_saturation, brake_span: (H,) the brake controller's e_sat and Δv_b per vehicle.
    Read-outs follow `FleetIndex`: rear axles (H, 2) and segment yaws in the fleet's segment order (S,).
    """

    def __init__(self, specs: Sequence[VehicleSpec], poses, goals, *, timestep: float, threads: int,
                 brake_saturation: np.ndarray, brake_span: np.ndarray, name: str = "scene"):
        models = [physics_model(fleet_spec([spec], [pose], [goal], timestep=timestep, name=f"{name}-v{i}"))
                  for i, (spec, pose, goal) in enumerate(zip(specs, poses, goals, strict=True))]
        # The fleet model's solver scale: stat.meaninertia is the mean over all its dofs.
        meaninertia = sum(model.stat.meaninertia * model.nv for model in models) / sum(model.nv for model in models)
        for model in models:
            model.stat.meaninertia = meaninertia
        self.models = models
        layouts: dict[tuple, list[int]] = {}
        for i, model in enumerate(models):
            layouts.setdefault((model.nq, model.nv, model.nu, model.na, model.nbody, model.nsite, model.ngeom),
                               []).append(i)
        self.groups = [_Group(members, [models[i] for i in members], threads) for members in layouts.values()]
        self.n = len(models)
        self.saturation, self.span = np.asarray(brake_saturation, float), np.asarray(brake_span, float)
        wheelbase, track = np.empty(self.n), np.empty(self.n)
        for group in self.groups:
            wheelbase[group.vehicles], track[group.vehicles] = group.index.wheelbase[0], group.index.track[0]
        self.wheelbase, self.track = wheelbase, track
        counts = np.zeros(self.n, dtype=int)
        for group in self.groups:
            counts[group.vehicles] = group.segments
        # where each vehicle's segments sit in the fleet's (S,) segment order (vehicle by vehicle)
        self.segment_offset = np.concatenate([[0], np.cumsum(counts)[:-1]])
        self.n_segments = int(counts.sum())
        self.segment_slots = (np.repeat(np.arange(self.n), counts), np.concatenate([np.arange(c) for c in counts]))
        """(vehicle, segment) of each of the (S,) segment yaws, as `FleetIndex.segment_slots`."""
        self.rim = np.zeros(self.n)
        self._axles = np.zeros((self.n, 2))
        self._yaws = np.zeros(self.n_segments)

    def reset(self) -> None:
        """Every vehicle at its model's initial state, forward dynamics computed (mj_resetData + mj_forward)."""
        for group in self.groups:
            group.batch.reset()
        for group in self.groups:  # the drive servos' reading of mj_forward at the start
            self.rim[group.vehicles] = group.actuator_velocity[:, group.index.drive[0]]
        self._read_current()

    def _segment_slots(self, group: _Group) -> np.ndarray:
        return (self.segment_offset[group.vehicles][:, None] + np.arange(group.segments)[None, :]).ravel()

    def _store(self, group: _Group, xmat: np.ndarray, site_xpos: np.ndarray, axles, yaws) -> None:
        """Rear axles and segment yaws of `group` from (n, nbody, 9) xmat and (n, nsite, 3) site_xpos."""
        axles[group.vehicles] = site_xpos[:, group.index.rear_axle_sites[0], :2]
        rotations = xmat[:, group.index.segment_bodies]
        yaws[self._segment_slots(group)] = np.arctan2(rotations[..., 3], rotations[..., 0]).ravel()

    def _read_current(self) -> None:
        for group in self.groups:
            self._store(group, *group.read(), self._axles, self._yaws)

    def read(self) -> tuple[np.ndarray, np.ndarray]:
        """(rear axles (H, 2) [m], segment yaws (S,) in (−π, π] [rad]) at the current state, in
        `FleetIndex.segment_slots` order."""
        return self._axles.copy(), self._yaws.copy()

    def _controls(self, group: _Group, speeds, steerings, pedals) -> np.ndarray:
        """(n, K, nu) controls of `group` for (K, H) speed and steering commands and (K, H) pedals."""
        v, phi = speeds[:, group.vehicles].T, steerings[:, group.vehicles].T  # (n, K)
        left, right = ackermann_angles(phi, wheelbase=self.wheelbase[group.vehicles][:, None],
                                       track=self.track[group.vehicles][:, None])
        control = np.repeat(np.array(group.ctrl)[:, None, :], v.shape[1], axis=1)
        index = group.index
        control[..., index.drive[0]], control[..., index.steer_left[0]] = v, left
        control[..., index.steer_right[0]] = right
        if len(group.brakes):
            control[..., group.brakes] = pedals[:, group.vehicles].T[..., None]
        return control

    def advance(self, speeds: np.ndarray, steerings: np.ndarray, samples: Sequence[int]):
        """Step every vehicle through the (K, H) shaped commands, one row per physics substep.

        samples: substep counts j in 1..K after which the state is sampled. Returns [(rear axles (H, 2),
        segment yaws (S,)) for each j in samples]; afterwards `read()` gives the end state.
        """
        K = len(speeds)
        sampled = [(np.zeros((self.n, 2)), np.zeros(self.n_segments)) for _ in samples]
        rim_end = self.rim.copy()
        for group in self.groups:
            vehicles = group.vehicles
            sat, span = self.saturation[vehicles], self.span[vehicles]
            pedals = np.zeros((K, self.n))
            pedals[0, vehicles] = brake_pedal(self.rim[vehicles], speeds[0, vehicles], sat, span)
            group.start[...] = group.batch.state
            records = group.batch.rollout(K, self._controls(group, speeds, steerings, pedals),
                                          record=("actuator_velocity", "xmat", "site_xpos"))
            rims = records["actuator_velocity"][:, :, group.index.drive[0]].T  # (K, n): rim speed before substep k
            if len(group.brakes) and np.any(brake_pedal(rims[:-1], speeds[1:, vehicles], sat, span) > 0):
                # A pedal came on inside the control step: rewind and take it substep by substep.
                group.batch.state[...] = group.start
                rim = self.rim[vehicles]
                parts = {name: [] for name in records}
                for k in range(K):
                    pedals[k, vehicles] = brake_pedal(rim, speeds[k, vehicles], sat, span)
                    step = group.batch.rollout(1, self._controls(group, speeds[k:k + 1], steerings[k:k + 1],
                                                                 pedals[k:k + 1]),
                                               record=("actuator_velocity", "xmat", "site_xpos"))
                    for name, values in step.items():
                        parts[name].append(values)
                    rim = step["actuator_velocity"][:, 0, group.index.drive[0]]
                records = {name: np.concatenate(values, axis=1) for name, values in parts.items()}
                rims = records["actuator_velocity"][:, :, group.index.drive[0]].T
            rim_end[vehicles] = rims[-1]
            for (axles, yaws), j in zip(sampled, samples, strict=True):
                if j < K:
                    self._store(group, records["xmat"][:, j], records["site_xpos"][:, j], axles, yaws)
        self.rim = rim_end
        self._read_current()
        for (axles, yaws), j in zip(sampled, samples, strict=True):
            if j == K:
                axles[...], yaws[...] = self._axles, self._yaws
        return sampled

    def problem(self) -> str | None:
        """What went wrong in the physics, if anything (NaN state or a MuJoCo warning), as the scene's check."""
        for group in self.groups:
            if not np.isfinite(group.batch.state).all():
                return "NaN or inf in the MuJoCo state (qpos/qvel)"
            counts = group.batch.warning[..., 1]
            if counts.any():
                fired = np.argwhere(counts > 0)
                sim, kind = (int(v) for v in fired[0])
                return (f"MuJoCo warning {mujoco.mjtWarning(kind).name} (info {group.batch.warning[sim, kind, 0]})"
                        f" in vehicle {int(group.vehicles[sim])}")
        return None

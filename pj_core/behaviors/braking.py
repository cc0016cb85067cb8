"""Collision prevention over the braking distance, danger (ours, an opt-in extension of paper 4.3.1).

The paper rolls each action out over d_coll^LA = 2 m with the others held where they are: it assumes a
HAV stops at once. Here each action (v, φ) is rolled out as the escape it leaves:

    speed     v held for the latency t_l, then braking at a_b to rest:
              s(t) = v·min(t, t_l) + v·τ − ½ a_b τ²,  τ = clip(t − t_l, 0, v / a_b)
    steering  φ(t) = φ_now + clip(φ − φ_now, −φ̇^max t, φ̇^max t), from the current steering
    horizon   T = t_l + v / a_b

and the truck's rear axle follows an exact arc of curvature tan φ(t_mid) / l0 over each time sample.
Its footprint (radius d_i) swept along that rollout is tested against every other HAV's footprint
(radius d_h) swept along the other's estimated velocity u_h: over the same horizon, the segment
p_h + u_h·[0, T], or over the other's own braking reach (it brakes too, `braking_sweeps`). The danger is
the number of HAVs whose swept footprint it meets, or, with a clearance c, comes within c of without
coming to rest further away than it is now (`clearance_danger`). With u_h = 0 and c = 0 this is the
paper's check on a longer, braking rollout. A v = 0 action is never blocked (the caller sets it).
"""

from __future__ import annotations

import numpy as np

from pj_core.world import World


def travelled(speed, latency, deceleration, times):
    """s(t): distance [m] covered at `times` by holding `speed` for t_l and then braking at a_b to rest.

    speed v: (...) [m/s]; latency t_l, deceleration a_b: broadcast with speed; times: (S,) [s].
    returns (..., S).
    """
    v, latency, deceleration = (np.asarray(x, dtype=float)[..., None] for x in (speed, latency, deceleration))
    braking = np.clip(times - latency, 0.0, v / deceleration)
    return v * np.minimum(times, latency) + v * braking - 0.5 * deceleration * braking ** 2


def ramped_steering(current, target, rate, times):
    """φ(t) = φ_now + clip(φ − φ_now, −φ̇ t, φ̇ t). current, target, rate: (...) [rad, rad/s]; times (S,).

    returns (..., S) [rad].
    """
    current, target, rate = (np.asarray(x, dtype=float)[..., None] for x in (current, target, rate))
    reach = rate * times
    return current + np.clip(target - current, -reach, reach)


def braking_rollout(rear_axle, heading, wheelbase, speed, steering, current_steering, limits, times):
    """Rear-axle samples along each action's braking rollout, and its horizon T.

    rear_axle: (k, 2) [m]; heading Θ0, wheelbase l0, current_steering φ_now: (k,);
    speed v, steering φ: (k, A) actions; limits: (a_b, t_l, φ̇^max), each (k,);
    times: (S + 1,) sample times from 0 [s].
    returns (samples (k, A, S, 2) at times[1:] [m], horizon (k, A) T = t_l + v / a_b [s]).
    """
    deceleration, latency, rate = (np.asarray(x, dtype=float)[:, None] for x in limits)
    s = travelled(speed, latency, deceleration, times)  # (k, A, S + 1)
    ds = np.diff(s, axis=-1)
    middle = 0.5 * (times[1:] + times[:-1])
    phi = ramped_steering(np.broadcast_to(np.asarray(current_steering)[:, None], np.shape(steering)), steering,
                          np.broadcast_to(rate, np.shape(steering)), middle)
    turn = np.tan(phi) / np.asarray(wheelbase)[:, None, None] * ds
    heading_after = np.asarray(heading)[:, None, None] + np.cumsum(turn, axis=-1)
    mid_heading = heading_after - 0.5 * turn
    chord = ds * np.sinc(turn / (2 * np.pi))
    steps = np.stack([chord * np.cos(mid_heading), chord * np.sin(mid_heading)], axis=-1)
    samples = np.asarray(rear_axle)[:, None, None, :] + np.cumsum(steps, axis=-2)
    return samples, latency + np.asarray(speed, dtype=float) / deceleration


def swept_gaps(samples, own, positions, sweeps, radii, world: World):
    """Smallest separation g = ‖p − q‖ − (d_i + d_h) [m] between each rollout and each other HAV's footprint
    swept along the segment q ∈ p_h + sweep_h·[0, 1].

    samples: (k, A, S, 2) rear-axle rollout samples of A actions of each of k HAVs [m];
    own: (k,) index of each rolling HAV in `positions`; positions: (H, 2) rear axles [m];
    sweeps: the other HAVs' sweep vectors [m], broadcastable to (k, A, H, 2); radii: (H,) d_i [m].
    returns (k, A, H) the smallest separation along each rollout; +inf to oneself. g ≤ 0: the footprints meet.
    """
    own = np.asarray(own)
    offset = world.displacement(positions[None, None, None, :, :], samples[:, :, :, None, :])  # (k, A, S, H, 2)
    sweep = np.broadcast_to(sweeps, (*samples.shape[:2], len(positions), 2))[:, :, None]
    length2 = (sweep ** 2).sum(axis=-1)
    along = np.clip((offset * sweep).sum(axis=-1) / np.where(length2 > 0, length2, 1.0), 0.0, 1.0)
    closest = offset - along[..., None] * sweep
    distance = np.hypot(closest[..., 0], closest[..., 1])  # (k, A, S, H)
    reach = radii[own][:, None] + radii[None, :]
    gaps = (distance - reach[:, None, None, :]).min(axis=2)  # (k, A, H)
    gaps[np.arange(len(own)), :, own] = np.inf
    return gaps


def braking_sweeps(velocities, latency, deceleration):
    """Each HAV's footprint sweep if it brakes too: along its velocity u_h over its braking reach
    |u_h|·t_l + |u_h|² / (2 a_b). velocities: (H, 2) [m/s]; latency, deceleration: (H,). returns (H, 2) [m]."""
    velocities = np.asarray(velocities, dtype=float)
    speed = np.hypot(velocities[:, 0], velocities[:, 1])
    reach = speed * np.asarray(latency) + speed ** 2 / (2 * np.asarray(deceleration))
    scale = np.divide(reach, speed, out=np.zeros_like(speed), where=speed > 0)
    return velocities * scale[:, None]


def clearance_danger(gaps, escape_gaps, current_gaps, clearance: float):
    """Number of other HAVs each action comes too close to, with a clearance and an escape (ours, opt-in).

    An action meets HAV h when its braking rollout's footprint meets h's swept footprint (g ≤ 0), or when
    it comes within the clearance c of it (g < c) without leading away: its rollout held over the escape
    distance ends further from h than the HAV is now. So HAVs stop c apart, and a HAV inside c may still
    turn away from h, never into contact.

    gaps: (k, A, H) smallest separations along the braking rollouts; escape_gaps: (k, A, H) the
    separation at the end of the held rollouts; current_gaps: (k, H) separations now [m]; clearance c [m].
    returns (k, A) danger, a count >= 0.
    """
    meets = gaps <= 0
    if clearance > 0:
        meets |= (gaps < clearance) & ~(escape_gaps > np.asarray(current_gaps)[:, None, :])
    return meets.sum(axis=-1).astype(float)

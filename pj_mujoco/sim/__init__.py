"""Running a fleet in MuJoCo: the physics scene and what it steps.

    scene      PhysicsScene: a scenario's fleet driven by a controller and judged by pj_core's run judge
    split      the opt-in split model: one MjModel per vehicle, stepped by `mujoco.batch`
    state      reading the state (virtual axles, segment headings) and writing commands, brakes included
    brakes     the brake controller (the service-brake pedal from the speed excess)
"""

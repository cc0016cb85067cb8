"""What a vehicle is: the physical presets, their MJCF models (MjSpec) and what was measured on them.

    vehicle_spec  physical vehicle presets: dimensions, masses, actuator limits, friction, sources
    mjcf          the MjSpec generator: each vehicle its own spec, attached to a fleet as `v{i}/`
    ackermann     the Ackermann split of one steering angle into the two front wheels'
    files         the repository's `models/` the Menagerie way (model.xml, scene.xml, README.md)
    identified    the presets' identified actuators and stops, stored in `data/`
    limits        each vehicle's limits as the physical controller assumes them
"""

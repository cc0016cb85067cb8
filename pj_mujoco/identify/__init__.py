"""Experiments on the generated models: what a vehicle does in MuJoCo, measured open loop.

    actuators      servo lags, dead times, gains and the drive-force limit (`pj identify`)
    braking        the stop from 4 m/s with and without service brakes (`pj mjcf --identify-braking`)
    swept_path     low-speed off-tracking on a 12.5 m 90° turn, physics against kinematics (`pj swept-path`)
    wheel_contact  open-loop checks of a wheel collision shape
"""

"""The comparison harness: one scenario in the three simulators, and how far their runs diverge.

    simulators  the simulators by name (twin, actuated, physics) and the compared pairs
    actuated    the actuated twin of a physics scene (identified actuators, the physics' clocks)
    compare     the runs side by side and their divergence measures
    replay      a run's decisions replayed open loop through the other simulators
    fleets      random fleets of baggage tractors, placed as the paper's random scenarios
"""

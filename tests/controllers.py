"""Controllers for the protocol tests: importable by path as `controllers:NAME` (tests/ is on sys.path)."""

from __future__ import annotations

import numpy as np

from pj_core.protocol import Command


class Faulty:
    """Drives every HAV straight at half speed, and at control step `at_step` returns one faulty command.

    fault: "shape" (one value too few), "nan" (a NaN steering), "speed" (above v^max), "reverse" (v < 0)
    """

    def __init__(self, context, fault: str = "nan", at_step: int = 3):
        self.context, self.fault, self.at_step = context, fault, at_step
        self.reset()

    def reset(self) -> None:
        self.step = 0

    def decide(self, observation):
        n = len(observation.active)
        speed, steering = np.full(n, 0.5 * self.context.v_max), np.zeros(n)
        if self.step == self.at_step:
            if self.fault == "shape":
                speed = speed[:-1]
            elif self.fault == "nan":
                steering[-1] = np.nan
            elif self.fault == "speed":
                speed[0] = 2 * self.context.v_max
            elif self.fault == "reverse":
                speed[0] = -1.0
        self.step += 1
        return Command(speed=speed, steering=steering)


class Standing:
    """Commands v = 0 for everyone; `blocked` says whether it reports every moving action blocked."""

    def __init__(self, context, blocked: bool = True):
        self.blocked = blocked

    def reset(self) -> None:
        pass

    def decide(self, observation):
        n = len(observation.active)
        return Command(speed=np.zeros(n), steering=np.zeros(n),
                       moving_blocked=np.full(n, self.blocked) if self.blocked else None)


class NotAController:
    """Has no decide()."""

    def __init__(self, context):
        pass

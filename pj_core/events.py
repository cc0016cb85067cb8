"""What the run judge reports: the kinds of events in a run and the ways a run ends, each named once.

Every simulator's run is judged by `pj_core.run.RunMonitor`, which books an `Event` for each thing that
happens to a HAV. The safety events are onsets (a HAV that stays jackknifed, or two footprints that stay
overlapping, count once):

    jackknife  some articulation |δ_j| exceeds δ^max (paper 4.2, `JackknifeParams.limit`)
    footprint  two footprint circles overlap: ‖p_i − p_h‖ < d_i + d_h (eq. 5)
    chain      two HAVs' polygonal chains intersect (eq. 6), checked among overlapping footprints
    arrival    a HAV reached goal `goal` (within the arrival tolerances of `RunParams`)
    replan     the controller planned a new path for a HAV (a new goal, or e_P > e_P^max)
    blocked    every moving (v > 0) action of a HAV became blocked (onset; the deadlock rule's condition)

A run ends in one `Outcome`: success, deadlock, livelock (the judge's), diverged (a physics model
that blew up: the simulator stops the run) or error (a study task that raised: the study records it).

In files (run.json, the recording) an event is the JSON object of `Event.to_dict`; the per-run counts keep
their documented summary names (`EventKind.summary_key`: `collision_events` counts footprint onsets).
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import StrEnum
from typing import Any


class _Spelled(StrEnum):
    """A StrEnum whose value is its spelling in every output, parsed back by `parse`."""

    @classmethod
    def label(cls) -> str:
        return cls.__name__

    @classmethod
    def parse(cls, text: str):
        """The member spelled `text`; ValueError naming the known spellings."""
        try:
            return cls(text)
        except ValueError:
            raise ValueError(f"unknown {cls.label()} {text!r}; known: {', '.join(m.value for m in cls)}") from None


class EventKind(_Spelled):
    """The kinds of events a run judge books (module docstring); the value is the spelling in every output."""

    JACKKNIFE = "jackknife"
    FOOTPRINT = "footprint"
    CHAIN = "chain"
    ARRIVAL = "arrival"
    REPLAN = "replan"
    BLOCKED = "blocked"

    @property
    def is_safety(self) -> bool:
        """A safety event: jackknife, footprint or chain."""
        return self in SAFETY_EVENTS

    @property
    def summary_key(self) -> str | None:
        """The run summary's count of this kind (the `pj twin --json` contract and the study rows' column); None for
        arrivals (the summary counts the goals each HAV reached instead)."""
        return _SUMMARY_KEYS.get(self)

    @classmethod
    def label(cls) -> str:
        return "event kind"


SAFETY_EVENTS = (EventKind.JACKKNIFE, EventKind.FOOTPRINT, EventKind.CHAIN)
"""The safety events, in the order tables list them."""

_SUMMARY_KEYS = {EventKind.JACKKNIFE: "jackknife_events", EventKind.FOOTPRINT: "collision_events",
                 EventKind.CHAIN: "chain_collision_events", EventKind.REPLAN: "replans",
                 EventKind.BLOCKED: "blocked_events"}


@dataclass(frozen=True, slots=True)
class Event:
    """One booked event.

    step   [-]  the control step after which it was seen (the judge's step count)
    hav    [-]  the HAV it happened to (the lower index of a pair)
    kind   -    what happened (`EventKind`)
    other  [-]  the other HAV of a footprint or chain event, else None
    goal   [-]  the goal index reached, for an arrival, else None
    """

    step: int
    hav: int
    kind: EventKind
    other: int | None = None
    goal: int | None = None

    def involves(self, hav: int) -> bool:
        """The event happened to `hav` (as the HAV or as the other of a pair)."""
        return hav == self.hav or hav == self.other

    def partner(self, hav: int) -> int | None:
        """The other HAV of a pair event, seen from `hav`; None for a single-HAV event."""
        if self.other is None:
            return None
        return self.other if hav == self.hav else self.hav

    def to_dict(self) -> dict[str, Any]:
        """{"step", "hav", "kind"} and "other" / "goal" where they are set: the event in run.json."""
        record: dict[str, Any] = {"step": self.step, "hav": self.hav, "kind": self.kind.value}
        if self.other is not None:
            record["other"] = self.other
        if self.goal is not None:
            record["goal"] = self.goal
        return record

    @classmethod
    def from_dict(cls, record: dict[str, Any]) -> Event:
        """The inverse of `to_dict`; ValueError naming an unknown kind."""
        other, goal = record.get("other"), record.get("goal")
        return cls(int(record["step"]), int(record["hav"]), EventKind.parse(record["kind"]),
                   None if other is None else int(other), None if goal is None else int(goal))

    def describe(self, names=None) -> str:
        """"v2 footprint (with v5)", "v0 arrival at goal 1": the event as a line of text (names: HAV names)."""
        text = f"{hav_label(self.hav, names)} {self.kind.value}"
        if self.goal is not None:
            text += f" at goal {self.goal}"
        if self.other is not None:
            text += f" (with {hav_label(self.other, names)})"
        return text


def hav_label(hav: int, names=None) -> str:
    """"v2 tug-c" (or "v2" without a name): how text names a HAV."""
    name = names[hav] if names is not None and hav < len(names) and names[hav] else ""
    return f"v{hav} {name}" if name else f"v{hav}"


class Outcome(_Spelled):
    """How a run ends (module docstring); the value is the spelling in every output."""

    SUCCESS = "success"
    DEADLOCK = "deadlock"
    LIVELOCK = "livelock"
    DIVERGED = "diverged"
    ERROR = "error"

    @classmethod
    def label(cls) -> str:
        return "outcome"


JUDGED_OUTCOMES = (Outcome.SUCCESS, Outcome.DEADLOCK, Outcome.LIVELOCK)
"""The outcomes the run judge gives (a run that ran to its end)."""

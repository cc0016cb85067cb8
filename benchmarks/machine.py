"""What the machine was doing beside a benchmark's figures: its CPUs, load average and stolen CPU time.

A 2-core virtual machine shared with other jobs gives a run only part of a core: the load average says how
many runnable tasks there were, the steal share how much CPU time the hypervisor gave to other guests
(/proc/stat, Linux; "n/a" elsewhere). The two do not see everything: on this machine the same run has been
measured twice as fast at one moment as at another with neither moving, so the benchmarks interleave the
variants they compare and report ratios measured side by side (e.g. RTF over the physics-only floor).
"""

from __future__ import annotations

import os


def _cpu_ticks() -> list[int] | None:
    """The aggregate CPU line of /proc/stat (user nice system idle iowait irq softirq steal ...), or None."""
    try:
        with open("/proc/stat") as stat:
            return [int(v) for v in stat.readline().split()[1:]]
    except (OSError, ValueError):
        return None


class Machine:
    """The machine's load from the moment it is made: `line()` describes it so far."""

    def __init__(self) -> None:
        self.start = _cpu_ticks()

    def steal_share(self) -> float | None:
        """Share of the CPU time since the start that the hypervisor stole (0..1), or None where unknown."""
        now = _cpu_ticks()
        if self.start is None or now is None or len(now) < 8:
            return None
        spent = [b - a for a, b in zip(self.start, now, strict=False)]
        total = sum(spent[:8])
        return spent[7] / total if total else 0.0

    def line(self) -> str:
        """CPUs, the load average now and the share of CPU time stolen since the start, in one line."""
        load = " ".join(f"{v:.2f}" for v in os.getloadavg())
        steal = self.steal_share()
        stolen = "n/a" if steal is None else f"{100 * steal:.1f} %"
        return f"cpus {os.cpu_count()}, load average {load}, CPU time stolen by the hypervisor {stolen}"

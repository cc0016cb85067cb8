"""The measurement behind the decision split's steering threshold (`pj_mujoco.harness.compare.STEERING_CELLS`).

    PYTHONPATH=. .venv/bin/python tools/split_rule.py --seeds 0:60 --params baggage-tractor,physical

Single-HAV random fleets (the validation study's generator, training seeds only: no seed here is one a result is
shown on) and the shipped solo scenes, each in the actuated twin and MuJoCo. Prints, for the steps before the
split of the rule without steering and replans (the old one), the distribution of the two runs' steering
difference in upsampled steering cells (2 φ^max / (n_φ^int − 1)): pure pursuit on slightly different states moves
the argmax by a cell, a jump of the context map's argmax to another bin by many; then, per candidate threshold
and for the rule as shipped, the max time-aligned error before the split (median, max, runs above 0.3 m).
"""

from __future__ import annotations

import argparse
import sys

import numpy as np


def _runs(preset: str, seeds: range, scenes: list[str]):
    import pj_kernels
    from pj_app import find_scenario
    from pj_core.params import load_preset
    from pj_core.run import RunParams
    from pj_mujoco.harness import compare
    from pj_mujoco.harness.fleets import BAGGAGE_PRESETS, random_fleet_scenario
    from pj_mujoco.params import PhysicsParams

    pj_kernels.install()
    params = load_preset(preset)
    scenarios = [(f"seed {s}", random_fleet_scenario(1, 0.12, s, BAGGAGE_PRESETS)) for s in seeds]
    scenarios += [(name, find_scenario(name)) for name in scenes]
    for label, scenario in scenarios:
        result = compare.compare(scenario, params, RunParams(max_steps=3000), PhysicsParams(), context_hav=None,
                                 simulators=("actuated", "physics"))
        a, b = (compare._view(result.runs[name], 1).tracks[0] for name in ("actuated", "physics"))
        yield label, params, a, b


def _before(error: np.ndarray, n: int, split: int | None) -> float:
    """The max time-aligned error up to a split (the whole run without one), as the comparison measures it."""
    return float(error[:max(2, n if split is None else split)].max())


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--seeds", default="0:60", help="training seeds FIRST:LAST (default %(default)s)")
    parser.add_argument("--params", default="baggage-tractor,physical", help="controller presets")
    parser.add_argument("--scenes", default="one-tug,u-turn", help="shipped single-HAV scenes")
    args = parser.parse_args(argv)
    from pj_mujoco.harness import compare

    first, last = (int(v) for v in args.seeds.split(":"))
    thresholds = (0.5, 1.0, 1.5, 2.0, 3.0, 5.0)
    for preset in args.params.split(","):
        gaps, errors = [], {th: [] for th in (*thresholds, "old", "shipped")}
        for label, params, a, b in _runs(preset, range(first, last), args.scenes.split(",")):
            cell = 2 * params.grid.phi_max / (params.grid.n_phi_int - 1)
            n = min(len(a.speed), len(b.speed)) - 1
            error = np.hypot(*(a.path[:n + 1] - b.path[:n + 1]).T)
            old = compare.decision_split(a, b, compare.DECISIONS_BEFORE_STEERING)
            end = n if old is None else old
            gaps.append(np.abs(a.steering[:end] - b.steering[:end]) / cell)

            errors["old"].append(_before(error, n, old))
            errors["shipped"].append(_before(error, n, compare.decision_split(a, b, compare.SplitRule.of(params.grid))))
            for th in thresholds:
                split = compare.decision_split(a, b, compare.SplitRule.of(params.grid, th))
                errors[th].append(_before(error, n, split))
            if not label.startswith("seed"):
                print(f"{preset} {label}: max error before the split, old rule {errors['old'][-1]:.3f} m, "
                      f"shipped rule {errors['shipped'][-1]:.3f} m")
        gap = np.concatenate(gaps)
        edges = [0, 0.01, 1.01, 2.01, 3.01, 5.01, 10.01, np.inf]
        counts, _ = np.histogram(gap, bins=edges)
        print(f"\n{preset}: {len(errors['old'])} single-HAV runs, {len(gap):,} control steps before the old split")
        print("  |Δφ| in upsampled cells: " + ", ".join(
            f"{low:g}-{high:g}: {k:,}" for low, high, k in zip(edges[:-1], edges[1:], counts, strict=True)))
        for key, values in errors.items():
            values = np.asarray(values)
            name = (f"threshold {key:g} cells" if isinstance(key, float) else
                    {"old": "old rule (no steering, no replans)", "shipped": "the shipped rule"}[key])
            print(f"  {name:<38} max error before the split: median {np.median(values):.3f} m, "
                  f"90 % {np.quantile(values, 0.9):.3f} m, max {values.max():.3f} m, above 0.3 m in "
                  f"{int((values > 0.3).sum())} of {len(values)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

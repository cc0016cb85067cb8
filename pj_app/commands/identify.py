"""`pj identify`: measure a vehicle preset's servo lags on its MuJoCo model (the actuated twin's actuators).

    pj identify --vehicles baggage-2cart
    pj identify --vehicles baggage-2cart,baggage-4cart --write pj_mujoco/model/data/identified_actuators.json

Prints τ, the dead time and the static gain of the speed and steering servos with the fit's error; writes them only with
--write, into the file it names (other presets in that file are kept).
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path

from pj_app.commands.config import add_field_flag, from_flags
from pj_mujoco.params import PhysicsParams


def register(subparsers) -> None:
    parser = subparsers.add_parser("identify", help="measure a vehicle preset's servo lags in MuJoCo",
                                   description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--vehicles", required=True, metavar="NAMES",
                        help="vehicle presets, comma-separated (baggage-1cart .. baggage-4cart)")
    add_field_flag(parser, "physics.timestep", base=PhysicsParams(), unit="s", help="physics timestep")
    parser.add_argument("--write", type=Path, default=None, metavar="FILE",
                        help="write the identified values into FILE (the shipped one is "
                             "pj_mujoco/model/data/identified_actuators.json)")
    parser.add_argument("--no-progress", action="store_true", help="no progress bar")
    parser.set_defaults(run=run_command)


def run_command(args: argparse.Namespace) -> int:
    from pj_mujoco.identify.actuators import identify, write_identifications
    from pj_mujoco.model.vehicle_spec import preset
    from pj_studies.studies import parse_list

    names = parse_list(args.vehicles, str, "--vehicles")
    for name in names:
        preset(name)  # an unknown name fails before any simulation
    timestep = from_flags(args, "physics", PhysicsParams()).timestep
    from tqdm import tqdm

    found = []
    print(f"{'preset':<14} {'tau_v [s]':>9} {'T_v [s]':>8} {'K_v':>7} {'rms v [m/s]':>11} {'tau_phi [s]':>11} "
          f"{'T_phi [s]':>9} {'K_phi':>7} {'rms phi [deg]':>13}")
    quiet = True if args.no_progress else None  # None: a bar only on a terminal
    for name in tqdm(names, desc="identify", unit="preset", leave=False, disable=quiet):
        item = identify(name, timestep)
        found.append(item)
        tqdm.write(f"{name:<14} {item.speed_lag:>9.4f} {item.speed_delay:>8.3f} {item.speed_gain:>7.4f} "
              f"{item.speed_rms:>11.4f} {item.steering_lag:>11.4f} {item.steering_delay:>9.3f} "
              f"{item.steering_gain:>7.4f} {math.degrees(item.steering_rms):>13.4f}")
    if args.write is not None:
        write_identifications(args.write, found)
        print(f"wrote {args.write}")
    return 0

"""`pj swept-path`: low-speed off-tracking on a 12.5 m-radius 90° turn, MuJoCo against the kinematic model.

    pj swept-path                                    every baggage preset (1-4 carts), printed
    pj swept-path --vehicles baggage-4cart --radius 12.5 --out swept.csv

Per vehicle preset: the off-tracking of the last axle, the swept width, the front and rear swing [m] of the
kinematic model and of MuJoCo (the same Stanley steering on the front axle, the same body geometry), their
difference, and the steady-state off-tracking of the on-axle chain (pj_mujoco/identify/swept_path.py defines each).
"""

from __future__ import annotations

import argparse

from pj_app.commands import check_output_file
from pj_app.commands.config import add_field_flag, from_flags
from pj_mujoco.identify.swept_path import TurnParams
from pj_mujoco.params import PhysicsParams

MEASURES = ("off_tracking", "swept_width", "front_swing", "rear_swing")


def register(subparsers) -> None:
    parser = subparsers.add_parser("swept-path", help="low-speed swept path on a 90° turn: physics vs kinematics",
                                   description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--vehicles", default="baggage-1cart,baggage-2cart,baggage-3cart,baggage-4cart",
                        help="vehicle presets, comma-separated (default %(default)s)")
    turn = TurnParams()
    add_field_flag(parser, "turn.radius", base=turn, unit="m", help="radius R of the front-axle path")
    add_field_flag(parser, "turn.angle", base=turn, unit="rad", help="turn angle")
    add_field_flag(parser, "turn.speed", base=turn, unit="m/s", help="cruise speed")
    add_field_flag(parser, "physics.timestep", base=PhysicsParams(), unit="s", help="MuJoCo timestep")
    parser.add_argument("--parameter", default=None, metavar="NAME",
                        help="a vehicle parameter of the validity map (friction, hitch_offset, payload, wheel_shape): "
                             "the MuJoCo vehicle takes each of --values, the kinematic model keeps the preset")
    parser.add_argument("--values", default=None, help="its values, comma-separated (default: the map's)")
    parser.add_argument("--out", default=None, metavar="FILE.csv", help="also write the table as CSV")
    parser.set_defaults(run=run_command)


def run_command(args) -> int:
    from pj_mujoco.identify.swept_path import swept_path_table
    from pj_mujoco.model.vehicle_spec import preset
    from pj_studies.studies import parse_list

    presets = parse_list(args.vehicles, str, "--vehicles")
    for name in presets:
        preset(name)
    params = from_flags(args, "turn", TurnParams())
    timestep = from_flags(args, "physics", PhysicsParams()).timestep
    check_output_file(args.out, "--out")
    if args.parameter is None:
        table = swept_path_table(presets, params, timestep)
    else:
        table = _over_parameter(presets, params, timestep, args)
    print(format_table(table))
    if args.out:
        table.to_csv(args.out, index=False)
        print(f"written: {args.out}")
    return 0


def _over_parameter(presets, params, timestep: float, args):
    """The table once per value of a vehicle parameter (validity map), checked before any run."""
    import pandas as pd

    from pj_mujoco.identify.swept_path import swept_path_table
    from pj_studies.studies import parse_list
    from pj_studies.validation import VALIDITY_PARAMETERS, check_validity_value, vehicle_variant

    spec = VALIDITY_PARAMETERS.get(args.parameter)
    if spec is None or spec.where != "vehicle":
        vehicle = [name for name, p in VALIDITY_PARAMETERS.items() if p.where == "vehicle"]
        raise ValueError(f"--parameter {args.parameter!r}: the swept path varies a vehicle parameter, one of "
                         f"{', '.join(vehicle)}")
    values = spec.values if args.values is None else \
        tuple(spec.parse(v) for v in parse_list(args.values, str, "--values"))
    values = [check_validity_value(args.parameter, v) for v in values]
    tables = []
    for value in values:
        table = swept_path_table(presets, params, timestep,
                                 physical=lambda s, v=value: vehicle_variant(s, args.parameter, v))
        tables.append(table.assign(parameter=args.parameter, value=spec.label(value)))
    return pd.concat(tables, ignore_index=True)


def format_table(table) -> str:
    """One line per preset: steady-state off-tracking, then per measure kinematic / physics / difference [m]."""
    shown = table[[c for c in ("preset", "parameter", "value", "steady_state_off_tracking") if c in table]].copy()
    for measure in MEASURES:
        shown[measure] = [f"{k:.3f} / {p:.3f} / {d:+.3f}" for k, p, d in
                          zip(table[f"kinematic_{measure}"], table[f"physics_{measure}"],
                              table[f"difference_{measure}"], strict=True)]
    return ("Low-speed turn: kinematic / physics / physics − kinematic [m]\n"
            + shown.to_string(index=False, float_format=lambda v: f"{v:.3f}"))

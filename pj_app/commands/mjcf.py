"""`pj mjcf`: write a baggage-tractor vehicle or fleet to MJCF XML, regenerate models/, or re-identify the
presets' braking (pj_mujoco/model/data/identified_braking.json)."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from pj_app.commands import check_output_file
from pj_app.commands.config import add_field_flag, from_flags
from pj_mujoco.params import PhysicsParams

MAX_FLEET = 100
"""Largest --fleet: vehicles parked side by side in one model."""


def register(subparsers) -> None:
    parser = subparsers.add_parser(
        "mjcf",
        help="write a vehicle or fleet model to MJCF XML",
        description="Generate MuJoCo MJCF for an airport baggage tractor with carts (MjSpec). Examples: "
        "pj mjcf --vehicle baggage-4cart --out tug4.xml; "
        "pj mjcf --vehicle baggage-2cart --fleet 3 --out fleet.xml; "
        "pj mjcf --regenerate-models models; "
        "pj mjcf --identify-braking pj_mujoco/model/data/identified_braking.json",
    )
    parser.add_argument("--vehicle", default="baggage-2cart",
                        help="vehicle preset: baggage-1cart .. baggage-4cart (default %(default)s)")
    parser.add_argument("--carts", type=int, default=None, help="number of carts (1-5), overrides the preset's")
    parser.add_argument("--hitch-offset", type=float, default=None, metavar="M",
                        help="every hitch this far behind its axle [m] (0 = the kinematic on-axle model)")
    parser.add_argument("--fleet", type=int, default=None, metavar="N",
                        help=f"N vehicles parked side by side instead of one (1..{MAX_FLEET})")
    add_field_flag(parser, "physics.timestep", base=PhysicsParams(), unit="s", help="physics timestep")
    parser.add_argument("--out", type=Path, default=None, help="output file (default: print to stdout)")
    parser.add_argument("--force", action="store_true", help="overwrite an existing --out file")
    parser.add_argument("--regenerate-models", type=Path, default=None, metavar="DIR",
                        help="write every generated model file into DIR (the repository's models/) and exit")
    parser.add_argument("--identify-braking", type=Path, default=None, metavar="FILE",
                        help="measure every vehicle preset's stop from 4 m/s in MuJoCo, with and without service "
                        "brakes, write FILE (the repository's pj_mujoco/model/data/identified_braking.json) and exit")
    parser.set_defaults(run=run_command)


def run_command(args: argparse.Namespace) -> int:
    from pj_mujoco.model import mjcf
    from pj_mujoco.model.vehicle_spec import preset

    check_output_file(args.out, "--out", overwrite=args.force)
    if args.fleet is not None and not 1 <= args.fleet <= MAX_FLEET:
        raise ValueError(f"--fleet must be 1..{MAX_FLEET} vehicles; got {args.fleet}")
    timestep = from_flags(args, "physics", PhysicsParams()).timestep  # its bounds: one line naming the field
    if args.regenerate_models is not None:
        from pj_mujoco.model.files import write_models

        for path in write_models(args.regenerate_models):
            print(f"wrote {path}")
        return 0
    if args.identify_braking is not None:
        from pj_mujoco.identify.braking import write_identified

        print(f"wrote {write_identified(args.identify_braking)}")
        return 0
    spec = preset(args.vehicle)
    if args.carts is not None:
        spec = spec.with_carts(args.carts)
    if args.hitch_offset is not None:
        spec = spec.with_hitch_offset(args.hitch_offset)
    if args.fleet is None:
        model = mjcf.vehicle_spec_model(spec, timestep=timestep)
    else:
        model = mjcf.fleet_spec(spec, mjcf.side_by_side_poses(args.fleet, spec), name=f"fleet_{args.fleet}",
                                timestep=timestep)
    xml = model.to_xml()
    if args.out is None:
        sys.stdout.write(xml)
    else:
        args.out.parent.mkdir(parents=True, exist_ok=True)
        args.out.write_text(xml)
        print(f"wrote {args.out}")
    return 0

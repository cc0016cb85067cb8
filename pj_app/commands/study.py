"""`pj study`: the paper's studies as batches of kinematic-twin runs (pj_studies; docs/studies.md).

    pj study swarm --sizes 2,3,5,7,10,20 --densities 0.05,0.10,0.15,0.20,0.25 --runs 500 --out DIR
    pj study avoid-jack --runs 2500 --density 0.12 --out DIR
    pj study params --out DIR [--params-out pj_core/data/presets/tuned.json]
    pj study swarm --runs 20 --out DIR --workers 2            (a quick look; more --runs later extends it)
    pj study swarm --out DIR --scheduler tcp://host:8786      (a Dask cluster; or --scheduler local)
    pj study validate --sizes 1,2,3 --runs 50 --out DIR       (random baggage fleets in the ideal twin, the
                                                              actuated twin and MuJoCo; pj_studies.validation)
    pj study validity --parameter friction --values 0.2,0.4,0.8 --runs 20 --out DIR
                                                             (the same over one physical parameter)

    pj study swarm --params tuned --set controller.evade.weight=3 --out DIR   (a preset, one field changed)

Every finished run is written at once to DIR/runs/; run the same command again to resume.
Then `pj report DIR`. The twin studies (swarm, avoid-jack, params) take --config and --set with the sections
run (max_steps only) and controller (pj_app/commands/config.py).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from pj_app.commands import add_controller_arguments, controller_spec, csv, default
from pj_app.commands.config import PRESET_RULE, Bases, add_config_arguments, add_field_flag, add_params_argument
from pj_core.params import default_preset
from pj_core.run import RunParams
from pj_studies.studies import AVOID_JACK, DEFAULT_PARAMETERS, SWARM, ParamsDesign
from pj_studies.validation import VALIDATION, VALIDITY_PARAMETERS


def register(subparsers) -> None:
    parser = subparsers.add_parser("study", help="run one of the paper's studies (resumable, parallel)",
                                   description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    execution = argparse.ArgumentParser(add_help=False)
    out = execution.add_argument_group("output and execution")
    out.add_argument("--out", required=True, metavar="DIR", help="study folder (created; resumed if it exists)")
    out.add_argument("--workers", type=int, default=None, metavar="N",
                     help="parallel runs: 1 = serial in this process, N > 1 = a process pool, with "
                          "--scheduler local = Dask workers (default: the CPUs available)")
    out.add_argument("--scheduler", metavar="ADDR|local",
                     help="run on Dask: a scheduler address (tcp://host:8786) or 'local' for a local cluster")
    out.add_argument("--scheduler-timeout", type=float, default=5.0, metavar="S",
                     help="seconds to wait for the Dask scheduler (default 5)")
    out.add_argument("--retry-errors", action="store_true", help="run again the runs recorded as errors")
    out.add_argument("--wait", action="store_true",
                     help="if another `pj study` works on DIR, wait for it (default: say who and exit with status 2)")
    out.add_argument("--no-progress", action="store_true", help="no progress bar")
    out.add_argument("--seed-base", type=int, default=0, help="run k of a cell uses seed SEED_BASE + k (default 0)")
    common = argparse.ArgumentParser(add_help=False, parents=[execution])
    run = common.add_argument_group("runs")
    add_params_argument(run, f"{default_preset()}: {PRESET_RULE}; the paper uses its tuned set for swarm and "
                             "avoid-jack: --params tuned after `pj study params`")
    run.add_argument("--world", choices=("torus", "plane"), default="torus", help="world (default torus)")
    add_controller_arguments(run)

    studies = parser.add_subparsers(dest="study", required=True, metavar="STUDY")
    swarm = studies.add_parser("swarm", parents=[common], help="paper 5.5: N_H x rho grid (15,000 runs)",
                               description="Swarm performance over N_H x rho (paper 5.5).")
    swarm.add_argument("--sizes", default=csv(SWARM.sizes), help="swarm sizes N_H (default %(default)s)")
    swarm.add_argument("--densities", default=csv(SWARM.densities),
                       help="densities rho in (0, 1) (default %(default)s)")
    swarm.add_argument("--runs", type=int, default=SWARM.runs, help="scenarios per cell (default %(default)s)")
    add_run_parameters(swarm, SWARM.max_steps, "pj_studies.studies.SWARM")

    avoid = studies.add_parser("avoid-jack", parents=[common], help="paper 5.4: N_H = 1 and 2 (2 x 2,500 runs)",
                               description="The comparison to Avoid-Jack (paper 5.4): N_H = 1 and 2.")
    avoid.add_argument("--density", type=float, default=AVOID_JACK.densities[0],
                       help="density rho (the paper does not give it; default %(default)s)")
    avoid.add_argument("--sizes", default=csv(AVOID_JACK.sizes), help="swarm sizes N_H (default %(default)s)")
    avoid.add_argument("--runs", type=int, default=AVOID_JACK.runs, help="scenarios per size (default %(default)s)")
    add_run_parameters(avoid, AVOID_JACK.max_steps, "pj_studies.studies.AVOID_JACK")

    params = studies.add_parser("params", parents=[common], help="paper 5.2: one parameter at a time (3,700 runs)",
                                description="The parameter study (paper 5.2): one parameter at a time "
                                            "from the baseline (--params), the same scenarios for every value.")
    params.add_argument("--parameters", default=None,
                        help=f"comma-separated parameter paths (default: {', '.join(DEFAULT_PARAMETERS)})")
    params.add_argument("--havs", type=int, default=default(ParamsDesign, "n_havs"),
                        help="HAVs per scenario (default %(default)s)")
    params.add_argument("--density", type=float, default=default(ParamsDesign, "density"),
                        help="density rho (default %(default)s)")
    params.add_argument("--runs", type=int, default=default(ParamsDesign, "runs"),
                        help="scenarios per parameter set (default %(default)s)")
    add_run_parameters(params, default(ParamsDesign, "max_steps"), "pj_studies.studies.ParamsDesign.max_steps")
    params.add_argument("--params-out", metavar="FILE.json", type=Path,
                        help="also install the tuned set as this controller preset file, e.g. "
                             "pj_core/data/presets/tuned.json to replace the shipped one (it is always saved as "
                             "DIR/tuned.json)")
    validate = studies.add_parser(
        "validate", parents=[execution], help="random baggage fleets in twin, actuated twin and MuJoCo",
        description="Random fleets of baggage tractors (1-4 carts) on a plane, each run in the ideal twin, the "
                    "actuated twin and MuJoCo with the same controller preset (pj_studies/validation.py).")
    validity = studies.add_parser(
        "validity", parents=[execution], help="the validation study over one physical parameter (validity map)",
        description="The validation study over the values of one physical parameter; the twins keep the nominal "
                    "vehicles (pj_studies/validation.py).")
    for sub, sizes, runs in ((validate, VALIDATION.sizes, VALIDATION.runs),
                             (validity, VALIDATION.validity_sizes, VALIDATION.validity_runs)):
        sub.add_argument("--sizes", default=csv(sizes), help="swarm sizes N_H (default %(default)s)")
        sub.add_argument("--densities", default=csv(VALIDATION.densities),
                         help="densities rho in (0, 1): the square starts and goals are drawn in (default %(default)s)")
        sub.add_argument("--runs", type=int, default=runs, help="random fleets per cell (default %(default)s)")
        sub.set_defaults(config_bases=Bases(run=RunParams(max_steps=VALIDATION.max_steps), run_fields=("max_steps",)))
        add_field_flag(sub, "run.max_steps", unit="steps", type=int, help="step cap of every simulator",
                       source="pj_studies.validation.VALIDATION")
        sub.add_argument("--params", default=csv(VALIDATION.controller_presets), metavar="PRESETS",
                         help="controller presets, comma-separated, each on the same fleets (default %(default)s: "
                              "the preset for baggage tractors, pj_core.params.default_preset, and the physical "
                              "controller on it)")
        sub.add_argument("--vehicles", default=csv(VALIDATION.vehicle_presets),
                         help="vehicle presets a fleet is drawn from (default %(default)s)")
        sub.add_argument("--world", default="plane",
                         help="world (plane only: the physics scene has no torus)")
        sub.add_argument("--perturbation", type=float, default=VALIDATION.perturbation, metavar="EPS",
                         help="the chaos ceiling: every simulator runs each fleet once more with HAV 0's start moved "
                              "by EPS [m] in a seeded random direction (default %(default)s; 0: no ceiling)")
    validity.add_argument("--parameter", required=True, metavar="NAME",
                          help=f"the physical parameter: {', '.join(VALIDITY_PARAMETERS)}")
    validity.add_argument("--values", default=None,
                          help="its values, comma-separated (default: the parameter's map values, "
                               "pj_studies.validation.VALIDITY_PARAMETERS)")
    for sub in (swarm, avoid, params, validate, validity):
        sub.set_defaults(run=run_command)


def add_run_parameters(parser, max_steps: int, source: str) -> None:
    """--config, --set and --max-steps of a twin study: its runs are judged by RunParams with the study's step cap."""
    group = parser.add_argument_group("parameters (precedence: --params < --config < --max-steps < --set)")
    add_config_arguments(parser, Bases(run=RunParams(max_steps=max_steps), run_fields=("max_steps",)), group=group)
    add_field_flag(parser, "run.max_steps", unit="steps", type=int, group=group, help="step cap", source=source)


def build_design(args):
    """The design the command line describes (ValueError for bad input)."""
    from pj_app.commands.config import settings_from
    from pj_studies import studies

    if args.study in ("validate", "validity"):
        return build_validation_design(args)
    controller = controller_spec(args)
    settings = settings_from(args)  # the paper's random trucks: no vehicle preset, default_preset() = baseline
    params, max_steps = settings.controller, settings.run.max_steps
    common = {"params": params.to_dict(), "params_name": settings.label, "world": args.world,
              "seed_base": args.seed_base, "controller": None if controller is None else controller.to_dict()}
    if args.study == "params" and controller is not None:
        raise ValueError("--controller: the params study tunes PreventJack's parameters; it runs no other controller")
    if args.study == "swarm":
        sizes = studies.parse_list(args.sizes, int, "--sizes")
        densities = studies.parse_list(args.densities, float, "--densities")
        return studies.swarm_design(sizes, densities, runs=args.runs, max_steps=max_steps, **common)
    if args.study == "avoid-jack":
        sizes = studies.parse_list(args.sizes, int, "--sizes")
        studies.check_densities((args.density,), "--density")
        return studies.avoid_jack_design(args.density, runs=args.runs, max_steps=max_steps, sizes=sizes, **common)
    parameters = studies.DEFAULT_PARAMETERS if args.parameters is None else \
        studies.parse_list(args.parameters, str, "--parameters")
    studies.check_densities((args.density,), "--density")
    return studies.params_design(parameters, params, params_name=settings.label, runs=args.runs,
                                 n_havs=args.havs, density=args.density, max_steps=max_steps,
                                 world=args.world, seed_base=args.seed_base)


def build_validation_design(args):
    """The validation design (`pj study validate` / `validity`) the command line describes."""
    from pj_app.commands.config import from_flags
    from pj_studies import studies, validation

    parameter, values = None, ()
    if args.study == "validity":
        if args.parameter not in VALIDITY_PARAMETERS:
            raise ValueError(f"--parameter: unknown validity parameter {args.parameter!r}; known: "
                             f"{', '.join(VALIDITY_PARAMETERS)}")
        parameter = args.parameter
        spec = VALIDITY_PARAMETERS[parameter]
        values = spec.values if args.values is None else \
            tuple(spec.parse(v) for v in studies.parse_list(args.values, str, "--values"))
    return validation.validation_design(
        args.study, sizes=studies.parse_list(args.sizes, int, "--sizes"),
        densities=studies.parse_list(args.densities, float, "--densities"), runs=args.runs,
        max_steps=from_flags(args, "run").max_steps,
        controller_presets=studies.parse_list(args.params, str, "--params"),
        vehicle_presets=studies.parse_list(args.vehicles, str, "--vehicles"), parameter=parameter, values=values,
        seed_base=args.seed_base, world=args.world, perturbation=args.perturbation)


def run_command(args) -> int:
    from pj_studies.runner import run_study

    design = build_design(args)
    preset_paths = []
    if args.study == "params":
        preset_paths.append(Path(args.out) / "tuned.json")
        if args.params_out is not None:
            check_file_target(args.params_out, "--params-out")
            preset_paths.append(args.params_out)
    try:
        outcome = run_study(design, args.out, workers=args.workers, scheduler=args.scheduler,
                            scheduler_timeout=args.scheduler_timeout, progress=not args.no_progress,
                            retry_errors=args.retry_errors, preset_paths=preset_paths, wait=args.wait)
    except KeyboardInterrupt:
        print(f"interrupted: finished runs are in {args.out}; run the same command to resume", file=sys.stderr)
        return 130
    ran = sum(r.ran for r in outcome.results)
    skipped = outcome.results[0].done_before
    errors = sum(r.outcomes["error"] for r in outcome.results)
    wall = sum(r.wall_s for r in outcome.results)
    rate = f", {3600 * ran / wall:,.0f} runs/h" if ran and wall > 0 else ""
    print(f"ran {ran:,} runs in {wall:.1f} s{rate}; {skipped:,} were already done"
          + (f"; {errors} raised (outcome 'error', see the report)" if errors else ""))
    if outcome.missing:
        print(f"{outcome.missing:,} runs did not finish; run the same command again to resume", file=sys.stderr)
        return 1
    print(f"complete: pj report {args.out}")
    return 0


def check_file_target(path: Path, option: str) -> None:
    """Refuse, before any work, an output file that could not be written: a folder, or a missing parent."""
    if path.is_dir():
        raise ValueError(f"{option} {str(path)!r} is a folder; give a file name")
    if not path.parent.is_dir():
        raise ValueError(f"{option} {str(path)!r}: the folder {str(path.parent)!r} does not exist")

"""One config form for the commands that run simulations (`pj twin`, `pj compare`, `pj study`): the run, physics
and controller parameters of a command, from its flags, a file and dotted overrides, in one order.

    pj compare --scenario three-havs --config mine.toml --set physics.timestep=0.005 --out out/mine
    pj twin --set run.max_steps=2000 --set controller.evade.weight=3

A config file (`--config FILE`: JSON, or TOML by the suffix .toml) has up to three sections:

    run         pj_core.run.RunParams fields            {"max_steps": 2000, "arrival_distance": 1.5}
    physics     pj_mujoco.params.PhysicsParams fields   {"timestep": 0.005, "acceleration": "inf"}
    controller  a controller preset (name or JSON file), or a mapping as ControllerParams.from_dict takes,
                laid over the preset (--params, or the default one)   {"evade": {"weight": 3.0}}

`--set SECTION.FIELD=VALUE` (repeatable) sets one field; VALUE is a JSON scalar (a number, true, false, null, a
quoted string) or inf. Precedence, later wins, field by field:

    1. the dataclasses' defaults (the command's own judge where it has one: pj compare's COMPARISON_RUN, a study's
       step cap)
    2. --params PRESET (default: `pj_core.params.default_preset`, the preset for the vehicles simulated)
    3. --config FILE
    4. the command's own flags (--max-steps, --timestep, --acceleration, ...), where given
    5. --set, in the order given

A flag that sets a field is named after it (dashes for underscores), takes the field's unit (SI, radians) and
states its default as read from the object that owns it (`add_field_flag`); its argparse default is None, "not
given", so that the order above holds. Everything is checked before any work starts: an unknown section or field,
or a bad value, is one line naming the field and what is allowed (the dataclasses' own checks, ValueError).
"""

from __future__ import annotations

import dataclasses
import json
import math
import typing
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from pj_core.params import ControllerParams
    from pj_core.run import RunParams
    from pj_mujoco.params import PhysicsParams

SECTIONS = ("run", "physics", "controller")
"""The sections of a config file and of --set."""


@dataclass(frozen=True)
class Bases:
    """What a command's settings start from.

    run         its run judge (RunParams(), pj compare's COMPARISON_RUN, a study's step cap)
    physics     PhysicsParams() where it runs physics, None where it runs none (no physics section)
    run_fields  the RunParams fields it can set (None: all; a study sets max_steps only)
    """

    run: RunParams
    physics: PhysicsParams | None = None
    run_fields: tuple[str, ...] | None = None

    @property
    def sections(self) -> tuple[str, ...]:
        return tuple(name for name in SECTIONS if name != "physics" or self.physics is not None)


@dataclass(frozen=True)
class Settings:
    """A command's parameters once every source is applied (`settings_from`)."""

    run: RunParams
    physics: PhysicsParams | None
    """None for a command that runs no physics."""
    controller: ControllerParams
    preset: str
    """The controller preset it started from: --params, the config's controller name, or the default one."""
    changed: tuple[str, ...] = ()
    """The controller fields --config and --set changed from the preset, as path=value."""
    sweeps: dict[str, tuple[float, ...]] = field(default_factory=dict)
    """Physics field -> its values, for a list-valued flag given more than one value (pj compare's sweep)."""

    @property
    def label(self) -> str:
        """The preset, and what was changed from it (a study's params_name)."""
        return self.preset if not self.changed else f"{self.preset} with {', '.join(self.changed)}"

    def to_config(self) -> dict[str, Any]:
        """These settings as a --config mapping (non-finite numbers as "inf"), which reproduces them."""
        data: dict[str, Any] = {"description": f"controller: {self.label}", "run": dataclasses.asdict(self.run)}
        if self.physics is not None:
            data["physics"] = dataclasses.asdict(self.physics)
        data["controller"] = self.controller.to_dict()
        return _inf_as_text(data)


# --- the options --------------------------------------------------------------------------------------------


def add_params_argument(parser, default: str) -> None:
    """--params: the controller preset, a name or a JSON file; `default` says which preset runs without it."""
    from pj_core.params import PAPER_PRESET, PRESET_DIR

    names = ", ".join([PAPER_PRESET, *sorted(path.stem for path in PRESET_DIR.glob("*.json"))])
    parser.add_argument("--params", default=None, metavar="PRESET",
                        help=f"controller preset: a name ({names}) or a JSON file (default: {default})")


PRESET_RULE = ("the preset for the vehicles simulated, pj_core.params.default_preset: the paper's baseline for the "
               "paper's trucks, baggage-tractor for physical vehicle presets")
"""How --params' default reads in the help of every command that runs a simulation."""


def add_config_arguments(parser, bases: Bases, group=None) -> None:
    """--config FILE and --set SECTION.FIELD=VALUE, and the `bases` the command's settings start from."""
    parser.set_defaults(config_bases=bases)
    target = parser if group is None else group
    sections = [f"{name} ({type_name(getattr(bases, name))} fields)" for name in bases.sections if name != "controller"]
    sections.append("controller (a preset, or a mapping of ControllerParams fields laid over --params)")
    target.add_argument("--config", default=None, metavar="FILE",
                        help=f"parameters from a JSON or TOML (.toml) file with the sections {', '.join(sections)}; "
                             "the flags and --set win over it (pj_app/commands/config.py)")
    target.add_argument("--set", action="append", dest="overrides", default=None, metavar="SECTION.FIELD=VALUE",
                        help="set one field, e.g. run.max_steps=2000, controller.evade.weight=3"
                             + (", physics.timestep=0.005" if bases.physics is not None else "")
                             + " (a JSON scalar or inf; repeatable; wins over --config and the flags)")


def add_field_flag(parser, path: str, *, unit: str, help: str, type=float, group=None, base=None,
                   source: str | None = None, listed: bool = False, none: str | None = None,
                   note: str | None = None, metavar: str | None = None) -> None:
    """A flag that sets the field `path` ("section.field"), named after the field, in its unit, its default stated
    as read from `base` (default: the parser's config bases' section), argparse default None (not given).

    source: where the help says the default comes from (default "Class.field"); listed: the flag takes a
    comma-separated list (pj compare sweeps over more than one value); none: what the field's None means
    (e.g. "the vehicle preset's"); note: appended to the help. A bool field is an on/off flag.
    """
    section, name = path.split(".")
    if base is None:
        base = getattr(parser.get_default("config_bases"), section)
    value = getattr(base, name)  # an unknown field raises here, when the parser is built
    flag = "--" + name.replace("_", "-")
    target = parser if group is None else group
    source = source or f"{type_name(base)}.{name}"
    notes = "".join(f"; {text}" for text in (note, "a comma-separated list runs one comparison per value"
                                             if listed else None) if text)
    if isinstance(value, bool):
        target.add_argument(flag, action="store_true", default=None,
                            help=f"{help} (default {'on' if value else 'off'}: {source}{notes})")
    else:
        shown = f": {none}, {source} = None" if value is None else f" {describe(value, unit)}: {source}"
        units = "" if unit == "-" else f" [{unit}]"
        target.add_argument(flag, type=str if listed else type, default=None, metavar=metavar or unit_metavar(unit),
                            help=f"{help}{units} (default{shown}{notes})")
    flags = parser.get_default("field_flags") or ()
    parser.set_defaults(field_flags=(*flags, (name, path, listed)))


def type_name(obj) -> str:
    return type(obj).__name__


def unit_metavar(unit: str) -> str:
    return {"-": "N", "steps": "N"}.get(unit, unit.upper().replace("/", "_").replace("²", "2"))


def describe(value, unit: str) -> str:
    """A default with its unit; radians also in degrees (0.261799 rad ≈ 15°)."""
    text = f"{value:g}" if isinstance(value, float) else str(value)
    if unit in ("-", "steps"):
        return text
    if unit.startswith("rad") and isinstance(value, int | float) and math.isfinite(value):
        return f"{text} {unit} ≈ {math.degrees(value):g}°{unit[3:]}"
    return f"{text} {unit}"


def flag_values(args, section: str) -> dict[str, Any]:
    """The fields of `section` the command's flags were given (a list-valued flag: its values as a tuple)."""
    given = {}
    for dest, path, listed in getattr(args, "field_flags", ()) or ():
        where, name = path.split(".")
        value = getattr(args, dest)
        if where == section and value is not None:
            given[name] = parse_list(value, "--" + name.replace("_", "-")) if listed else value
    return given


def from_flags(args, section: str, base=None):
    """`base` (default: the command's config bases' `section`) with the fields its flags were given, checked
    (for commands without --config: pj mjcf, identify, swept-path, study validate)."""
    if base is None:
        base = getattr(args.config_bases, section)
    return _built(base, flag_values(args, section), section)


def parse_list(text: str, option: str) -> tuple[float, ...]:
    """A comma-separated list of numbers (inf allowed), each once; ValueError naming the option."""
    try:
        values = tuple(float(v.strip()) for v in text.split(","))
    except ValueError:
        raise ValueError(f"{option} must be a number or a comma-separated list of numbers (inf allowed); "
                         f"got {text!r}") from None
    if len(set(values)) != len(values):
        raise ValueError(f"{option} lists a value twice; got {text!r}")
    return values


# --- the settings -----------------------------------------------------------------------------------------


def settings_from(args, vehicle_presets=()) -> Settings:
    """The run, physics and controller parameters of a command, every source applied in the module's order.

    vehicle_presets: the simulated HAVs' physical vehicle presets (`HAVTask.preset`, None for none), which pick
    the default controller preset (`pj_core.params.default_preset`). ValueError (one line) for anything wrong.
    """
    from pj_core.params import default_preset, load_preset

    bases: Bases = args.config_bases
    config = read_config(args.config, bases) if args.config else {}
    overrides = [parse_set(text, bases) for text in args.overrides or ()]

    named = config.get("controller") if isinstance(config.get("controller"), str) else None
    if named is not None and args.params is not None:
        raise ValueError(f"--params {args.params} and --config {args.config}'s controller {named!r} both name the "
                         "controller preset; give it once (a mapping in the config's controller is laid over "
                         "--params)")
    preset = named or args.params or default_preset(vehicle_presets)
    controller = load_preset(preset)

    changes: dict[str, dict[str, Any]] = {"run": {}, "physics": {}}
    for section in changes:
        for name, value in config.get(section, {}).items():
            changes[section][name] = value
    sweeps: dict[str, tuple[float, ...]] = {}
    for section in changes:
        for name, value in flag_values(args, section).items():
            if isinstance(value, tuple) and len(value) > 1:
                sweeps[name] = value
            else:
                changes[section][name] = value[0] if isinstance(value, tuple) else value
    data = None  # the controller as a mapping, once anything changes it
    if isinstance(config.get("controller"), dict):
        data = _merge(controller.to_dict(), config["controller"])
    for text, section, name, value in overrides:
        if section == "controller":
            _check_controller_path(controller, data, name, text)
            data = _merge(controller.to_dict() if data is None else data, _nested(name, value))
            continue
        if section == "physics" and name in sweeps:
            raise ValueError(f"--set {text} and the list --{name.replace('_', '-')} set the same field; give one")
        changes[section][name] = value

    run = _built(bases.run, changes["run"], "run", bases.run_fields)
    physics = None if bases.physics is None else _built(bases.physics, changes["physics"], "physics")
    changed: tuple[str, ...] = ()
    if data is not None:
        from pj_core.params import ControllerParams

        built = ControllerParams.from_dict(data)
        changed = tuple(f"{path}={_text(value)}" for path, value in _differences(controller.to_dict(),
                                                                                  built.to_dict()))
        controller = built
    return Settings(run, physics, controller, str(preset), changed, sweeps)


def read_config(path: str, bases: Bases) -> dict[str, Any]:
    """The sections of a --config file (JSON, or TOML by suffix), checked for their shape (not yet their values)."""
    file = Path(path)
    if not file.is_file():
        raise ValueError(f"--config {path!r}: no such file")
    try:
        text = file.read_text(encoding="utf-8")
    except UnicodeDecodeError as error:
        raise ValueError(f"--config {path}: not UTF-8 text (byte {error.start}: {error.reason})") from None
    if file.suffix.lower() == ".toml":
        import tomllib

        try:
            data = tomllib.loads(text)
        except tomllib.TOMLDecodeError as error:
            raise ValueError(f"--config {path} is not valid TOML: {error}") from None
    else:
        try:
            data = json.loads(text)
        except json.JSONDecodeError as error:
            raise ValueError(f"--config {path} is not valid JSON: {error}") from None
    if not isinstance(data, dict):
        raise ValueError(f"--config {path} must hold a mapping of sections ({', '.join(bases.sections)}); "
                         f"got {type(data).__name__}")
    data = {key: value for key, value in data.items() if key != "description"}
    for key, value in data.items():
        where = f"--config {path}"
        _check_section(key, bases, where)
        if key == "controller":
            if not isinstance(value, str | dict):
                raise ValueError(f"{where}: controller must be a preset name or a mapping of ControllerParams "
                                 f"fields; got {value!r}")
        elif not isinstance(value, dict):
            raise ValueError(f"{where}: {key} must be a mapping of {type_name(getattr(bases, key))} fields; "
                             f"got {value!r}")
    return data


def parse_set(text: str, bases: Bases) -> tuple[str, str, str, Any]:
    """(text, section, field path, value) of one --set SECTION.FIELD=VALUE; ValueError naming what is wrong."""
    target, equals, raw = text.partition("=")
    section, dot, name = target.strip().partition(".")
    if not equals or not dot or not name:
        raise ValueError(f"--set {text!r} must be SECTION.FIELD=VALUE, e.g. run.max_steps=2000; sections: "
                         f"{', '.join(bases.sections)}")
    _check_section(section, bases, f"--set {text}")
    if section != "controller" and "." in name:
        raise ValueError(f"--set {text}: {section} has no nested fields; "
                         f"{_fields_text(getattr(bases, section))}")
    return text, section, name, parse_value(raw)


def parse_value(text: str) -> Any:
    """A --set value: a JSON scalar (number, true, false, null, "string"), inf / -inf, or else the bare text."""
    word = text.strip()
    if word.lower() in ("inf", "+inf", "infinity"):
        return math.inf
    if word.lower() in ("-inf", "-infinity"):
        return -math.inf
    try:
        value = json.loads(word)
    except ValueError:
        return word
    if isinstance(value, dict | list):
        raise ValueError(f"--set takes one value, not {type(value).__name__}; got {text!r}")
    return value


# --- helpers ------------------------------------------------------------------------------------------------


def _check_section(section: str, bases: Bases, where: str) -> None:
    if section in bases.sections:
        return
    if section in SECTIONS:
        raise ValueError(f"{where}: this command runs no physics, so {section!r} sets nothing here; sections: "
                         f"{', '.join(bases.sections)}")
    raise ValueError(f"{where}: unknown section {section!r}; sections: {', '.join(bases.sections)}")


def _fields_text(obj) -> str:
    return f"{type_name(obj)} has the fields {', '.join(f.name for f in dataclasses.fields(obj))}"


def _built(base, changes: dict[str, Any], section: str, allowed: tuple[str, ...] | None = None):
    """`base` with `changes` (field -> value) replaced at once (so checks across fields see the final values),
    each value checked against the field's type first; ValueError naming the field."""
    if not changes:
        return base
    names = {f.name for f in dataclasses.fields(base)}
    typed = {}
    for name, value in changes.items():
        if name not in names:
            raise ValueError(f"unknown field {section}.{name}: {_fields_text(base)}")
        if allowed is not None and name not in allowed:
            raise ValueError(f"{section}.{name} cannot be set here: this command sets "
                             f"{', '.join(f'{section}.{n}' for n in allowed)} only (its runs keep "
                             f"{type_name(base)}'s other defaults)")
        typed[name] = _typed(base, name, value)
    return dataclasses.replace(base, **typed)


def _typed(base, name: str, value: Any) -> Any:
    """`value` as field `name` of `base`'s dataclass holds it (int, float, bool, or None where it may be None);
    ValueError "{Class}.{name} must be ...; got value" otherwise (bounds are the dataclass's own check)."""
    hint = typing.get_type_hints(type(base))[name]
    kinds = set(typing.get_args(hint)) or {hint}
    optional = type(None) in kinds
    owner = f"{type_name(base)}.{name}"
    if isinstance(value, str) and value.strip().lower() in ("inf", "+inf", "infinity") and float in kinds:
        value = math.inf
    if value is None:
        if optional:
            return None
        raise ValueError(f"{owner} cannot be null; got None")
    if bool in kinds:
        if isinstance(value, bool):
            return value
        raise ValueError(f"{owner} must be true or false; got {value!r}")
    numeric = isinstance(value, int | float) and not isinstance(value, bool)
    if int in kinds:
        if numeric and math.isfinite(value) and value == int(value):
            return int(value)
        raise ValueError(f"{owner} must be an integer; got {value!r}")
    if float in kinds:
        if numeric:
            return float(value)
        raise ValueError(f"{owner} must be a number{' or null' if optional else ''}; got {value!r}")
    return value


def _check_controller_path(controller, data: dict[str, Any] | None, path: str, text: str) -> None:
    """Refuse, naming the known fields, a --set controller path that is unknown, a whole section, or under an
    optional section (physical) that neither the preset nor the config's controller mapping gives."""
    from pj_core.params import field_value

    head, _, rest = path.partition(".")
    target = controller
    if head in {f.name for f in dataclasses.fields(controller)} and getattr(controller, head) is None and rest:
        if not isinstance((data or {}).get(head), dict):
            raise ValueError(f"--set {text}: the preset has no {head!r} section, so controller.{path} has nothing to "
                             f"set (a preset with one, e.g. --params physical, or a --config controller mapping "
                             f"sets it)")
        section = next(kind for kind in typing.get_args(typing.get_type_hints(type(controller))[head])
                       if kind is not type(None))
        target, path = section(), rest  # the config gave the section: its fields are the dataclass's
    try:
        value = field_value(target, path)
    except ValueError as error:
        raise ValueError(f"--set {text}: {error}") from None
    if dataclasses.is_dataclass(value):
        raise ValueError(f"--set {text}: controller.{path} is a section; set one of its fields: "
                         f"{', '.join(f.name for f in dataclasses.fields(value))}")


def _merge(base: dict[str, Any], changes: dict[str, Any]) -> dict[str, Any]:
    """`base` with `changes` laid over it, mapping by mapping."""
    out = dict(base)
    for key, value in changes.items():
        out[key] = _merge(out[key], value) if isinstance(value, dict) and isinstance(out.get(key), dict) else value
    return out


def _nested(path: str, value: Any) -> dict[str, Any]:
    head, _, rest = path.partition(".")
    return {head: _nested(rest, value) if rest else value}


def _differences(before: dict[str, Any], after: dict[str, Any], prefix: str = ""):
    """(path, value) of every leaf of `after` that differs from `before`, in `after`'s order."""
    for key, value in after.items():
        old = before.get(key) if isinstance(before, dict) else None
        if isinstance(value, dict):
            yield from _differences(old if isinstance(old, dict) else {}, value, f"{prefix}{key}.")
        elif value != old:
            yield f"{prefix}{key}", value


def _text(value: Any) -> str:
    return f"{value:g}" if isinstance(value, float) else json.dumps(value)


def _inf_as_text(data: Any) -> Any:
    if isinstance(data, dict):
        return {key: _inf_as_text(value) for key, value in data.items()}
    if isinstance(data, float) and math.isinf(data):
        return "inf" if data > 0 else "-inf"
    return data

"""The per-study options a manifest column or a cohort flag may set, with the CLI's names.

Each option belongs to one stage of a pipeline: `read` (vistf.read_volume), `auto_tf`
(vistf.auto_tf) or `render` (vistf.render_views). Values arrive as text (CSV cells, flags)
and are converted here; ranges are left to the module, whose ValueError then fails the
study with its own message.
"""

from dataclasses import dataclass
from typing import Callable


def _auto_or_float(text: str):
    return "auto" if text == "auto" else float(text)


def _views(text: str):
    return "all6" if text == "all6" else int(text)


def _size(text: str):
    w, sep, h = text.lower().partition("x")
    if not sep:
        raise ValueError("expected WxH")
    return (int(w), int(h))


def _axes(text: str):
    return [a.strip() for a in text.split(",") if a.strip()]


@dataclass(frozen=True)
class Option:
    name: str        # keyword name (underscores); the CLI's flag is --name with dashes
    stage: str       # read | auto_tf | render
    convert: Callable[[str], object]
    expects: str     # for error messages
    metavar: str     # for --help


OPTIONS = {o.name: o for o in [
    Option("frame", "read", int, "an integer", "N"),
    Option("series", "read", str, "a series number or UID", "N|UID"),
    Option("target", "auto_tf", str, "int, gmag, occ-int, occ-gmag, prop-int or prop-gmag", "T"),
    Option("threshold", "auto_tf", float, "a number", "X"),
    Option("prior_int", "auto_tf", float, "a number", "I"),
    Option("prior_sigma", "auto_tf", float, "a number", "S"),
    Option("views", "auto_tf", _views, "all6 or a number of viewpoints", "all6|N"),
    Option("rays", "auto_tf", int, "an integer", "N"),
    Option("iterations", "auto_tf", int, "an integer", "N"),
    Option("tolerance", "auto_tf", float, "a number", "D"),
    Option("newton_step", "auto_tf", float, "a number", "S"),
    Option("step_rule", "auto_tf", str, "limit or scale", "limit|scale"),
    Option("opacity_scale", "auto_tf", _auto_or_float, "auto or a number", "auto|K"),
    Option("segments", "auto_tf", int, "an integer", "K"),
    Option("exposure", "render", _auto_or_float, "auto or a number", "auto|G"),
    Option("up", "render", str, "an axis such as +z", "AXIS"),
    Option("flip", "render", _axes, "axes x, y or z, comma-separated", "AXES"),
    Option("size", "render", _size, "WxH, e.g. 512x512", "WxH"),
    Option("tile", "render", int, "an integer (pixels of each of the six views)", "N"),
]}

# The stages each pipeline runs; an option of another stage does not apply to it.
PIPELINE_STAGES = {
    "auto-tf": ("read", "auto_tf", "render"),
    "rules": ("read", "render"),
    "render": ("read", "render"),
}


def option_name(column: str) -> str:
    """A column or flag name in the keyword form: `newton-step` -> `newton_step`."""
    return column.strip().lower().replace("-", "_")


def unusable(name: str, pipeline: str, kind: str = "option"):
    """Why option `name` cannot be set for `pipeline` (a message), or None when it can."""
    option = OPTIONS.get(name)
    if option is None:
        known = ", ".join(sorted(n for n, o in OPTIONS.items() if o.stage in PIPELINE_STAGES[pipeline]))
        return f"unknown {kind} '{name}' (known for --pipeline {pipeline}: {known})"
    if option.stage not in PIPELINE_STAGES[pipeline]:
        return f"{kind} '{name}' does not apply to --pipeline {pipeline}"
    return None


def convert(name: str, text: str, pipeline: str, where: str):
    """The value of option `name` from `text`; ValueError naming `where` when it does not fit."""
    problem = unusable(name, pipeline)
    if problem:
        raise ValueError(f"{where}: {problem}")
    option = OPTIONS[name]
    try:
        return option.convert(text.strip())
    except ValueError:
        raise ValueError(f"{where}: {name} must be {option.expects}, got '{text}'") from None


def split_by_stage(options: dict) -> dict:
    """{stage: {name: value}} of a study's options, for the module's keyword arguments."""
    stages = {}
    for name, value in options.items():
        stages.setdefault(OPTIONS[name].stage, {})[name] = value
    return stages

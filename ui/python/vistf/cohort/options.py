"""The per-study options a manifest column or a cohort flag may set, with the CLI's names.

Each option belongs to one stage of a pipeline: `read` (vistf.read_volume), `auto_tf`
(vistf.auto_tf) or `render` (vistf.render_views, or rules.apply's rendering). Values arrive
as text (CSV cells, flags) and are converted here, and every value (a converted one, or one
that run_cohort's caller passes) is checked here against the module's own ranges before any
study runs, so that a bad value is one usage or manifest error rather than a failure of
every study.
"""

import math
from dataclasses import dataclass
from typing import Callable

# ---- text to values -------------------------------------------------------------------------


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


# ---- the module's ranges --------------------------------------------------------------------
# vistf has no call that checks parameters without doing the work (auto_tf, render_views and
# rules.apply check theirs first but then run, on a device), so the ranges are copied here, in
# this one table, from the module: help(vistf.auto_tf) and `vistf auto-tf --help` state some
# (opacity_scale [1, 64], prior_int 0..255, views all6 or 1..1000); the rest are the module's
# checks (auto_tf: compute/autotf/auto_tf.cpp validate() and ui/python/src/bind_auto_tf.cpp;
# render_views: ui/python/src/bind_render.cpp; rules.apply: its docstring, size 16..8192).
# A check returns None, or what the value must be ("must be in 0..1000").

AXES = ("+x", "-x", "+y", "-y", "+z", "-z")


def _is_int(v) -> bool:
    return isinstance(v, int) and not isinstance(v, bool)


def _is_number(v) -> bool:
    return (_is_int(v) or isinstance(v, float)) and math.isfinite(v)


def integer(lo, hi=None):
    span = f"{lo}..{hi}" if hi is not None else f">= {lo}"

    def check(v, pipeline):
        return None if _is_int(v) and v >= lo and (hi is None or v <= hi) else f"must be an integer {'in ' if hi is not None else ''}{span}"
    return check


def number(lo, hi, lo_open=False, auto=False):
    span = f"{'(' if lo_open else '['}{lo:g}, {hi:g}]"

    def check(v, pipeline):
        if auto and v == "auto":
            return None
        ok = _is_number(v) and (v > lo if lo_open else v >= lo) and v <= hi
        return None if ok else f"must be {'auto or ' if auto else ''}a number in {span}"
    return check


def one_of(*choices):
    def check(v, pipeline):
        return None if v in choices else f"must be one of {', '.join(choices)}"
    return check


def _views_check(v, pipeline):
    return None if v == "all6" or (_is_int(v) and 1 <= v <= 1000) else "must be all6 or a number of viewpoints in 1..1000"


def _text(v, pipeline):
    return None if isinstance(v, str) and v else "must be a non-empty text"


def _flip_check(v, pipeline):
    ok = isinstance(v, (list, tuple)) and all(a in ("x", "y", "z") for a in v)
    return None if ok else "must be axes x, y or z, comma-separated"


def _size_check(v, pipeline):
    lo, hi = (16, 8192) if pipeline == "rules" else (1, 16384)  # rules.apply's, render_views'
    ok = isinstance(v, (list, tuple)) and len(v) == 2 and all(_is_int(s) and lo <= s <= hi for s in v)
    return None if ok else f"must be WxH with {lo}..{hi} pixels a side"


@dataclass(frozen=True)
class Option:
    name: str        # keyword name (underscores); the CLI's flag is --name with dashes
    stage: str       # read | auto_tf | render
    convert: Callable[[str], object]
    check: Callable[[object, str], object]  # (value, pipeline kind) -> None or "must be ..."
    expects: str     # for --help
    metavar: str     # for --help
    not_for: tuple = ()  # pipelines whose module call does not take it


OPTIONS = {o.name: o for o in [
    Option("frame", "read", int, integer(0), "an integer >= 0", "N"),
    Option("series", "read", str, _text, "a series number or UID", "N|UID"),
    Option("target", "auto_tf", str, one_of("int", "gmag", "occ-int", "occ-gmag", "prop-int", "prop-gmag"),
           "int, gmag, occ-int, occ-gmag, prop-int or prop-gmag", "T"),
    Option("threshold", "auto_tf", float, number(0, 1), "a number in [0, 1]", "X"),
    Option("prior_int", "auto_tf", float, number(0, 255), "a number in [0, 255]", "I"),
    Option("prior_sigma", "auto_tf", float, number(0, 1000, lo_open=True), "a number in (0, 1000]", "S"),
    Option("views", "auto_tf", _views, _views_check, "all6 or a number of viewpoints (1..1000)", "all6|N"),
    Option("rays", "auto_tf", int, integer(16, 2048), "an integer in 16..2048", "N"),
    Option("iterations", "auto_tf", int, integer(0, 1000), "an integer in 0..1000", "N"),
    Option("tolerance", "auto_tf", float, number(0, 1), "a number in [0, 1]", "D"),
    Option("newton_step", "auto_tf", float, number(0, 10, lo_open=True), "a number in (0, 10]", "S"),
    Option("step_rule", "auto_tf", str, one_of("limit", "scale"), "limit or scale", "limit|scale"),
    Option("opacity_scale", "auto_tf", _auto_or_float, number(1, 64, auto=True), "auto or a number in [1, 64]", "auto|K"),
    Option("segments", "auto_tf", int, integer(1, 1000), "an integer in 1..1000", "K"),
    Option("exposure", "render", _auto_or_float, number(0, 64, lo_open=True, auto=True), "auto or a number in (0, 64]",
           "auto|G", not_for=("rules",)),
    Option("up", "render", str, one_of(*AXES), "an axis: +x -x +y -y +z -z", "AXIS"),
    Option("flip", "render", _axes, _flip_check, "axes x, y or z, comma-separated", "AXES"),
    Option("size", "render", _size, _size_check, "WxH, e.g. 512x512 (16..8192 a side for rules)", "WxH"),
    Option("tile", "render", int, integer(16, 4096), "an integer in 16..4096 (pixels of each of the six views)", "N",
           not_for=("rules",)),
]}

# The stages each pipeline runs; an option of another stage does not apply to it.
PIPELINE_STAGES = {
    "auto-tf": ("read", "auto_tf", "render"),
    "rules": ("read", "render"),
    "render": ("read", "render"),
}

# Of the render options, those vistf.rules.apply takes (it renders at one size, no six-view sheet).
RULES_RENDER_OPTIONS = ("size", "up", "flip")


def option_name(column: str) -> str:
    """A column or flag name in the keyword form: `newton-step` -> `newton_step`."""
    return column.strip().lower().replace("-", "_")


def applies(name: str, pipeline: str) -> bool:
    option = OPTIONS[name]
    return option.stage in PIPELINE_STAGES[pipeline] and pipeline not in option.not_for


def unusable(name: str, pipeline: str, kind: str = "option"):
    """Why option `name` cannot be set for `pipeline` (a message), or None when it can."""
    if name not in OPTIONS:
        known = ", ".join(sorted(n for n in OPTIONS if applies(n, pipeline)))
        return f"unknown {kind} '{name}' (known for --pipeline {pipeline}: {known})"
    if not applies(name, pipeline):
        return f"{kind} '{name}' does not apply to --pipeline {pipeline}"
    return None


def check(name: str, value, pipeline: str, where: str) -> None:
    """ValueError naming `where` and the option when `value` does not fit the module's range."""
    problem = unusable(name, pipeline)
    if problem:
        raise ValueError(f"{where}: {problem}")
    if must := OPTIONS[name].check(value, pipeline):
        raise ValueError(f"{where}: {name} {must}, got {value!r}")


def convert(name: str, text: str, pipeline: str, where: str):
    """The value of option `name` from `text`, checked; ValueError naming `where` when it does not fit."""
    problem = unusable(name, pipeline)
    if problem:
        raise ValueError(f"{where}: {problem}")
    option = OPTIONS[name]
    try:
        value = option.convert(text.strip())
    except ValueError:
        raise ValueError(f"{where}: {name} must be {option.expects}, got '{text}'") from None
    if must := option.check(value, pipeline):
        raise ValueError(f"{where}: {name} {must}, got '{text.strip()}'")
    return value


def split_by_stage(options: dict) -> dict:
    """{stage: {name: value}} of a study's options, for the module's keyword arguments."""
    stages = {}
    for name, value in options.items():
        stages.setdefault(OPTIONS[name].stage, {})[name] = value
    return stages

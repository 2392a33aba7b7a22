"""What a cohort runs on each study: `auto-tf`, `rules:RULES.json` or `render:TF.json`.

Each pipeline writes the files the CLI would write for one volume into a study's folder
(under the names the cohort documents) and returns its results for study.json.
"""

import os
import time
from dataclasses import dataclass
from pathlib import Path

from .options import RULES_RENDER_OPTIONS


class PipelineError(ValueError):
    """A --pipeline that cannot run: a bad spelling, a missing file, a module without it."""


@dataclass(frozen=True)
class Pipeline:
    kind: str                  # auto-tf | rules | render
    file: str | None = None    # RULES.json or TF.json, absolute

    @classmethod
    def parse(cls, text: str) -> "Pipeline":
        kind, sep, file = text.partition(":")
        if kind == "auto-tf" and not sep:
            return cls("auto-tf")
        if kind in ("rules", "render") and file:
            path = os.path.abspath(os.path.expanduser(file))
            if not os.path.isfile(path):
                raise PipelineError(f"--pipeline {text}: {file}: no such file")
            return cls(kind, path)
        raise PipelineError(f"--pipeline takes auto-tf, rules:RULES.json or render:TF.json, got '{text}'")

    def __str__(self):
        return self.kind if self.file is None else f"{self.kind}:{self.file}"


def check_available(pipeline: Pipeline, vistf) -> None:
    """PipelineError when this vistf module cannot run `pipeline` (checked before any work)."""
    needs = {"auto-tf": ("auto_tf", "render_views", "write_png"),
             "render": ("render_views", "write_png", "TransferFunction"),
             "rules": ("rules", "write_png")}[pipeline.kind]
    missing = [n for n in needs if not hasattr(vistf, n)]
    if pipeline.kind == "rules" and not missing and not hasattr(vistf.rules, "apply"):
        missing = ["rules.apply"]
    if missing:
        raise PipelineError(f"--pipeline {pipeline.kind} needs vistf.{', vistf.'.join(missing)}, "
                            f"which this vistf module ({getattr(vistf, '__file__', '?')}) does not have")
    # A RULES.json or TF.json that does not load would fail every study: say so once, up front.
    load = None
    if pipeline.kind == "rules" and hasattr(vistf.rules, "RuleTemplate"):
        load = vistf.rules.RuleTemplate.load
    elif pipeline.kind == "render":
        load = vistf.TransferFunction.load
    if load is not None:
        try:
            load(pipeline.file)
        except (OSError, ValueError) as e:
            raise PipelineError(f"--pipeline {pipeline}: {' '.join(str(e).split())}") from None


def _write_renderings(vistf, volume, tf, render_options: dict, folder: Path, results: dict) -> None:
    # render.png and render_views.png: what `vistf auto-tf --render render.png` writes.
    started = time.perf_counter()
    rendered = vistf.render_views(volume, tf, **render_options)
    results["timings_s"]["render"] = time.perf_counter() - started
    vistf.write_png(str(folder / "render.png"), rendered["view"])
    vistf.write_png(str(folder / "render_views.png"), rendered["sheet"])
    results["exposure_gain"] = rendered.get("exposure_gain")
    results["outputs"] += ["render.png", "render_views.png"]


def run_auto_tf(vistf, volume, stages: dict, folder: Path, pipeline: Pipeline) -> dict:
    r = vistf.auto_tf(volume, **stages.get("auto_tf", {}))
    written = r.save(str(folder / "tf.json"))  # and tf_histogram.png, tf_visibility.png, tf_convergence.png
    js = [float(x) for x in r.js_divergence]
    results = {"js_divergence": js, "js_before": js[0] if js else None,
               "js_after": float(r.js_divergence_shown) if js else None,
               "opacity_scale": float(r.opacity_scale), "timings_s": dict(r.timings), "outputs": [Path(p).name for p in written]}
    _write_renderings(vistf, volume, r.tf, stages.get("render", {}), folder, results)
    return results


def _plain(value):
    """A module result's value (dicts, lists, numbers) as JSON holds it."""
    if isinstance(value, dict):
        return {str(k): _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    if isinstance(value, (bool, int, float, str)) or value is None:
        return value
    return float(value) if hasattr(value, "__float__") else str(value)


def run_rules(vistf, volume, stages: dict, folder: Path, pipeline: Pipeline) -> dict:
    # What `vistf rules apply FILE --rules RULES.json -o target.nii.gz --render ...` writes, under
    # the cohort's names: target.nii.gz and target_refinement.png; render.png the enhanced view
    # alone (as auto-tf's render.png is its one view) and render_views.png the default and
    # enhanced views side by side (the CLI's --render OUT.png).
    render = {k: v for k, v in stages.get("render", {}).items() if k in RULES_RENDER_OPTIONS}
    started = time.perf_counter()
    r = vistf.rules.apply(volume, pipeline.file, render=True, **render)
    elapsed = time.perf_counter() - started
    saved = [Path(p).name for p in r.save(str(folder / "target.nii.gz"))]
    vistf.write_png(str(folder / "render.png"), r.images["enhanced"])
    vistf.write_png(str(folder / "render_views.png"), r.images["sheet"])
    timings = {f"rules_{k}": float(v) for k, v in dict(r.timings or {}).items() if k != "total"}
    fit = r.template_fit
    return {"outputs": saved + ["render.png", "render_views.png"],
            "timings_s": timings | {"rules_apply": elapsed},
            "target_voxels": int(r.target_voxels),
            # js_divergence per attribute, target_share beside training_target_share, poor
            "template_fit": _plain(fit) if fit is not None else None,
            "warnings": [str(w) for w in (r.warnings or [])]}


def run_render(vistf, volume, stages: dict, folder: Path, pipeline: Pipeline) -> dict:
    tf = vistf.TransferFunction.load(pipeline.file)
    tf.save(str(folder / "tf.json"))  # the TF the pictures show, beside them
    results = {"outputs": ["tf.json"], "timings_s": {}}
    _write_renderings(vistf, volume, tf, stages.get("render", {}), folder, results)
    return results


RUNNERS = {"auto-tf": run_auto_tf, "rules": run_rules, "render": run_render}

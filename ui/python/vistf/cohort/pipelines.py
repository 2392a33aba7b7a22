"""What a cohort runs on each study: `auto-tf`, `rules:RULES.json` or `render:TF.json`.

Each pipeline writes the files the CLI would write for one volume into a study's folder
(under the names the cohort documents) and returns its results for study.json.
"""

import os
import time
from dataclasses import dataclass
from pathlib import Path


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
    r.tf.save(str(folder / "tf.json"))
    js = [float(x) for x in r.js_divergence]
    results = {"js_divergence": js, "js_before": js[0] if js else None,
               "js_after": float(r.js_divergence_shown) if js else None,
               "opacity_scale": float(r.opacity_scale), "timings_s": dict(r.timings), "outputs": ["tf.json"]}
    for name, image in (r.diagnostics() or {}).items():  # histogram, visibility, convergence
        if image is not None:
            vistf.write_png(str(folder / f"tf_{name}.png"), image)
            results["outputs"].append(f"tf_{name}.png")
    _write_renderings(vistf, volume, r.tf, stages.get("render", {}), folder, results)
    return results


def run_rules(vistf, volume, stages: dict, folder: Path, pipeline: Pipeline) -> dict:
    r = vistf.rules.apply(volume, pipeline.file)
    results = {"outputs": [], "timings_s": dict(getattr(r, "timings", {}) or {})}
    tf = getattr(r, "tf", None)
    if tf is not None:
        tf.save(str(folder / "tf.json"))
        results["outputs"].append("tf.json")
        _write_renderings(vistf, volume, tf, stages.get("render", {}), folder, results)
    elif getattr(r, "image", None) is not None:
        vistf.write_png(str(folder / "render.png"), r.image)
        results["outputs"].append("render.png")
    return results


def run_render(vistf, volume, stages: dict, folder: Path, pipeline: Pipeline) -> dict:
    tf = vistf.TransferFunction.load(pipeline.file)
    tf.save(str(folder / "tf.json"))  # the TF the pictures show, beside them
    results = {"outputs": ["tf.json"], "timings_s": {}}
    _write_renderings(vistf, volume, tf, stages.get("render", {}), folder, results)
    return results


RUNNERS = {"auto-tf": run_auto_tf, "rules": run_rules, "render": run_render}

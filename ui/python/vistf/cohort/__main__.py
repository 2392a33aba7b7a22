"""`python3 -m vistf.cohort`: parses, calls run_cohort, and turns its outcome into an exit code."""

import argparse
import sys

from .cluster import default_workers
from .manifest import ManifestError
from .options import OPTIONS, convert
from .pipelines import Pipeline, PipelineError
from .runner import CohortBusy, run_cohort

EPILOG = """\
MANIFEST is a CSV with a column 'path' (relative paths are relative to the CSV's folder), an
optional column 'study' (the output folder's name; default: the file or folder name less its
suffix, made unique) and optional columns named like the options above (e.g. target,
iterations, frame, views, segments), which override them for that row. Or MANIFEST is a
folder: each volume file in it and each subfolder holding DICOM is a study. Every option and
cell is checked against the module's ranges before any study runs.

Each study writes OUTDIR/STUDY/, all at once or not at all, with study.json and
  auto-tf:         tf.json, tf_histogram.png, tf_visibility.png, tf_convergence.png, render.png
                   (the default view) and render_views.png (the six axis views), as
                   `vistf auto-tf -o tf.json --render render.png` writes them
  rules:RULES.json target.nii.gz (as `vistf rules apply -o target.nii.gz`: n_fs inside the
                   refined target), render.png (the enhanced view) and render_views.png (the
                   default and the enhanced view side by side: what `--render` writes); size,
                   up and flip apply, exposure and tile do not
  render:TF.json   tf.json (the TF), render.png and render_views.png as for auto-tf
OUTDIR/summary.csv has a row per study (status ok or failed; pending while it runs, cancelled
after Ctrl-C). A study whose study.json matches its input's bytes, its parameters and the vistf
version is not run again. Workers must see MANIFEST's files and OUTDIR at the same paths.

exit status: 0 all studies ok; 1 some studies failed (see summary.csv); 2 usage error;
3 bad manifest; 130 interrupted.
"""


def parse_args(argv):
    p = argparse.ArgumentParser(prog="python3 -m vistf.cohort", epilog=EPILOG,
                                formatter_class=argparse.RawDescriptionHelpFormatter,
                                description="Runs a vistf pipeline on every study of a cohort, on Dask.")
    p.add_argument("manifest", metavar="MANIFEST", help="a CSV of studies, or a folder of volumes")
    p.add_argument("-o", dest="outdir", metavar="OUTDIR", required=True, help="output folder")
    p.add_argument("--pipeline", default="auto-tf", metavar="auto-tf|rules:RULES.json|render:TF",
                   help="what to run on each study (default auto-tf)")
    p.add_argument("--scheduler", metavar="ADDRESS", help="a Dask scheduler (default: a local cluster)")
    p.add_argument("--workers", type=int, metavar="N",
                   help=f"local workers, one process each (default one per 2 CPU cores: {default_workers()})")
    p.add_argument("--retries", type=int, default=3, metavar="N",
                   help="how often a study may lose its worker before it fails (default 3; a --scheduler "
                        "keeps its own distributed.scheduler.allowed-failures)")
    p.add_argument("--dashboard-address", default=":8787", metavar="HOST:PORT",
                   help="the local cluster's dashboard (default :8787)")
    p.add_argument("--quiet", action="store_true", help="no progress lines on stderr")
    group = p.add_argument_group("study options (the vistf CLI's; per-study columns override them)")
    for name, option in OPTIONS.items():
        group.add_argument("--" + name.replace("_", "-"), dest="opt_" + name, metavar=option.metavar,
                           help=f"{option.expects} ({option.stage.replace('_', '-')})")
    return p, p.parse_args(argv)


def main(argv=None) -> int:
    parser, args = parse_args(sys.argv[1:] if argv is None else argv)
    if args.workers is not None and args.workers < 1 or args.retries < 0:
        parser.error("--workers takes a number >= 1 and --retries one >= 0")
    try:
        pipeline = Pipeline.parse(args.pipeline)
        options = {name: convert(name, getattr(args, "opt_" + name), pipeline.kind, "--" + name.replace("_", "-"))
                   for name in OPTIONS if getattr(args, "opt_" + name) is not None}
    except ValueError as e:  # PipelineError too
        parser.error(str(e))
    try:
        rows = run_cohort(args.manifest, args.outdir, pipeline, options, scheduler=args.scheduler,
                          workers=args.workers, retries=args.retries, dashboard_address=args.dashboard_address,
                          quiet=args.quiet)
    except ManifestError as e:
        print(f"cohort: {e}", file=sys.stderr)
        return 3
    except (PipelineError, CohortBusy) as e:
        print(f"cohort: {e}", file=sys.stderr)
        return 2
    except ImportError as e:
        print(f"cohort: cannot import the vistf module ({e}); is PYTHONPATH the build's python folder?", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("cohort: interrupted; summary.csv has the studies done so far", file=sys.stderr)
        return 130
    return 1 if any(r["status"] != "ok" for r in rows) else 0


if __name__ == "__main__":
    sys.exit(main())

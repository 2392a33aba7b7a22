"""Cohort runs: one vistf pipeline over every study of a manifest, on Dask.

    python3 -m vistf.cohort MANIFEST -o OUTDIR [--pipeline auto-tf|rules:RULES.json|render:TF]

or in Python, `vistf.cohort.run_cohort(manifest, outdir, ...)`, which returns the summary rows.
"""

from .manifest import ManifestError, Study, read_manifest
from .pipelines import Pipeline, PipelineError
from .runner import CohortBusy, run_cohort

__all__ = ["run_cohort", "read_manifest", "Study", "Pipeline", "ManifestError", "PipelineError", "CohortBusy"]

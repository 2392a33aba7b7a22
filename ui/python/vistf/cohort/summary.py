"""OUTDIR/summary.csv: one row per study in manifest order, rewritten as studies finish.

Each rewrite goes to a temporary file that then replaces summary.csv, so a reader (or a
killed run) never sees half a table. Studies still running are `pending` until their row
becomes `ok` or `failed`; an interrupted run leaves the unfinished ones `cancelled`.

A row is a dict of values (run_cohort returns them): study, path, status and error are str,
reused a bool, js_before, js_after, opacity_scale and seconds a float or None (not measured:
a failed or unfinished study, or a pipeline without them). summary.csv has them as text.
"""

import csv
import os
from pathlib import Path

COLUMNS = ["study", "path", "status", "reused", "js_before", "js_after", "opacity_scale", "seconds", "error"]
# How summary.csv writes each number column.
FORMATS = {"js_before": ".6g", "js_after": ".6g", "opacity_scale": ".6g", "seconds": ".2f"}
SUMMARY_NAME = "summary.csv"
TEMP_GLOB = f".{SUMMARY_NAME}.*.tmp"  # Summary.write's temporary files


def _float(x):
    return None if x is None else float(x)


def row_of(study, record: dict, reused: bool) -> dict:
    """The summary row of `study` from its record (a worker's, or the stored study.json)."""
    return {"study": study.name, "path": str(study.path), "status": record.get("status", "failed"),
            "reused": bool(reused), **{name: _float(record.get(name)) for name in FORMATS},
            "error": record.get("error", "") or ""}


def csv_row(row: dict) -> dict:
    """`row` as summary.csv has it: numbers formatted, '' for None, reused yes or no."""
    text = {k: ("" if v is None else str(v)) for k, v in row.items()}
    text["reused"] = "yes" if row["reused"] else "no"
    for name, fmt in FORMATS.items():
        text[name] = "" if row[name] is None else format(row[name], fmt)
    return text


def failed_row(study, error: str) -> dict:
    return row_of(study, {"status": "failed", "error": error}, reused=False)


def pending_row(study) -> dict:
    return dict(row_of(study, {}, False), status="pending")


class Summary:
    """The rows of a run, keyed by study name, in manifest order."""

    def __init__(self, outdir, studies):
        self.path = Path(outdir) / SUMMARY_NAME
        self.rows = {s.name: pending_row(s) for s in studies}

    def set(self, row: dict) -> None:
        self.rows[row["study"]] = row

    def count(self, status: str) -> int:
        return sum(r["status"] == status for r in self.rows.values())

    def write(self) -> None:
        tmp = self.path.with_name(f".{self.path.name}.{os.getpid()}.tmp")
        try:
            with open(tmp, "w", newline="", encoding="utf-8") as f:
                w = csv.DictWriter(f, fieldnames=COLUMNS, lineterminator="\n")
                w.writeheader()
                w.writerows(csv_row(r) for r in self.rows.values())
                f.flush()
                os.fsync(f.fileno())
            os.replace(tmp, self.path)
        except BaseException:
            tmp.unlink(missing_ok=True)  # a full disk or Ctrl-C mid-write leaves no temporary file
            raise

"""OUTDIR/summary.csv: one row per study in manifest order, rewritten as studies finish.

Each rewrite goes to a temporary file that then replaces summary.csv, so a reader (or a
killed run) never sees half a table. Studies still running are `pending` until their row
becomes `ok` or `failed`; an interrupted run leaves the unfinished ones `cancelled`.
"""

import csv
import os
from pathlib import Path

COLUMNS = ["study", "path", "status", "reused", "js_before", "js_after", "opacity_scale", "seconds", "error"]


def _number(x, fmt):
    return "" if x is None else format(x, fmt)


def row_of(study, record: dict, reused: bool) -> dict:
    """The summary row of `study` from its record (a worker's, or the stored study.json)."""
    return {"study": study.name, "path": str(study.path), "status": record.get("status", "failed"),
            "reused": "yes" if reused else "no",
            "js_before": _number(record.get("js_before"), ".6g"), "js_after": _number(record.get("js_after"), ".6g"),
            "opacity_scale": _number(record.get("opacity_scale"), ".6g"),
            "seconds": _number(record.get("seconds"), ".2f"), "error": record.get("error", "")}


def failed_row(study, error: str) -> dict:
    return row_of(study, {"status": "failed", "error": error}, reused=False)


def pending_row(study) -> dict:
    return dict(row_of(study, {}, False), status="pending")


class Summary:
    """The rows of a run, keyed by study name, in manifest order."""

    def __init__(self, outdir, studies):
        self.path = Path(outdir) / "summary.csv"
        self.rows = {s.name: pending_row(s) for s in studies}

    def set(self, row: dict) -> None:
        self.rows[row["study"]] = row

    def count(self, status: str) -> int:
        return sum(r["status"] == status for r in self.rows.values())

    def write(self) -> None:
        tmp = self.path.with_name(f".{self.path.name}.{os.getpid()}.tmp")
        with open(tmp, "w", newline="", encoding="utf-8") as f:
            w = csv.DictWriter(f, fieldnames=COLUMNS, lineterminator="\n")
            w.writeheader()
            w.writerows(self.rows.values())
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, self.path)

"""Fixtures of tests/python/test_cohort.py: the shared volumes, a 2-worker LocalCluster, and
small manifests. Imported by the test file (tests/python/conftest.py is the module's own)."""

import os
import shutil
from pathlib import Path

import pytest

SHARED_DATA = Path(__file__).resolve().parents[2].parent / "shared" / "data"

# Small enough that a study takes about a second on lavapipe.
FAST_OPTIONS = {"iterations": 2, "rays": 16, "size": (64, 64), "tile": 64}
GOOD_VOLUMES = ["sim/fuel.nii.gz", "mr/monai/anatomical.nii", "sim/neghip.slc", "ct/headsq/quarter.nhdr",
                "mr/monai/anatomical_label.nii.gz"]
# A small GA (as tests/python/test_methods.py's): learning on the 33 x 41 x 25 MR takes well under a second.
GA_OPTIONS = {"population": 20, "generations": 20, "stall": 5, "seed": 3}


def require(condition: bool, why: str) -> None:
    """Skips with `why` when `condition` fails; under CI=true that is a failure instead."""
    if condition:
        return
    if os.environ.get("CI") == "true":
        pytest.fail(why)
    pytest.skip(why, allow_module_level=True)


@pytest.fixture(scope="module")
def shared_data() -> Path:
    require(all((SHARED_DATA / v).is_file() for v in GOOD_VOLUMES),
            f"{SHARED_DATA} (with {', '.join(GOOD_VOLUMES)}) is absent: the cohort runs use the shared volumes")
    return SHARED_DATA


@pytest.fixture(scope="module")
def dask_client():
    """One LocalCluster of 2 single-thread worker processes for the module's runs."""
    import dask
    from dask.distributed import Client, LocalCluster

    with dask.config.set({"distributed.scheduler.allowed-failures": 3}):
        cluster = LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0")
    client = Client(cluster)
    yield client
    client.close()
    cluster.close()


@pytest.fixture(scope="module")
def rules_file(shared_data, tmp_path_factory) -> Path:
    """A RULES.json learnt on the small labelled MR."""
    import vistf

    path = tmp_path_factory.mktemp("rules") / "rules.json"
    mr = shared_data / "mr/monai"
    vistf.rules.learn(mr / "anatomical.nii", mr / "anatomical_label.nii.gz", **GA_OPTIONS).save(path)
    return path


@pytest.fixture(scope="module")
def tf_file(shared_data, tmp_path_factory) -> Path:
    """A TF.json from one Newton iteration of auto_tf on the small MR."""
    import vistf

    path = tmp_path_factory.mktemp("tf") / "tf.json"
    volume = vistf.read_volume(shared_data / "mr/monai/anatomical.nii")
    vistf.auto_tf(volume, iterations=1, rays=16).tf.save(str(path))
    return path


def corrupt_copy(source: Path, target: Path) -> Path:
    """A truncated copy of a .nii.gz: its gzip stream ends early."""
    data = source.read_bytes()
    target.write_bytes(data[: len(data) // 2])
    return target


def write_manifest(path: Path, rows: list, columns=("path", "study", "iterations")) -> Path:
    lines = [",".join(columns)] + [",".join(str(r.get(c, "")) for c in columns) for r in rows]
    path.write_text("\n".join(lines) + "\n")
    return path


def copy_outdir(source: Path, target: Path) -> Path:
    shutil.copytree(source, target, copy_function=shutil.copy2)  # copy2 keeps mtimes
    return target

"""Shared by the Python module's tests: the shared data (skipped with a message where absent,
failed in CI, as the C++ tests do), the CLI beside the module, and the rule of every GPU test
here that a Vulkan validation message fails the test."""
import os
import pathlib
import subprocess

import pytest
import vistf

ROOT = pathlib.Path(__file__).resolve().parents[2]
SHARED_DATA = ROOT.parent / "shared" / "data"
CH2 = pathlib.Path("/usr/share/mricron/templates/ch2.nii.gz")


def in_ci():
    return os.environ.get("CI") == "true"


def require(path):
    """`path`, or a skip naming it (a failure in CI, where ../shared and mricron-data exist)."""
    path = pathlib.Path(path)
    if not path.exists():
        if in_ci():
            pytest.fail(f"{path} is missing, and CI provides it")
        pytest.skip(f"skipped: {path} is not present (../shared/data is provided in CI; see its README)")
    return path


def shared(relative):
    """A file of ../shared/data, or a skip."""
    return require(SHARED_DATA / relative)


@pytest.fixture
def cli():
    """Runs build/vistf (VISTF_CLI, set by ctest) and returns the completed process."""
    binary = os.environ.get("VISTF_CLI")
    if not binary:
        pytest.fail("VISTF_CLI is not set: run these tests through ctest, or set it to build/vistf")

    def run(*args, check=True):
        done = subprocess.run([binary, "--quiet", *map(str, args)], capture_output=True, text=True)
        if check and done.returncode != 0:
            raise AssertionError(f"vistf {' '.join(map(str, args))} exited {done.returncode}: {done.stderr}")
        return done

    return run


@pytest.fixture(autouse=True)
def no_validation_messages():
    """Fails a test during which the validation layers (VISTF_VALIDATION=1) said anything."""
    before = len(vistf.validation_messages())
    yield
    new = vistf.validation_messages()[before:]
    assert not new, "Vulkan validation messages:\n" + "\n".join(new)

"""Shared by the Python module's tests: the shared data (skipped with a message where absent,
failed in CI, as the C++ tests do), the CLI beside the module, the comparisons with its files
and reports, and the rule of every test here that a Vulkan validation message fails it (and
that without a usable device it is skipped, saying why; failed in CI)."""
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
    """Runs build/vistf (VISTF_CLI, set by ctest), with --quiet unless quiet=False, and returns
    the completed process."""
    binary = os.environ.get("VISTF_CLI")
    if not binary:
        pytest.fail("VISTF_CLI is not set: run these tests through ctest, or set it to build/vistf")

    def run(*args, check=True, quiet=True):
        done = subprocess.run([binary, *(["--quiet"] if quiet else []), *map(str, args)], capture_output=True, text=True)
        if check and done.returncode != 0:
            raise AssertionError(f"vistf {' '.join(map(str, args))} exited {done.returncode}: {done.stderr}")
        return done

    return run


def same_bytes(a, b):
    return pathlib.Path(a).read_bytes() == pathlib.Path(b).read_bytes()


def close(report_value, value):
    """The CLI's reports print 13 significant digits."""
    return value == pytest.approx(report_value, rel=1e-11, abs=1e-13)


def option_args(options):
    """{"som": 12, "refine_centres": 5} as the CLI's ["--som", 12, "--refine-centres", 5]."""
    return [a for k, v in options.items() for a in (f"--{k.replace('_', '-')}", v)]


@pytest.fixture
def mr():
    """A small MR volume and its label volume (../shared/data/mr/monai)."""
    return shared("mr/monai/anatomical.nii"), shared("mr/monai/anatomical_label.nii.gz")


_no_device = []  # the DeviceError's message, once the context could not be made


@pytest.fixture(autouse=True)
def no_validation_messages():
    """Fails a test during which the validation layers (VISTF_VALIDATION=1) said anything.
    Without a usable Vulkan device the test is skipped, saying why (failed in CI, which has
    one): the context is made here, once, before the first test."""
    if not _no_device:
        try:
            before = len(vistf.validation_messages())
        except vistf.DeviceError as e:
            _no_device.append(str(e))
    if _no_device:
        if in_ci():
            pytest.fail(f"no usable Vulkan device, and CI provides one: {_no_device[0]}")
        pytest.skip(f"skipped: no usable Vulkan device ({_no_device[0]})")
    yield
    new = vistf.validation_messages()[before:]
    assert not new, "Vulkan validation messages:\n" + "\n".join(new)

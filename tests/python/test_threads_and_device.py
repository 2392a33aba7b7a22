"""Calls from two threads at once, the GIL released while they work, and a missing device."""
import os
import pathlib
import shutil
import subprocess
import sys
import threading
import time

import numpy as np
import vistf

from conftest import ROOT, shared


def test_two_threads_get_what_one_thread_gets():
    volumes = [vistf.read_volume(shared("sim/fuel.nii.gz")), vistf.read_volume(shared("sim/neghip.slc"))]
    alone = [vistf.auto_tf(v, iterations=3).tf for v in volumes]
    together = [None, None]

    def run(k):
        together[k] = vistf.auto_tf(volumes[k], iterations=3).tf

    threads = [threading.Thread(target=run, args=(k,)) for k in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert together == alone


def test_the_gil_is_released_while_the_work_runs():
    """The main thread counts in pure Python while another thread runs auto_tf; the progress
    callback, at each Newton evaluation, notes the count. Between two callbacks the other
    thread is in C++ (one GPU submission each): the count grows there only if that work has let
    go of the GIL. Held, it would grow only by what a switch interval lets through at each
    callback, not for the whole of the evaluations between them."""
    volume = vistf.read_volume(shared("ct/engine.nii.gz"))
    done = threading.Event()
    ticks = [0]
    marks = []  # (ticks, seconds) at each Newton evaluation
    errors = []

    def note(stage, fraction):
        if stage == "newton":
            marks.append((ticks[0], time.perf_counter()))

    def work():
        try:
            vistf.auto_tf(volume, iterations=6, progress=note)
        except BaseException as e:  # raised again in the main thread
            errors.append(e)
        finally:
            done.set()

    # The main thread's rate alone (the same loop), to say how much of a span it ran.
    probe, count = threading.Event(), [0]
    start = time.perf_counter()
    while not probe.is_set() and count[0] < 300_000:
        count[0] += 1
    rate = count[0] / (time.perf_counter() - start)

    # A short switch interval: where the work held the GIL, the main thread would get it only
    # for that long at each callback (it asks the holder to drop it after one interval, and
    # the holder asks it back as soon), and it waits no longer for the GIL than that otherwise.
    interval = sys.getswitchinterval()
    sys.setswitchinterval(0.0002)
    try:
        t = threading.Thread(target=work)
        t.start()
        while not done.is_set():  # pure Python: it runs only while the other thread has let go of the GIL
            ticks[0] += 1
        t.join()
    finally:
        sys.setswitchinterval(interval)
    if errors:
        raise errors[0]
    assert len(marks) >= 5, marks
    spans = [(b[0] - a[0], b[1] - a[1]) for a, b in zip(marks, marks[1:])]
    ran = sum(grew for grew, _ in spans) / (rate * sum(seconds for _, seconds in spans))
    # With the GIL held in the work it was 1-4% here (lavapipe, 2 cores), released 40-60% (the
    # GPU driver's threads share the cores).
    assert min(grew for grew, _ in spans) > 0 and ran > 0.15, f"the main thread ran {ran:.0%} of the time between callbacks: {spans}"


def test_a_missing_device_raises_runtime_error_and_the_interpreter_goes_on():
    script = (
        "import numpy as np, vistf\n"
        "v = vistf.Volume(np.zeros((4, 4, 4), np.uint8), spacing=(1, 1, 1))\n"
        "try:\n"
        "    vistf.render(v, 'ct-bone')\n"
        "except RuntimeError as e:\n"
        "    print('RuntimeError', type(e).__name__, e)\n"
        "print('still here')\n"
    )
    env = dict(os.environ, VISTF_DEVICE="no such device anywhere")
    done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, env=env, cwd=ROOT)
    assert done.returncode == 0, done.stderr
    assert "RuntimeError DeviceError" in done.stdout and "no such device anywhere" in done.stdout
    assert "still here" in done.stdout


def test_without_a_device_the_tests_skip_saying_why(tmp_path):
    """conftest's fixture: a test on a machine without a usable device is skipped with the
    reason, and fails under CI=true, rather than erroring in the fixture."""
    shutil.copy(pathlib.Path(__file__).with_name("conftest.py"), tmp_path)
    (tmp_path / "test_any.py").write_text("def test_any():\n    pass\n")
    env = dict(os.environ, VISTF_DEVICE="no such device anywhere")
    env.pop("CI", None)

    def pytest_run():
        return subprocess.run([sys.executable, "-m", "pytest", "-q", "-rs", "-p", "no:cacheprovider", "test_any.py"], capture_output=True, text=True,
                              env=env, cwd=tmp_path)

    done = pytest_run()
    assert done.returncode == 0 and "1 skipped" in done.stdout, done.stdout + done.stderr
    assert "no usable Vulkan device" in done.stdout and "no such device anywhere" in done.stdout, done.stdout
    env["CI"] = "true"
    done = pytest_run()
    assert done.returncode != 0 and "CI provides one" in done.stdout, done.stdout + done.stderr


def test_one_context_serves_every_call():
    name = vistf.device_name()
    assert isinstance(name, str) and name.strip(), name
    vistf.render(vistf.Volume(np.full((8, 8, 8), 200, np.uint8), spacing=(1, 1, 1)), "ct-bone", size=(16, 16), tf_units="range")
    assert vistf.device_name() == name  # the work used the one context, not a second one
    vistf.use_device(name)  # the device in use is accepted, by its name or part of it
    vistf.use_device(name[: max(1, len(name) // 2)])
    try:
        vistf.use_device("another device")
    except ValueError as e:
        assert "must come before the first call" in str(e)
    else:
        raise AssertionError("use_device after the first call should raise")


def test_import_works_as_the_readme_says():
    done = subprocess.run([sys.executable, "-c", "import vistf, numpy; print(vistf.__version__)"], capture_output=True, text=True,
                          env=dict(os.environ), cwd=ROOT)
    assert done.returncode == 0 and done.stdout.strip() == vistf.__version__, done.stderr

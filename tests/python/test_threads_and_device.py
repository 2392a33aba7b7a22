"""Calls from two threads at once, the GIL released while they work, and a missing device."""
import os
import subprocess
import sys
import threading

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
    volume = vistf.read_volume(shared("ct/engine.nii.gz"))
    done = threading.Event()
    ticks = 0

    def work():
        vistf.auto_tf(volume, iterations=3)
        done.set()

    t = threading.Thread(target=work)
    t.start()
    while not done.is_set():  # pure Python: runs only while the other thread has let go of the GIL
        ticks += 1
    t.join()
    assert ticks > 1000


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


def test_one_context_serves_every_call():
    assert vistf.device_name() == vistf.device_name()
    vistf.use_device(vistf.device_name())  # the device in use is accepted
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

"""The Dask client a cohort runs on: a scheduler's address, or a LocalCluster of processes.

A worker is a process with one thread: the module keeps one device context per process,
and one study at a time uses it.
"""

import importlib.util
import os
from contextlib import contextmanager


def default_workers() -> int:
    """One worker per 2 CPU cores: with lavapipe (a CPU Vulkan driver) each study already
    runs on several threads. On GPU machines this would be one worker per GPU, each pinned
    to its device (VISTF_DEVICE in the worker's environment)."""
    try:
        cores = len(os.sched_getaffinity(0))
    except AttributeError:
        cores = os.cpu_count() or 1
    return max(1, cores // 2)


@contextmanager
def cohort_client(scheduler=None, workers=None, retries=3, dashboard_address=":8787", log=None):
    """Yields a distributed Client, closed (with its LocalCluster) on exit.

    `retries` is how often a study may lose its worker (killed, out of memory) before it
    fails: the scheduler's distributed.scheduler.allowed-failures. For a LocalCluster it is
    set here; a scheduler at `scheduler` keeps its own setting."""
    import dask
    from dask.distributed import Client, LocalCluster

    if scheduler:
        client = Client(scheduler)
        try:
            if log:
                log(f"cohort: scheduler {scheduler}, {len(client.scheduler_info()['workers'])} workers, "
                    f"dashboard {client.dashboard_link}")
            yield client
        finally:
            client.close()
        return
    n = workers or default_workers()
    with dask.config.set({"distributed.scheduler.allowed-failures": int(retries)}):
        cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True,
                               dashboard_address=dashboard_address)
    try:
        client = Client(cluster)
        try:
            if log:
                has_dashboard = importlib.util.find_spec("bokeh") is not None
                log(f"cohort: {n} local workers, dashboard "
                    f"{client.dashboard_link if has_dashboard else 'none (bokeh is not installed)'}")
            yield client
        finally:
            client.close()
    finally:
        cluster.close()

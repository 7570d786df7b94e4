"""Distributed rendering on a Dask cluster (the ``nearfar[distributed]`` extra: dask, distributed).

    from dask.distributed import Client, LocalCluster
    import nearfar
    with LocalCluster(n_workers=4, threads_per_worker=1) as cluster, Client(cluster) as client:
        result = nearfar.render("scene.json", client=client, integrator="radiance_cache", spp=4)

``nearfar.render(scene, ..., client=...)`` gives the image of ``nearfar.render(scene, ...)`` bit for
bit, for every integrator and any number of workers (graph.py has the task graph, tasks.py the
tasks, bundle.py how the scene reaches the workers, stats.py how the statistics are merged).
``connect(workers=N)`` / ``connect(scheduler="tcp://host:port")`` make the client the command line
uses.
"""

from __future__ import annotations

import os
from typing import Any, Optional

from ..extras import require


def require_dask(tool: str = "distributed rendering"):
    """Imports distributed or raises MissingExtra naming ``pip install 'nearfar[distributed]'``."""
    require("dask", "distributed", tool)
    return require("distributed", "distributed", tool)


def connect(workers: Optional[int] = None, scheduler: Optional[str] = None, threads: int = 0):
    """A Dask client and the cluster it owns (None for an external scheduler).

    workers:   start a LocalCluster of this many worker processes (one Dask thread each; the
               render uses ``threads`` per worker, default: the cores shared out evenly).
    scheduler: connect to a running ``dask scheduler`` at this address instead.
    """
    distributed = require_dask("nearfar render --workers/--scheduler")
    if scheduler:
        return distributed.Client(scheduler), None
    n = int(workers or 1)
    cluster = distributed.LocalCluster(n_workers=n, threads_per_worker=1, processes=True,
                                       dashboard_address=None, silence_logs=40)
    return distributed.Client(cluster), cluster


def local_threads(workers: int, threads: int) -> int:
    """Threads per worker of a LocalCluster: ``threads`` if given, else the cores shared out."""
    if threads > 0:
        return threads
    return max(1, (os.cpu_count() or 1) // max(1, workers))


def render(scene: Any, client: Any, **kwargs: Any):
    require_dask()
    from .graph import render as _render
    return _render(scene, client, **kwargs)

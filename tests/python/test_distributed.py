"""nearfar.render(client=...) on Dask: bit-identical to the local render for the same seed, with
a LocalCluster of processes, with an external `dask scheduler` and `dask worker`s on 127.0.0.1,
and with a worker killed during the render. Loopback only; small images and few samples."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time

import pytest

import nearfar

distributed = pytest.importorskip("distributed")

from distributed_helpers import SETTINGS, assert_same_render, write_scene  # noqa: E402

CROP = (2, 3, 38, 27)


@pytest.fixture(scope="module")
def scene_file(tmp_path_factory):
    return write_scene(str(tmp_path_factory.mktemp("scene")))


@pytest.fixture(scope="module")
def local_client():
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None,
                                  silence_logs=40) as cluster, distributed.Client(cluster) as client:
        yield client


def _both(scene_file, client, integrator, **kw):
    args = dict(integrator=integrator, spp=2, seed=5, threads=1, crop=CROP, **SETTINGS[integrator])
    args.update(kw)
    local = nearfar.render(nearfar.load(scene_file), **args)
    remote = nearfar.render(scene_file, client=client, **args)
    return local, remote


@pytest.mark.parametrize("integrator", ["path", "radiance_cache", "irradiance_cache", "gather"])
def test_local_cluster_is_bit_identical(scene_file, local_client, integrator):
    local, remote = _both(scene_file, local_client, integrator)
    assert_same_render(local, remote)
    c = remote.stats["counters"]
    assert c["distributed.workers"] == 2
    # The scene, its mesh and its texture were shipped once to each worker.
    files = os.path.getsize(scene_file) + sum(os.path.getsize(os.path.join(os.path.dirname(scene_file), "assets", f))
                                              for f in ("quad.obj", "checker.pfm"))
    assert c["distributed.scene_bytes_per_worker"] == files
    assert c["distributed.scene_bytes_shipped"] == 2 * files


@pytest.mark.parametrize("integrator", ["near_field_only", "photon_view", "irradiance_cache_records"])
def test_other_integrators_are_bit_identical(scene_file, local_client, integrator):
    replicated = ()
    if integrator == "near_field_only":  # pieces shaded on first use, per worker
        replicated = ("rays.shadow", "rays.total", "radiance_cache.near_pieces_shaded")
    assert_same_render(*_both(scene_file, local_client, integrator), replicated=replicated)


def test_radiance_cache_views_and_maps(scene_file, local_client):
    """A debug view, the directional maps (records with a variable-length field) and the SH
    gradients (records with an optional field)."""
    assert_same_render(*_both(scene_file, local_client, "radiance_cache", view="records"))
    assert_same_render(*_both(scene_file, local_client, "radiance_cache", far_directions="map"))
    assert_same_render(*_both(scene_file, local_client, "radiance_cache", far_gradients=True))


def test_dict_scene_and_shared_path(scene_file, local_client, tmp_path):
    d = {"camera": {"origin": [0, 0, 3], "target": [0, 0, 0], "fov": 20, "resolution": [16, 12]},
         "shapes": [{"type": "mesh", "file": "assets/quad.obj"}], "environment": {"radiance": 1}}
    base = os.path.dirname(scene_file)
    scene = nearfar.load_dict(d, base_dir=base)
    local = nearfar.render(scene, spp=2, seed=3)
    assert_same_render(local, nearfar.render(scene, client=local_client, spp=2, seed=3))
    # shared_path: the workers read the file themselves (here the same machine); nothing shipped.
    shared = nearfar.render(scene_file, client=local_client, shared_path=scene_file, spp=1, seed=2, crop=CROP)
    assert shared.stats["counters"]["distributed.scene_bytes_shipped"] == 0
    assert_same_render(nearfar.render(nearfar.load(scene_file), spp=1, seed=2, crop=CROP), shared)


def test_bad_arguments_fail_on_the_client(scene_file, local_client):
    with pytest.raises(nearfar.Error, match="max_dpth"):
        nearfar.render(scene_file, client=local_client, integrator="path", max_dpth=3)
    with pytest.raises(nearfar.Error, match="crop"):
        nearfar.render(scene_file, client=local_client, crop=(0, 0, 500, 10))


# External scheduler and workers ---------------------------------------------------------------

def _dask_command(*args):
    return [sys.executable, "-m", "distributed.cli.dask_" + args[0]] + list(args[1:])


@pytest.fixture
def external_cluster(tmp_path):
    """`dask scheduler` and two `dask worker` processes on 127.0.0.1, stopped after the test."""
    sched_file = str(tmp_path / "scheduler.json")
    # Short connect timeouts: a killed worker is given up on quickly (the default waits 30 s).
    env = dict(os.environ, DASK_DISTRIBUTED__COMM__TIMEOUTS__CONNECT="5s")
    procs = [subprocess.Popen(_dask_command("scheduler", "--host", "127.0.0.1", "--port", "0",
                                            "--dashboard-address", ":0", "--scheduler-file", sched_file),
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=env)]
    deadline = time.monotonic() + 60
    while not os.path.exists(sched_file) and time.monotonic() < deadline:
        time.sleep(0.1)
    workers = [subprocess.Popen(_dask_command("worker", "--scheduler-file", sched_file, "--nthreads", "1",
                                              "--no-nanny", "--host", "127.0.0.1", "--no-dashboard"),
                                stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=env)
               for _ in range(2)]
    procs += workers
    client = distributed.Client(scheduler_file=sched_file, timeout=60)
    try:
        client.wait_for_workers(2, timeout=60)
        yield client, workers, sched_file
    finally:
        client.close()
        for p in reversed(procs):
            p.terminate()
        for p in procs:
            try:
                p.wait(timeout=5)
            except subprocess.TimeoutExpired:
                p.kill()
                p.wait()


def test_external_scheduler_is_bit_identical(scene_file, external_cluster):
    client, _, _ = external_cluster
    for integrator in ("path", "radiance_cache", "irradiance_cache"):
        assert_same_render(*_both(scene_file, client, integrator))


def test_worker_killed_mid_render(scene_file, external_cluster):
    """One of the two workers is killed when a third of the tasks are done: Dask reruns its tasks
    (and recomputes the results it held) on the other, and the image is the same."""
    client, workers, _ = external_cluster
    from nearfar.distributed.graph import render as render_on
    args = dict(integrator="radiance_cache", spp=2, seed=5, threads=1, crop=CROP)
    params = SETTINGS["radiance_cache"]
    local = nearfar.render(nearfar.load(scene_file), **args, **params)
    killed = []

    def kill_one(done, total):
        if not killed and done >= total // 3:
            workers[1].send_signal(signal.SIGKILL)
            killed.append(done)

    remote = render_on(scene_file, client, params=params, tasks_per_worker=6, on_task_done=kill_one, **args)
    assert killed, "the worker was not killed"
    assert workers[1].wait(timeout=20) == -signal.SIGKILL
    assert_same_render(local, remote)

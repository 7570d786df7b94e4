"""render(): arrays, analytic values, determinism, parameters, statistics, threads, Ctrl-C."""

import os
import signal
import threading
import time

import numpy as np
import pytest

import nearfar
from conftest import plane_scene


def test_result_arrays(plane):
    r = nearfar.render(plane, spp=4)
    assert isinstance(r, nearfar.RenderResult)
    for name, array, shape in [("image", r.image, (32, 32, 3)),
                               ("albedo", r.aovs["albedo"], (32, 32, 3)),
                               ("normal", r.aovs["normal"], (32, 32, 3)),
                               ("depth", r.aovs["depth"], (32, 32))]:
        assert isinstance(array, np.ndarray), name
        assert array.shape == shape, name
        assert array.dtype == np.float32, name
        assert array.flags["C_CONTIGUOUS"], name
        assert np.all(np.isfinite(array)), name
    assert sorted(r.aovs) == ["albedo", "depth", "normal"]
    assert not r.cancelled
    assert r.pixels_done == r.pixels_total == 32 * 32
    assert r.window == (0, 0, 32, 32)
    assert "32x32" in repr(r)
    # The AOVs of the plane: albedo 0.5, normal +z, depth from the camera at distance ~3.
    np.testing.assert_allclose(r.aovs["albedo"], 0.5, atol=1e-6)
    np.testing.assert_allclose(r.aovs["normal"], np.broadcast_to([0, 0, 1], (32, 32, 3)), atol=1e-5)
    assert r.aovs["depth"].min() >= 3.0 - 1e-4 and r.aovs["depth"].max() <= 3.0 / np.cos(np.radians(7.5))


def test_arrays_are_owned_by_python(plane):
    r = nearfar.render(plane, spp=1)
    image = r.image
    del r
    image[...] = 1.0  # still valid and writable after the result is gone
    assert image.sum() == 32 * 32 * 3


def test_analytic_plane_under_constant_sky():
    # Radiance leaving a diffuse plane of albedo rho lit by a constant sky of radiance L (upper
    # hemisphere only, nothing else in the scene): rho * L, at every pixel.
    rho, L = 0.5, 1.0
    scene = nearfar.load_dict(plane_scene(resolution=(32, 32), albedo=rho, radiance=L, fov=10))
    image = nearfar.render(scene, spp=64, seed=1).image
    np.testing.assert_allclose(image, rho * L, rtol=0.03)
    assert abs(image.mean() - rho * L) < 0.01 * rho * L


def test_same_seed_same_image_at_any_thread_count(plane):
    a = nearfar.render(plane, spp=8, seed=42, threads=1)
    b = nearfar.render(plane, spp=8, seed=42, threads=2)
    assert np.array_equal(a.image, b.image)
    for name in a.aovs:
        assert np.array_equal(a.aovs[name], b.aovs[name]), name
    c = nearfar.render(plane, spp=8, seed=43, threads=2)
    assert not np.array_equal(a.image, c.image)


def test_spp_defaults_to_the_scene():
    scene = nearfar.load_dict(plane_scene(resolution=(8, 8), render={"spp": 3}))
    assert scene.default_spp == 3
    r = nearfar.render(scene)
    assert r.stats["spp"] == 3
    assert nearfar.render(scene, spp=5).stats["spp"] == 5


def test_stats(plane):
    stats = nearfar.render(plane, spp=2, max_depth=3).stats
    assert isinstance(stats, dict)
    assert "phases" in stats and "counters" in stats
    assert stats["counters"]["rays.total"] > 0
    assert stats["phases"]["total"] > 0
    assert stats["integrator"] == "path"
    assert stats["settings"]["max_depth"] == 3
    assert stats["spp"] == 2 and stats["seed"] == 0
    assert stats["cancelled"] is False


def test_unknown_integrator(plane):
    with pytest.raises(nearfar.Error) as info:
        nearfar.render(plane, integrator="pathh", spp=1)
    assert "'pathh'" in str(info.value)
    assert "path" in str(info.value).split("'pathh'")[1]


def test_unknown_parameter(plane):
    with pytest.raises(nearfar.Error, match="did you mean 'max_depth'"):
        nearfar.render(plane, spp=1, max_dpth=3)


def test_bad_parameter_values(plane):
    with pytest.raises(nearfar.Error, match="max_depth"):
        nearfar.render(plane, spp=1, max_depth="deep")
    with pytest.raises(nearfar.Error, match="max_depth"):
        nearfar.render(plane, spp=1, max_depth=-1)


def test_bad_settings(plane):
    with pytest.raises(nearfar.Error, match="spp"):
        nearfar.render(plane, spp=0)
    with pytest.raises(nearfar.Error, match="crop"):
        nearfar.render(plane, spp=1, crop=(0, 0, 64, 8))
    with pytest.raises(ValueError, match="crop"):
        nearfar.render(plane, spp=1, crop=(0, 0, 8))
    with pytest.raises(nearfar.Error, match="filter"):
        nearfar.render(plane, spp=1, filter="sinc")  # pbrt's name; nearfar calls it lanczos
    with pytest.raises(nearfar.Error, match="radius"):
        nearfar.render(plane, spp=1, filter_radius=0)
    with pytest.raises(nearfar.Error, match="threads"):
        nearfar.render(plane, spp=1, threads=-1)
    with pytest.raises(ValueError, match="seed"):
        nearfar.render(plane, spp=1, seed=-1)
    with pytest.raises(TypeError):
        nearfar.render(plane, spp=1.5)


def test_crop_matches_the_full_image(plane):
    full = nearfar.render(plane, spp=4, seed=3)
    part = nearfar.render(plane, spp=4, seed=3, crop=[5, 7, 20, 12])
    assert part.image.shape == (5, 15, 3)
    assert part.window == (5, 7, 20, 12)
    assert np.array_equal(part.image, full.image[7:12, 5:20])
    assert part.aovs["depth"].shape == (5, 15)


def test_filters_and_no_aovs(plane):
    for f in ("box", "tent", "gaussian"):
        r = nearfar.render(plane, spp=2, filter=f, filter_radius=1.0, aovs=False)
        assert r.aovs == {}
        assert r.image.shape == (32, 32, 3)


def test_two_python_threads_render_at_once():
    scene = nearfar.load_dict(plane_scene(resolution=(64, 64)))
    settings = [dict(spp=32, seed=5, threads=1), dict(spp=16, seed=6, threads=1, max_depth=2)]
    references = [nearfar.render(scene, **kw).image for kw in settings]
    results, errors = [None, None], []
    barrier = threading.Barrier(2)

    def work(i):
        try:
            barrier.wait(10)
            results[i] = nearfar.render(scene, **settings[i]).image
        except BaseException as e:  # noqa: BLE001 - reported below
            errors.append(e)

    threads = [threading.Thread(target=work, args=(i,)) for i in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join(60)
    assert not errors
    for image, reference in zip(results, references):
        assert np.array_equal(image, reference)


def test_gil_is_released_while_rendering():
    scene = nearfar.load_dict(plane_scene(resolution=(64, 64)))
    done = threading.Event()
    ticks = 0

    def work():
        nearfar.render(scene, spp=128, threads=1)
        done.set()

    t = threading.Thread(target=work)
    start = time.perf_counter()
    t.start()
    while not done.is_set():
        ticks += 1
        time.sleep(0.001)
    t.join()
    elapsed = time.perf_counter() - start
    # Had the render held the GIL, this thread could not have run during it.
    assert elapsed > 0.05
    assert ticks >= 10


@pytest.fixture
def default_sigint():
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    yield
    signal.signal(signal.SIGINT, previous)


def test_ctrl_c_cancels_the_render(default_sigint):
    # ~270 M samples: minutes without cancellation.
    scene = nearfar.load_dict(plane_scene(resolution=(256, 256)))
    sent = []

    def interrupt():
        sent.append(time.perf_counter())
        os.kill(os.getpid(), signal.SIGINT)

    timer = threading.Timer(0.3, interrupt)
    start = time.perf_counter()
    try:
        timer.start()
        with pytest.raises(KeyboardInterrupt):
            nearfar.render(scene, spp=4096)
    finally:
        timer.cancel()
    end = time.perf_counter()
    assert sent, "the render finished before the interrupt was sent"
    assert end - sent[0] < 2.0
    assert end - start < 3.0
    # The process is fine afterwards: a new render (its own cancel flag) completes.
    r = nearfar.render(scene, spp=1, crop=(0, 0, 16, 16))
    assert not r.cancelled and r.pixels_done == 256

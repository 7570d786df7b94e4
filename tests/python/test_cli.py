"""The Python command line (`nearfar` from pip, `python -m nearfar`): render, info and convert
as the C++ CLI, the C++ CLI handing a distributed render over, and missing extras as one line
with exit code 2."""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys

import numpy as np
import pytest

import nearfar
from distributed_helpers import write_scene

PACKAGE_DIR = os.path.dirname(os.path.dirname(os.path.abspath(nearfar.__file__)))  # <build>/python
CPP_CLI = os.path.join(os.path.dirname(PACKAGE_DIR), "apps", "nearfar")


def _python(*args, env=None, code=None):
    cmd = [sys.executable] + (["-c", code] if code else ["-m", "nearfar"]) + list(args)
    e = dict(os.environ, PYTHONPATH=PACKAGE_DIR)
    e.update(env or {})
    return subprocess.run(cmd, capture_output=True, text=True, env=e, timeout=300)


@pytest.fixture(scope="module")
def scene_file(tmp_path_factory):
    return write_scene(str(tmp_path_factory.mktemp("cli_scene")), resolution=(24, 18))


def test_python_render_equals_cpp_render(scene_file, tmp_path):
    if not os.path.exists(CPP_CLI):
        pytest.skip("the C++ CLI is not built next to the module")
    py_out, cpp_out = str(tmp_path / "py.pfm"), str(tmp_path / "cpp.pfm")
    common = ["--spp", "2", "--seed", "4", "-i", "radiance_cache", "--set", "photons=3000", "--set",
              "rays_per_record=16", "-q"]
    r = _python("render", scene_file, "-o", py_out, "--stats-json", str(tmp_path / "py.json"), *common)
    assert r.returncode == 0, r.stderr
    r = subprocess.run([CPP_CLI, "render", scene_file, "-o", cpp_out, "--stats-json", str(tmp_path / "cpp.json"),
                        *common], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    with open(py_out, "rb") as a, open(cpp_out, "rb") as b:
        assert a.read() == b.read()
    py_stats, cpp_stats = (json.load(open(tmp_path / f)) for f in ("py.json", "cpp.json"))
    assert py_stats["counters"]["radiance_cache.records"] == cpp_stats["counters"]["radiance_cache.records"]


def test_cpp_cli_hands_workers_to_python(scene_file, tmp_path):
    pytest.importorskip("distributed")
    if not os.path.exists(CPP_CLI):
        pytest.skip("the C++ CLI is not built next to the module")
    local, remote = str(tmp_path / "local.pfm"), str(tmp_path / "remote.pfm")
    common = ["--spp", "2", "--seed", "1", "-i", "irradiance_cache", "--set", "photons=3000", "--set", "rays=16",
              "--set", "prime_stride=4", "--threads", "1"]
    r = subprocess.run([CPP_CLI, "render", scene_file, "-o", local, "-q", *common], capture_output=True, text=True,
                       timeout=300)
    assert r.returncode == 0, r.stderr
    r = subprocess.run([CPP_CLI, "render", scene_file, "-o", remote, "--workers", "2",
                        "--stats-json", str(tmp_path / "s.json"), *common],
                       capture_output=True, text=True, timeout=600,
                       env=dict(os.environ, NEARFAR_PYTHON=sys.executable))
    assert r.returncode == 0, r.stderr
    assert "2 local workers" in r.stderr and "wrote " + remote in r.stderr and "statistics:" in r.stderr
    with open(local, "rb") as a, open(remote, "rb") as b:
        assert a.read() == b.read()
    stats = json.load(open(tmp_path / "s.json"))
    assert stats["counters"]["distributed.workers"] == 2


def _long_options(help_text: str):
    return set(re.findall(r"(--[a-z][a-z0-9-]+)", help_text)) - {"--help"}


def test_same_render_options_as_the_cpp_cli():
    if not os.path.exists(CPP_CLI):
        pytest.skip("the C++ CLI is not built next to the module")
    cpp = subprocess.run([CPP_CLI, "render", "--help"], capture_output=True, text=True).stdout
    py = _python("render", "--help").stdout
    assert _long_options(cpp) == _long_options(py)


def test_info_and_convert(scene_file, tmp_path):
    r = _python("info", scene_file, "--json")
    assert r.returncode == 0, r.stderr
    info = json.loads(r.stdout)
    assert info == nearfar.load(scene_file).info | {"load_seconds": info["load_seconds"],
                                                    "bvh_build_seconds": info["bvh_build_seconds"]}
    r = _python("info", scene_file)
    assert "camera:       24x18" in r.stdout
    out = str(tmp_path / "converted.json")
    r = _python("convert", scene_file, out)
    assert r.returncode == 0, r.stderr
    assert nearfar.load(out).triangle_count == nearfar.load(scene_file).triangle_count


def test_errors_are_one_line(scene_file, tmp_path):
    r = _python("render", scene_file, "-o", str(tmp_path / "x.pfm"), "--set", "max_dpth=3", "-q")
    assert r.returncode == 1
    assert "did you mean 'max_depth'" in r.stderr and "Traceback" not in r.stderr


BLOCK = "import sys; sys.modules[{!r}] = None; from nearfar.__main__ import main; sys.exit(main(sys.argv[1:]))"


def test_missing_distributed_extra(scene_file, tmp_path):
    r = _python("render", scene_file, "-o", str(tmp_path / "x.pfm"), "--workers", "2",
                code=BLOCK.format("distributed"))
    assert r.returncode == 2, r.stderr
    assert r.stderr.strip().count("\n") == 0 and "Traceback" not in r.stderr
    assert "pip install 'nearfar[distributed]'" in r.stderr


def test_missing_tools_extra(tmp_path):
    a = str(tmp_path / "a.pfm")
    nearfar.write_image(a, np.ones((4, 4, 3), np.float32))
    r = _python("compare", "--reference", a, a, code=BLOCK.format("flip_evaluator"))
    assert r.returncode == 2, r.stderr
    assert r.stderr.strip().count("\n") == 0 and "Traceback" not in r.stderr
    assert "pip install 'nearfar[tools]'" in r.stderr


def test_api_takes_the_scene_files_render_block_as_the_cli(tmp_path):
    # A scene whose render block asks for a tent filter, a crop window and a depth (what `nearfar
    # convert` writes from pbrt's PixelFilter, cropwindow and maxdepth): the API, left to its
    # defaults, renders the image the C++ CLI renders, and that image is not the box filter's.
    if not os.path.exists(CPP_CLI):
        pytest.skip("the C++ CLI is not built next to the module")
    path = write_scene(str(tmp_path), resolution=(24, 18))
    with open(path) as f:
        d = json.load(f)
    d["render"] = {"spp": 2, "filter": {"type": "tent", "radius": 1.0}, "max_depth": 2, "crop": [3, 2, 20, 15]}
    with open(path, "w") as f:
        json.dump(d, f)
    cpp_out = str(tmp_path / "cpp.pfm")
    r = subprocess.run([CPP_CLI, "render", path, "-o", cpp_out, "-i", "path", "--seed", "4", "-q",
                        "--stats-json", str(tmp_path / "cpp.json")], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    api = nearfar.render(path, integrator="path", seed=4, aovs=False)
    assert api.window == (3, 2, 20, 15)
    assert api.stats["settings"]["max_depth"] == 2
    assert json.load(open(tmp_path / "cpp.json"))["settings"]["max_depth"] == 2
    assert np.array_equal(api.image, nearfar.read_image(cpp_out))
    box = nearfar.render(path, integrator="path", seed=4, aovs=False, filter="box", filter_radius=0.5)
    assert not np.array_equal(api.image, box.image)
    # What the caller gives wins over the scene's.
    deep = nearfar.render(path, integrator="path", seed=4, aovs=False, max_depth=5, crop=(0, 0, 24, 18))
    assert deep.stats["settings"]["max_depth"] == 5 and deep.window == (0, 0, 24, 18)

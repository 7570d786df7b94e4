"""`pip install .` gives the whole tool: a wheel built from this checkout, installed in a fresh
virtual environment, has a `nearfar` command that renders. Slow (it compiles the core in the
wheel build: minutes on 2 cores): run with `pytest -m slow tests/python/test_wheel.py`."""

from __future__ import annotations

import glob
import os
import subprocess
import sys
import venv

import pytest

from distributed_helpers import write_scene

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


@pytest.mark.slow
def test_wheel_installs_a_nearfar_command(tmp_path):
    env = dict(os.environ)
    if os.path.isdir("/opt/wheels"):
        env.setdefault("PIP_FIND_LINKS", "/opt/wheels")
    env.pop("PYTHONPATH", None)
    wheels = tmp_path / "wheels"
    subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps", "-w", str(wheels), REPO],
                   check=True, env=env, capture_output=True, timeout=3600)
    (wheel,) = glob.glob(str(wheels / "nearfar-*.whl"))
    target = tmp_path / "venv"
    venv.create(target, with_pip=True)
    pip = str(target / "bin" / "pip")
    subprocess.run([pip, "install", "-q", wheel], check=True, env=env, capture_output=True, timeout=1200)
    nearfar = str(target / "bin" / "nearfar")
    scene = write_scene(str(tmp_path / "scene"), resolution=(16, 12))
    out = str(tmp_path / "out.pfm")
    r = subprocess.run([nearfar, "render", scene, "-o", out, "--spp", "1", "-q"], capture_output=True, text=True,
                       env=env, cwd=str(tmp_path), timeout=300)
    assert r.returncode == 0, r.stderr
    assert os.path.getsize(out) > 16 * 12 * 12
    r = subprocess.run([nearfar, "info", scene], capture_output=True, text=True, env=env, timeout=300)
    assert r.returncode == 0 and "camera:       16x12" in r.stdout
    # No extras installed: each missing one is a single line naming its pip install, exit code 2.
    r = subprocess.run([nearfar, "render", scene, "-o", out, "--workers", "2"], capture_output=True, text=True,
                       env=env, timeout=300)
    assert r.returncode == 2 and "pip install 'nearfar[distributed]'" in r.stderr and "Traceback" not in r.stderr
    r = subprocess.run([nearfar, "compare", "--reference", out, out], capture_output=True, text=True, env=env,
                       timeout=300)
    assert r.returncode == 2 and "pip install 'nearfar[tools]'" in r.stderr and "Traceback" not in r.stderr

"""nearfar.bench: spec checking, equal-error / equal-time interpolation, the reference cache key,
and a tiny bench run end to end (renders through the compiled module)."""

import importlib
import json
import math
import os
import pathlib
import subprocess
import sys

import numpy as np
import pytest

from nearfar import bench as bench
from nearfar.cli import bench as bench_cli

# Error halves... quarters per 4x time: slope -1 in log-log.
A = [(1.0, 1.0), (4.0, 0.25), (16.0, 0.0625)]
B = [(0.5, 1.0), (2.0, 0.25), (8.0, 0.0625)]   # B: the same errors in half the time


def runs_of(method, points, metric="relmse"):
    return [{"method": method, "time": t, "metrics": {metric: e}} for t, e in points]


# ---- interpolation ----------------------------------------------------------------------------

def test_time_to_error_log_log():
    assert bench.time_to_error(A, 0.5) == (pytest.approx(2.0), "")
    assert bench.time_to_error(A, 0.25) == (pytest.approx(4.0), "")
    assert bench.time_to_error(A, 0.125) == (pytest.approx(8.0), "")
    assert bench.time_to_error(A, 2.0) == (1.0, "≤")           # already there at the first run
    assert bench.time_to_error(A, 0.01) == (16.0, ">")          # never reached
    assert bench.time_to_error([], 0.1) == (None, "")
    # not monotone: the first crossing counts
    assert bench.time_to_error([(1, 1.0), (2, 0.1), (4, 0.5), (8, 0.05)], 0.2)[0] < 2


def test_error_at_time_log_log():
    assert bench.error_at_time(A, 2.0) == (pytest.approx(0.5), "")
    assert bench.error_at_time(A, 8.0) == (pytest.approx(0.125), "")
    assert bench.error_at_time(A, 16.0) == (pytest.approx(0.0625), "")
    assert bench.error_at_time(A, 0.5) == (1.0, "≥")
    assert bench.error_at_time(A, 32.0) == (0.0625, "≤")


def test_summarize_speedups_and_ratios():
    runs = runs_of("a", A) + runs_of("b", B)
    s = bench.summarize(runs, ["a", "b"], "relmse", "a", target_errors=[0.5], target_times=[2.0])
    ee = s["equal_error"][0]
    assert ee["methods"]["a"]["time"] == pytest.approx(2.0) and ee["methods"]["b"]["time"] == pytest.approx(1.0)
    assert ee["speedup"] == {"a": pytest.approx(1.0), "b": pytest.approx(2.0)}
    et = s["equal_time"][0]
    assert et["methods"]["a"]["error"] == pytest.approx(0.5) and et["methods"]["b"]["error"] == pytest.approx(0.25)
    assert et["ratio"]["b"] == pytest.approx(2.0)
    assert s["pairwise"]["matrix"]["b"]["a"] == pytest.approx(2.0)   # b is 2x faster than a
    assert s["pairwise"]["matrix"]["a"]["b"] == pytest.approx(0.5)


def test_summarize_no_ratio_for_bounds():
    runs = runs_of("a", A) + runs_of("b", B)
    s = bench.summarize(runs, ["a", "b"], "relmse", "a", target_errors=[0.01], target_times=[100.0])
    assert s["equal_error"][0]["methods"]["a"]["qualifier"] == ">"
    assert s["equal_error"][0]["speedup"]["b"] is None
    assert s["equal_time"][0]["ratio"]["b"] is None


def test_default_targets_every_method_reaches():
    runs = runs_of("a", A) + runs_of("b", B)
    s = bench.summarize(runs, ["a", "b"])
    # lowest error both reach: 0.0625 rounded up to 2 digits; time: geometric middle of the
    # overlap [1, 8] rounded down to 2 digits
    assert s["equal_error"][0]["target"] == 0.063
    assert s["equal_time"][0]["target"] == 2.8
    assert all(d["qualifier"] == "" for d in s["equal_error"][0]["methods"].values())
    assert all(d["qualifier"] == "" for d in s["equal_time"][0]["methods"].values())


def test_summarize_ssim_uses_one_minus_ssim():
    runs = [{"method": "a", "time": t, "metrics": {"ssim": 1 - e}} for t, e in A]
    s = bench.summarize(runs, ["a"], "ssim", target_errors=[0.5])
    assert s["equal_error"][0]["methods"]["a"]["time"] == pytest.approx(2.0)


def test_records_aov_is_found_by_name():
    import numpy as np
    assert bench.records_aov({"albedo": np.zeros((2, 2, 3)), "depth": np.zeros((2, 2))}) == (None, None)
    name, arr = bench.records_aov({"depth": np.zeros((2, 2)), "records": np.ones((2, 2))})
    assert name == "records" and arr.shape == (2, 2)


# ---- spec -------------------------------------------------------------------------------------

def write(path, doc):
    path.write_text(json.dumps(doc))
    return str(path)


def test_spec_errors_are_clear(tmp_path):
    scene = tmp_path / "s.json"
    scene.write_text("{}")
    base = {"scenes": ["s.json"], "methods": [{"integrator": "path", "sweep": {"spp": [1, 2]}}]}

    def bad(change, match):
        doc = json.loads(json.dumps(base))
        change(doc)
        with pytest.raises(bench.BenchError, match=match):
            bench.normalize_spec(doc, str(tmp_path / "spec.json"))

    bad(lambda d: d.update(methdos=[]), "did you mean 'methods'")
    bad(lambda d: d["methods"][0].update(sweep={"spp": [1], "max_depth": [2]}), "one knob")
    bad(lambda d: d["methods"][0].update(sweep={"spp": [0]}), "positive integers")
    bad(lambda d: d.update(baseline="nope"), "baseline 'nope'")
    bad(lambda d: d.update(scenes=["missing.json"]), "no such scene file")
    bad(lambda d: d.update(metric="psnr"), "metric must be one of")
    bad(lambda d: d["methods"].append({"integrator": "path"}), "unique")
    bad(lambda d: d["methods"][0].update(params={"spp": 3}, sweep={"max_depth": [1]}, spp=0), "spp must be")
    spec = bench.normalize_spec(base, str(tmp_path / "spec.json"))
    assert spec["output"] == str(tmp_path / "spec-results")
    assert spec["scenes"][0]["file"] == str(scene) and spec["scenes"][0]["name"] == "s"
    assert spec["reference"]["integrator"] == "path" and spec["reference"]["seed"] != spec["seed"]
    assert spec["methods"][0]["knob"] == "spp" and spec["baseline"] == "path"


def test_toml_spec(tmp_path):
    if sys.version_info < (3, 11):
        pytest.importorskip("tomli")
    (tmp_path / "s.json").write_text("{}")
    (tmp_path / "b.toml").write_text(
        'name = "t"\n[reference]\nspp = 8\n[[scenes]]\nfile = "s.json"\nresolution = [8, 6]\n'
        '[[methods]]\nintegrator = "path"\nparams = {max_depth = 3}\nsweep = {spp = [1, 2]}\n')
    spec = bench.normalize_spec(bench.load_spec(str(tmp_path / "b.toml")), str(tmp_path / "b.toml"))
    assert spec["reference"]["spp"] == 8 and spec["scenes"][0]["resolution"] == [8, 6]
    assert spec["methods"][0]["params"] == {"max_depth": 3} and spec["methods"][0]["values"] == [1, 2]


def test_reference_key(tmp_path):
    f = tmp_path / "s.json"
    f.write_text('{"a": 1}')
    ref = {"integrator": "path", "spp": 64, "seed": 5, "params": {}}
    k = bench.reference_key(str(f), (32, 24), ref)
    assert k == bench.reference_key(str(f), (32, 24), dict(ref))
    assert k != bench.reference_key(str(f), (32, 25), ref)
    assert k != bench.reference_key(str(f), (32, 24), dict(ref, spp=65))
    f.write_text('{"a": 2}')
    assert k != bench.reference_key(str(f), (32, 24), ref)


# ---- end to end ------------------------------------------------------------------------------

TINY_SCENE = {
    "camera": {"origin": [0, 1, 0.9], "target": [0, 1, 0], "fov": 40, "resolution": [32, 24]},
    "shapes": [
        {"type": "box", "inward": True, "transform": {"translate": [0, 1, 0]}, "material": {"albedo": 0.7}},
        {"type": "rectangle", "emission": 8,
         "transform": [{"scale": 0.3}, {"rotate": [90, 1, 0, 0]}, {"translate": [0, 1.98, 0]}]},
    ],
}


@pytest.fixture
def compiled():
    try:
        importlib.import_module("nearfar._nearfar")
    except ImportError as e:
        pytest.skip(f"the compiled module nearfar._nearfar is not importable ({e}); build it first")
    return importlib.import_module("nearfar")


def test_bench_end_to_end(tmp_path, compiled, capsys):
    write(tmp_path / "tiny.json", TINY_SCENE)
    spec = write(tmp_path / "spec.json", {
        "name": "tiny", "reference": {"spp": 64}, "cache": "cache", "threads": 2,
        "scenes": [{"file": "tiny.json"}, {"name": "tiny-small", "file": "tiny.json", "resolution": [16, 12]}],
        "methods": [{"name": "path", "integrator": "path", "sweep": {"spp": [1, 4, 16]}},
                    {"name": "path-d1", "integrator": "path", "params": {"max_depth": 1}, "spp": 4,
                     "sweep": {"rr_depth": [1, 2]}}],
    })
    out = tmp_path / "out"
    assert bench_cli.main([spec, "-o", str(out)]) == 0
    captured = capsys.readouterr()
    assert "time to relMSE" in captured.out and "rendering the reference" in captured.err
    results = json.loads((out / "results.json").read_text())
    assert [s["name"] for s in results["scenes"]] == ["tiny", "tiny-small"]
    tiny, small = results["scenes"]
    assert small["resolution"] == [16, 12] and tiny["resolution"] == [32, 24]
    runs = tiny["runs"]
    assert [(r["method"], r["value"]) for r in runs] == [("path", 1), ("path", 4), ("path", 16),
                                                        ("path-d1", 1), ("path-d1", 2)]
    for r in runs:
        assert r["time"] > 0 and r["phases"]["total"] == r["time"]
        assert set(r["metrics"]) >= {"relmse", "rmse", "ssim", "flip"}
        assert all(math.isfinite(r["metrics"][k]) for k in ("relmse", "rmse", "ssim", "flip"))
        assert (out / r["image"]).is_file()
    assert runs[3]["params"] == {"max_depth": 1, "rr_depth": 1} and runs[3]["spp"] == 4
    path_runs = runs[:3]
    assert path_runs[2]["metrics"]["relmse"] < path_runs[0]["metrics"]["relmse"]
    assert path_runs[2]["metrics"]["flip"] < path_runs[0]["metrics"]["flip"]
    assert path_runs[2]["metrics"]["ssim"] > path_runs[0]["metrics"]["ssim"]
    s = tiny["summary"]
    assert s["baseline"] == "path" and s["methods"] == ["path", "path-d1"]
    assert s["equal_error"] and s["equal_time"] and s["pairwise"]
    assert tiny["reference"]["source"] == "render" and tiny["reference"]["cached"] is False
    cached = pathlib.Path(tiny["reference"]["image"])
    assert cached.parent == tmp_path / "cache" and cached.is_file()
    html = (out / "report.html").read_text()
    assert html.startswith("<!DOCTYPE html>") and "Error vs time" in html and "Equal error" in html

    # second run: the references come from the cache
    assert bench_cli.main([spec, "-o", str(out), "--no-report", "--json"]) == 0
    captured = capsys.readouterr()
    assert "reference from cache" in captured.err
    again = json.loads(captured.out)
    assert again["scenes"][0]["reference"]["cached"] is True
    assert again["scenes"][0]["reference"]["key"] == tiny["reference"]["key"]

    # the report can be rebuilt from results.json
    rebuilt = bench.report_from_results(str(out / "results.json"), str(tmp_path / "again.html"))
    assert "Error vs time" in pathlib.Path(rebuilt).read_text()


def test_bench_render_error_names_the_run(tmp_path, compiled, capsys):
    write(tmp_path / "tiny.json", dict(TINY_SCENE, camera=dict(TINY_SCENE["camera"], resolution=[8, 6])))
    spec = write(tmp_path / "spec.json", {
        "reference": {"spp": 4}, "cache": "cache", "flip": "none", "scenes": ["tiny.json"],
        "methods": [{"integrator": "path", "params": {"max_dpth": 2}, "sweep": {"spp": [1]}}]})
    assert bench_cli.main([spec]) == 1
    err = capsys.readouterr().err
    assert "scene tiny, path spp=1" in err and "max_depth" in err


def test_python_m_nearfar_bench(tmp_path, compiled):
    pkg = pathlib.Path(compiled.__file__).parent
    if not (pkg / "__main__.py").is_file():
        pytest.skip(f"{pkg} has no __main__.py yet (python/CMakeLists.txt NEARFAR_PYTHON_FILES)")
    write(tmp_path / "tiny.json", dict(TINY_SCENE, camera=dict(TINY_SCENE["camera"], resolution=[8, 6])))
    spec = write(tmp_path / "spec.json", {
        "reference": {"spp": 8}, "cache": "cache", "scenes": ["tiny.json"],
        "methods": [{"integrator": "path", "sweep": {"spp": [1, 2]}}]})
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(p for p in sys.path if p))
    p = subprocess.run([sys.executable, "-m", "nearfar", "bench", spec], capture_output=True, text=True,
                       env=env, timeout=300)
    assert p.returncode == 0, p.stderr
    assert (tmp_path / "spec-results" / "results.json").is_file()
    assert (tmp_path / "spec-results" / "report.html").is_file()


def test_bench_cache_methods_carry_their_record_positions(tmp_path, compiled, capsys):
    write(tmp_path / "tiny.json", TINY_SCENE)
    spec = write(tmp_path / "spec.json", {
        "reference": {"spp": 16}, "cache": "cache", "flip": "none", "scenes": ["tiny.json"],
        "methods": [{"integrator": "radiance_cache",
                     "params": {"photons": 2000, "rays_per_record": 16, "alpha_fraction": 0.03},
                     "sweep": {"spp": [1]}},
                    {"integrator": "irradiance_cache", "params": {"photons": 2000, "rays": 32},
                     "sweep": {"spp": [1]}}]})
    out = tmp_path / "out"
    assert bench_cli.main([spec, "-o", str(out)]) == 0
    runs = json.loads((out / "results.json").read_text())["scenes"][0]["runs"]
    for r in runs:
        assert r["records"], r["method"]
        mask = np.load(out / r["records"])
        assert mask.shape == (24, 32) and 0 < np.count_nonzero(mask) < mask.size, r["method"]
        assert "record_positions" in r["records_note"], r["records_note"]
    assert "record" in (out / "report.html").read_text().lower()


# ---- the reference's own noise ----------------------------------------------------------------

def test_reference_relmse_inverts_the_noise_model():
    v, n, big_n = 0.8, 4, 64
    assert bench.reference_relmse(v / n + v / big_n, n, big_n) == pytest.approx(v / big_n, rel=1e-12)


def test_reference_noise_check_flags_runs_the_reference_dominates():
    runs = [{"label": "a", "metrics": {"relmse": 0.01}}, {"label": "b", "metrics": {"relmse": 0.1}},
            {"label": "c", "metrics": {"relmse": None}}]
    quiet = bench.reference_noise_check(runs, 0.001)
    assert quiet["dominated"] == [] and quiet["warning"] is None and quiet["runs"] == 2
    noisy = bench.reference_noise_check(runs, 0.008)
    assert noisy["dominated"] == ["a"] and "1 of 2 runs" in noisy["warning"]
    assert noisy["best_relmse"] == 0.01


def test_bench_warns_when_the_reference_is_noisier_than_the_methods(tmp_path, compiled, capsys):
    # A 2-spp reference against 16- and 64-spp path images: every relMSE is mostly the reference's.
    write(tmp_path / "tiny.json", dict(TINY_SCENE, camera=dict(TINY_SCENE["camera"], resolution=[16, 12])))
    spec = write(tmp_path / "spec.json", {
        "reference": {"spp": 2, "noise_spp": 2}, "cache": "cache", "flip": "none", "scenes": ["tiny.json"],
        "methods": [{"integrator": "path", "sweep": {"spp": [16, 64]}}]})
    out = tmp_path / "out"
    assert bench_cli.main([spec, "-o", str(out)]) == 0
    captured = capsys.readouterr()
    assert "WARNING: the reference's own noise" in captured.out and "2 of 2 runs" in captured.out
    scene = json.loads((out / "results.json").read_text())["scenes"][0]
    noise = scene["reference_noise"]
    assert noise["dominated"] == ["path spp=16", "path spp=64"]
    assert noise["reference_relmse"] > 0.5 * max(r["metrics"]["relmse"] for r in scene["runs"])
    assert scene["reference"]["noise"]["spp"] == 2
    assert "Warning:</b> the reference&#x27;s own noise" in (out / "report.html").read_text()
    # rebuilt from results.json, the report keeps the warning; the cached reference keeps its estimate
    rebuilt = bench.report_from_results(str(out / "results.json"), str(tmp_path / "again.html"))
    assert "Warning:</b>" in pathlib.Path(rebuilt).read_text()
    assert bench_cli.main([spec, "-o", str(out), "--no-report"]) == 0
    captured = capsys.readouterr()
    assert "estimating the reference's noise" not in captured.err and "WARNING" in captured.out


def test_bench_without_warning_for_a_converged_reference(tmp_path, compiled, capsys):
    write(tmp_path / "tiny.json", dict(TINY_SCENE, camera=dict(TINY_SCENE["camera"], resolution=[16, 12])))
    spec = write(tmp_path / "spec.json", {
        "reference": {"spp": 1024}, "cache": "cache", "flip": "none", "scenes": ["tiny.json"],
        "methods": [{"integrator": "path", "sweep": {"spp": [1, 2]}}]})
    assert bench_cli.main([spec, "-o", str(tmp_path / "out")]) == 0
    out = capsys.readouterr().out
    assert "the reference's own noise: ~" in out and "WARNING" not in out


# ---- commented JSON ---------------------------------------------------------------------------

def test_scenes_and_specs_may_hold_comments(tmp_path, compiled, capsys):
    # as nearfar convert writes them: // lines at the top (and a block comment for good measure)
    text = ("// Converted by nearfar convert from x.pbrt\n// warning: something approximated\n"
            + json.dumps(dict(TINY_SCENE, camera=dict(TINY_SCENE["camera"], resolution=[8, 6])), indent=1)
            .replace('"shapes"', '/* the room */ "shapes"', 1))
    (tmp_path / "converted.json").write_text(text)
    (tmp_path / "spec.json").write_text(
        '// a spec with comments\n{"reference": {"spp": 4}, "cache": "cache", "flip": "none",\n'
        ' "scenes": ["converted.json", {"name": "small", "file": "converted.json", "resolution": [4, 3]}],'
        ' /* one method */\n "methods": [{"integrator": "path", "sweep": {"spp": [1]}}]}\n')
    assert bench_cli.main([str(tmp_path / "spec.json"), "-o", str(tmp_path / "out")]) == 0
    scenes = json.loads((tmp_path / "out" / "results.json").read_text())["scenes"]
    assert [s["resolution"] for s in scenes] == [[8, 6], [4, 3]]


def test_spec_syntax_errors_name_the_line(tmp_path):
    (tmp_path / "spec.json").write_text('// comment\n{"scenes": [],\n "methods": ]}\n')
    with pytest.raises(bench.BenchError, match=r"spec.json:3:\d+"):
        bench.load_spec(str(tmp_path / "spec.json"))


# ---- record positions -------------------------------------------------------------------------

def test_pinhole_projection_matches_the_camera():
    cam = bench.PinholeCamera.from_json({"origin": [0, 0, 5], "target": [0, 0, 0], "fov": 90,
                                         "resolution": [20, 10]})
    # tan(45 deg) = 1: at distance 5 the image spans y in [-5, 5] and x in [-10, 10]
    x, y, d = cam.project([[0, 0, 0], [10, 5, 0], [-10, -5, 0], [0, 0, 6]])
    np.testing.assert_allclose(x[:3], [10, 20, 0], atol=1e-9)
    np.testing.assert_allclose(y[:3], [5, 0, 10], atol=1e-9)
    assert d[0] == pytest.approx(5) and np.isnan(x[3])   # behind the camera


def test_visible_records_mask_hides_occluded_records():
    cam = bench.PinholeCamera.from_json({"origin": [0, 0, 5], "target": [0, 0, 0], "fov": 90,
                                         "resolution": [40, 40]})
    depth = np.full((40, 40), 5.0)                    # a wall at z = 0
    depth[12, 28] = 5.7                               # its distance where the last two points are
    points = np.array([[0.1, 0.1, 0.0], [0.1, 0.1, -3.0], [2.0, 1.9, 0.0], [2.1, 1.9, 0.0]])
    mask = bench.visible_records_mask(points, cam, depth)
    # the second is behind the wall; the last two share a pixel
    assert mask.sum() == 3 and mask[19, 20] == 1 and mask[12, 28] == 2


def test_records_of_a_scene_without_camera_say_why():
    class Result:
        aovs = {"depth": np.zeros((2, 2))}
        stats = {"radiance_cache.record_positions": [0.0, 0.0, 0.0]}

    note, mask = bench.records_of_render(Result(), None)
    assert mask is None and "camera" in note
    assert bench.records_of_render(type("R", (), {"aovs": {}, "stats": {}})(), None) == (None, None)


# ---- path+oidn --------------------------------------------------------------------------------

def test_spec_denoised_methods_and_gather_reference_block(tmp_path):
    (tmp_path / "s.json").write_text("{}")
    base = {"scenes": ["s.json"], "methods": [{"integrator": "path+oidn", "sweep": {"spp": [1, 4]}},
                                              {"integrator": "radiance_cache"}, {"integrator": "irradiance_cache"},
                                              {"name": "p", "integrator": "path", "denoise": "oidn"}]}
    spec = bench.normalize_spec(base, str(tmp_path / "spec.json"))
    m = spec["methods"]
    assert (m[0]["name"], m[0]["integrator"], m[0]["denoise"]) == ("path+oidn", "path", "oidn")
    assert m[1]["denoise"] is None and m[3]["denoise"] == "oidn"
    assert spec["gather_reference"] is None
    spec = bench.normalize_spec(dict(base, gather_reference={}), str(tmp_path / "spec.json"))
    assert spec["gather_reference"] == {"rays": 1024, "params": {},
                                        "methods": ["radiance_cache", "irradiance_cache"]}

    def bad(change, match):
        doc = json.loads(json.dumps(base))
        change(doc)
        with pytest.raises(bench.BenchError, match=match):
            bench.normalize_spec(doc, str(tmp_path / "spec.json"))

    bad(lambda d: d["methods"][3].update(denoise="optix"), "denoise must be one of oidn")
    bad(lambda d: d.update(gather_reference={"rays": 0}), "rays must be a positive integer")
    bad(lambda d: d.update(gather_reference={"rys": 64}), "did you mean 'rays'")
    bad(lambda d: d.update(gather_reference={"methods": ["nope"]}), "'nope' is not a method")
    bad(lambda d: d.update(gather_reference={"params": {"rays": 3}}), "rays is its own key")


def test_gather_params_follow_the_cache_settings():
    rc = {"alpha": 0.0, "environment": "gather", "photons": 5000, "photon_k": 50, "secondary": "photon",
          "direct": "exact", "light_samples": 8, "rays_per_record": 1024}
    p = bench.gather_params(rc, 1024, {"photon_k": 20})
    assert p == {"environment": "gather", "photons": 5000, "photon_k": 20, "secondary": "photon", "direct": "exact",
                 "light_samples": 8, "rays": 1024}


def test_missing_pyoidn_is_one_line_and_exit_code_2(tmp_path, compiled, capsys, monkeypatch):
    monkeypatch.setitem(sys.modules, "pyoidn", None)  # import pyoidn raises ImportError
    write(tmp_path / "tiny.json", dict(TINY_SCENE, camera=dict(TINY_SCENE["camera"], resolution=[8, 6])))
    spec = write(tmp_path / "spec.json", {
        "reference": {"spp": 4}, "cache": "cache", "flip": "none", "scenes": ["tiny.json"],
        "methods": [{"integrator": "path+oidn", "sweep": {"spp": [1]}}]})
    assert bench_cli.main([spec, "-o", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "pip install pyoidn" in err
    assert "rendering the reference" not in err   # it fails before any render


def test_bench_path_oidn_is_path_plus_denoise(tmp_path, compiled, capsys):
    try:
        importlib.import_module("pyoidn")
    except ImportError as e:
        pytest.skip(f"pyoidn (Intel Open Image Denoise, requirements-dev.txt) is not importable ({e})")
    write(tmp_path / "tiny.json", TINY_SCENE)
    spec = write(tmp_path / "spec.json", {
        "reference": {"spp": 256}, "cache": "cache", "threads": 2, "scenes": ["tiny.json"],
        "methods": [{"integrator": "path", "sweep": {"spp": [1, 4]}},
                    {"integrator": "path+oidn", "sweep": {"spp": [1, 4]}}]})
    out = tmp_path / "out"
    assert bench_cli.main([spec, "-o", str(out)]) == 0
    assert "denoise (s)" in capsys.readouterr().out
    runs = json.loads((out / "results.json").read_text())["scenes"][0]["runs"]
    plain, denoised = runs[:2], runs[2:]
    assert [r["method"] for r in denoised] == ["path+oidn", "path+oidn"]
    for r in denoised:
        assert r["integrator"] == "path" and r["denoise"]["filter"] == "RT" and r["denoise"]["hdr"] is True
        assert r["denoise_time"] > 0 and r["time"] == pytest.approx(r["render_time"] + r["denoise_time"])
        assert r["render_time"] == r["phases"]["total"]
        assert (out / r["image"]).is_file() and (out / r["noisy_image"]).is_file()
    for r in plain:
        assert r["denoise"] is None and r["denoise_time"] is None and r["time"] == r["phases"]["total"]
    # same renders (same seed), so the denoiser alone takes the error down
    for p, d in zip(plain, denoised):
        assert d["metrics"]["relmse"] < p["metrics"]["relmse"]
        assert d["metrics"]["flip"] < p["metrics"]["flip"]


# ---- each cache's own error -------------------------------------------------------------------

def test_bench_gather_reference_measures_each_cache_against_its_own_gi_solution(tmp_path, compiled, capsys):
    write(tmp_path / "tiny.json", dict(TINY_SCENE, camera=dict(TINY_SCENE["camera"], resolution=[16, 12])))
    spec = write(tmp_path / "spec.json", {
        "reference": {"spp": 64}, "cache": "cache", "threads": 2, "scenes": ["tiny.json"],
        "gather_reference": {"rays": 128},
        "methods": [{"integrator": "radiance_cache",
                     "params": {"photons": 2000, "rays_per_record": 16, "alpha_fraction": 0.03}, "spp": 1},
                    {"integrator": "irradiance_cache", "params": {"photons": 2000, "rays": 32}, "spp": 1},
                    {"name": "rc-direct-sky", "integrator": "radiance_cache",
                     "params": {"photons": 2000, "rays_per_record": 16, "environment": "direct"}, "spp": 1},
                    {"integrator": "path", "spp": 2}]})
    out = tmp_path / "out"
    assert bench_cli.main([spec, "-o", str(out)]) == 0
    assert "FLIP vs gather" in capsys.readouterr().out
    scene = json.loads((out / "results.json").read_text())["scenes"][0]
    rc, ic, rc_direct, path = scene["runs"]
    assert path["metrics_vs_gather"] is None and path["gather_reference"] is None
    refs = {g["key"]: g for g in scene["gather_references"]}
    # the two caches share photon settings and the sky in the gather: one reference; the third differs
    assert rc["gather_reference"] == ic["gather_reference"] != rc_direct["gather_reference"]
    assert len(refs) == 2
    shared, direct = refs[rc["gather_reference"]], refs[rc_direct["gather_reference"]]
    assert shared["runs"] == ["radiance_cache", "irradiance_cache"] and shared["rays"] == 128
    assert shared["params"]["photons"] == 2000 and shared["params"]["environment"] == "gather"
    assert direct["params"]["environment"] == "direct"
    assert shared["spp"] == 1 and shared["seed"] == 1
    for g in refs.values():
        assert (out / g["copy"]).is_file() and math.isfinite(g["metrics"]["flip"])
    for r in (rc, ic, rc_direct):
        assert set(r["metrics_vs_gather"]) >= {"relmse", "flip"}
        assert all(math.isfinite(r["metrics_vs_gather"][k]) for k in ("relmse", "flip"))
    # second run: the gather reference comes from the cache
    assert bench_cli.main([spec, "-o", str(out), "--no-report"]) == 0
    assert "gather reference from cache" in capsys.readouterr().err

"""nearfar.compare: metrics against hand-computed values, FLIP against NVIDIA's implementation
(flip-evaluator's API and its `flip` command line), and `python -m nearfar compare`."""

import importlib
import json
import math
import os
import pathlib
import re
import shutil
import subprocess
import sys

import numpy as np
import pytest





from nearfar import compare as compare
from nearfar.cli import compare as compare_cli
flip_evaluator = pytest.importorskip("flip_evaluator", reason="flip-evaluator is in requirements-dev.txt")

EPS = 1e-2


def write_pfm(path, img):
    img = np.asarray(img, dtype="<f4")
    h, w = img.shape[:2]
    with open(path, "wb") as f:
        f.write(f"PF\n{w} {h}\n-1.0\n".encode())
        f.write(np.ascontiguousarray(img[::-1]).tobytes())


# ---- relative MSE, RMSE -------------------------------------------------------------------------

def test_relative_mse_hand_computed_2x2():
    a = np.array([[1.0, 2.0], [3.0, 4.0]])
    r = np.array([[1.0, 1.0], [2.0, 2.0]])
    # (a-r)^2 = 0, 1, 1, 4; r^2 + eps = 1.01, 1.01, 4.01, 4.01
    expected = (0 / 1.01 + 1 / 1.01 + 1 / 4.01 + 4 / 4.01) / 4
    assert compare.relative_mse(a, r) == pytest.approx(expected, rel=1e-12)
    assert compare.RELMSE_EPS == EPS


def test_relative_mse_averages_over_channels_and_eps():
    r = np.full((2, 2, 3), 0.5)
    a = r.copy()
    a[0, 0, 1] = 1.5      # one channel of one pixel off by 1
    # 1 / (0.25 + eps) over 12 values
    assert compare.relative_mse(a, r) == pytest.approx(1 / 0.26 / 12, rel=1e-12)
    assert compare.relative_mse(a, r, eps=1.0) == pytest.approx(1 / 1.25 / 12, rel=1e-12)
    m = compare.relative_mse_map(a, r)
    assert m.shape == (2, 2)
    assert m[0, 0] == pytest.approx(1 / 0.26 / 3) and m[1, 1] == 0
    assert m.mean() == pytest.approx(compare.relative_mse(a, r))


def test_relative_mse_of_black_reference_uses_eps():
    a = np.array([[0.1, 0.0], [0.0, 0.0]])
    r = np.zeros((2, 2))
    assert compare.relative_mse(a, r) == pytest.approx(0.01 / 0.01 / 4)


def test_rmse_hand_computed_2x2():
    a = np.array([[1.0, 2.0], [3.0, 4.0]])
    r = np.array([[1.0, 1.0], [2.0, 2.0]])
    assert compare.rmse(a, r) == pytest.approx(math.sqrt((0 + 1 + 1 + 4) / 4), rel=1e-12)
    assert compare.rmse(r, r) == 0.0


# ---- SSIM ------------------------------------------------------------------------------------

def test_ssim_2x2_is_the_luminance_term():
    # A 2x2 image gets a 1x1 window: mean = pixel, no variance, so SSIM per pixel is
    # (2xy + C1) / (x^2 + y^2 + C1); linear luminance, L = reference range = 1, C1 = 1e-4.
    r = np.array([[0.0, 1.0], [0.5, 0.25]])
    a = np.array([[0.0, 1.0], [0.25, 0.5]])
    c1 = (0.01 * 1.0) ** 2
    t = (2 * 0.5 * 0.25 + c1) / (0.5 ** 2 + 0.25 ** 2 + c1)
    assert compare.ssim(a, r, tonemap=False) == pytest.approx((1 + 1 + t + t) / 4, rel=1e-12)
    assert compare.ssim_window_size(2, 2) == 1


def test_ssim_single_11x11_window_hand_computed():
    rng = np.random.default_rng(3)
    x = rng.random((11, 11))
    y = np.clip(x + 0.2 * rng.standard_normal((11, 11)), 0, 1)
    g = np.exp(-((np.arange(11) - 5.0) ** 2) / (2 * 1.5 ** 2))
    w = np.outer(g, g)
    w /= w.sum()
    mx, my = (w * x).sum(), (w * y).sum()
    vx, vy = (w * x * x).sum() - mx ** 2, (w * y * y).sum() - my ** 2
    cxy = (w * x * y).sum() - mx * my
    L = y.max() - y.min()           # tonemap=False: the reference's range
    c1, c2 = (0.01 * L) ** 2, (0.03 * L) ** 2
    expected = (2 * mx * my + c1) * (2 * cxy + c2) / ((mx ** 2 + my ** 2 + c1) * (vx + vy + c2))
    assert compare.ssim(x, y, tonemap=False) == pytest.approx(expected, rel=1e-10)
    assert compare.ssim_map(x, y, tonemap=False).shape == (1, 1)


def test_ssim_matches_brute_force_valid_windows_on_display_values():
    rng = np.random.default_rng(5)
    ref = rng.random((16, 13, 3)) * 1.5          # some values above 1: clipped by the display encoding
    img = ref * (1 + 0.3 * rng.standard_normal(ref.shape))
    lum = lambda a: compare.srgb_encode(a @ np.array([0.2126, 0.7152, 0.0722]))  # noqa: E731
    X, Y = lum(img), lum(ref)
    g = np.exp(-((np.arange(11) - 5.0) ** 2) / (2 * 1.5 ** 2))
    w = np.outer(g, g)
    w /= w.sum()
    c1, c2 = 0.01 ** 2, 0.03 ** 2
    vals = []
    for i in range(16 - 10):
        for j in range(13 - 10):
            x, y = X[i:i + 11, j:j + 11], Y[i:i + 11, j:j + 11]
            mx, my = (w * x).sum(), (w * y).sum()
            vx, vy = (w * x * x).sum() - mx ** 2, (w * y * y).sum() - my ** 2
            cxy = (w * x * y).sum() - mx * my
            vals.append((2 * mx * my + c1) * (2 * cxy + c2) / ((mx ** 2 + my ** 2 + c1) * (vx + vy + c2)))
    assert compare.ssim_map(img, ref).shape == (6, 3)
    assert compare.ssim(img, ref) == pytest.approx(np.mean(vals), rel=1e-10)
    assert compare.ssim(ref, ref) == pytest.approx(1.0)


# ---- FLIP --------------------------------------------------------------------------------------

def test_flip_wrapper_equals_flip_evaluator():
    rng = np.random.default_rng(7)
    ref = (rng.random((40, 48, 3)) * 2.0).astype(np.float32)
    img = np.clip(ref + 0.3 * rng.standard_normal(ref.shape), 0, None).astype(np.float32)
    ours = compare.flip(img, ref, "hdr")
    emap, mean, _ = flip_evaluator.evaluate(ref, img, "HDR", applyMagma=False)
    assert ours.mean == pytest.approx(float(mean), abs=1e-7)
    assert ours.map.shape == (40, 48)
    np.testing.assert_allclose(ours.map, np.asarray(emap)[:, :, 0], atol=1e-7)
    ldr_ref, ldr_img = np.clip(ref, 0, 1), np.clip(img, 0, 1)
    assert compare.flip(ldr_img, ldr_ref, "ldr").mean == pytest.approx(
        float(flip_evaluator.evaluate(ldr_ref, ldr_img, "LDR")[1]), abs=1e-7)


def test_flip_identical_is_zero_and_black_vs_white_is_near_one():
    white = np.ones((16, 16, 3))
    black = np.zeros((16, 16, 3))
    grey = np.full((16, 16, 3), 0.5)
    assert compare.flip(grey, grey, "ldr").mean == 0.0
    assert compare.flip(black, white, "ldr").mean > 0.9
    assert compare.flip(white, black, "ldr").mean > 0.9


def test_flip_black_reference_does_not_exit(tmp_path):
    # HDR-FLIP derives exposures from the reference's maximum luminance and calls exit() when it
    # is 0; our wrapper sidesteps that. Run in a child process so a regression cannot kill pytest.
    code = (
        "import sys, numpy as np\n"
        f"sys.path.insert(0, {str(pathlib.Path(compare.__file__).parent.parent)!r})\n"
        "from nearfar import compare as c\n"
        "z = np.zeros((8, 8, 3)); o = np.full((8, 8, 3), 0.5)\n"
        "print(c.flip(z, z).mean, c.flip(o, z).mean > 0)\n")
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stdout + p.stderr
    assert p.stdout.split() == ["0.0", "True"]


def _flip_cli():
    exe = shutil.which("flip") or str(pathlib.Path(sys.executable).parent / "flip")
    return exe if os.path.exists(exe) else None


def _cli_mean(exe, ref_path, test_path, cwd):
    p = subprocess.run([exe, "-r", str(ref_path), "-t", str(test_path), "-nerm", "-nexm"], cwd=cwd,
                       capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stdout + p.stderr
    return float(re.search(r"Mean:\s*([0-9.eE+-]+)", p.stdout).group(1))


def test_flip_matches_the_reference_command_line_ldr(tmp_path):
    exe = _flip_cli()
    if exe is None:
        pytest.skip("the flip command of flip-evaluator is not on the PATH")
    from nearfar import report
    rng = np.random.default_rng(11)
    yy, xx = np.mgrid[0:48, 0:64]
    ref8 = np.stack([(xx * 4) % 256, (yy * 5) % 256, ((xx + yy) * 2) % 256], axis=2).astype(np.uint8)
    test8 = np.clip(ref8.astype(int) + rng.integers(-40, 41, ref8.shape), 0, 255).astype(np.uint8)
    (tmp_path / "ref.png").write_bytes(report.encode_png(ref8))
    (tmp_path / "test.png").write_bytes(report.encode_png(test8))
    cli = _cli_mean(exe, "ref.png", "test.png", tmp_path)
    ours = compare.flip(test8 / 255.0, ref8 / 255.0, "ldr").mean
    assert ours == pytest.approx(cli, abs=2e-6)   # the CLI prints 6 decimals


def test_flip_matches_the_reference_command_line_hdr(tmp_path):
    exe = _flip_cli()
    if exe is None:
        pytest.skip("the flip command of flip-evaluator is not on the PATH")
    nearfar = pytest.importorskip("nearfar", reason="writing EXR needs the compiled module")
    if not hasattr(nearfar, "write_image"):
        pytest.skip("nearfar.write_image missing")
    rng = np.random.default_rng(13)
    yy, xx = np.mgrid[0:40, 0:56]
    ref = np.stack([xx / 20.0, yy / 15.0, np.full(xx.shape, 0.3)], axis=2).astype(np.float32)
    ref[5:9, 5:9] = 12.0     # a bright spot: really HDR
    test = np.clip(ref * (1 + 0.25 * rng.standard_normal(ref.shape)), 0, None).astype(np.float32)
    nearfar.write_image(str(tmp_path / "ref.exr"), ref)
    nearfar.write_image(str(tmp_path / "test.exr"), test)
    cli = _cli_mean(exe, "ref.exr", "test.exr", tmp_path)
    ours = compare.flip(compare.read_image(str(tmp_path / "test.exr")),
                        compare.read_image(str(tmp_path / "ref.exr")), "hdr").mean
    assert ours == pytest.approx(cli, abs=2e-6)


def test_flip_rejects_bad_settings_instead_of_exiting():
    a = np.zeros((4, 4, 3))
    with pytest.raises(compare.CompareError):
        compare.flip(a, a, "medium")
    with pytest.raises(compare.CompareError):
        compare.flip(a, a, "hdr", {"ppd": -1})
    with pytest.raises(compare.CompareError):
        compare.flip(a, a, "hdr", {"tonemapper": "filmic"})


# ---- evaluate, files, CLI ---------------------------------------------------------------------

def test_evaluate_counts_non_finite_pixels():
    r = np.full((12, 12, 3), 0.5)
    a = r.copy()
    a[0, 0, 0] = np.nan
    a[1, 1, :] = np.inf
    with pytest.warns(RuntimeWarning, match="2 pixel"):
        m = compare.evaluate(a, r, flip_mode=None)
    assert m.nonfinite == 2
    assert all(math.isfinite(v) for v in (m.relmse, m.rmse, m.ssim))


def test_shape_mismatch_is_an_error():
    with pytest.raises(compare.CompareError, match="3x2"):
        compare.relative_mse(np.zeros((2, 3, 3)), np.zeros((3, 2, 3)))


def test_evaluate_as_dict_and_error_direction():
    rng = np.random.default_rng(1)
    r = rng.random((20, 20, 3))
    m = compare.evaluate(r + 0.1, r, maps=True)
    d = m.as_dict()
    assert set(d) == {"relmse", "rmse", "ssim", "flip", "nonfinite"}
    assert d["rmse"] == pytest.approx(0.1)
    assert m.flip_map.shape == (20, 20) and m.relmse_map.shape == (20, 20)
    assert compare.as_error("ssim", 0.75) == 0.25 and compare.as_error("relmse", 0.2) == 0.2


def test_pfm_round_trip_orientation(tmp_path):
    img = np.zeros((2, 3, 3), np.float32)
    img[0, 0] = [1, 2, 3]     # top-left
    write_pfm(tmp_path / "a.pfm", img)
    np.testing.assert_array_equal(compare.read_image(str(tmp_path / "a.pfm")), img)
    np.testing.assert_array_equal(compare._read_pfm(str(tmp_path / "a.pfm")), img)


def test_compare_command_table_and_json(tmp_path, capsys):
    rng = np.random.default_rng(2)
    ref = (rng.random((24, 32, 3)) + 0.1).astype(np.float32)
    a = (ref * (1 + 0.2 * rng.standard_normal(ref.shape))).astype(np.float32)
    b = (ref * (1 + 0.05 * rng.standard_normal(ref.shape))).astype(np.float32)
    for name, img in (("ref", ref), ("a", a), ("b", b)):
        write_pfm(tmp_path / f"{name}.pfm", img)
    paths = [str(tmp_path / "a.pfm"), str(tmp_path / "b.pfm")]
    assert compare_cli.main(["--reference", str(tmp_path / "ref.pfm"), *paths]) == 0
    out = capsys.readouterr().out
    assert "relMSE" in out and "HDR-FLIP" in out and "a.pfm" in out and "b.pfm" in out
    assert compare_cli.main(["--reference", str(tmp_path / "ref.pfm"), *paths, "--json",
                         "--label", "A", "--label", "B"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert [i["label"] for i in doc["images"]] == ["A", "B"]
    expected = compare.evaluate(compare.read_image(paths[0]), compare.read_image(str(tmp_path / "ref.pfm")))
    got = doc["images"][0]
    for k in ("relmse", "rmse", "ssim", "flip"):
        assert got[k] == pytest.approx(getattr(expected, k), rel=1e-9)
    assert doc["images"][0]["relmse"] > doc["images"][1]["relmse"]


def test_compare_command_errors(tmp_path, capsys):
    write_pfm(tmp_path / "r.pfm", np.zeros((4, 4, 3)))
    write_pfm(tmp_path / "s.pfm", np.zeros((4, 5, 3)))
    assert compare_cli.main(["--reference", str(tmp_path / "r.pfm"), str(tmp_path / "s.pfm")]) == 1
    assert "5x4" in capsys.readouterr().err
    assert compare_cli.main(["--reference", str(tmp_path / "r.pfm"), str(tmp_path / "missing.exr")]) == 1
    assert "no such file" in capsys.readouterr().err


def test_compare_command_writes_a_report(tmp_path, capsys):
    rng = np.random.default_rng(4)
    ref = (rng.random((12, 16, 3)) + 0.1).astype(np.float32)
    write_pfm(tmp_path / "r.pfm", ref)
    write_pfm(tmp_path / "a.pfm", ref * 1.1)
    out = tmp_path / "cmp.html"
    assert compare_cli.main(["-r", str(tmp_path / "r.pfm"), str(tmp_path / "a.pfm"), "--report", str(out)]) == 0
    text = out.read_text()
    assert text.startswith("<!DOCTYPE html>") and 'id="nearfar-data"' in text
    assert "http://" not in text.replace("http://www.w3.org", "") and "https://" not in text


def test_package_ships_the_tools():
    """The build tree's package must contain the tool files (python/CMakeLists.txt
    NEARFAR_PYTHON_FILES); skipped when the package is not importable at all."""
    try:
        nearfar = importlib.import_module("nearfar")
    except ImportError:
        pytest.skip("nearfar is not importable")
    pkg = pathlib.Path(nearfar.__file__).parent
    src = pathlib.Path(__file__).resolve().parents[2] / "python" / "nearfar"
    if pkg.resolve() == src.resolve():
        pytest.skip("nearfar is imported from the source tree, not a build")
    files = [f.relative_to(src).as_posix() for f in sorted(src.rglob("*.py"))]
    files += ["report_assets/report.js", "report_assets/report.css"]
    missing = [f for f in files if not (pkg / f).is_file()]
    assert not missing, (f"{pkg} lacks {missing}: add them to NEARFAR_PYTHON_FILES in python/CMakeLists.txt")

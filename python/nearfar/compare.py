"""Error metrics of rendered images against a reference, and reading the images to measure.

Every function takes ``(image, reference)`` in that order: linear RGB arrays of shape
(height, width, 3) (or (height, width) for one channel), any float dtype. The metrics:

relmse   relative MSE: ``mean((a - r)^2 / (r^2 + eps))`` over every pixel *and* channel, with
         ``eps = RELMSE_EPS = 1e-2``. The eps keeps black reference pixels from dominating; it is
         the usual choice in rendering papers for images whose bright regions are around 1.
rmse     ``sqrt(mean((a - r)^2))`` over every pixel and channel, in linear units.
ssim     SSIM (Wang, Bovik, Sheikh and Simoncelli 2004) of the *luminance*
         (Y = 0.2126 R + 0.7152 G + 0.0722 B) after display encoding: clipped to [0, 1] at
         exposure 0 and sRGB-encoded, so the dynamic range is L = 1 and the SSIM constants
         (K1 = 0.01, K2 = 0.03) mean what they do for 8-bit images. That is the image as shown
         with the report's default exposure. ``ssim(..., tonemap=False)`` uses linear luminance
         with L = the reference's luminance range instead. 11 x 11 Gaussian window, sigma 1.5,
         population (not sample) statistics, mean over the 'valid' part of the image (no padding),
         as in the authors' reference code; images smaller than 11 pixels use the largest odd
         window that fits (1 x 1 for a 2 x 2 image, which leaves only the luminance term).
flip     mean FLIP (Andersson et al. 2020; HDR-FLIP, Andersson et al. 2021) through NVIDIA's own
         implementation, the ``flip-evaluator`` package. HDR-FLIP for linear (EXR/PFM) data, with
         its automatic exposure range and ACES tone mapper at 67 pixels per degree; LDR-FLIP takes
         display-encoded values in [0, 1]. Negative values are clamped to 0 for FLIP only.

Non-finite pixels (NaN, inf) are counted (``nonfinite``) and replaced by 0 before measuring, so
one NaN does not hide every other number; a warning says so.
"""

from __future__ import annotations

import math
import os
import warnings
from dataclasses import dataclass, field
from typing import Any, Dict, Optional, Sequence, Tuple

import numpy as np

RELMSE_EPS = 1e-2
SSIM_WINDOW = 11
SSIM_SIGMA = 1.5
SSIM_K1 = 0.01
SSIM_K2 = 0.03
LUMINANCE_WEIGHTS = (0.2126, 0.7152, 0.0722)

METRICS = ("relmse", "rmse", "ssim", "flip")
METRIC_LABELS = {"relmse": "relMSE", "rmse": "RMSE", "ssim": "SSIM", "flip": "FLIP"}
# For plots and equal-error search every metric is turned into an error (lower is better).
HIGHER_IS_BETTER = {"ssim"}

HDR_EXTENSIONS = (".exr", ".pfm", ".hdr")
LDR_EXTENSIONS = (".png", ".jpg", ".jpeg", ".bmp", ".tga")


class CompareError(ValueError):
    """Bad input to a metric or to ``nearfar compare`` (shapes, files, options)."""


# --------------------------------------------------------------------------------------------
# Helpers


def as_image(array: Any, name: str = "image") -> np.ndarray:
    """float64 (H, W, C) with C in {1, 3}; (H, W) becomes (H, W, 1), RGBA drops alpha."""
    a = np.asarray(array, dtype=np.float64)
    if a.ndim == 2:
        a = a[:, :, None]
    if a.ndim != 3 or a.shape[2] not in (1, 3, 4) or a.shape[0] == 0 or a.shape[1] == 0:
        raise CompareError(f"{name}: expected an array of shape (height, width[, 1|3|4]), got {a.shape}")
    if a.shape[2] == 4:
        a = a[:, :, :3]
    return a


def _pair(image: Any, reference: Any) -> Tuple[np.ndarray, np.ndarray]:
    a = as_image(image, "image")
    r = as_image(reference, "reference")
    if a.shape[:2] != r.shape[:2]:
        raise CompareError(
            f"image is {a.shape[1]}x{a.shape[0]} but the reference is {r.shape[1]}x{r.shape[0]} (width x height)")
    if a.shape[2] != r.shape[2]:
        if a.shape[2] == 1:
            a = np.repeat(a, r.shape[2], axis=2)
        elif r.shape[2] == 1:
            r = np.repeat(r, a.shape[2], axis=2)
    return a, r


def finite(a: np.ndarray) -> Tuple[np.ndarray, int]:
    """(copy with NaN/inf replaced by 0, number of pixels that had a non-finite channel)."""
    bad = ~np.isfinite(a)
    if not bad.any():
        return a, 0
    count = int(bad.reshape(bad.shape[0], bad.shape[1], -1).any(axis=2).sum())
    return np.where(bad, 0.0, a), count


def luminance(image: Any) -> np.ndarray:
    """Rec. 709 / sRGB luminance of linear RGB, (H, W); one-channel input is returned as is."""
    a = as_image(image)
    if a.shape[2] == 1:
        return a[:, :, 0]
    w = np.asarray(LUMINANCE_WEIGHTS)
    return a @ w


def srgb_encode(linear: Any) -> np.ndarray:
    """The sRGB transfer function of values clipped to [0, 1]."""
    x = np.clip(np.asarray(linear, dtype=np.float64), 0.0, 1.0)
    return np.where(x <= 0.0031308, 12.92 * x, 1.055 * np.power(x, 1.0 / 2.4) - 0.055)


def display_encode(linear: Any, exposure: float = 0.0) -> np.ndarray:
    """What a display shows: scaled by 2^exposure, clipped to [0, 1], sRGB-encoded."""
    return srgb_encode(np.asarray(linear, dtype=np.float64) * (2.0 ** exposure))


# --------------------------------------------------------------------------------------------
# Metrics


def relative_mse_map(image: Any, reference: Any, eps: float = RELMSE_EPS) -> np.ndarray:
    """Per-pixel relative squared error, the mean over channels of (a - r)^2 / (r^2 + eps); its
    mean is ``relative_mse``."""
    a, r = _pair(image, reference)
    a, _ = finite(a)
    r, _ = finite(r)
    return np.mean((a - r) ** 2 / (r * r + eps), axis=2)


def relative_mse(image: Any, reference: Any, eps: float = RELMSE_EPS) -> float:
    """mean((a - r)^2 / (r^2 + eps)) over every pixel and channel; eps = 1e-2 by default."""
    if eps <= 0:
        raise CompareError(f"relative MSE: eps must be positive, got {eps}")
    return float(np.mean(relative_mse_map(image, reference, eps)))


def mse(image: Any, reference: Any) -> float:
    a, r = _pair(image, reference)
    a, _ = finite(a)
    r, _ = finite(r)
    return float(np.mean((a - r) ** 2))


def rmse(image: Any, reference: Any) -> float:
    """sqrt(mean((a - r)^2)) over every pixel and channel."""
    return math.sqrt(mse(image, reference))


def gaussian_window(size: int = SSIM_WINDOW, sigma: float = SSIM_SIGMA) -> np.ndarray:
    """Normalised 1-D Gaussian of odd ``size``; the 2-D SSIM window is its outer product."""
    if size < 1 or size % 2 == 0:
        raise CompareError(f"SSIM window size must be odd and positive, got {size}")
    x = np.arange(size, dtype=np.float64) - (size - 1) / 2.0
    w = np.exp(-(x * x) / (2.0 * sigma * sigma))
    return w / w.sum()


def _filter_valid(x: np.ndarray, w: np.ndarray) -> np.ndarray:
    """Separable 'valid' correlation of a 2-D array with the window w (x) w."""
    n = len(w)
    if n == 1:
        return x * (w[0] * w[0])
    rows = np.lib.stride_tricks.sliding_window_view(x, n, axis=0) @ w      # (H-n+1, W)
    return np.lib.stride_tricks.sliding_window_view(rows, n, axis=1) @ w   # (H-n+1, W-n+1)


def ssim_window_size(height: int, width: int, size: int = SSIM_WINDOW) -> int:
    """The window actually used: ``size``, or the largest odd size fitting the image."""
    n = min(size, height, width)
    return n if n % 2 == 1 else n - 1


def ssim_map(image: Any, reference: Any, tonemap: bool = True, window: int = SSIM_WINDOW,
             sigma: float = SSIM_SIGMA) -> np.ndarray:
    """The local SSIM map (the 'valid' part, (H - n + 1, W - n + 1)); see ``ssim``."""
    a, r = _pair(image, reference)
    a, _ = finite(a)
    r, _ = finite(r)
    ya, yr = luminance(a), luminance(r)
    if tonemap:
        ya, yr = srgb_encode(ya), srgb_encode(yr)
        dynamic_range = 1.0
    else:
        dynamic_range = float(yr.max() - yr.min()) or 1.0
    c1 = (SSIM_K1 * dynamic_range) ** 2
    c2 = (SSIM_K2 * dynamic_range) ** 2
    w = gaussian_window(ssim_window_size(*ya.shape, size=window), sigma)
    mu_a = _filter_valid(ya, w)
    mu_r = _filter_valid(yr, w)
    var_a = np.maximum(_filter_valid(ya * ya, w) - mu_a * mu_a, 0.0)
    var_r = np.maximum(_filter_valid(yr * yr, w) - mu_r * mu_r, 0.0)
    cov = _filter_valid(ya * yr, w) - mu_a * mu_r
    return ((2 * mu_a * mu_r + c1) * (2 * cov + c2)) / ((mu_a ** 2 + mu_r ** 2 + c1) * (var_a + var_r + c2))


def ssim(image: Any, reference: Any, tonemap: bool = True) -> float:
    """Mean SSIM of the luminance; 1 for identical images. With ``tonemap`` (the default) on
    display-encoded luminance (clip to [0, 1], sRGB), L = 1; otherwise on linear luminance."""
    return float(np.mean(ssim_map(image, reference, tonemap=tonemap)))


# FLIP ---------------------------------------------------------------------------------------

# flip-evaluator runs on OpenMP, whose idle worker threads busy-wait by default and then starve
# the NumPy work between FLIP calls (and renders) of CPU: many times slower on a small machine.
# libgomp reads this when it is loaded, so it is set here, before flip_evaluator is imported;
# an explicit OMP_WAIT_POLICY in the environment wins.
os.environ.setdefault("OMP_WAIT_POLICY", "PASSIVE")


def _flip_module():
    # Missing: MissingExtra (an ImportError) naming pip install 'nearfar[tools]'; the command
    # line prints it as one line and exits 2.
    from .extras import require
    return require("flip_evaluator", "tools", "FLIP (NVIDIA's flip-evaluator)")


@dataclass
class FlipResult:
    mean: float
    map: np.ndarray                     # (H, W) float32 in [0, 1]
    parameters: Dict[str, Any] = field(default_factory=dict)


def _flip_rgb(a: np.ndarray) -> np.ndarray:
    if a.shape[2] == 1:
        a = np.repeat(a, 3, axis=2)
    return np.ascontiguousarray(a, dtype=np.float32)


def flip(image: Any, reference: Any, mode: str = "hdr", parameters: Optional[Dict[str, Any]] = None) -> FlipResult:
    """FLIP error of ``image`` against ``reference`` by flip-evaluator (``evaluate(reference,
    test, "HDR"|"LDR")``). ``mode="hdr"``: linear values >= 0 (negatives clamped); ``"ldr"``:
    display-encoded values, clipped to [0, 1]. ``parameters`` go to flip-evaluator (e.g.
    {"ppd": 67}). Returns the mean and the (H, W) error map."""
    mode = mode.lower()
    if mode not in ("hdr", "ldr"):
        raise CompareError(f"FLIP mode must be 'hdr' or 'ldr', got {mode!r}")
    a, r = _pair(image, reference)
    a, _ = finite(a)
    r, _ = finite(r)
    params = dict(parameters or {})
    # flip-evaluator calls exit() on bad settings; check them here so that we raise instead.
    if "ppd" in params and "vc" in params:
        raise CompareError("FLIP parameters 'ppd' and 'vc' are mutually exclusive")
    if "ppd" in params and not params["ppd"] > 0:
        raise CompareError("FLIP parameter 'ppd' must be positive")
    if "tonemapper" in params and str(params["tonemapper"]).lower() not in ("aces", "hable", "reinhard"):
        raise CompareError("FLIP parameter 'tonemapper' must be ACES, Hable or Reinhard")
    if mode == "hdr":
        a, r = np.maximum(a, 0.0), np.maximum(r, 0.0)
        # HDR-FLIP derives its exposure range from the reference's largest and median luminance
        # and exits the process when the largest is (nearly) zero: use a single exposure then.
        ymax = float(luminance(r).max())
        if ymax < 1e-6 and "startExposure" not in params and "stopExposure" not in params:
            params.update(startExposure=0.0, stopExposure=0.0)
        s, t = params.get("startExposure"), params.get("stopExposure")
        if s is not None and t is not None and s > t:
            raise CompareError("FLIP parameter startExposure must not exceed stopExposure")
    else:
        a, r = np.clip(a, 0.0, 1.0), np.clip(r, 0.0, 1.0)
    fe = _flip_module()
    error_map, mean, used = fe.evaluate(_flip_rgb(r), _flip_rgb(a), mode.upper(), applyMagma=False,
                                        computeMeanError=True, parameters=params)
    error_map = np.asarray(error_map, dtype=np.float32)
    if error_map.ndim == 3:
        error_map = error_map[:, :, 0]
    return FlipResult(mean=float(mean), map=error_map, parameters=dict(used))


def mean_flip(image: Any, reference: Any, mode: str = "hdr") -> float:
    return flip(image, reference, mode).mean


# All metrics --------------------------------------------------------------------------------

@dataclass
class Metrics:
    relmse: float
    rmse: float
    ssim: float
    flip: Optional[float]
    nonfinite: int = 0
    relmse_map: Optional[np.ndarray] = None
    flip_map: Optional[np.ndarray] = None

    def as_dict(self) -> Dict[str, Any]:
        return {"relmse": self.relmse, "rmse": self.rmse, "ssim": self.ssim, "flip": self.flip,
                "nonfinite": self.nonfinite}


def evaluate(image: Any, reference: Any, eps: float = RELMSE_EPS, flip_mode: Optional[str] = "hdr",
             maps: bool = False, ssim_tonemap: bool = True, name: str = "image") -> Metrics:
    """Every metric at once. ``flip_mode`` None skips FLIP; ``maps`` keeps the per-pixel relative
    MSE and FLIP maps (for the report)."""
    a, r = _pair(image, reference)
    a, bad = finite(a)
    r, bad_ref = finite(r)
    if bad:
        warnings.warn(f"{name}: {bad} pixel(s) with NaN or inf, measured as 0", RuntimeWarning, stacklevel=2)
    if bad_ref:
        warnings.warn(f"reference: {bad_ref} pixel(s) with NaN or inf, measured as 0", RuntimeWarning, stacklevel=2)
    rel_map = relative_mse_map(a, r, eps)
    f = None
    if flip_mode is not None:
        if flip_mode == "ldr":
            f = flip(display_encode(a), display_encode(r), "ldr")
        else:
            f = flip(a, r, flip_mode)
    return Metrics(
        relmse=float(np.mean(rel_map)),
        rmse=rmse(a, r),
        ssim=ssim(a, r, tonemap=ssim_tonemap),
        flip=None if f is None else f.mean,
        nonfinite=bad,
        relmse_map=rel_map if maps else None,
        flip_map=None if (f is None or not maps) else f.map,
    )


def as_error(metric: str, value: Optional[float]) -> Optional[float]:
    """A metric as an error, lower is better: 1 - SSIM for SSIM, the value otherwise."""
    if value is None:
        return None
    return 1.0 - value if metric in HIGHER_IS_BETTER else value


# --------------------------------------------------------------------------------------------
# Image files


def _read_pfm(path: str) -> np.ndarray:
    with open(path, "rb") as f:
        kind = f.readline().strip()
        if kind not in (b"PF", b"Pf"):
            raise CompareError(f"{path}: not a PFM file")
        dims = f.readline().split()
        while len(dims) < 2:
            dims += f.readline().split()
        width, height = int(dims[0]), int(dims[1])
        scale = float(f.readline().strip())
        dtype = "<f4" if scale < 0 else ">f4"
        channels = 3 if kind == b"PF" else 1
        data = np.frombuffer(f.read(width * height * channels * 4), dtype=dtype)
    if data.size != width * height * channels:
        raise CompareError(f"{path}: truncated PFM file")
    img = data.reshape(height, width, channels)[::-1].astype(np.float32)
    return np.repeat(img, 3, axis=2) if channels == 1 else img


def read_image(path: str) -> np.ndarray:
    """Linear RGB float32 (H, W, 3) from .exr, .pfm, .png, ... With the compiled module by
    ``nearfar.read_image``; without it .exr/.png by flip-evaluator's loader and .pfm here."""
    path = os.fspath(path)
    if not os.path.isfile(path):
        raise CompareError(f"{path}: no such file")
    try:
        import nearfar  # the compiled module may be missing while only the metrics are needed
        reader = getattr(nearfar, "read_image")
    except (ImportError, AttributeError):
        reader = None
    if reader is not None:
        try:
            return np.asarray(reader(path), dtype=np.float32)
        except RuntimeError as e:  # nearfar.Error
            raise CompareError(str(e)) from e
    ext = os.path.splitext(path)[1].lower()
    if ext == ".pfm":
        return _read_pfm(path)
    if ext in (".exr",) + LDR_EXTENSIONS:
        img = np.asarray(_flip_module().load(path), dtype=np.float32)[:, :, :3]
        if ext != ".exr":  # flip-evaluator returns LDR files as sRGB-encoded values in [0, 1]
            img = np.where(img <= 0.04045, img / 12.92, ((img + 0.055) / 1.055) ** 2.4).astype(np.float32)
        return img
    raise CompareError(f"{path}: cannot read '{ext}' images without the compiled nearfar module")


def is_ldr_file(path: str) -> bool:
    return os.path.splitext(os.fspath(path))[1].lower() in LDR_EXTENSIONS


# --------------------------------------------------------------------------------------------
# Tables


def format_value(metric: str, value: Optional[float]) -> str:
    if value is None:
        return "-"
    if not math.isfinite(value):
        return str(value)
    if metric == "ssim":
        return f"{value:.4f}"
    if metric == "flip":
        return f"{value:.4f}"
    return f"{value:.3e}"


def format_table(headers: Sequence[str], rows: Sequence[Sequence[str]], align: Optional[str] = None) -> str:
    """Plain-text table; ``align`` is one 'l' or 'r' per column (default: first left, rest right)."""
    align = align or ("l" + "r" * (len(headers) - 1))
    widths = [max(len(str(h)), *(len(str(r[i])) for r in rows)) if rows else len(str(h))
              for i, h in enumerate(headers)]

    def line(cells):
        return "  ".join(str(c).ljust(w) if a == "l" else str(c).rjust(w)
                         for c, w, a in zip(cells, widths, align)).rstrip()

    out = [line(headers), line(["-" * w for w in widths])]
    out += [line(r) for r in rows]
    return "\n".join(out)


# --------------------------------------------------------------------------------------------
# Files


def compare_files(reference: str, images: Sequence[str], flip_mode: str = "auto", eps: float = RELMSE_EPS,
                  ssim_tonemap: bool = True, maps: bool = False):
    """Reads and measures; returns (reference array, [(path, array, Metrics)])."""
    if flip_mode == "auto":
        flip_mode = "ldr" if all(is_ldr_file(p) for p in [reference, *images]) else "hdr"
    ref = read_image(reference)
    out = []
    for path in images:
        img = read_image(path)
        if img.shape != ref.shape:
            raise CompareError(f"{path} is {img.shape[1]}x{img.shape[0]} but the reference {reference} is "
                               f"{ref.shape[1]}x{ref.shape[0]}")
        m = evaluate(img, ref, eps=eps, flip_mode=None if flip_mode == "none" else flip_mode,
                     maps=maps, ssim_tonemap=ssim_tonemap, name=path)
        out.append((path, img, m))
    return ref, out, flip_mode

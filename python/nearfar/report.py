"""Self-contained HTML reports: images side by side, error maps, error-vs-time plots, tables.

The page opens from disk and needs no network (a Content-Security-Policy forbids any): the CSS
and JavaScript (``report_assets/``) are inlined and every image is embedded. Rendered images are
embedded as *linear* RGB half floats (zlib-deflated, base64) and tone-mapped in the browser
(2^exposure, clip, sRGB), so the exposure control shows the real HDR values; error maps, colour
bars and record views are 8-bit PNG data URIs.

    from nearfar import report
    ref = report.ReportImage("reference", "reference", reference_array)
    imgs = [report.ReportImage("a", "path 16 spp", a), report.ReportImage("b", "path 64 spp", b)]
    report.write_report("report.html", [report.ReportScene("cbox", ref, imgs)])

Missing metrics and error maps are computed (``nearfar.compare``). Scenes from ``nearfar bench``
also carry their runs (time, metrics) for the log-log error-vs-time plots and the equal-error /
equal-time tables.

Error images: the FLIP map uses FLIP's magma colour map on [0, 1]; the relative-error heatmap is
the per-pixel relative MSE (mean over channels of (a - r)^2 / (r^2 + eps)) on a log scale, viridis,
with one range per scene so that methods can be compared by colour.
"""

from __future__ import annotations

import base64
import datetime
import html
import json
import math
import os
import struct
import zlib
from dataclasses import dataclass, field
from typing import Any, Dict, List, Mapping, Optional, Sequence

import numpy as np

from . import compare

# 256-entry colour maps, 8-bit sRGB hex, from NVIDIA FLIP (FLIP.h: MapMagma, MapViridis; BSD-3-Clause),
# the same magma table flip-evaluator uses for its error maps (matplotlib's magma and viridis).
MAGMA_HEX = (
    "00000401000501010601010802010902020b02020d03030f03031204041405041606051806051a07061c08071e090720"
    "0a08220b09240c09260d0a290e0b2b100b2d110c2f120d31130d34140e36150e38160f3b180f3d19103f1a10421c1044"
    "1d11471e114920114b21114e22115024125325125527125829115a2a115c2c115f2d11612f1163311165331067341069"
    "36106b38106c390f6e3b0f703d0f713f0f72400f74420f75440f764510774710784910784a10794c117a4e117b4f127b"
    "51127c52137c54137d56147d57157e59157e5a167e5c167f5d177f5f187f601880621980641a80651a80671b80681c81"
    "6a1c816b1d816d1d816e1e81701f81721f817320817521817621817822817922827b23827c23827e2482802582812581"
    "8326818426818627818827818928818b29818c29818e2a81902a81912b81932b80942c80962c80982d80992d809b2e7f"
    "9c2e7f9e2f7fa02f7fa1307ea3307ea5317ea6317da8327daa337dab337cad347cae347bb0357bb2357bb3367ab5367a"
    "b73779b83779ba3878bc3978bd3977bf3a77c03a76c23b75c43c75c53c74c73d73c83e73ca3e72cc3f71cd4071cf4070"
    "d0416fd2426fd3436ed5446dd6456cd8456cd9466bdb476adc4869de4968df4a68e04c67e24d66e34e65e44f64e55064"
    "e75263e85362e95462ea5661eb5760ec5860ed5a5fee5b5eef5d5ef05f5ef1605df2625df2645cf3655cf4675cf4695c"
    "f56b5cf66c5cf66e5cf7705cf7725cf8745cf8765cf9785df9795df97b5dfa7d5efa7f5efa815ffb835ffb8560fb8761"
    "fc8961fc8a62fc8c63fc8e64fc9065fd9266fd9467fd9668fd9869fd9a6afd9b6bfe9d6cfe9f6dfea16efea36ffea571"
    "fea772fea973feaa74feac76feae77feb078feb27afeb47bfeb67cfeb77efeb97ffebb81febd82febf84fec185fec287"
    "fec488fec68afec88cfeca8dfecc8ffecd90fecf92fed194fed395fed597fed799fed89afdda9cfddc9efddea0fde0a1"
    "fde2a3fde3a5fde5a7fde7a9fde9aafdebacfcecaefceeb0fcf0b2fcf2b4fcf4b6fcf6b8fcf7b9fcf9bbfcfbbdfcfdbf"
)
VIRIDIS_HEX = (
    "44015444025645045745055946075a46085c460a5d460b5e470d60470e61471063471164471365481467481668481769"
    "48186a481a6c481b6d481c6e481d6f481f70482071482173482374482475482576482677482878482979472a7a472c7a"
    "472d7b472e7c472f7d46307e46327e46337f463480453581453781453882443983443a83443b84433d84433e85423f85"
    "4240864241864142874144874045884046883f47883f48893e49893e4a893e4c8a3d4d8a3d4e8a3c4f8a3c508b3b518b"
    "3b528b3a538b3a548c39558c39568c38588c38598c375a8c375b8d365c8d365d8d355e8d355f8d34608d34618d33628d"
    "33638d32648e32658e31668e31678e31688e30698e306a8e2f6b8e2f6c8e2e6d8e2e6e8e2e6f8e2d708e2d718e2c718e"
    "2c728e2c738e2b748e2b758e2a768e2a778e2a788e29798e297a8e297b8e287c8e287d8e277e8e277f8e27808e26818e"
    "26828e26828e25838e25848e25858e24868e24878e23888e23898e238a8d228b8d228c8d228d8d218e8d218f8d21908d"
    "21918c20928c20928c20938c1f948c1f958b1f968b1f978b1f988b1f998a1f9a8a1e9b8a1e9c891e9d891f9e891f9f88"
    "1fa0881fa1881fa1871fa28720a38620a48621a58521a68522a78522a88423a98324aa8325ab8225ac8226ad8127ad81"
    "28ae8029af7f2ab07f2cb17e2db27d2eb37c2fb47c31b57b32b67a34b67935b77937b87838b9773aba763bbb753dbc74"
    "3fbc7340bd7242be7144bf7046c06f48c16e4ac16d4cc26c4ec36b50c46a52c56954c56856c66758c7655ac8645cc863"
    "5ec96260ca6063cb5f65cb5e67cc5c69cd5b6ccd5a6ece5870cf5773d05675d05477d1537ad1517cd2507fd34e81d34d"
    "84d44b86d54989d5488bd6468ed64590d74393d74195d84098d83e9bd93c9dd93ba0da39a2da37a5db36a8db34aadc32"
    "addc30b0dd2fb2dd2db5de2bb8de29bade28bddf26c0df25c2df23c5e021c8e020cae11fcde11dd0e11cd2e21bd5e21a"
    "d8e219dae319dde318dfe318e2e418e5e419e7e419eae51aece51befe51cf1e51df4e61ef6e620f8e621fbe723fde725"
)

WARNING_STYLE = "border-left: 4px solid #d97706; background: #fef3c7; color: #78350f; padding: 6px 10px;"
ASSETS_DIR = os.path.join(os.path.dirname(os.path.abspath(__file__)), "report_assets")


def _lut(hex_table: str) -> np.ndarray:
    return np.frombuffer(bytes.fromhex(hex_table), dtype=np.uint8).reshape(256, 3)


COLORMAPS = {"magma": _lut(MAGMA_HEX), "viridis": _lut(VIRIDIS_HEX)}


# --------------------------------------------------------------------------------------------
# Data model


@dataclass
class ReportImage:
    """One image of a scene. ``image`` is linear RGB (H, W, 3). The maps and ``metrics`` (a dict
    with relmse, rmse, ssim, flip) are computed against the scene's reference when missing.
    ``records`` is an optional (H, W) or (H, W, 3) AOV of cache-record positions."""
    key: str
    label: str
    image: Any
    method: Optional[str] = None
    metrics: Optional[Dict[str, Any]] = None
    time: Optional[float] = None
    relmse_map: Optional[Any] = None
    flip_map: Optional[Any] = None
    records: Optional[Any] = None
    info: Dict[str, Any] = field(default_factory=dict)


@dataclass
class ReportScene:
    """A reference, the images to compare with it, and (from ``nearfar bench``) the runs: dicts
    with method, label, knob, value, time, phases, metrics; ``summary`` holds the equal-error and
    equal-time tables (see ``nearfar.bench.summarize``)."""
    name: str
    reference: ReportImage
    images: List[ReportImage]
    runs: List[Dict[str, Any]] = field(default_factory=list)
    summary: Optional[Dict[str, Any]] = None
    notes: List[str] = field(default_factory=list)
    info: Dict[str, Any] = field(default_factory=dict)
    warnings: List[str] = field(default_factory=list)  # shown prominently under the scene's title


# --------------------------------------------------------------------------------------------
# Encoding


def encode_png(pixels: Any) -> bytes:
    """A PNG file of 8-bit pixels, (H, W) grey, (H, W, 3) RGB or (H, W, 4) RGBA."""
    a = np.asarray(pixels)
    if a.dtype != np.uint8:
        raise ValueError(f"encode_png: expected uint8 pixels, got {a.dtype}")
    if a.ndim == 2:
        a = a[:, :, None]
    h, w, c = a.shape
    color_type = {1: 0, 3: 2, 4: 6}[c]
    raw = np.concatenate([np.zeros((h, 1), np.uint8), a.reshape(h, w * c)], axis=1).tobytes()

    def chunk(kind: bytes, data: bytes) -> bytes:
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)

    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, color_type, 0, 0, 0))
            + chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b""))


def png_data_uri(pixels: Any) -> str:
    return "data:image/png;base64," + base64.b64encode(encode_png(pixels)).decode("ascii")


def to_srgb8(linear: Any, exposure: float = 0.0) -> np.ndarray:
    return np.round(compare.display_encode(linear, exposure) * 255.0).astype(np.uint8)


def encode_hdr(image: Any) -> Dict[str, Any]:
    """Linear RGB as little-endian half floats, deflated (zlib) and base64: what report.js decodes."""
    a = compare.as_image(image)
    if a.shape[2] == 1:
        a = np.repeat(a, 3, axis=2)
    h, w = a.shape[:2]
    half = np.clip(np.nan_to_num(a, nan=0.0, posinf=65504.0, neginf=-65504.0), -65504.0, 65504.0)
    data = zlib.compress(np.ascontiguousarray(half, dtype="<f2").tobytes(), 6)
    return {"w": w, "h": h, "enc": "f16-deflate", "data": base64.b64encode(data).decode("ascii")}


def colormap(values: Any, name: str = "magma") -> np.ndarray:
    """Values in [0, 1] to 8-bit RGB by a 256-entry map, index round(255 v) as FLIP does."""
    lut = COLORMAPS[name]
    v = np.nan_to_num(np.asarray(values, dtype=np.float64), nan=0.0)
    idx = np.clip(np.floor(v * 255.0 + 0.5), 0, 255).astype(np.int64)
    return lut[idx]


def heatmap_range(maps: Sequence[Any]) -> tuple:
    """A common log range (whole decades) for relative-error heatmaps: the 1st to 99.5th
    percentile of the positive values of all maps, at most 6 decades."""
    values = [np.asarray(m, dtype=np.float64).ravel() for m in maps if m is not None]
    values = [v[np.isfinite(v) & (v > 0)] for v in values]
    values = [v for v in values if v.size]
    if not values:
        return (1e-4, 1.0)
    allv = np.concatenate(values)
    lo = 10.0 ** math.floor(math.log10(float(np.percentile(allv, 1.0))))
    hi = 10.0 ** math.ceil(math.log10(float(np.percentile(allv, 99.5))))
    if hi <= lo:
        hi = lo * 10.0
    lo = max(lo, hi * 1e-6)
    return (lo, hi)


def relmse_heatmap(rel_map: Any, lo: float, hi: float) -> np.ndarray:
    v = np.asarray(rel_map, dtype=np.float64)
    t = (np.log10(np.maximum(v, lo)) - math.log10(lo)) / (math.log10(hi) - math.log10(lo))
    return colormap(np.clip(t, 0.0, 1.0), "viridis")


def records_overlay(image: Any, records: Any) -> np.ndarray:
    """The image's display luminance, dimmed, with the records (any value > 0) in orange-red,
    stronger where the AOV is larger."""
    y = compare.srgb_encode(compare.luminance(image))
    base = 0.1 + 0.45 * y
    r = np.asarray(records, dtype=np.float64)
    if r.ndim == 3:
        r = r.max(axis=2)
    r = np.nan_to_num(r, nan=0.0)
    top = float(np.percentile(r[r > 0], 99)) if (r > 0).any() else 1.0
    alpha = np.where(r > 0, 0.55 + 0.45 * np.clip(r / (top or 1.0), 0.0, 1.0), 0.0)
    color = np.array([1.0, 0.35, 0.1])
    out = base[:, :, None] * (1.0 - alpha[:, :, None]) + color * alpha[:, :, None]
    return np.round(np.clip(out, 0, 1) * 255).astype(np.uint8)


def colorbar_html(name: str, lo: float, hi: float, log: bool, label: str) -> str:
    bar = colormap(np.linspace(0.0, 1.0, 256)[None, :].repeat(2, axis=0), name)
    if log:
        decades = list(range(int(round(math.log10(lo))), int(round(math.log10(hi))) + 1))
        step = max(1, math.ceil(len(decades) / 7))
        ticks = [(10.0 ** d, (d - math.log10(lo)) / (math.log10(hi) - math.log10(lo))) for d in decades[::step]]
        text = lambda v: f"1e{int(round(math.log10(v)))}"  # noqa: E731
    else:
        ticks = [(lo + (hi - lo) * f, f) for f in (0.0, 0.25, 0.5, 0.75, 1.0)]
        text = lambda v: f"{v:g}"  # noqa: E731
    spans = "".join(f'<span style="left:{100 * f:.2f}%">{html.escape(text(v))}</span>' for v, f in ticks)
    return (f'<div class="colorbar" data-colormap="{name}"><img class="cbar" alt="{html.escape(label)} colour bar" '
            f'src="{png_data_uri(bar)}"><div class="ticks">{spans}</div>{html.escape(label)}</div>')


# --------------------------------------------------------------------------------------------
# Filling in


def complete(scene: ReportScene, flip_mode: Optional[str] = "hdr") -> ReportScene:
    """Computes what is missing: metrics and error maps of every image against the reference."""
    ref = compare.as_image(scene.reference.image)
    for im in scene.images:
        need_flip = flip_mode is not None and im.flip_map is None
        if im.metrics is None or im.relmse_map is None or need_flip:
            m = compare.evaluate(im.image, ref, flip_mode=flip_mode if (need_flip or im.metrics is None) else None,
                                 maps=True, name=im.label)
            if im.metrics is None:
                im.metrics = m.as_dict()
            if im.relmse_map is None:
                im.relmse_map = m.relmse_map
            if im.flip_map is None and m.flip_map is not None:
                im.flip_map = m.flip_map
    return scene


# --------------------------------------------------------------------------------------------
# HTML


def _e(x: Any) -> str:
    return html.escape(str(x), quote=True)


def _metric_line(metrics: Optional[Mapping[str, Any]], time: Optional[float]) -> str:
    parts = []
    for k in compare.METRICS:
        if metrics and metrics.get(k) is not None:
            parts.append(f"{compare.METRIC_LABELS[k]} {compare.format_value(k, metrics[k])}")
    if time is not None:
        parts.append(f"{time:.3g} s")
    return " · ".join(parts)


def _fmt_time(t: Optional[float]) -> str:
    return "-" if t is None else f"{t:.3g} s"


def _runs_table(scene: ReportScene) -> str:
    if not scene.runs:
        return ""
    phase_names: List[str] = []
    for r in scene.runs:
        for k in (r.get("phases") or {}):
            if k != "total" and not k.startswith("scene.") and k not in phase_names:
                phase_names.append(k)
    best = {}
    for k in compare.METRICS:
        vals = [compare.as_error(k, (r.get("metrics") or {}).get(k)) for r in scene.runs]
        vals = [v for v in vals if v is not None]
        if vals:
            best[k] = min(vals)
    head = ("<tr><th class=l>method</th><th class=l>setting</th><th>spp</th><th>time</th>"
            + "".join(f"<th>{_e(p)}</th>" for p in phase_names)
            + "".join(f"<th>{compare.METRIC_LABELS[k]}</th>" for k in compare.METRICS) + "</tr>")
    rows = []
    for r in scene.runs:
        m = r.get("metrics") or {}
        cells = [f"<td class=l>{_e(r.get('method', ''))}</td>",
                 f"<td class=l>{_e(r.get('setting', r.get('label', '')))}</td>",
                 f"<td>{_e(r.get('spp', '-'))}</td>", f"<td>{_fmt_time(r.get('time'))}</td>"]
        cells += [f"<td>{_fmt_time((r.get('phases') or {}).get(p))}</td>" for p in phase_names]
        for k in compare.METRICS:
            v = m.get(k)
            cls = ' class="best"' if v is not None and best.get(k) == compare.as_error(k, v) else ""
            cells.append(f"<td{cls}>{compare.format_value(k, v)}</td>")
        rows.append("<tr>" + "".join(cells) + "</tr>")
    return (f'<h3>Runs</h3><table class="data runs"><thead>{head}</thead><tbody>{"".join(rows)}</tbody></table>'
            '<p class="note">time: the render\'s total phase (prepare + image), without loading the scene; '
            'best value per column in green.</p>')


def _qualified(value: Optional[float], qualifier: str, fmt) -> str:
    if value is None:
        return "-"
    return (_e(qualifier) + " " if qualifier else "") + fmt(value)


def _summary_tables(scene: ReportScene) -> str:
    s = scene.summary
    if not s or not s.get("methods"):
        return ""
    metric = s.get("metric", "relmse")
    mlabel = compare.METRIC_LABELS.get(metric, metric) if metric != "ssim" else "1 - SSIM"
    base = s.get("baseline")
    head = ["<th class=l>method</th>"]
    for ee in s.get("equal_error", []):
        head.append(f"<th>time to {mlabel} {ee['target']:.3g}</th>"
                    f"<th>speed-up vs {_e(base)}</th>")
    for et in s.get("equal_time", []):
        head.append(f"<th>{mlabel} at {_fmt_time(et['target'])}</th><th>error ratio {_e(base)} / method</th>")
    rows = []
    for m in s["methods"]:
        cells = [f"<td class=l>{_e(m)}</td>"]
        for ee in s.get("equal_error", []):
            d = ee["methods"].get(m, {})
            sp = ee.get("speedup", {}).get(m)
            cells.append(f"<td>{_qualified(d.get('time'), d.get('qualifier', ''), _fmt_time)}</td>")
            cells.append(f"<td>{'-' if sp is None else f'{sp:.3g}×'}</td>")
        for et in s.get("equal_time", []):
            d = et["methods"].get(m, {})
            ratio = et.get("ratio", {}).get(m)
            cells.append(f"<td>{_qualified(d.get('error'), d.get('qualifier', ''), lambda v: compare.format_value('relmse', v))}</td>")
            cells.append(f"<td>{'-' if ratio is None else f'{ratio:.3g}×'}</td>")
        rows.append("<tr>" + "".join(cells) + "</tr>")
    out = [f'<h3>Equal error and equal time ({_e(mlabel)})</h3>',
           f'<table class="data summary"><thead><tr>{"".join(head)}</tr></thead><tbody>{"".join(rows)}</tbody></table>']
    pw = s.get("pairwise")
    if pw and pw.get("matrix"):
        ms = s["methods"]
        head = "<th class=l>speed-up of column over row</th>" + "".join(f"<th>{_e(m)}</th>" for m in ms)
        body = []
        for mj in ms:
            cells = [f"<td class=l>{_e(mj)}</td>"]
            for mi in ms:
                v = pw["matrix"].get(mi, {}).get(mj)
                cells.append(f"<td>{'-' if v is None else f'{v:.3g}×'}</td>")
            body.append("<tr>" + "".join(cells) + "</tr>")
        out.append(f'<table class="data pairwise"><thead><tr>{head}</tr></thead><tbody>{"".join(body)}</tbody></table>'
                   f'<p class="note">Speed-up of the column method over the row method at equal {_e(mlabel)} '
                   f'{pw["target"]:.3g} (time of row / time of column).</p>')
    out.append('<p class="note">Interpolated piecewise linearly in log(time)-log(error) along each method\'s sweep; '
               '"≤" means the first run is already at or below the target, "&gt;" that no run reaches it '
               '(the value shown is the longest run), "≥" / "≤" at equal time that the time is outside the '
               'sweep (the nearest run is shown).</p>')
    return "".join(out)


def _scene_html(si: int, scene: ReportScene, scene_data: Dict[str, Any]) -> str:
    w, h = scene_data["width"], scene_data["height"]
    all_images = [scene.reference] + list(scene.images)
    opts = "".join(f'<option value="{_e(im.key)}">{_e(im.label)}</option>' for im in all_images)
    b_key = scene.images[0].key if scene.images else scene.reference.key

    def selected(options: str, key: str) -> str:
        return options.replace(f'value="{_e(key)}"', f'value="{_e(key)}" selected', 1)

    notes = "".join(f'<p class="note">{_e(n)}</p>' for n in scene.notes)
    # Inline style: report.css knows no warning class, and the page must stand alone.
    notes += "".join(f'<p class="warning" role="alert" style="{WARNING_STYLE}"><b>Warning:</b> {_e(w)}</p>'
                     for w in scene.warnings)
    info = " · ".join(f"{_e(k)}: {_e(v)}" for k, v in scene.info.items())
    parts = [f'<section class="scene" id="scene-{si}" data-scene="{si}">',
             f'<h2>{_e(scene.name)}</h2><div class="meta">{w}×{h}{" · " + info if info else ""}</div>{notes}']
    # viewer
    parts.append(
        f'<div class="viewer-block" data-scene="{si}">'
        f'<div class="controls"><label>A <select class="sel-a">{selected(opts, scene.reference.key)}</select></label>'
        f'<label>B <select class="sel-b">{selected(opts, b_key)}</select></label>'
        '<button class="mode-slider active" title="A left of the split, B right of it">slider</button>'
        '<button class="mode-flip" title="one image at a time">flip</button>'
        '<button class="flip-now" title="show A or B (key F)">A⇄B</button>'
        '<label><input type="checkbox" class="auto-flip"> auto-flip</label>'
        '<label>zoom <select class="zoom"><option value="fit" selected>fit</option>'
        + "".join(f'<option value="{z}">{z}×</option>' for z in (1, 2, 4, 8, 16)) + '</select></label></div>'
        f'<div class="viewer-wrap"><div class="viewer"><canvas class="view" width="{w}" height="{h}"></canvas>'
        '<div class="split-line"></div><div class="marker"></div><span class="tag a"></span><span class="tag b"></span>'
        '</div></div>'
        '<input type="range" class="split" min="0" max="1000" value="500" aria-label="split position A | B">'
        '<div class="note">Drag on the image (or the slider) to move the split; click an image to place the '
        'zoom insets. Exposure applies to the linear HDR values.</div></div>')
    # insets
    parts.append('<h3>Zoom <span class="note inset-where"></span></h3><div class="insets">')
    for im in all_images:
        parts.append(f'<figure><canvas class="inset" data-scene="{si}" data-key="{_e(im.key)}" width="1" height="1">'
                     f'</canvas><figcaption>{_e(im.label)}</figcaption></figure>')
    parts.append("</div>")
    # side by side
    parts.append('<h3>Images</h3><div class="grid">')
    for im in all_images:
        parts.append(
            f'<figure><div class="thumb"><canvas class="full" data-scene="{si}" data-key="{_e(im.key)}" '
            f'width="{w}" height="{h}"></canvas><div class="marker"></div></div>'
            f'<figcaption><b>{_e(im.label)}</b> <button class="small to-a" data-key="{_e(im.key)}">A</button>'
            f'<button class="small to-b" data-key="{_e(im.key)}">B</button><br>{_e(_metric_line(im.metrics, im.time))}'
            '</figcaption></figure>')
    parts.append("</div>")
    # error images
    if scene.images:
        lo, hi = scene_data["relmse_range"]
        has_flip = any(im.flip_map is not None for im in scene.images)
        parts.append('<h3>Error images</h3><table class="errors"><thead><tr><th></th>')
        if has_flip:
            parts.append("<th>" + colorbar_html("magma", 0.0, 1.0, False, "FLIP") + "</th>")
        parts.append("<th>" + colorbar_html("viridis", lo, hi, True, "relative squared error (a-r)²/(r²+ε), log")
                     + "</th></tr></thead><tbody>")
        for im in scene.images:
            parts.append(f'<tr><td><b>{_e(im.label)}</b><br><span class="note">{_e(_metric_line(im.metrics, None))}</span></td>')
            if has_flip:
                if im.flip_map is not None:
                    parts.append(f'<td><img class="map flip" alt="FLIP map of {_e(im.label)}" '
                                 f'src="{png_data_uri(colormap(im.flip_map, "magma"))}"></td>')
                else:
                    parts.append("<td></td>")
            parts.append(f'<td><img class="map relmse" alt="relative error of {_e(im.label)}" '
                         f'src="{png_data_uri(relmse_heatmap(im.relmse_map, lo, hi))}"></td></tr>')
        parts.append("</tbody></table>")
    # record positions
    with_records = [im for im in scene.images if im.records is not None]
    if with_records:
        parts.append('<h3>Record positions</h3><div class="grid">')
        for im in with_records:
            parts.append(f'<figure><img class="records" alt="records of {_e(im.label)}" style="width:320px" '
                         f'src="{png_data_uri(records_overlay(im.image, im.records))}">'
                         f'<figcaption><b>{_e(im.label)}</b>: {_e(im.info.get("records_note", "record positions"))}'
                         '</figcaption></figure>')
        parts.append("</div>")
    # plots and tables
    if scene.runs:
        parts.append('<h3>Error vs time</h3><div class="plots"></div>')
    parts.append(_summary_tables(scene))
    parts.append(_runs_table(scene))
    parts.append("</section>")
    return "".join(parts)


def _read_asset(name: str) -> str:
    with open(os.path.join(ASSETS_DIR, name), encoding="utf-8") as f:
        return f.read()


def _json_runs(runs: Sequence[Mapping[str, Any]]) -> List[Dict[str, Any]]:
    keep = ("method", "label", "setting", "knob", "value", "spp", "time", "metrics")
    return [{k: r.get(k) for k in keep} for r in runs]


def build_html(scenes: Sequence[ReportScene], title: str = "nearfar report",
               meta: Optional[Mapping[str, Any]] = None, flip_mode: Optional[str] = "hdr") -> str:
    """The report as one HTML string (see ``write_report``)."""
    data: Dict[str, Any] = {"title": title, "metrics": list(compare.METRICS),
                            "metric_labels": dict(compare.METRIC_LABELS), "scenes": []}
    bodies = []
    for si, scene in enumerate(scenes):
        complete(scene, flip_mode)
        ref = compare.as_image(scene.reference.image)
        h, w = ref.shape[:2]
        keys = [scene.reference.key] + [im.key for im in scene.images]
        if len(set(keys)) != len(keys):
            raise ValueError(f"scene {scene.name!r}: image keys are not unique: {keys}")
        for im in scene.images:
            if compare.as_image(im.image).shape[:2] != (h, w):
                raise ValueError(f"scene {scene.name!r}: {im.label} is not {w}x{h} like the reference")
        sd = {
            "name": scene.name, "width": w, "height": h,
            "relmse_range": list(heatmap_range([im.relmse_map for im in scene.images])),
            "images": [{"key": im.key, "label": im.label, "method": im.method, "metrics": im.metrics,
                        "time": im.time, "hdr": encode_hdr(im.image)}
                       for im in [scene.reference] + list(scene.images)],
            "runs": _json_runs(scene.runs),
            "summary": scene.summary,
        }
        data["scenes"].append(sd)
        bodies.append(_scene_html(si, scene, sd))
    meta = dict(meta or {})
    meta.setdefault("created", datetime.datetime.now().astimezone().isoformat(timespec="seconds"))
    meta_html = " · ".join(f"{_e(k)}: {_e(v)}" for k, v in meta.items())
    nav = "".join(f'<a href="#scene-{i}">{_e(s.name)}</a>' for i, s in enumerate(scenes))
    blob = json.dumps(data, allow_nan=False, default=_json_default).replace("</", "<\\/")
    return (
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
        # Nothing may be fetched: inline code and style, data: images only.
        "<meta http-equiv=\"Content-Security-Policy\" content=\"default-src 'none'; img-src data: blob:; "
        "style-src 'unsafe-inline'; script-src 'unsafe-inline'\">"
        "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">"
        f"<title>{_e(title)}</title><style>{_read_asset('report.css')}</style></head><body>"
        f"<header class=\"top\"><h1>{_e(title)}</h1>"
        "<label>exposure <input type=\"range\" id=\"exposure\" min=\"-10\" max=\"10\" step=\"0.1\" value=\"0\"> "
        "<output id=\"exposure-value\">+0.0 EV</output></label><button id=\"exposure-reset\">0 EV</button>"
        "<label>inset <select id=\"inset-size\">"
        + "".join(f'<option value="{n}"{" selected" if n == 24 else ""}>{n} px</option>' for n in (8, 16, 24, 32, 48, 64))
        + "</select></label><label>inset zoom <select id=\"inset-zoom\">"
        + "".join(f'<option value="{n}"{" selected" if n == 8 else ""}>{n}×</option>' for n in (2, 4, 6, 8, 12, 16))
        + f"</select></label><nav>{nav}</nav></header>"
        f"<main><div class=\"meta\">{meta_html}</div>{''.join(bodies)}</main>"
        f"<script type=\"application/json\" id=\"nearfar-data\">{blob}</script>"
        f"<script>{_read_asset('report.js')}</script></body></html>\n")


def _json_default(value: Any) -> Any:
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, np.ndarray):
        return value.tolist()
    raise TypeError(f"cannot store {type(value).__name__} in the report")


def write_report(path: str, scenes: Sequence[ReportScene], title: str = "nearfar report",
                 meta: Optional[Mapping[str, Any]] = None, flip_mode: Optional[str] = "hdr") -> str:
    """Writes the self-contained HTML report; returns its path. Computes missing metrics and
    maps (``flip_mode`` None: no FLIP maps)."""
    text = build_html(scenes, title, meta, flip_mode)
    d = os.path.dirname(os.path.abspath(path))
    os.makedirs(d, exist_ok=True)
    tmp = path + ".tmp"
    with open(tmp, "w", encoding="utf-8") as f:
        f.write(text)
    os.replace(tmp, path)
    return path

"""``nearfar compare --reference REF IMAGE...``: error metrics (relMSE, RMSE, SSIM, FLIP) of
images against a reference, as a table, JSON, or a self-contained HTML report. The metrics
are defined in nearfar.compare."""

from __future__ import annotations

import argparse
import json
import os
import sys
import warnings
from typing import List, Optional

from . import tool_main
from .. import report
from ..compare import RELMSE_EPS, CompareError, compare_files, format_table, format_value

DESCRIPTION = "error metrics of rendered images against a reference (relMSE, RMSE, SSIM, FLIP)"


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("images", nargs="+", metavar="IMAGE", help="images to measure (.exr, .pfm, .png)")
    p.add_argument("-r", "--reference", required=True, metavar="REF", help="the reference image")
    p.add_argument("--json", action="store_true", help="print JSON instead of a table")
    p.add_argument("--flip", choices=("hdr", "ldr", "none", "auto"), default="auto",
                   help="FLIP variant: HDR-FLIP on linear values, LDR-FLIP on display-encoded ones, "
                        "or none; auto (default): LDR if every file is an 8-bit format, else HDR")
    p.add_argument("--eps", type=float, default=RELMSE_EPS,
                   help=f"relative MSE: (a-r)^2 / (r^2 + eps) (default {RELMSE_EPS:g})")
    p.add_argument("--ssim-linear", action="store_true",
                   help="SSIM on linear luminance (default: on display-encoded luminance, clipped at exposure 0)")
    p.add_argument("--report", metavar="HTML", help="also write a self-contained HTML report here")
    p.add_argument("--label", action="append", default=None, metavar="NAME",
                   help="display name per image for the table and report (repeat, in order)")


def run(args: argparse.Namespace) -> int:
    if args.label is not None and len(args.label) != len(args.images):
        raise CompareError(f"--label given {len(args.label)} time(s) for {len(args.images)} image(s)")
    labels = args.label or list(args.images)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        ref, results, flip_mode = compare_files(args.reference, args.images, args.flip, args.eps,
                                                not args.ssim_linear, maps=bool(args.report))
    for w in caught:
        print(f"warning: {w.message}", file=sys.stderr)
    h, w_ = ref.shape[:2]
    if args.json:
        doc = {
            "reference": args.reference,
            "resolution": [w_, h],
            "definitions": {
                "relmse": f"mean((a-r)^2/(r^2+eps)) over pixels and channels, eps={args.eps:g}",
                "rmse": "sqrt(mean((a-r)^2)) over pixels and channels, linear",
                "ssim": ("SSIM of linear luminance" if args.ssim_linear else
                         "SSIM of display-encoded luminance (clip [0,1] at exposure 0, sRGB), L=1") +
                        ", 11x11 Gaussian sigma 1.5",
                "flip": "none" if flip_mode == "none" else f"mean {flip_mode.upper()}-FLIP (flip-evaluator)",
            },
            "images": [dict(path=p, label=l, **m.as_dict()) for (p, _, m), l in zip(results, labels)],
        }
        print(json.dumps(doc, indent=2))
    else:
        flip_head = "FLIP" if flip_mode == "none" else f"{flip_mode.upper()}-FLIP"
        rows = [[l, format_value("relmse", m.relmse), format_value("rmse", m.rmse),
                 format_value("ssim", m.ssim), format_value("flip", m.flip)]
                for (_, _, m), l in zip(results, labels)]
        print(f"reference: {args.reference} ({w_}x{h}); relMSE eps={args.eps:g}")
        print(format_table(["image", "relMSE", "RMSE", "SSIM", flip_head], rows))
    if args.report:
        scene = report.ReportScene(
            name=os.path.basename(args.reference),
            reference=report.ReportImage(key="reference", label="reference", image=ref),
            images=[report.ReportImage(key=f"img{i}", label=l, image=img, metrics=m.as_dict(),
                                       relmse_map=m.relmse_map, flip_map=m.flip_map)
                    for i, ((p, img, m), l) in enumerate(zip(results, labels))],
        )
        report.write_report(args.report, [scene], title="nearfar compare: " + os.path.basename(args.reference),
                            meta={"reference": args.reference, "eps": args.eps, "flip": flip_mode},
                            flip_mode=None if flip_mode == "none" else flip_mode)
        print(f"wrote {args.report}", file=sys.stderr)
    return 0


def main(argv: Optional[List[str]] = None) -> int:
    try:
        return tool_main("nearfar compare", DESCRIPTION, add_arguments, run, argv)
    except CompareError as e:
        print(f"error: {e}", file=sys.stderr)
        return 1


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())

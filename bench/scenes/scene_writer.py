"""What the bench's scene writers (make_*.py beside this file) share: their command line (the
output folder, plus any options of their own), the repository root, and the third-party files in
../shared/scenes, which are referenced where they are rather than copied."""
import argparse
import pathlib

ROOT = pathlib.Path(__file__).resolve().parents[2]


def parse_command_line(doc: str, add_options=None):
    """(arguments, the output folder, made if missing) for a writer whose docstring is ``doc``;
    ``add_options(parser)`` adds the writer's own options."""
    ap = argparse.ArgumentParser(description=doc, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("out_dir", nargs="?", default=".")
    if add_options:
        add_options(ap)
    args = ap.parse_args()
    out = pathlib.Path(args.out_dir)
    out.mkdir(parents=True, exist_ok=True)
    return args, out


def shared_scene_file(relative: str) -> pathlib.Path:
    """../shared/scenes/<relative>, or exit saying where it was looked for."""
    path = ROOT.parent / "shared/scenes" / relative
    if not path.is_file():
        raise SystemExit(f"{path}: not found (the third-party scenes live in ../shared/scenes)")
    return path

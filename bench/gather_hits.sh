#!/usr/bin/env bash
# Issue 11's gather-hit measurements (docs/integrators.md, "Gather hits"):
#   1. error per second per setting on the default scene at 160x120: gather rays=64, 2 spp, with
#      direct=exact|photon and photon_continue 0|1|2, and secondary=path, against path REF_SPP;
#   2. the Breakfast Room's glows at 320x180: gather rays=256, 2 spp, photon_continue 0|1 and
#      secondary=path against path BF_REF_SPP; then the table (crop 280,320,680,370) at the
#      scene's 960x540 against path 1024 spp, with photon_precompute_fraction 1/8 (the old default)
#      and 1 (the default), photon_continue=0 and secondary=path.
# Time is CPU seconds of each render (/usr/bin/time: user + sys), because wall time on a shared
# machine measures the others' load; errors come from `nearfar compare` (relMSE, FLIP).
#
# Environment: BUILD (build), OUT (bench/results/gather_hits), REF_SPP (1024), BF_REF_SPP (2048),
#              SKIP_BREAKFAST=1 to run step 1 only. References are kept in OUT and reused.
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${BUILD:-$ROOT/build}"
OUT="${OUT:-$ROOT/bench/results/gather_hits}"
REF_SPP="${REF_SPP:-1024}"
BF_REF_SPP="${BF_REF_SPP:-2048}"
NEARFAR="$BUILD/apps/nearfar"
PY="${PYTHON:-$ROOT/.venv/bin/python}"
export PYTHONPATH="$BUILD/python${PYTHONPATH:+:$PYTHONPATH}"
mkdir -p "$OUT"

# scene_at IN OUT W H: IN with the camera resolution W x H (mesh paths made absolute).
scene_at() {
  "$PY" - "$1" "$2" "$3" "$4" <<'EOF'
import json, pathlib, sys
from nearfar import jsonc
src, dst, w, h = pathlib.Path(sys.argv[1]), pathlib.Path(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4])
d = jsonc.load(src)
d["camera"]["resolution"] = [w, h]
for s in d.get("shapes", []):
    if "file" in s:
        s["file"] = str((src.parent / s["file"]).resolve())
dst.write_text(json.dumps(d))
EOF
}

# render NAME SCENE ARGS...: OUT/NAME.pfm and its CPU seconds in OUT/times.txt.
render() {
  local name=$1 scene=$2
  shift 2
  /usr/bin/time -f "$name %U %S" -a -o "$OUT/times.txt" \
    "$NEARFAR" render "$scene" -o "$OUT/$name.pfm" --no-aovs -q "$@"
}

compare_all() {  # REF IMAGES...
  local ref=$1
  shift
  "$PY" -m nearfar compare --reference "$ref" "$@"
}

: >"$OUT/times.txt"
scene_at "$ROOT/data/default/scene.json" "$OUT/default160.json" 160 120
[[ -f "$OUT/default_ref.pfm" ]] || render default_ref "$OUT/default160.json" -i path --spp "$REF_SPP" --seed 100001
G=(-i gather --spp 2 --seed 1 --set rays=64)
render default_exact_c0 "$OUT/default160.json" "${G[@]}" --set photon_continue=0
render default_exact_c1 "$OUT/default160.json" "${G[@]}" --set photon_continue=1
render default_exact_c2 "$OUT/default160.json" "${G[@]}" --set photon_continue=2
render default_photon_c0 "$OUT/default160.json" "${G[@]}" --set direct=photon --set photon_continue=0
render default_photon_c1 "$OUT/default160.json" "${G[@]}" --set direct=photon --set photon_continue=1
render default_path_source "$OUT/default160.json" "${G[@]}" --set secondary=path
compare_all "$OUT/default_ref.pfm" "$OUT"/default_exact_c*.pfm "$OUT"/default_photon_c*.pfm "$OUT/default_path_source.pfm"

if [[ "${SKIP_BREAKFAST:-0}" != 1 ]]; then
  BF="$OUT/breakfast/breakfast.json"
  if [[ ! -f "$BF" ]]; then
    mkdir -p "$OUT/breakfast"
    "$NEARFAR" convert "$ROOT/../shared/scenes/breakfast-room/scene-v4.pbrt" "$BF"
  fi
  scene_at "$BF" "$OUT/breakfast/breakfast320.json" 320 180  # next to its meshes and textures
  [[ -f "$OUT/breakfast_ref.pfm" ]] ||
    render breakfast_ref "$OUT/breakfast/breakfast320.json" -i path --spp "$BF_REF_SPP" --seed 100001
  B=(-i gather --spp 2 --seed 1 --set rays=256)
  render breakfast_c0 "$OUT/breakfast/breakfast320.json" "${B[@]}" --set photon_continue=0
  render breakfast_c1 "$OUT/breakfast/breakfast320.json" "${B[@]}" --set photon_continue=1
  render breakfast_path_source "$OUT/breakfast/breakfast320.json" "${B[@]}" --set secondary=path
  compare_all "$OUT/breakfast_ref.pfm" "$OUT/breakfast_c0.pfm" "$OUT/breakfast_c1.pfm" "$OUT/breakfast_path_source.pfm"
  # The table at 960x540 (the converted scene's own resolution), where the pixels resolve the cups.
  T=(--crop 280,320,680,370)
  [[ -f "$OUT/table_ref1024.pfm" ]] || render table_ref1024 "$BF" -i path --spp 1024 --seed 100001 "${T[@]}"
  render table_c0 "$BF" "${B[@]}" "${T[@]}" --set photon_continue=0
  render table_sparse "$BF" "${B[@]}" "${T[@]}" --set photon_precompute_fraction=0.125
  render table_c1 "$BF" "${B[@]}" "${T[@]}" --set photon_continue=1
  render table_path_source "$BF" "${B[@]}" "${T[@]}" --set secondary=path
  compare_all "$OUT/table_ref1024.pfm" "$OUT/table_c0.pfm" "$OUT/table_sparse.pfm" "$OUT/table_c1.pfm" \
    "$OUT/table_path_source.pfm"
fi
echo "CPU seconds (user, sys) per render: $OUT/times.txt"

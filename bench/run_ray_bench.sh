#!/usr/bin/env bash
# Builds the benchmarks (into build-bench, if needed) and runs them:
#   1. nearfar_bench_load: load_mesh per format (and its steps: read, check, parse, validate) and
#      the Embree BVH build on a 1M-triangle grid (also keeps the grid as bench/results/mesh_1m.ply);
#   2. nearfar_bench_rays on the default scene (data/default/scene.json, else /tmp/t/cbox.json)
#      and on bench/results/mesh_1m.json, a scene made here around that grid.
# Results: bench/results/*.json (git-ignored) and the tables on stdout (also bench/results/*.txt).
# (nearfar_bench_irradiance_cache, much longer, is run by hand; see its --help.)
#
# Environment: SPP (default 32), WIDTH (384), THREADS (nproc), REPS (3), MAX_RAYS (30000000),
#              JOBS (ninja -j, default 2), BUILD_DIR (build-bench), SKIP_LOAD=1 to skip step 1
#              (the mesh is regenerated only when missing).
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${BUILD_DIR:-$ROOT/build-bench}"
RESULTS="$ROOT/bench/results"
SPP="${SPP:-32}"
WIDTH="${WIDTH:-384}"
THREADS="${THREADS:-$(nproc)}"
REPS="${REPS:-3}"
MAX_RAYS="${MAX_RAYS:-30000000}"
JOBS="${JOBS:-2}"
mkdir -p "$RESULTS"

if [[ ! -f "$BUILD/build.ninja" ]]; then
  cmake -S "$ROOT" -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=Release -DNEARFAR_BUILD_PYTHON=OFF \
    -DNEARFAR_BUILD_TESTS=OFF -DNEARFAR_BUILD_BENCH=ON
fi
ninja -j"$JOBS" -C "$BUILD" nearfar_bench_rays nearfar_bench_load

MESH="$RESULTS/mesh_1m.ply"
if [[ "${SKIP_LOAD:-0}" != 1 ]]; then
  echo "== mesh load / BVH build (1M triangles)"
  "$BUILD/bench/nearfar_bench_load" --triangles 1000000 --reps "$REPS" --keep "$MESH" \
    --json "$RESULTS/mesh_load.json" | tee "$RESULTS/mesh_load.txt"
elif [[ ! -f "$MESH" ]]; then
  "$BUILD/bench/nearfar_bench_load" --triangles 1000000 --reps 1 --keep "$MESH" >/dev/null
fi

# The grid spans x in [-2, 2], z in [-1, 1], heights within +-0.2 (y up).
cat >"$RESULTS/mesh_1m.json" <<'EOF'
{
  "camera": {"origin": [0.5, 1.2, 2.0], "target": [0, -0.1, 0], "up": [0, 1, 0], "fov": 45,
             "resolution": [512, 256]},
  "materials": {"terrain": {"albedo": [0.6, 0.55, 0.5]}},
  "shapes": [{"type": "mesh", "file": "mesh_1m.ply", "material": "terrain",
              "transform": {"translate": [0, 0, 0]}}],
  "lights": [{"type": "directional", "direction": [-0.3, -1, -0.2], "irradiance": [3, 3, 3]}],
  "environment": {"radiance": [0.2, 0.2, 0.2]}
}
EOF

DEFAULT="$ROOT/data/default/scene.json"
[[ -f "$DEFAULT" ]] || DEFAULT=/tmp/t/cbox.json

run_rays() {  # name scene
  echo "== ray throughput: $1 ($2)"
  "$BUILD/bench/nearfar_bench_rays" "$2" --spp "$SPP" --width "$WIDTH" --threads "$THREADS" \
    --reps "$REPS" --max-rays "$MAX_RAYS" --json "$RESULTS/rays_$1.json" | tee "$RESULTS/rays_$1.txt"
}
run_rays default "$DEFAULT"
run_rays mesh_1m "$RESULTS/mesh_1m.json"
echo "results in $RESULTS"

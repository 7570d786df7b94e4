#!/usr/bin/env bash
# ThreadSanitizer run of multi-threaded renders (docs/fuzzing.md): builds the CLI with
# -fsanitize=thread (gcc) in its own folder and renders bench/tsan/scene.json with THREADS worker
# threads through every integrator and the options that own shared state: the path tracer, the
# photon map build and its look-ups, the gather, the irradiance cache's priming and final passes
# (records inserted while other threads read), the radiance cache's record placement, far-field
# build and its lazily cached near-piece radiance (raster visibility, the piece hierarchy, the
# directional maps). Any TSan report fails the run; the reports are in OUT/logs, the table in
# OUT/summary.txt. Suppressions: bench/tsan/suppressions.txt (Embree's own TBB use, justified there).
#
# oneTBB must be built with TSan too: TSan cannot see the happens-before edges inside an
# uninstrumented libtbb (a task written by one thread and run by another), and reports them as
# races in nearfar's code. TBB_SRC (a oneTBB source tree; default: fetched by the caller, e.g.
# git clone -b v2021.8.0 https://github.com/oneapi-src/oneTBB) is built once into
# BUILD_DIR/tbb-tsan and put first on LD_LIBRARY_PATH (Embree then runs on it as well).
#
# Usage: bench/tsan/run.sh     Environment: BUILD_DIR (default build-tsan), THREADS (default 4),
#                              TBB_SRC (required unless BUILD_DIR/tbb-tsan is already built)
set -euo pipefail
cd "$(dirname "$0")/../.."
BUILD_DIR=${BUILD_DIR:-build-tsan}
THREADS=${THREADS:-4}
OUT="$BUILD_DIR/tsan"
TBB_PREFIX="$PWD/$BUILD_DIR/tbb-tsan"
mkdir -p "$OUT/logs"

if [ ! -f "$TBB_PREFIX/lib/libtbb.so.12" ] && [ ! -f "$TBB_PREFIX/lib64/libtbb.so.12" ]; then
  [ -n "${TBB_SRC:-}" ] || { echo "run.sh: set TBB_SRC to a oneTBB v2021.8.0 source tree" >&2; exit 2; }
  cmake -S "$TBB_SRC" -B "$BUILD_DIR/tbb-tsan-build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_CXX_FLAGS="-fsanitize=thread" -DCMAKE_C_FLAGS="-fsanitize=thread" \
    -DCMAKE_SHARED_LINKER_FLAGS="-fsanitize=thread" -DTBB_TEST=OFF -DTBB_EXAMPLES=OFF \
    -DTBB_STRICT=OFF -DTBBMALLOC_BUILD=OFF -DCMAKE_INSTALL_PREFIX="$TBB_PREFIX" \
    -DCMAKE_INSTALL_LIBDIR=lib >/dev/null
  cmake --build "$BUILD_DIR/tbb-tsan-build" -j"$(nproc)"
  cmake --install "$BUILD_DIR/tbb-tsan-build" >/dev/null
fi

cmake -S . -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" -DNEARFAR_SANITIZE=thread \
  -DTBB_DIR="$TBB_PREFIX/lib/cmake/TBB" \
  -DNEARFAR_BUILD_APPS=ON -DNEARFAR_BUILD_TESTS=OFF -DNEARFAR_BUILD_PYTHON=OFF \
  -DNEARFAR_BUILD_BENCH=OFF >/dev/null
cmake --build "$BUILD_DIR" -j"$(nproc)" --target nearfar

# name | integrator and --set options
RUNS=(
  "path|-i path"
  "gather_photon|-i gather --set rays=16 --set photons=20000"
  "gather_path|-i gather --set rays=8 --set secondary=path --set max_depth=3"
  "photon_view|-i photon_view --set photons=20000"
  "irradiance_cache|-i irradiance_cache --set photons=20000"
  "irradiance_cache_records|-i irradiance_cache_records --set photons=20000"
  "radiance_cache|-i radiance_cache --set photons=20000 --set rays_per_record=128"
  "radiance_cache_raster_hierarchy_map|-i radiance_cache --set photons=20000 --set rays_per_record=128 --set near_visibility=raster --set near_solid_angle=0.05 --set far_directions=map"
  "radiance_cache_rays|-i radiance_cache --set photons=20000 --set rays_per_record=64 --set near_visibility=rays --set near_reference_rays=32"
  "near_field_only|-i near_field_only"
)
export LD_LIBRARY_PATH="$TBB_PREFIX/lib${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"
# halt_on_error=0: every report of a run is logged; exitcode makes any report fail the run.
# Suppressions (each justified in the file): only Embree's uninstrumented use of oneTBB.
export TSAN_OPTIONS="halt_on_error=0 exitcode=66 second_deadlock_stack=1 history_size=7 suppressions=$PWD/bench/tsan/suppressions.txt"
failed=0
printf '%-38s %8s %8s\n' run seconds reports | tee "$OUT/summary.txt"
for r in "${RUNS[@]}"; do
  name=${r%%|*}; opts=${r#*|}
  start=$(date +%s.%N)
  # shellcheck disable=SC2086
  if "$BUILD_DIR/apps/nearfar" render bench/tsan/scene.json -o "$OUT/$name.pfm" --threads "$THREADS" \
      --seed 1 -q $opts >"$OUT/logs/$name.log" 2>&1; then status=0; else status=$?; fi
  seconds=$(echo "$(date +%s.%N) - $start" | bc)
  reports=$(grep -c "^WARNING: ThreadSanitizer" "$OUT/logs/$name.log" || true)
  printf '%-38s %8.1f %8s\n' "$name" "$seconds" "$reports" | tee -a "$OUT/summary.txt"
  if [ "$status" != 0 ] || [ "$reports" != 0 ]; then
    failed=1; echo "  exit $status, see $OUT/logs/$name.log" | tee -a "$OUT/summary.txt"
  fi
done
exit "$failed"

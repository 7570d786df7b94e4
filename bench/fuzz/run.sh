#!/usr/bin/env bash
# A fuzzing campaign over nearfar's loaders (docs/fuzzing.md): builds the libFuzzer targets
# (clang, ASan + UBSan, NEARFAR_BUILD_FUZZ=ON) and runs each for SECONDS, JOBS targets at a time,
# then writes a table (executions, coverage, features, corpus, findings per target) to
# $RESULTS.txt and $RESULTS.json (default bench/results/fuzz).
#
# Usage: bench/fuzz/run.sh SECONDS [TARGET ...]     (default: every target)
# Environment: BUILD_DIR (default build-fuzz), JOBS (targets run at once, default 2),
#              RSS_LIMIT_MB (per fuzzing process, default 2048), TIMEOUT (seconds per input, 10),
#              RESULTS (output name, default bench/results/fuzz: .txt and .json are written).
#
# Each target runs in libFuzzer's fork mode with one worker, so that a finding is saved and the
# campaign goes on: the working corpus grows in BUILD_DIR/fuzz/corpus/TARGET (seeded from
# tests/fuzz/corpus/TARGET and tests/fuzz/regressions/TARGET, which are never written), findings
# go to BUILD_DIR/fuzz/findings/TARGET/{crash,timeout,oom,leak}-*, the log to
# BUILD_DIR/fuzz/logs/TARGET.log. A finding, once fixed, is copied into
# tests/fuzz/regressions/TARGET/ (see docs/fuzzing.md).
set -euo pipefail
cd "$(dirname "$0")/../.."
[ $# -ge 1 ] || { sed -n '2,16p' "$0" | sed 's/^# \{0,1\}//'; exit 2; }
SECONDS_PER_TARGET=$1; shift
BUILD_DIR=${BUILD_DIR:-build-fuzz}
JOBS=${JOBS:-2}
RSS_LIMIT_MB=${RSS_LIMIT_MB:-2048}
TIMEOUT=${TIMEOUT:-10}
RESULTS=${RESULTS:-bench/results/fuzz}
ALL_TARGETS=(json_scene pbrt_tokenizer pbrt_scene obj ply gltf pfm exr ldr set_params)
TARGETS=("${@:-${ALL_TARGETS[@]}}")

command -v clang++ >/dev/null || {
  echo "run.sh: needs clang (Debian: apt-get install clang; libFuzzer comes with libclang-rt-dev)" >&2
  exit 2
}
cmake -S . -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
  -DNEARFAR_BUILD_FUZZ=ON -DNEARFAR_SANITIZE=address,undefined \
  -DCMAKE_CXX_FLAGS="-fno-sanitize-recover=all" \
  -DNEARFAR_BUILD_TESTS=OFF -DNEARFAR_BUILD_APPS=OFF -DNEARFAR_BUILD_PYTHON=OFF \
  -DNEARFAR_BUILD_BENCH=OFF >/dev/null
cmake --build "$BUILD_DIR" -j"$(nproc)" --target "${TARGETS[@]/#/nearfar_fuzz_}"

OUT="$BUILD_DIR/fuzz"
mkdir -p "$OUT/logs"
run_one() {
  local t=$1
  mkdir -p "$OUT/corpus/$t" "$OUT/findings/$t" "tests/fuzz/regressions/$t"
  # UBSan: a report is fatal (the build also has -fno-sanitize-recover) and prints a stack.
  UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 ASAN_OPTIONS=detect_leaks=1 \
    "$BUILD_DIR/tests/fuzz/nearfar_fuzz_$t" -fork=1 -ignore_crashes=1 -ignore_timeouts=1 \
      -ignore_ooms=1 -max_total_time="$SECONDS_PER_TARGET" -timeout="$TIMEOUT" \
      -rss_limit_mb="$RSS_LIMIT_MB" -malloc_limit_mb="$RSS_LIMIT_MB" \
      -artifact_prefix="$OUT/findings/$t/" -print_final_stats=1 \
      "$OUT/corpus/$t" "tests/fuzz/corpus/$t" "tests/fuzz/regressions/$t" \
      >"$OUT/logs/$t.log" 2>&1 || true
  echo "run.sh: $t done" >&2
}
pids=()
for t in "${TARGETS[@]}"; do
  while [ "$(jobs -rp | wc -l)" -ge "$JOBS" ]; do wait -n || true; done
  echo "run.sh: $t for ${SECONDS_PER_TARGET}s" >&2
  run_one "$t" &
  pids+=($!)
done
wait "${pids[@]}" || true

mkdir -p "$(dirname "$RESULTS")"
python3 bench/fuzz/summarize.py --out-dir "$OUT" --seconds "$SECONDS_PER_TARGET" \
  --json "$RESULTS.json" --table "$RESULTS.txt" "${TARGETS[@]}"

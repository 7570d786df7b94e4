#!/usr/bin/env bash
# Builds nearfar (installing what it needs) and runs the whole default test suite: the C++ tests
# through ctest, the Python tests through pytest, and the C++ tests again under AddressSanitizer
# and UndefinedBehaviorSanitizer (build-asan/: gcc, -O1, only the library and the C++ tests; any
# report fails the run). Long reference tests are marked slow and run from bench/ instead.
# Exits non-zero when anything fails or when a runner collects no tests.
#
# Usage: scripts/test.sh [--no-sanitizers]    (--no-sanitizers skips the ASan+UBSan pass, for
#                                              quick local runs; CI runs the default)
set -euo pipefail
cd "$(dirname "$0")/.."
sanitizers=1
for arg in "$@"; do
  case "$arg" in
    --no-sanitizers) sanitizers=0 ;;
    *) echo "usage: scripts/test.sh [--no-sanitizers]" >&2; exit 2 ;;
  esac
done
scripts/setup.sh

echo "== C++ tests (ctest)"
ctest --test-dir build -j"$(nproc)" --output-on-failure --no-tests=error

echo "== Python tests (pytest)"
# pytest exits 5 when it collects nothing: that is a failure here too (set -e).
PYTHONPATH="$PWD/build/python" .venv/bin/python -m pytest -q tests/python

if [ "$sanitizers" = 1 ]; then
  echo "== C++ tests under ASan+UBSan (build-asan, ctest)"
  # -O1: fast enough to run the suite, still a useful stack; -fno-sanitize-recover makes every
  # UBSan report fatal, so the test that triggers it fails.
  cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -g1" \
    -DCMAKE_CXX_FLAGS="-fno-sanitize-recover=undefined" -DNEARFAR_SANITIZE=address,undefined \
    -DNEARFAR_BUILD_TESTS=ON -DNEARFAR_BUILD_APPS=OFF -DNEARFAR_BUILD_PYTHON=OFF \
    -DNEARFAR_BUILD_BENCH=OFF >/dev/null
  cmake --build build-asan -j"$(nproc)"
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=0 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    ctest --test-dir build-asan -j"$(nproc)" --output-on-failure --no-tests=error
fi

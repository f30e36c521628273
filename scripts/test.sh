#!/usr/bin/env bash
# Quick start, command 2: build and run the full test suite twice, exactly as CI does:
#   1. optimised build with -Wall -Wextra -Werror, all tests;
#   2. AddressSanitizer + UndefinedBehaviorSanitizer build, all tests of the library (the example
#      programs' command-line tests and the optional CNN baseline's tests run in pass 1).
# Pass --no-sanitize to skip the second pass.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/deps.sh
jobs=$(nproc)
sanitize=1
[[ "${1:-}" == "--no-sanitize" ]] && sanitize=0

# Ninja schedules the compile jobs better than Make; a build folder made earlier with another
# generator is started afresh (CMake refuses to switch generators in place).
generator="Ninja"
command -v ninja >/dev/null || generator="Unix Makefiles"
configure() {  # configure BUILD_DIR CMAKE_ARGS...
  local dir=$1; shift
  if [[ -f "$dir/CMakeCache.txt" ]] && ! grep -qx "CMAKE_GENERATOR:INTERNAL=$generator" "$dir/CMakeCache.txt"; then
    echo "liex: $dir was configured with another generator; starting it afresh" >&2
    rm -rf "$dir"
  fi
  cmake -S . -B "$dir" -G "$generator" "$@" >/dev/null
}

# The optional CNN baseline (LibTorch) is built and tested in this pass when libtorch-dev is present.
cnn=OFF
dpkg-query -W -f='${Status}' libtorch-dev 2>/dev/null | grep -q "install ok installed" && cnn=ON
echo "== liex: Release build, warnings as errors (CNN baseline: $cnn) ==" >&2
configure build-test -DCMAKE_BUILD_TYPE=Release -DLIEX_WERROR=ON -DLIEX_WITH_CNN=$cnn
cmake --build build-test -j "$jobs"
ctest --test-dir build-test --output-on-failure -j "$jobs" --timeout 1200

if ((sanitize)); then
  echo "== liex: ASan + UBSan build ==" >&2
  # The library's code paths run under the sanitizers through the test programs (the fuzz replay
  # covers the model loaders); the example programs and benchmarks are checked by the first pass.
  # -O1 -g1: line tables only (enough for the sanitizers' stack traces); -O1 compiles a third faster
  # than -O2 under the sanitizers and the tests still run in a few minutes.
  configure build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1 -DNDEBUG" \
        -DLIEX_WERROR=ON -DLIEX_SANITIZE=ON \
        -DLIEX_BUILD_BENCHMARKS=OFF -DLIEX_BUILD_EXAMPLES=OFF
  cmake --build build-asan -j "$jobs"
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    ctest --test-dir build-asan --output-on-failure -j "$jobs" --timeout 2400 -E '^consumer\.'
fi
echo "liex: all tests passed" >&2

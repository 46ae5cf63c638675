#!/usr/bin/env bash
# Builds benchmark_log.cpp against Debian's libompl-dev (OMPL 1.5.2) outside the repository and
# writes OMPL's own benchmark log to crates/pp-cli/tests/data/ompl/reference.log (or $1).
#   apt-get install -y libompl-dev
#   crates/pp-cli/benches/ompl/reference_log.sh [OUT.log]
# 5 runs per planner, 0.25 s per run, seed 19: about 4 s of planning (RRTstar and the
# tiny-range RRTConnect use their whole time limit).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
out="${1:-$here/../../tests/data/ompl/reference.log}"
build="${PP_OMPL_BUILD_DIR:-/tmp/pp-ompl-benchmark-log}"
mkdir -p "$build"
g++ -O2 -std=c++17 -I/usr/include/ompl-1.5 -I/usr/include/eigen3 \
    "$here/benchmark_log.cpp" -o "$build/benchmark_log" -lompl
"$build/benchmark_log" "$out" 5 0.25 19
echo "wrote $out"

#!/usr/bin/env bash
# The benchmarks the issues name, each against its baseline in the same run.
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
install_missing
configure_and_build benchmarks session_memory
# Peak memory and write time of a one-hour session, before vs after streaming (about 30 s).
"$BUILD_DIR/bench/session_memory"
configure_and_build pavtrainer
# The batch benchmarks (issue 14): whole processes, about a minute.
bash "$ROOT/bench/batch_bench.sh" "$BUILD_DIR/trainer/pavtrainer"
exec "$BUILD_DIR/bench/benchmarks" --benchmark_min_time=0.5 "$@"

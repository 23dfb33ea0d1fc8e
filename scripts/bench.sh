#!/usr/bin/env bash
# The benchmarks the issues name, each against its baseline in the same run.
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
install_missing
configure_and_build benchmarks
exec "$BUILD_DIR/bench/benchmarks" --benchmark_min_time=0.5 "$@"

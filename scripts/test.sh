#!/usr/bin/env bash
# Builds everything (warnings as errors) and runs the whole test suite.
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
install_missing
configure_and_build
# The MCAP reader test's npm packages (@mcap/core, fzstd, lz4js, @foxglove/schemas, ajv), exactly as locked,
# into its own test folder; nothing at build time.
(cd "$ROOT/tests/recordings/mcap_reader" && npm ci --no-audit --no-fund --loglevel=error)
cd "$BUILD_DIR"
# The batch contract on real schedulers: a one-node Slurm cluster and GNU parallel (docs/studies.md). Before
# ctest, so that ctest's summary stays the closing lines.
scheduler=0
bash "$ROOT/scripts/scheduler_test.sh" "$BUILD_DIR/trainer/pavtrainer" || scheduler=$?
ctest --output-on-failure -j"${PAV_JOBS:-2}"
if [ "$scheduler" -ne 0 ]; then
  echo "scripts/scheduler_test.sh failed (exit $scheduler)" >&2
  exit "$scheduler"
fi

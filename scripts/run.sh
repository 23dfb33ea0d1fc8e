#!/usr/bin/env bash
# The main job: the paper's head-on simulation (Section V) flown by the
# scripted pilot, recorded to out/paper-headon.json, summary printed; then its report, out/report/index.html
# (a self-contained page: open it in any browser, offline).
# Extra arguments go to `pavtrainer fly` (e.g. --no-assist, --duration 20).
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
install_missing
configure_and_build pavtrainer  # only what it runs: no tests, no benchmarks
mkdir -p "$ROOT/out"
cd "$ROOT"
# The main job's own output: each run replaces the last one (--overwrite), so the command stays idempotent.
"$BUILD_DIR/trainer/pavtrainer" fly --scenario assets/scenarios/paper-headon.json \
  --record out/paper-headon.json --overwrite "$@"
"$BUILD_DIR/trainer/pavtrainer" report out/paper-headon.json --out out/report
echo "open         file://$ROOT/out/report/index.html"

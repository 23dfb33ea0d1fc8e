#!/usr/bin/env bash
# Builds everything (warnings as errors) and runs the whole test suite.
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
install_missing
configure_and_build
cd "$BUILD_DIR"
ctest --output-on-failure -j"${PAV_JOBS:-2}"

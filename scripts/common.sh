# Shared by run.sh, test.sh and bench.sh: install what is missing (apt), configure, build.
# Idempotent: a second call installs nothing and rebuilds only what changed.
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD_DIR="${PAV_BUILD_DIR:-$ROOT/build}"

# The Debian packages the build needs (Debian 12).
PACKAGES=(
  build-essential cmake pkg-config git clang-format
  libeigen3-dev libode-dev nlohmann-json3-dev libcli11-dev libpng-dev libvalijson-dev
  catch2 libbenchmark-dev libsdl2-dev
  libosmesa6-dev libopencv-dev libpcl-dev
  libsqlite3-dev sqlite3 parallel slurm-wlm munge
  chromium chromium-driver python3-selenium  # the report's browser test (tests/trainer/report/)
  libsdl2-ttf-dev fonts-dejavu-core xvfb xauth ffmpeg
  libx11-dev libxtst-dev  # the window tests' real key events (XTEST: tests/trainer/view/x_keys.cpp)
  libzstd-dev liblz4-dev  # MCAP chunks (recordings/mcap/), compressed sessions (recordings/session/)
  zstd  # the compressed sessions' independent reader (tests/recordings/session/compressed_file_test.cpp)
  r-base-core r-cran-lme4  # analyze --model: the mixed-effects model (recordings/analysis/mixed_model.hpp)
  nodejs  # the MCAP export's independent reader (tests/recordings/mcap_reader/, @mcap/core from npm)
)
# npm: Debian's package, unless the nodejs installed already brings its own (NodeSource's does; Debian's npm
# would conflict with it).
command -v npm >/dev/null 2>&1 || PACKAGES+=(npm)

install_missing() {
  local missing=()
  for p in "${PACKAGES[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  echo "==> installing: ${missing[*]}"
  local sudo=""
  [ "$(id -u)" -ne 0 ] && sudo="sudo"
  $sudo env DEBIAN_FRONTEND=noninteractive apt-get update -q
  $sudo env DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends "${missing[@]}"
}

# configure_and_build [TARGET...]: builds the given targets, or everything without one.
configure_and_build() {
  # Warnings are errors in every build these scripts make (CI included).
  cmake -S "$ROOT" -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release -DPAV_WERROR=ON >/dev/null
  local targets=()
  [ $# -gt 0 ] && targets=(--target "$@")
  cmake --build "$BUILD_DIR" -j"${PAV_JOBS:-2}" "${targets[@]}"
}

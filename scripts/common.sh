# Shared by scripts/test and scripts/reproduce (sourced): installs the Debian
# packages that are missing and builds the Release preset.

ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
PYTHON=/usr/bin/python3  # Debian's: sees python3-numpy & co (a pyenv python3 on PATH does not)

PACKAGES=(
  g++ cmake ninja-build
  libeigen3-dev libfmt-dev libgsl-dev libtomlplusplus-dev libcli11-dev nlohmann-json3-dev catch2
  python3 python3-pytest python3-numpy python3-scipy python3-matplotlib python3-meshio python3-hypothesis
  python3-distributed  # Dask: studies on a cluster (--scheduler), and its test
)

ensure_packages() {
  local missing=() p
  for p in "${PACKAGES[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  if ((${#missing[@]})); then
    local sudo=""
    if [ "$(id -u)" -ne 0 ]; then sudo=sudo; fi
    echo "installing: ${missing[*]}" >&2
    $sudo apt-get update
    DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y --no-install-recommends "${missing[@]}"
  fi
}

build_release() {
  cd "$ROOT"
  cmake --preset release >/dev/null
  cmake --build --preset release -j "$(nproc)"
}

SPH="$ROOT/build/release/solver/app/sph"

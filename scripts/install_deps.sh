#!/usr/bin/env bash
# Installs every Debian 12 package bipedsim needs to build, test and report, then the studio's
# npm packages pinned in package-lock.json (uPlot for the page, playwright-core for its browser
# test; node 18 or later). Run as root.
set -euo pipefail
packages=(
  cmake ninja-build g++ pkg-config
  libeigen3-dev libyaml-cpp-dev libcli11-dev libfmt-dev nlohmann-json3-dev
  libsundials-dev libnlopt-cxx-dev gnuplot-nox
  libcairo2-dev ffmpeg chromium fonts-dejavu-core
  libgtest-dev libgmock-dev libbenchmark-dev libmujoco-dev libqhull-dev
  libgl-dev libopengl-dev libglx-dev  # MuJoCo's CMake package finds OpenGL (mujocoConfig.cmake)
  libopenmpi-dev openmpi-bin
  clang libclang-rt-14-dev libomp-14-dev
  python3-dev pybind11-dev python3-numpy python3-pytest python3-matplotlib
  liburdfdom-dev
  libcpp-httplib-dev  # the studio's HTTP server (src/studio)
  ca-certificates  # npm's HTTPS, with the machine's own certificate authorities (below)
)
# The studio page's packages (npm ci) and its browser test (tests/browser): Debian's nodejs and
# npm, unless a node and npm are there already (NodeSource's nodejs bundles npm and conflicts
# with Debian's).
command -v node >/dev/null || packages+=(nodejs)
command -v npm >/dev/null || packages+=(npm)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "installing: ${missing[*]}"
  apt-get update
  DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends "${missing[@]}"
fi
cd "$(dirname "$0")/.."
# The system's certificate authorities besides node's own: a machine behind a proxy that
# re-signs HTTPS trusts it through /usr/local/share/ca-certificates, and npm should too.
bundle=/etc/ssl/certs/ca-certificates.crt
NODE_EXTRA_CA_CERTS=${NODE_EXTRA_CA_CERTS:-$([ -f $bundle ] && echo $bundle)} \
  npm ci --ignore-scripts --no-audit --no-fund --loglevel=error

#!/usr/bin/env bash
# Installs every Debian 12 package mqa needs to build, test and run. Idempotent:
# packages already present are not touched, and apt is not even asked when
# nothing is missing. Needs root (or sudo).
set -euo pipefail

packages=(
  # toolchain
  g++ cmake ninja-build pkg-config git clang-format
  # middleware: Fast DDS 2.9 + fastddsgen 2.3 + the fastdds tool (discovery server)
  libfastrtps-dev libfastcdr-dev fastddsgen fastdds-tools
  # simulation, robot, rendering
  libsimbody-dev liburdfdom-dev liburdfdom-headers-dev libosmesa6-dev libeigen3-dev
  # images, configuration, data
  libopencv-core-dev libopencv-imgproc-dev libopencv-imgcodecs-dev
  libyaml-cpp-dev nlohmann-json3-dev libtinyxml2-dev
  # command lines, component logs, the graph store (SQLite), assignment (dlib), learned
  # models (libtorch, CPU)
  libcli11-dev libspdlog-dev libsqlite3-dev libdlib-dev libtorch-dev
  # tests and benchmarks (network namespaces need iproute2; the loss test iptables; the
  # DDS Security test makes its certificates with openssl)
  libgtest-dev libgmock-dev libbenchmark-dev iproute2 procps iptables openssl
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

sudo_cmd=()
[ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -q
"${sudo_cmd[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"

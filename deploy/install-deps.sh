#!/usr/bin/env bash
# Installs every Debian 12 package stride needs. Idempotent: it runs apt-get update and
# apt-get install only when a package is missing.
set -euo pipefail

packages=(
  build-essential cmake pkg-config git
  libeigen3-dev
  libfastrtps-dev libfastcdr-dev fastddsgen default-jre-headless
  cyclonedds-dev cyclonedds-tools
  libode-dev
  liburdfdom-dev libtinyxml-dev
  libyaml-cpp-dev
  nlohmann-json3-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  python3 python3-matplotlib python3-numpy
  iproute2 procps
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

echo "install-deps: installing ${missing[*]}"
if [ "$(id -u)" -ne 0 ]; then
  SUDO=sudo
else
  SUDO=
fi
$SUDO apt-get update
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y --no-install-recommends "${missing[@]}"

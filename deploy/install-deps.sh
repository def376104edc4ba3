#!/usr/bin/env bash
# Installs every Debian 12 package stride needs. Idempotent: it runs apt-get update and
# apt-get install only when a package is missing.
set -euo pipefail

packages=(
  build-essential cmake pkg-config git
  libeigen3-dev
  libfastrtps-dev libfastcdr-dev fastddsgen default-jre-headless
  cyclonedds-dev cyclonedds-tools
  iceoryx
  libode-dev
  liburdfdom-dev libtinyxml-dev
  libyaml-cpp-dev
  nlohmann-json3-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  python3 python3-matplotlib python3-numpy python3-yaml
  iproute2 procps
  # the viewer's browser test (tests/viewer): Debian's chromium, driven headless
  chromium
  nftables   # test_peers_firewall: the firewall rules of docs/deploy.md, checked in namespaces
  # the sanitizer and fuzzing job (deploy/ci/sanitizers.sh): clang 14 with libFuzzer and the sanitizer runtimes
  clang libclang-rt-14-dev
  parallel openssh-server openssh-client util-linux   # stride-campaign: GNU parallel over ssh, unshare
  openssl libssl-dev tcpdump
)
# node and npm bundle the viewer's page (viewer/web); Debian's nodejs when none is on the PATH
if ! command -v node >/dev/null 2>&1 || ! command -v npm >/dev/null 2>&1; then
  packages+=(nodejs npm)
fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
else
  echo "install-deps: installing ${missing[*]}"
  if [ "$(id -u)" -ne 0 ]; then
    SUDO=sudo
  else
    SUDO=
  fi
  $SUDO apt-get update
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y --no-install-recommends "${missing[@]}"
fi

# the viewer's npm packages (three, uplot, esbuild, playwright-core), at the versions of
# viewer/web/package-lock.json, into viewer/web/node_modules; bundled into the build by cmake
web="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)/viewer/web"
if [ -f "$web/package-lock.json" ]; then
  if [ ! -f "$web/node_modules/.package-lock.json" ] ||
     [ "$web/package-lock.json" -nt "$web/node_modules/.package-lock.json" ]; then
    echo "install-deps: npm ci in viewer/web"
    (cd "$web" && npm ci --no-audit --no-fund --loglevel=error)
  else
    echo "install-deps: viewer/web npm packages present"
  fi
fi

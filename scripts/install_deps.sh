#!/usr/bin/env bash
# Installs every Debian 12 package contactfusion needs (build, tests, reports).
# Idempotent: when everything is present it only checks (well under a second).
# Fails with a message naming the package that could not be installed.
set -euo pipefail

packages=(
  build-essential cmake pkg-config git python3 zlib1g-dev
  libeigen3-dev liboctomap-dev libfcl-dev libccd-dev
  libbullet-dev libbullet-extras-dev
  libassimp-dev liburdfdom-dev liburdfdom-headers-dev libyaml-cpp-dev
  libspdlog-dev libfmt-dev nlohmann-json3-dev libcli11-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  chromium libjs-three libjs-chart.js
  cyclonedds-dev cyclonedds-tools libfastrtps-dev fastddsgen
  openssl clang
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install_deps: all ${#packages[@]} packages present"
  exit 0
fi

if [ "$(id -u)" -ne 0 ]; then
  echo "install_deps: missing packages: ${missing[*]}" >&2
  echo "install_deps: run as root (or: sudo apt-get install ${missing[*]})" >&2
  exit 1
fi

echo "install_deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq || { echo "install_deps: apt-get update failed" >&2; exit 1; }
if ! apt-get install -y -qq --no-install-recommends "${missing[@]}" >/tmp/contactfusion-apt.log 2>&1; then
  # Find out which one failed so the message names it.
  for p in "${missing[@]}"; do
    if ! apt-get install -y -qq --no-install-recommends "$p" >>/tmp/contactfusion-apt.log 2>&1; then
      echo "install_deps: could not install Debian package '$p' (log: /tmp/contactfusion-apt.log)" >&2
      exit 1
    fi
  done
fi
for p in "${missing[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || {
    echo "install_deps: package '$p' is still not installed (log: /tmp/contactfusion-apt.log)" >&2
    exit 1
  }
done
echo "install_deps: done"

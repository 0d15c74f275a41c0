#!/usr/bin/env bash
# Installs the Debian packages pbtune builds against (idempotent; run as root).
set -euo pipefail
packages=(cmake g++ make libeigen3-dev libnlopt-dev libnlopt-cxx-dev libceres-dev libyaml-cpp-dev libcli11-dev
          nlohmann-json3-dev libtinyxml2-dev libssl-dev libgtest-dev libgmock-dev libbenchmark-dev
          python3
          liburdfdom-dev                         # URDF plants: the loader parses with urdfdom
          liborocos-kdl-dev libkdl-parser-dev    # the chain dynamics' reference in tests (orocos-kdl)
          clang libclang-rt-14-dev   # clang + its runtime: the libFuzzer targets (scripts/fuzz.sh)
          clang-format               # scripts/format.sh
          libplplot-dev plplot-driver-cairo)  # plots (--plot): PLplot, its svg/pngcairo drivers at run time
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi
echo "install-deps: installing ${missing[*]}"
if [ "$(id -u)" -ne 0 ]; then
  echo "install-deps: missing packages and not root; run: sudo bash scripts/install-deps.sh" >&2
  exit 1
fi
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends "${missing[@]}"

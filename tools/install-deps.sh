#!/usr/bin/env bash
# Install the Debian 12 packages hfdem needs, only those missing (run as root).
set -euo pipefail
pkgs=(cmake g++ make libeigen3-dev libboost-dev doctest-dev libbenchmark-dev
      libtomlplusplus-dev libcli11-dev nlohmann-json3-dev python3-matplotlib python3-numpy
      python3-vtk9)
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "hfdem: installing ${missing[*]}" >&2
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -q
  apt-get install -y -q --no-install-recommends "${missing[@]}"
else
  echo "hfdem: all Debian packages present" >&2
fi

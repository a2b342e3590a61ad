#!/usr/bin/env bash
# Installs the Debian packages fieldray needs (only those missing), then configures and
# builds Release into build/. Extra CMake arguments: FIELDRAY_CMAKE_ARGS="-DFOO=ON".
set -euo pipefail
cd "$(dirname "$0")/.."

missing=()
while read -r pkg; do
  [[ -z "$pkg" || "$pkg" == \#* ]] && continue
  dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed" || missing+=("$pkg")
done < cmake/debian-packages.txt

if ((${#missing[@]})); then
  sudo=""
  [[ $(id -u) -ne 0 ]] && sudo=sudo
  echo "fieldray: installing ${missing[*]}" >&2
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

# shellcheck disable=SC2086
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release ${FIELDRAY_CMAKE_ARGS:-} >/dev/null
cmake --build build -j"$(nproc)"

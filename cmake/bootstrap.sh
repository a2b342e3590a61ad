#!/usr/bin/env bash
# Installs the Debian packages fieldray needs (only those missing), then configures Release
# into build/ and builds the `fieldray` binary only; `cmake/bootstrap.sh --tests` builds
# everything (the test suite and the benchmark too). Extra CMake arguments:
# FIELDRAY_CMAKE_ARGS="-DFOO=ON".
set -euo pipefail
[[ $# -eq 0 || "$1" == "--tests" ]] || { echo "usage: cmake/bootstrap.sh [--tests]" >&2; exit 2; }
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

# The browser tests' one npm package (playwright-core, pinned by its lock file; it drives
# Debian's Chromium and downloads no browser).
if [[ "${1:-}" == "--tests" && ! -d tests/browser/node_modules/playwright-core ]]; then
  npm ci --prefix tests/browser --no-audit --no-fund >/dev/null
fi

# shellcheck disable=SC2086
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release ${FIELDRAY_CMAKE_ARGS:-} >/dev/null
if [[ "${1:-}" == "--tests" ]]; then
  cmake --build build -j"$(nproc)"
else
  cmake --build build -j"$(nproc)" --target fieldray
fi

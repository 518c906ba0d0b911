#!/usr/bin/env bash
# Installs the Debian 12 packages qaview needs, only those that are missing.
# Run as root (or with sudo available). Idempotent.
set -euo pipefail
packages=(build-essential cmake ninja-build pkg-config clang-format ccache
  libeigen3-dev liboctomap-dev libembree-dev libcgal-dev libboost-program-options-dev catch2
  libyaml-cpp-dev nlohmann-json3-dev libsqlite3-dev libpng-dev libtbb-dev liblink-grammar-dev libicu-dev
  libgraphicsmagick++1-dev libproj-dev libssl-dev wordnet-base libcpp-httplib-dev libjemalloc-dev)
if [[ "${QAVIEW_WITH_CLANG:-1}" == 1 ]]; then packages+=(clang libclang-rt-14-dev); fi
# Optional: only the serve module's browser test (tests/serve/test_browser.cpp) uses them, and it
# is skipped, with the reason, without them; a failure to install them is not an error.
# QAVIEW_WITH_BROWSER=0 leaves them out.
optional=()
if [[ "${QAVIEW_WITH_BROWSER:-1}" == 1 ]]; then optional+=(chromium chromium-driver); fi
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
missing_optional=()
for p in "${optional[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing_optional+=("$p")
done
[[ ${#missing[@]} -eq 0 && ${#missing_optional[@]} -eq 0 ]] && exit 0
echo "qaview: installing ${missing[*]} ${missing_optional[*]}" >&2
SUDO=""
if [[ $(id -u) -ne 0 ]]; then
  if ! command -v sudo >/dev/null; then
    [[ ${#missing[@]} -eq 0 ]] && { echo "qaview: not installing ${missing_optional[*]} (optional; needs root)" >&2; exit 0; }
    echo "qaview: need root (or sudo) to apt-get install: ${missing[*]}" >&2
    exit 1
  fi
  SUDO=sudo
fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
if [[ ${#missing[@]} -gt 0 ]]; then $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"; fi
if [[ ${#missing_optional[@]} -gt 0 ]]; then
  $SUDO apt-get install -y -qq --no-install-recommends "${missing_optional[@]}" ||
    echo "qaview: could not install ${missing_optional[*]} (optional): the browser test will be skipped" >&2
fi

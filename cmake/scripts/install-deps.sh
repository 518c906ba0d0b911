#!/usr/bin/env bash
# Installs the Debian 12 packages qaview needs, only those that are missing. The packages are the
# debian column of cmake/dependencies.txt (the one list; CMake finds the same rows). Run as root
# (or with sudo available). Idempotent.
#   QAVIEW_WITH_CLANG=0    leaves out clang (the fuzzers and the clang sanitizer build)
#   QAVIEW_WITH_BROWSER=0  leaves out chromium (optional: only the serve module's browser test,
#                          tests/serve/test_browser.cpp, uses it, and it is skipped, with the
#                          reason, without it; a failure to install it is not an error)
set -euo pipefail
table="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)/dependencies.txt"
packages=()
optional=()
while IFS='|' read -r part debian _; do
  part=${part//[[:space:]]/}
  [[ -z "$part" || "$part" == \#* ]] && continue
  read -r -a names <<<"$debian"
  case "$part" in
    clang) [[ "${QAVIEW_WITH_CLANG:-1}" == 1 ]] && packages+=("${names[@]}") ;;
    browser) [[ "${QAVIEW_WITH_BROWSER:-1}" == 1 ]] && optional+=("${names[@]}") ;;
    *) packages+=("${names[@]}") ;;
  esac
done <"$table"
[[ ${#packages[@]} -gt 0 ]] || { echo "qaview: no packages read from $table" >&2; exit 1; }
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

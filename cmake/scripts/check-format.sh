#!/usr/bin/env bash
# Fails when a tracked C++ file differs from what clang-format (the repo's .clang-format) makes of
# it, listing the files. Fix with: git ls-files '*.cpp' '*.hpp' | xargs clang-format -i
# Also fails when README.md is longer than 300 lines (it is the door: detail goes to docs/), or a
# relative link of a tracked Markdown file names a file that does not exist.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/../.."
readme_lines=$(wc -l <README.md)
if ((readme_lines > 300)); then
  echo "check-format: README.md has $readme_lines lines, at most 300 (move the detail to docs/)" >&2
  exit 1
fi
broken=()
while IFS= read -r md; do
  while IFS= read -r target; do
    target=${target%%#*}
    [[ -z "$target" || "$target" =~ ^[a-z]+: ]] && continue
    [[ -e "$(dirname "$md")/$target" ]] || broken+=("$md: $target")
  done < <(grep -o '](\([^)[:space:]]*\))' "$md" | sed 's/^](\(.*\))$/\1/')
done < <(git ls-files '*.md')
if [[ ${#broken[@]} -gt 0 ]]; then
  echo "check-format: ${#broken[@]} relative link(s) to missing files:" >&2
  printf '  %s\n' "${broken[@]}" >&2
  exit 1
fi
command -v clang-format >/dev/null || { echo "check-format: clang-format not found (apt-get install clang-format)" >&2; exit 1; }
bad=()
while IFS= read -r f; do
  clang-format --dry-run -Werror "$f" >/dev/null 2>&1 || bad+=("$f")
done < <(git ls-files '*.cpp' '*.hpp')
if [[ ${#bad[@]} -gt 0 ]]; then
  echo "check-format: ${#bad[@]} file(s) not formatted with .clang-format:" >&2
  printf '  %s\n' "${bad[@]}" >&2
  exit 1
fi
echo "check-format: all $(git ls-files '*.cpp' '*.hpp' | wc -l) C++ files formatted" >&2

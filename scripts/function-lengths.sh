#!/usr/bin/env bash
# No function over LIMIT lines (default 100) outside tests and benches, as
# ctags (universal-ctags) measures them: prints the offenders, longest first,
# and exits 1 if there is any. Exits 77 (skipped) without universal-ctags.
set -euo pipefail
cd "$(dirname "$0")/.."
limit="${1:-100}"
if ! ctags --version 2>/dev/null | grep -q "Universal Ctags"; then
  echo "function-lengths: universal-ctags is not installed; nothing measured" >&2
  exit 77
fi
long="$(git ls-files '*.cc' '*.h' | grep -v '^tests/\|^bench/' |
  xargs ctags --fields=+ne --c++-kinds=f -o - --language-force=c++ 2>/dev/null |
  awk -F'\t' -v limit="$limit" '{
    line = ""; end = ""
    for (i = 4; i <= NF; i++) {
      if ($i ~ /^line:/) line = substr($i, 6)
      if ($i ~ /^end:/) end = substr($i, 5)
    }
    if (line != "" && end != "" && end - line + 1 > limit) print end - line + 1, $2 ":" line, $1
  }' | sort -rn)"
if [ -n "$long" ]; then
  echo "functions over $limit lines (a key table is data: declare it as data):"
  echo "$long"
  exit 1
fi
echo "function-lengths: no function over $limit lines"

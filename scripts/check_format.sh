#!/usr/bin/env bash
# Fails when a tracked C++ file differs from what .clang-format gives (CI's first step, ~2 s).
# Lists every such file and the command that fixes them all. Needs Debian's clang-format
# (installed when missing); the tree is formatted with clang-format 14.
#   bash scripts/check_format.sh          # check
#   bash scripts/check_format.sh --fix    # format the files in place
set -euo pipefail
cd "$(dirname "$0")/.."

bash scripts/install_packages.sh clang-format

# Tracked files and new ones not yet added (not those .gitignore leaves out).
mapfile -t files < <(git ls-files --cached --others --exclude-standard '*.cpp' '*.hpp' '*.h' '*.cc')
if [ "${1:-}" = --fix ]; then
  printf '%s\0' "${files[@]}" | xargs -0 -P2 -n 40 clang-format -i
  echo "check_format: formatted ${#files[@]} files"
  exit 0
fi

# One clang-format per 40 files; each difference is reported as "FILE:LINE:COL: error: ...".
# Listed as "FILE (first difference at line N)".
mapfile -t unformatted < <(printf '%s\0' "${files[@]}" |
  xargs -0 -P2 -n 40 clang-format --dry-run --Werror 2>&1 |
  sed -nE 's/^(.+):([0-9]+):[0-9]+: error: .*/\1 \2/p' | sort -k1,1 -k2,2n -u |
  awk '$1 != last { print $1 " (first difference at line " $2 ")"; last = $1 }')
if ((${#unformatted[@]})); then
  echo "check_format: FAILED: ${#unformatted[@]} of ${#files[@]} files are not formatted" \
       "($(clang-format --version | head -1)):" >&2
  printf '  %s\n' "${unformatted[@]}" >&2
  echo "fix: bash scripts/check_format.sh --fix   (or clang-format -i FILE...)" >&2
  exit 1
fi
echo "check_format: ${#files[@]} files formatted"

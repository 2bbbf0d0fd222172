#!/usr/bin/env bash
# Fails when a tracked C/C++ file differs from what clang-format makes of it
# with the repository's .clang-format (120 columns). A ctest of the host build
# (clang_format_clean); `tools/format_check.sh --fix` reformats in place.
set -euo pipefail
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "${repo}"
command -v clang-format >/dev/null || { echo "format_check: clang-format is not installed (tools/setup.sh installs it)" >&2; exit 1; }
mapfile -t files < <(git ls-files '*.cpp' '*.hpp' '*.c' '*.h')
if [[ "${1:-}" == "--fix" ]]; then
  clang-format -i "${files[@]}"
  exit 0
fi
clang-format --dry-run --Werror "${files[@]}"
echo "format_check: ${#files[@]} files clean"

#!/usr/bin/env bash
# The checks of tools/bench_page.sh must be able to fail: a hand edit of one
# figure on the page, a figure quoted on another page, and a figure that differs
# from a fresh run must each make them exit 1 with their message. Exit 0 only
# when all three are caught (and the untouched page still passes).
set -euo pipefail
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
render="${repo}/tools/bench_page.sh"
page="${repo}/docs/benchmarks.md"
tmp="$(mktemp -d)"
trap 'rm -rf "${tmp}"' EXIT
mkdir -p "${tmp}/root/docs"
echo "# empty" >"${tmp}/root/README.md"

expect_failure() {  # $1: what, $2: expected message, then the command
  local what="$1" message="$2"
  shift 2
  local status=0
  "$@" >"${tmp}/out.txt" 2>&1 || status=$?
  if [[ "${status}" -ne 1 ]] || ! grep -q "${message}" "${tmp}/out.txt"; then
    echo "not caught: ${what} (exit ${status})"
    cat "${tmp}/out.txt"
    exit 1
  fi
  echo "caught: ${what}"
}

# The page as committed passes (against a root that quotes nothing).
bash "${render}" --check "${page}" "${tmp}/root"

# 1. One digit of one table cell changed by hand.
awk '!done && /^\| `frame_dsp_16x64` \| [0-9]/ { sub(/\| [0-9]/, "| 9"); done = 1 } { print }' "${page}" >"${tmp}/edited.md"
cmp -s "${page}" "${tmp}/edited.md" && { echo "the edit did not apply"; exit 1; }
expect_failure "a hand edit of a figure" "differs from what tools/bench_page.sh renders" \
  bash "${render}" --check "${tmp}/edited.md" "${tmp}/root"

# 2. Another page quoting a figure.
value="$(awk '$1 == "bench" && $2 == "frame_dsp_16x64" { print $3 }' "${page}")"
echo "The detector takes \`frame_dsp_16x64\` = ${value} instructions." >"${tmp}/root/docs/method.md"
expect_failure "a figure quoted outside the page" "quotes frame_dsp_16x64" \
  bash "${render}" --check "${page}" "${tmp}/root"

# 3. A fresh run that differs in one figure.
awk '$1 == "bench" && $2 != "frame_dsp_16x64" { print } $1 == "bench" && $2 == "frame_dsp_16x64" { print $1, $2, $3 + 1, $4 }' \
  "${page}" >"${tmp}/run.txt"
expect_failure "a figure that changed" "the figures differ" \
  bash "${render}" --compare "${page}" "${tmp}/run.txt" --except '^$'

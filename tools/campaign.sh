#!/usr/bin/env bash
# The closed-loop campaigns of the README: N randomised trials (default
# 1 000) of each scenario set, VO and the paper's sidestep mode side by side,
# and the markdown table of success rate, collisions and the minimum-clearance
# distribution. Not part of CI (6 x 1 000 trials take tens of minutes).
#
#   tools/campaign.sh [N] [SEED] [OUT]      defaults: 1000 1 build/campaign
#
# Each run is `radavoid sim --batch N --seed SEED --scenario-set SET --mode MODE`;
# its trials.csv and summary.json stay in OUT/SET-MODE/, the table goes to
# OUT/table.md and stdout. Builds the host tools first when missing
# (RADAVOID_BIN=path runs another build of the tool).
set -euo pipefail
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
n="${1:-1000}"
seed="${2:-1}"
out="${3:-${repo}/build/campaign}"
bin="${RADAVOID_BIN:-${repo}/build/host/bin/radavoid}"
if [[ ! -x "${bin}" ]]; then
  bash "${repo}/tools/build_all.sh" host
fi
mkdir -p "${out}"
# The three sets run side by side (one process each), the two modes of a set
# one after the other; each batch's line goes to OUT/SET-MODE.txt.
pids=()
for set in paper crossing wall; do
  (
    for mode in vo sidestep; do
      "${bin}" sim --batch "${n}" --seed "${seed}" --scenario-set "${set}" --mode "${mode}" \
        --out "${out}/${set}-${mode}" >"${out}/${set}-${mode}.txt" 2>&1
      cat "${out}/${set}-${mode}.txt" >&2
    done
  ) &
  pids+=("$!")
done
status=0
for pid in "${pids[@]}"; do wait "${pid}" || status=1; done
if ((status != 0)); then
  echo "campaign: a batch failed (see ${out}/*.txt)" >&2
  exit 1
fi
python3 - "${out}" "${n}" "${seed}" <<'PY' | tee "${out}/table.md"
import json, sys
out, n, seed = sys.argv[1], sys.argv[2], sys.argv[3]
def cell(s):
    c = s["min_clearance_m"]
    return (f"{s['success_rate_pct']:.1f} % ({s['collisions']}) | "
            f"{c['min']:.2f} / {c['p5']:.2f} / {c['p50']:.2f} / {c['p95']:.2f}")
print(f"{n} trials per set and mode, seed {seed} (`tools/campaign.sh {n} {seed}`); clearance in m, "
      "min / p5 / p50 / p95 of the per-trial minimum.\n")
print("| set | VO: success (collisions) | VO: clearance | sidestep: success (collisions) | sidestep: clearance |")
print("|---|---:|---|---:|---|")
for name in ("paper", "crossing", "wall"):
    vo = json.load(open(f"{out}/{name}-vo/summary.json"))
    ss = json.load(open(f"{out}/{name}-sidestep/summary.json"))
    print(f"| `{name}` | {cell(vo)} | {cell(ss)} |")
PY

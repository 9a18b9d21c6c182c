#!/usr/bin/env bash
# The robustness table of BENCHMARKS.md section 7: for each bundled part at K = 4,
# verify-graph on a sample of edges with a jaw in-position window (and error) of
# JAW mm, and the lengths of plans between sampled node pairs, nominal against
# `plan --robust` at plate frictions 0.05, 0.1 and 0.2.
#
#   shared/gripper/benches/robust_table.sh [SAMPLE] [PAIRS] [JAW] [TOL]
#   (defaults 200 10 0.01 0.1; TOL: the pose tolerance, mm)
#
# Needs the `pingrip` binary (target/release, else target/debug) and jq.
set -euo pipefail
sample=${1:-200}
pairs=${2:-10}
jaw=${3:-0.01}
tol=${4:-0.1}
root=$(cd "$(dirname "$0")/../../.." && pwd)
bin=$root/target/release/pingrip
[ -x "$bin" ] || bin=$root/target/debug/pingrip
parts=(tetrahedron poly10 dented_octahedron chamfered_block)

echo "## edges (sample $sample, K = 4, jaw window and error $jaw mm, tolerance $tol mm)"
echo "| part | reached | μ 0.05 | μ 0.1 | μ 0.2 | survive μ 0.1 + ε $jaw | median sensitivity (mm/mm) | median friction tolerance |"
echo "|---|---|---|---|---|---|---|---|"
for p in "${parts[@]}"; do
  f=$root/deploy/parts/$p.obj
  doc=$("$bin" verify-graph "$f" --grid 4 --sample "$sample" --friction 0.1 \
    --jaw-error "$jaw" --pin-error "$jaw" --tolerance-mm "$tol" --json - 2>/dev/null)
  echo "$doc" | jq -r --arg p "$p" '
    def median: sort | if length == 0 then null else .[(length / 2 | floor)] end;
    [.edges[] | select(.outcome == "reached")] as $r
    | "| \($p) | \(.reached) | \(.friction_survivors[0].edges) | \(.friction_survivors[1].edges) | \(.friction_survivors[2].edges) | \(.survivors) | \([$r[].sensitivity] | median | . * 100 | round / 100) | \([$r[] | .friction_tolerance // 99] | median | . * 1000 | round / 1000) |"'
done

echo
echo "## plan lengths (K = 4, $pairs pairs per part, jaw window and error $jaw mm, exact pins, tolerance $tol mm)"
echo "| part | pairs | nominal steps | robust μ 0.05 | robust μ 0.1 | robust μ 0.2 |"
echo "|---|---|---|---|---|---|"
for p in "${parts[@]}"; do
  f=$root/deploy/parts/$p.obj
  art=$(mktemp --suffix=.graph)
  "$bin" graph "$f" --grid 4 --artifact "$art" >/dev/null 2>&1
  nodes=$("$bin" graph "$f" --grid 4 --artifact "$art" --json - 2>/dev/null | jq .nodes)
  step=$(( nodes / (pairs * 4) + 1 ))
  found=0; nominal=0; declare -A sum=([0.05]=0 [0.1]=0 [0.2]=0) none=([0.05]=0 [0.1]=0 [0.2]=0)
  for ((s = 0; s < nodes && found < pairs; s += step)); do
    goal=$("$bin" plan "$f" --grid 4 --artifact "$art" --reach "$s" --json - 2>/dev/null \
      | jq '.nodes | if length > 1 then .[-1] else empty end')
    [ -n "$goal" ] || continue
    n=$("$bin" plan "$f" --grid 4 --artifact "$art" --from "$s" --to "$goal" --json - 2>/dev/null \
      | jq '.steps | length')
    [ "$n" -ge 2 ] || continue
    found=$((found + 1)); nominal=$((nominal + n))
    for mu in 0.05 0.1 0.2; do
      if r=$("$bin" plan "$f" --grid 4 --artifact "$art" --from "$s" --to "$goal" --robust \
          --friction "$mu" --jaw-error "$jaw" --pin-error 0 --tolerance-mm "$tol" --json - 2>/dev/null); then
        sum[$mu]=$(( ${sum[$mu]} + $(echo "$r" | jq '.steps | length') ))
      else
        none[$mu]=$(( ${none[$mu]} + 1 ))
      fi
    done
  done
  cell() { echo "${sum[$1]} steps, ${none[$1]} without a plan"; }
  echo "| $p | $found | $nominal | $(cell 0.05) | $(cell 0.1) | $(cell 0.2) |"
  rm -f "$art"
done

#!/usr/bin/env bash
# A CAD job through a running cell against the same job in-process, alternating:
# `pingrip submit PART` (enumeration on the grasp-enum instances, graph on graph-build,
# until the client holds the graph) and `pingrip graph PART` (enumeration and build in
# one process), wall time of each command. Before every run it waits until both cores
# have been at least 95 % idle for 0.5 s, so neither side pays for what the other left
# running (the cell's artifact, shard files and indexing go on after its job).
#
# Usage: start a cell first (`pingrip up` in another shell, release build), then
#   tests/benches/cad_cell.sh [RUNS] PART...      e.g. tests/benches/cad_cell.sh 8 hex_nut
# PART names a file deploy/parts/cad/PART.stl. Prints one line per run and the medians.
set -euo pipefail
cd "$(dirname "$0")/../.."
. tests/benches/idle.sh
bin=target/release/pingrip
runs=6
if [[ ${1:-} =~ ^[0-9]+$ ]]; then runs=$1; shift; fi
for part in "$@"; do
  f=deploy/parts/cad/$part.stl
  cells=(); locals=()
  for run in $(seq "$runs"); do
    idle; c=$(wall "$bin" submit "$f")
    idle; l=$(wall "$bin" graph "$f")
    echo "$part run $run: cell $c s, in-process $l s"
    cells+=("$c"); locals+=("$l")
  done
  mc=$(printf '%s\n' "${cells[@]}" | median)
  ml=$(printf '%s\n' "${locals[@]}" | median)
  echo "$part: medians cell $mc s, in-process $ml s, cell/in-process $(echo "scale=4; $mc / $ml" | bc)"
done

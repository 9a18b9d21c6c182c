#!/usr/bin/env bash
# Two builds of the cell on one CAD job, alternating: for each run, cell A is started
# fresh, takes `pingrip submit PART` once and is stopped, then `pingrip graph PART` runs
# in-process; then the same with cell B. Every command starts once both cores have been
# at least 95 % idle for 0.5 s. Each cell's log (RUST_LOG as given, e.g.
# "info,pingrip_grasp_enum=debug" for the shards' times) goes to $LOGS/<A|B>-<run>.log.
#
# Usage: tests/benches/cell_ab.sh DIR_A DIR_B PART [RUNS]
#   DIR_A, DIR_B: directories holding `pingrip` and the service binaries (release), e.g.
#   a copy of target/release built at another commit. PART names deploy/parts/cad/PART.stl.
#   The cells use deploy/pingrip.toml (so no other cell may run).
set -euo pipefail
cd "$(dirname "$0")/../.."
. tests/benches/idle.sh
a=$1 b=$2 part=$3 runs=${4:-5}
logs=${LOGS:-/tmp}
cli=target/release/pingrip
for run in $(seq "$runs"); do
  for side in A B; do
    dir=$a; [[ $side == B ]] && dir=$b
    ("$dir/pingrip" up > "$logs/$side-$run.log" 2>&1 &)
    until "$cli" status 2>/dev/null | grep -q "actuator.*Running"; do sleep 0.2; done
    sleep 1; idle
    c=$(wall "$cli" submit "deploy/parts/cad/$part.stl")
    pkill -TERM -f pingrip-supervisor
    while pgrep -f pingrip-supervisor > /dev/null; do sleep 0.2; done
    idle
    l=$(wall "$cli" graph "deploy/parts/cad/$part.stl")
    echo "$part run $run $side: cell $c s, in-process $l s"
  done
done

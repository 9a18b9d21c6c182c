#!/usr/bin/env bash
# The CAD-fixture table of BENCHMARKS.md: `pingrip grasps` on every part of
# deploy/parts/cad on the default cell (8×8, H = 10), one run each, with its peak RSS;
# then `pingrip graph` where the enumeration finished with feasible grasps.
# Usage: shared/planner/benches/cad_table.sh [MAX_SECONDS]   (after a release build)
set -euo pipefail
cd "$(dirname "$0")/../../.."
bin=target/release/pingrip
max=${1:-120}
echo "| part | triangles | planar faces | bottoms | face triples (paper) | spanning | grasps | feasible | time (s) | peak RSS (MiB) | graph nodes | graph edges | graph build (s) | graph peak RSS (MiB) | note |"
echo "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|"
for stl in deploy/parts/cad/*.stl; do
  out=$(mktemp)
  /usr/bin/time -f "%M %e" -o "$out.time" "$bin" grasps "$stl" --max-seconds "$max" >"$out" 2>/dev/null || true
  read -r rss wall <"$out.time"
  : >"$out.graph"
  echo "0 0" >"$out.gtime"
  if ! grep -q PARTIAL "$out" && ! grep -qE "^ total +[0-9]+ +0 " "$out"; then
    /usr/bin/time -f "%M %e" -o "$out.gtime" "$bin" graph "$stl" --max-seconds "$max" >"$out.graph" 2>/dev/null || true
  fi
  read -r grss gwall <"$out.gtime"
  python3 - "$stl" "$out" "$rss" "$wall" "$out.graph" "$grss" <<'PY'
import re, sys
name, path, rss, wall, gpath, grss = sys.argv[1].split('/')[-1], sys.argv[2], int(sys.argv[3]), sys.argv[4], sys.argv[5], int(sys.argv[6])
t = open(path).read()
gt = open(gpath).read()
m = re.search(r"(\d+) triangles, (\d+) planar faces after merging, \d+ convex faces, (\d+) bottom", t)
w = re.search(r"face triples \((\d+) positively spanning\)", t)
q = re.search(r"pin faces over the bottoms, (\d+) face triples", t)
tot = re.search(r"^ total\s+(\d+)\s+(\d+)", t, re.M)
el = re.search(r"enumerate ([0-9.]+) s", t)
note = "partial: " + re.search(r"PARTIAL: stopped by the ([^,]+)", t).group(1) if "PARTIAL" in t else ""
rep = re.search(r"^repairs: (.*)$", t, re.M)
if rep: note = (note + "; " if note else "") + "repairs: " + rep.group(1)
gr = re.search(r"^graph: +\d+ prototypes \(layers\), (\d+) nodes, (\d+) edges", gt, re.M)
gtimes = re.search(r"ICS ([0-9.]+) s, nodes ([0-9.]+) s, edges ([0-9.]+) s", gt)
build = f"{sum(float(x) for x in gtimes.groups()):.3f}" if gtimes else "–"
g = lambda x, i=1: x.group(i) if x else "?"
gn = lambda x, i: x.group(i) if x else "–"
print(f"| {name} | {g(m)} | {g(m,2)} | {g(m,3)} | {g(q)} | {g(w)} | {g(tot)} | {g(tot,2)} | {g(el)} | {rss//1024} | {gn(gr,1)} | {gn(gr,2)} | {build} | {grss//1024 if gr else '–'} | {note} |")
PY
  rm -f "$out" "$out.time" "$out.graph" "$out.gtime"
done

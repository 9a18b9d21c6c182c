# Helpers the CAD cell benches source: `idle` waits until both cores have been at least
# 95 % idle for 0.5 s; `wall CMD...` runs CMD (output dropped) and prints its wall time
# in seconds; `median` prints the median of the numbers on stdin.
idle() {
  local a b busy total
  while true; do
    read -r -a a < <(head -1 /proc/stat)
    sleep 0.5
    read -r -a b < <(head -1 /proc/stat)
    # user nice system idle iowait irq softirq steal
    busy=$(( (b[1]+b[2]+b[3]+b[6]+b[7]+b[8]) - (a[1]+a[2]+a[3]+a[6]+a[7]+a[8]) ))
    total=$(( busy + (b[4]+b[5]) - (a[4]+a[5]) ))
    (( total > 0 && busy * 100 / total < 5 )) && return
  done
}
wall() { local t0 t1; t0=$(date +%s.%N); "$@" > /dev/null 2>&1; t1=$(date +%s.%N); echo "$t1 - $t0" | bc; }
median() { sort -g | awk '{v[NR]=$1} END {print (NR % 2) ? v[(NR+1)/2] : (v[NR/2] + v[NR/2+1]) / 2}'; }

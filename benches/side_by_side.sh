#!/usr/bin/env bash
# Side-by-side timing of two meha-explore builds, alternately, on the same machine in one run
# (the README's "Where it stands" tables). A shared VM's speed drifts by tens of percent
# between hours, so only figures from one run of this script compare.
#
#   benches/side_by_side.sh BEFORE_BIN AFTER_BIN ROUNDS FILE.toml [FILE.toml ...]
#
# e.g. build each tree with `cargo build --release -p meha-explore`, copy the binaries, then
#   benches/side_by_side.sh /tmp/meha-before /tmp/meha-after 2 examples/quick.toml examples/grid.toml
#
# For each file and round it runs before and after (`--out DIR --quiet --force`; before first
# in odd rounds, after first in even ones, so use an even ROUNDS on a drifting VM), times each
# with /usr/bin/time (wall, user + system CPU, peak RSS) and reads summary.json's
# run.wall_time_s (which stops before report.html) and run.simulations_per_s. It prints one
# line per run and, per file, a markdown row of the medians (wall (summary) / CPU /
# simulations/s / peak RSS) and whether the last pair's designs.csv and pareto.csv are
# byte-equal. Each run's output is deleted after it is read (grid.toml writes ~1.3 GB; a
# pile of dirty pages from earlier runs slows the next run's writes).
set -euo pipefail
if [ $# -lt 4 ]; then
  sed -n '5,6p' "$0" >&2
  exit 2
fi
before=$1 after=$2 rounds=$3
shift 3
for bin in "$before" "$after"; do
  [ -x "$bin" ] || { echo "side_by_side: $bin: not an executable" >&2; exit 2; }
done
case $rounds in '' | *[!0-9]* | 0) echo "side_by_side: ROUNDS = '$rounds': a whole number >= 1" >&2; exit 2 ;; esac
[ -x /usr/bin/time ] || { echo "side_by_side: /usr/bin/time missing (Debian: apt-get install time)" >&2; exit 2; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

median() { sort -g | awk '{a[NR] = $1} END {if (NR % 2) print a[(NR + 1) / 2]; else print (a[NR / 2] + a[NR / 2 + 1]) / 2}'; }

one() { # one TAG BIN FILE -> appends "wall cpu summary_wall sims_per_s rss_mb" to $work/TAG
  local tag=$1 bin=$2 file=$3 out=$work/out_$1
  rm -rf "$out"
  /usr/bin/time -f "%e %U %S %M" -o "$work/time" "$bin" "$file" --out "$out" --quiet --force >/dev/null
  read -r wall user sys rss_kb <"$work/time"
  local rss_mb=$((rss_kb / 1024))
  local summary
  summary=$(python3 -c 'import json, sys; r = json.load(open(sys.argv[1]))["run"]; print("%.2f %.0f" % (r["wall_time_s"], r["simulations_per_s"]))' "$out/summary.json")
  local cpu
  cpu=$(awk -v u="$user" -v s="$sys" 'BEGIN {printf "%.2f", u + s}')
  echo "$wall $cpu $summary $rss_mb" >>"$work/$tag"
  printf '%-6s %-28s wall %7.2f s  cpu %7.2f s  summary %s s, %s simulations/s  peak RSS %s MB  (load %s)\n' \
    "$tag" "$(basename "$file")" "$wall" "$cpu" ${summary} "$rss_mb" "$(cut -d' ' -f1 /proc/loadavg)"
}

for file in "$@"; do
  [ -f "$file" ] || { echo "side_by_side: $file: no such file" >&2; exit 2; }
  rm -f "$work/before" "$work/after"
  for r in $(seq "$rounds"); do
    # ABBA: odd rounds run before first, even rounds after first, so that a VM whose speed
    # drifts steadily during the run favours neither side.
    if [ $((r % 2)) = 1 ]; then
      one before "$before" "$file"
      one after "$after" "$file"
    else
      one after "$after" "$file"
      one before "$before" "$file"
    fi
    same=yes
    for f in designs.csv pareto.csv; do
      if [ -f "$work/out_before/$f" ] || [ -f "$work/out_after/$f" ]; then
        cmp -s "$work/out_before/$f" "$work/out_after/$f" || same=no
      fi
    done
    rm -rf "$work/out_before" "$work/out_after"
  done
  row=""
  for side in before after; do
    w=$(cut -d' ' -f1 "$work/$side" | median)
    c=$(cut -d' ' -f2 "$work/$side" | median)
    s=$(cut -d' ' -f3 "$work/$side" | median)
    r=$(cut -d' ' -f4 "$work/$side" | median)
    m=$(cut -d' ' -f5 "$work/$side" | median)
    row="$row | $w ($s) / $c / $r / $m MB"
    eval "wall_$side=$w"
  done
  change=$(awk -v b="$wall_before" -v a="$wall_after" 'BEGIN {printf "%+.1f %%", 100 * (a / b - 1)}')
  echo "| \`$(basename "$file")\`, median of $rounds$row | $change wall | outputs byte-equal: $same |"
done

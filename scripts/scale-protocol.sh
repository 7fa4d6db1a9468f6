#!/usr/bin/env bash
# The scale protocol: marrt's default algorithm against lacam3 on the Moving AI maps of
# data/movingai/, scenarios random-1..5, one agent ladder per map (LADDER below, the one place
# it is written), 10 s per solve, one thread per solve.
#
# Usage: scripts/scale-protocol.sh [options] OUT_DIR
#   --only lacam3|marrt   run one side only (default: both, lacam3 first)
#   --lacam3 BIN          lacam3 binary (default /tmp/lacam3/lacam3; build it from
#                         github.com/Kei18/lacam3 with CMake: cmake -B build && make -C build)
#   --marrt BIN           marrt binary (default target/release/marrt)
#   --scenarios LIST      random scenario numbers, comma-separated (default 1,2,3,4,5)
#   --maps LIST           maps, comma-separated (default every map of LADDER)
#   --first-rung          only the first rung of each map's ladder (a smoke run)
#   --time-limit S        seconds per solve (default 10)
#   --separations LIST    marrt's separations, comma-separated (default 0.5,0.8)
#   --threads N           marrt solves run at once, each on one thread (default 2)
#   --paired              side by side in one run: each instance's lacam3 run and marrt solve
#                         (at the first of --separations) start together, one per core, and
#                         the next instance starts when both have ended; the other
#                         separations follow as usual
#
# Writes, under OUT_DIR:
#   lacam3/MAP/random-K/N.txt   lacam3's output for each instance (one process at a time,
#                               --no-multi-thread); lacam3/MAP/random-K/N.wall its wall seconds
#   marrt-SEP/                  `marrt experiment --suite movingai` at that separation:
#                               results.jsonl, scale.md, scale-success.svg, scale-cost.svg
# Resumable: a lacam3 instance whose output exists is skipped (outputs are written to a
# temporary name and moved into place when lacam3 exits), and marrt runs with --resume.
# Compare the two sides with scripts/scale-compare.py OUT_DIR.
set -euo pipefail

# MAP=rungs. Rungs stay within each scenario's size (random-32-32-10 461, random-32-32-20 409,
# room-32-32-4 341, maze-32-32-2 333, empty-32-32 512, warehouse and den312d 1000), four or five
# per map, so that marrt's side at both separations (2 x 140 solves x 10 s on 2 cores) takes
# about 25 minutes.
LADDER=(
  "random-32-32-10=100,200,300,400"
  "random-32-32-20=100,200,300,400"
  "room-32-32-4=100,200,300"
  "maze-32-32-2=50,100,200,300"
  "empty-32-32=100,200,300,400,500"
  "warehouse-10-20-10-2-1=250,500,750,1000"
  "den312d=250,500,750,1000"
)

here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
only=both
lacam3=/tmp/lacam3/lacam3
marrt=$here/target/release/marrt
scenarios=1,2,3,4,5
maps=
first_rung=0
limit=10
separations=0.5,0.8
threads=2
paired=0
out=

die() { echo "scale-protocol.sh: $*" >&2; exit 2; }
while [ $# -gt 0 ]; do
  case $1 in
    --only) only=${2:?--only needs lacam3 or marrt}; shift 2 ;;
    --lacam3) lacam3=${2:?}; shift 2 ;;
    --marrt) marrt=${2:?}; shift 2 ;;
    --scenarios) scenarios=${2:?}; shift 2 ;;
    --maps) maps=${2:?}; shift 2 ;;
    --first-rung) first_rung=1; shift ;;
    --time-limit) limit=${2:?}; shift 2 ;;
    --separations) separations=${2:?}; shift 2 ;;
    --threads) threads=${2:?}; shift 2 ;;
    --paired) paired=1; shift ;;
    -h|--help) sed -n '2,/^set -euo/p' "$0" | sed '$d; s/^# \{0,1\}//'; exit 0 ;;
    -*) die "unknown option $1 (see --help)" ;;
    *) [ -z "$out" ] || die "one OUT_DIR only, got $out and $1"; out=$1; shift ;;
  esac
done
[ -n "$out" ] || die "missing OUT_DIR (see --help)"
case $only in both|lacam3|marrt) ;; *) die "--only takes lacam3 or marrt, not $only" ;; esac
[ "$paired" = 0 ] || [ "$only" = both ] || die "--paired runs both sides; drop --only"
data=$here/data/movingai
mkdir -p "$out"
out=$(cd "$out" && pwd)

# Prints "MAP RUNGS" lines for the maps asked for, RUNGS comma-separated.
ladder() {
  local entry map rungs
  for entry in "${LADDER[@]}"; do
    map=${entry%%=*}
    rungs=${entry#*=}
    if [ -n "$maps" ] && [[ ",$maps," != *",$map,"* ]]; then continue; fi
    [ "$first_rung" = 1 ] && rungs=${rungs%%,*}
    echo "$map $rungs"
  done
}
[ -n "$(ladder)" ] || die "--maps $maps: none of them is in the ladder"

# lacam3 on MAP random-K with N agents, unless its output exists.
lacam3_one() {
  local map=$1 k=$2 n=$3 dir txt start
  dir=$out/lacam3/$map/random-$k
  txt=$dir/$n.txt
  [ -s "$txt" ] && return 0
  mkdir -p "$dir"
  echo "lacam3 $map random-$k $n agents" >&2
  start=$(date +%s.%N)
  # lacam3 exits non-zero when it finds no plan; its output still says solved=0.
  "$lacam3" -m "$data/$map/$map.map" -i "$data/$map/$map-random-$k.scen" -N "$n" \
    -t "$limit" --no-multi-thread -o "$txt.tmp" --verbose 0 > /dev/null || true
  echo "$(date +%s.%N) - $start" | bc > "$dir/$n.wall"
  [ -s "$txt.tmp" ] || echo "solved=0" > "$txt.tmp"
  mv "$txt.tmp" "$txt"
}

check_lacam3() {
  [ -x "$lacam3" ] || die "no lacam3 at $lacam3 (build it from github.com/Kei18/lacam3 with CMake, or pass --lacam3 BIN)"
}

run_lacam3() {
  check_lacam3
  local map rungs k n
  while read -r map rungs; do
    for k in ${scenarios//,/ }; do
      for n in ${rungs//,/ }; do
        lacam3_one "$map" "$k" "$n"
      done
    done
  done < <(ladder)
}

# `marrt experiment` on MAP with RUNGS at separation SEP, JOBS solves at once.
marrt_map() {
  local map=$1 rungs=$2 sep=$3 jobs=$4 scen=${5:-$scenarios}
  "$marrt" experiment --suite movingai --movingai-dir "$data" --maps "$map" \
    --scenarios "$scen" --ladder "$rungs" --separation "$sep" \
    --algorithms auto --time-limit "${limit}s" --threads "$jobs" \
    --progress plain --resume --out "$out/marrt-$sep" > /dev/null
}

check_marrt() {
  [ -x "$marrt" ] || die "no marrt at $marrt (cargo build --release)"
}

run_marrt() {
  check_marrt
  local sep map rungs
  for sep in ${separations//,/ }; do
    # One `experiment` per map (each map has its own ladder), all into one output directory:
    # with --resume each adds its solves to results.jsonl, and the last one's report covers all.
    while read -r map rungs; do
      marrt_map "$map" "$rungs" "$sep" "$threads"
    done < <(ladder)
  done
}

# Each instance's lacam3 run and marrt solve at the first separation at the same time, so
# both see the same machine; then the other separations as in run_marrt.
run_paired() {
  check_lacam3
  check_marrt
  local first=${separations%%,*} rest sep map rungs k n
  while read -r map rungs; do
    for k in ${scenarios//,/ }; do
      for n in ${rungs//,/ }; do
        lacam3_one "$map" "$k" "$n" &
        marrt_map "$map" "$n" "$first" 1 "$k"
        wait
      done
    done
  done < <(ladder)
  [ "$separations" = "$first" ] && return 0
  rest=${separations#*,}
  for sep in ${rest//,/ }; do
    while read -r map rungs; do
      marrt_map "$map" "$rungs" "$sep" "$threads"
    done < <(ladder)
  done
}

case $only in
  both) if [ "$paired" = 1 ]; then run_paired; else run_lacam3; run_marrt; fi ;;
  lacam3) run_lacam3 ;;
  marrt) run_marrt ;;
esac

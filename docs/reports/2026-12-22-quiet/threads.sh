#!/usr/bin/env bash
# Two threads against one inside a solve, on four dense instances (>= 500 agents), alone on
# the machine: marrt `auto` and `-a lns -P warm_start=lacam` at --threads 1 and 2 (alternating,
# ROUNDS rounds), and lacam3 with and without its own multi-threading; 10 s each, 0.5.
# Usage: threads.sh MARRT LACAM3 OUT_DIR   (run from the repository's root)
set -u
m=$1 l3=$2 out=$3; rounds=${ROUNDS:-2}; mkdir -p "$out"
D=data/movingai
inst=(
  "warehouse-10-20-10-2-1 random-1 1000"
  "warehouse-10-20-10-2-1 random-2 1000"
  "den312d random-1 750"
  "empty-32-32 random-1 500"
)
T="/usr/bin/time -f %e,%M"
for r in $(seq 1 "$rounds"); do
  for i in "${inst[@]}"; do
    set -- $i; map=$D/$1/$1.map scen=$D/$1/$1-$2.scen n=$3 tag=$1-$2-$3
    for th in 1 2; do
      for a in auto lns; do
        extra=(); [ $a = lns ] && extra=(-P warm_start=lacam)
        $T -o "$out/$tag-$a-t$th-r$r.time" "$m" solve --map "$map" --scen "$scen" --agents "$n" \
          --separation 0.5 --time-limit 10s --threads "$th" -a $a "${extra[@]}" \
          > "$out/$tag-$a-t$th-r$r.json" 2> "$out/$tag-$a-t$th-r$r.err"
      done
    done
    if [ "$r" = 1 ]; then
      for mt in single multi; do
        flag=(); [ $mt = single ] && flag=(--no-multi-thread)
        $T -o "$out/$tag-lacam3-$mt.time" "$l3" -m "$map" -i "$scen" -N "$n" -t 10 "${flag[@]}" \
          -o "$out/$tag-lacam3-$mt.txt" > /dev/null 2>&1
      done
    fi
  done
done

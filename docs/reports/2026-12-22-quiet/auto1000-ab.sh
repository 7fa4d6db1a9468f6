#!/usr/bin/env bash
# `auto` at 1000 agents, two binaries side by side: for each instance of auto1000.json (and
# each round), A and B solve it at once, one per core; 10 s, one thread, 0.5.
# Usage (from the repository's root): auto1000-ab.sh A B OUT_DIR [ROUNDS]
set -u
a=$1 b=$2 out=$3 rounds=${4:-2}; mkdir -p "$out"
D=data/movingai
for r in $(seq 1 "$rounds"); do
  for map in warehouse-10-20-10-2-1 den312d; do for k in 1 2 3 4 5; do
    args=(solve --map "$D/$map/$map.map" --scen "$D/$map/$map-random-$k.scen" --agents 1000
          --separation 0.5 --time-limit 10s --threads 1)
    "$a" "${args[@]}" > "$out/A-$map-$k-r$r.json" &
    "$b" "${args[@]}" > "$out/B-$map-$k-r$r.json"
    wait
  done; done
done
python3 "$(dirname "$0")/auto1000-ab.py" "$out"

#!/bin/sh
# Round 2: `auto` at 0.8, 10 s, one thread, on the 15 worst instances of round 1, the base
# binary and the new one alternating per instance; every plan checked with `marrt validate`.
# Usage: auto15.sh BASE_BIN NEW_BIN OUT_DIR   (run from the repository root, under
# `flock /work/plan/measure.lock`)
set -eu
base=$1 new=$2 out=$3
mkdir -p "$out"
: > "$out/base.jsonl"; : > "$out/new.jsonl"
uptime > "$out/load.txt"
while read -r map k n; do
  m=data/movingai/$map/$map.map s=data/movingai/$map/$map-random-$k.scen
  for who in base new; do
    eval bin=\$$who
    "$bin" solve --map "$m" --scen "$s" --agents "$n" -a auto --separation 0.8 \
      --time-limit 10s --threads 1 > "$out/one.jsonl"
    "$bin" validate --map "$m" --scen "$s" --agents "$n" "$out/one.jsonl" >> "$out/validate.txt" 2>&1
    python3 -c 'import json,sys; d=json.loads(open(sys.argv[1]).readline()); d.pop("paths",None); d["instance"]=sys.argv[2]; print(json.dumps(d))' \
      "$out/one.jsonl" "$map random-$k $n" >> "$out/$who.jsonl"
  done
  uptime >> "$out/load.txt"
done <<LIST
den312d 1 500
den312d 1 750
maze-32-32-2 1 200
maze-32-32-2 1 300
room-32-32-4 1 300
random-32-32-20 1 400
empty-32-32 1 500
empty-32-32 2 500
random-32-32-10 1 400
random-32-32-10 2 400
warehouse-10-20-10-2-1 1 1000
empty-32-32 1 400
random-32-32-20 1 300
room-32-32-4 1 200
random-32-32-10 3 300
LIST
rm -f "$out/one.jsonl"

#!/usr/bin/env bash
# A/B of two option sets on the four dense instances of the threads measurement, 0.5, 10 s
# unless the options give a --time-limit:
# for each seed and instance, A then B, one solve at a time (each may use both cores).
# Usage (from the repository's root): ab.sh MARRT OUT_DIR "A_OPTIONS" "B_OPTIONS" "SEEDS"
# ALGARGS (default `-a lns -P warm_start=lacam`) picks the algorithm.
set -u
m=$1 out=$2 pa=$3 pb=$4 seeds=$5; mkdir -p "$out"
D=data/movingai
inst=("warehouse-10-20-10-2-1 random-1 1000" "warehouse-10-20-10-2-1 random-2 1000"
      "den312d random-1 750" "empty-32-32 random-1 500")
for s in $seeds; do for i in "${inst[@]}"; do
  set -- $i; map=$D/$1/$1.map scen=$D/$1/$1-$2.scen n=$3 tag=$1-$2-$3
  for v in A B; do p=$pa; [ $v = B ] && p=$pb
    tl=(--time-limit 10s); [[ "$p" == *--time-limit* ]] && tl=()
    # shellcheck disable=SC2086
    "$m" solve --map "$map" --scen "$scen" --agents "$n" --separation 0.5 "${tl[@]}" \
      --seed "$s" ${ALGARGS:--a lns -P warm_start=lacam} $p | python3 -c "
import json, sys
r = json.loads(sys.stdin.readline()); s = r['stats']
print(json.dumps({'v': '$v', 'tag': '$tag', 'seed': $s, 'cost': r['cost'], 'lb': r['lower_bound'],
    'it': s.get('lns_iterations', 0), 'exp': s.get('lns_expansions'), 'sync': s.get('lns_catch_up_work'),
    'wait': s.get('lns_wait_ms'), 'adopted': s.get('lns_adopted'), 'merged': s.get('lns_merged'),
    'time_by': s.get('time_ms_by')}))" >> "$out/results.jsonl"
  done
done; done
python3 "$(dirname "$0")/ab.py" "$out/results.jsonl"

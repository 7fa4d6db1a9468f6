#!/bin/bash
# Whether two binaries make the same plans: LaCAM* on bundled instances under iteration caps
# (so each run is a function of its settings), both binaries in turn; prints status, cost,
# expansions and a hash of the paths, one line per run, BASE's line first.
# Usage (from the repository's root): BASE=old-marrt NEW=new-marrt same-plans.sh
B=${BASE:?the binary before}; N=${NEW:-target/release/marrt}; D=data/movingai
run() { "$@" --time-limit 120s --threads 1 --seed 3 2>/dev/null | python3 -c "
import sys,json,hashlib
d=json.loads(sys.stdin.read()); print(d['status'],d.get('cost'),d['stats'].get('expansions'),hashlib.md5(json.dumps(d.get('paths')).encode()).hexdigest()[:10])"; }
for cfg in "den312d 500 0.5 -P draws=1 -P guide=false" "den312d 300 0.8" "warehouse-10-20-10-2-1 800 0.5" "empty-32-32 400 0.8 -P draws=3" "maze-32-32-2 100 0.5 -P anytime=false"; do
  set -- $cfg; m=$1 n=$2 sep=$3; shift 3
  for bin in $B $N; do run $bin solve --map $D/$m/$m.map --scen $D/$m/$m-random-1.scen --agents $n --separation $sep -a lacam --max-iterations 3000 "$@"; done
done

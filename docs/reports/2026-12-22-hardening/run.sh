#!/bin/bash
# Before/after table for issue 24. B = baseline 9eae8f8, N = this branch.
B=/work/baseline/marrt-9eae8f8
N=${N:-/tmp/marrt-new}
W=/tmp/m/work; rm -rf $W; mkdir -p $W/inst; cd $W
cp /work/wt/harden/data/examples/swap.json inst/
T="/usr/bin/time -f rc=%x,wall=%es,maxrss=%MKB"
echo "machine: $(nproc) cores; $(uptime)"
for bin in B N; do
  M=${!bin}; echo "===== $bin $M"
  echo "--- row1: batch inst --out /dev/full --resume (ulimit -v 6 GB, timeout 60 s)"
  ( ulimit -v 6000000; timeout 60 $T $M batch inst -a seq --out /dev/full --resume --progress off ) 2>&1 | tail -2
  echo "--- row2: stream < /dev/zero (timeout 20 s); first stdout line"
  ( ulimit -v 6000000; timeout 20 $T $M stream -a seq < /dev/zero > row2.out ) 2>&1 | tail -2; head -c 300 row2.out; echo
  echo "--- row3: one loop (inst/loop -> ..)"
  rm -rf l1 && mkdir l1 && cp inst/swap.json l1/ && ln -s .. l1/loop
  rm -f r3.jsonl; ( timeout 60 $T $M batch l1 -a seq --out r3.jsonl --progress off ) 2>&1 | tail -2; echo "lines: $(wc -l < r3.jsonl)"
  echo "--- row3: two loops (timeout 20 s)"
  rm -rf l2 && mkdir l2 && cp inst/swap.json l2/ && ln -s .. l2/a && ln -s .. l2/b
  rm -f r3b.jsonl; ( ulimit -v 6000000; timeout -s KILL 20 $T $M batch l2 -a seq --out r3b.jsonl --progress off ) 2>&1 | tail -2; echo "lines: $( [ -f r3b.jsonl ] && wc -l < r3b.jsonl)"
  for n in 2048 4096; do
    echo "--- row4: $n^2 open, 300 agents, lacam, --time-limit 2s, batch (one task)"
    rm -f r4.jsonl; ( timeout 120 $T $M batch /tmp/big/open$n.scen --agents 300 -a lacam --time-limit 2s --threads 1 --out r4.jsonl --progress off ) 2>&1 | tail -1
    grep -o '"status":"[a-z]*"\|"time_ms":[0-9.]*' r4.jsonl | tr '\n' ' '; echo
    echo "--- row4: $n^2 open, 300 agents, lacam, --time-limit 2s, solve"
    ( timeout 120 $T $M solve --map /tmp/big/open$n.map --scen /tmp/big/open$n.scen --agents 300 -a lacam --time-limit 2s --threads 1 > r4s.out ) 2>&1 | tail -1
    grep -o '"status":"[a-z]*"\|"time_ms":[0-9.]*' r4s.out | tr '\n' ' '; echo
  done
  echo "--- row4: SIGTERM 3 s into a 4096^2 300-agent run with --time-limit 30s"
  rm -f r4t.jsonl; $M batch /tmp/big/open4096.scen --agents 300 -a lacam --time-limit 30s --threads 1 --out r4t.jsonl --progress off 2>/dev/null & pid=$!
  sleep 3; t0=$(date +%s.%N); kill -TERM $pid; wait $pid; rc=$?; t1=$(date +%s.%N); echo "rc=$rc, signal to exit: $(awk "BEGIN{print $t1-$t0}") s"
  echo "--- row5: 50 000-agent JSON instance, solve -a seq --time-limit 1s"
  ( timeout 120 $T $M solve /tmp/big/k50000.json -a seq --time-limit 1s --threads 1 > r5.out ) 2>&1 | tail -1
  grep -o '"status":"[a-z]*"\|"time_ms":[0-9.]*' r5.out | tr '\n' ' '; echo
  echo "--- row6: solve / stream / gen --jsonl > /dev/full"
  $M solve inst/swap.json -a seq > /dev/full 2>e6; echo "solve rc=$? $(cat e6)"
  $M gen --sizes 10 --agents 1 --per-cell 2 --jsonl > /dev/full 2>e6; echo "gen rc=$? $(cat e6)"
  $M gen --sizes 10 --agents 1 --per-cell 2 --jsonl | $M stream -a seq > /dev/full 2>e6; echo "stream rc=$? $(cat e6)"
  echo "--- row8: resume after fixing an input that gave an error line"
  rm -rf i8 r8.jsonl; mkdir i8; cp inst/swap.json i8/a.json; echo '{"map": [' > i8/b.json
  $M batch i8 -a lacam --out r8.jsonl --progress off 2>&1 | tail -1
  cp inst/swap.json i8/b.json; $M batch i8 -a lacam --out r8.jsonl --resume --progress off 2>&1 | tail -1
  echo "lines: $(wc -l < r8.jsonl); statuses: $(grep -o '"status":"[a-z]*"' r8.jsonl | tr '\n' ' ')"
  echo "--- row9: two batch --resume at once on one file (40 tasks)"
  rm -rf i9 r9.jsonl; mkdir i9; for i in $(seq -w 1 40); do echo '{"map": [".."], "agents": [{"start": [0, 0], "goal": [1, 0]}, {"start": [1, 0], "goal": [0, 0]}]}' > i9/c$i.json; done
  ($M batch i9 -a marrt --time-limit 50ms --threads 1 --out r9.jsonl --resume --progress off 2>e9a; echo "first rc=$? $(tail -1 e9a)") &
  ($M batch i9 -a marrt --time-limit 50ms --threads 1 --out r9.jsonl --resume --progress off 2>e9b; echo "second rc=$? $(tail -1 e9b)") &
  wait; echo "lines: $(wc -l < r9.jsonl), distinct keys: $(grep -o '"key":"[^"]*"' r9.jsonl | sort -u | wc -l)"
  echo "--- row10: --restarts 1000000000 (ulimit -v 6 GB)"
  ( ulimit -v 6000000; $T $M solve inst/swap.json -a marrt --restarts 1000000000 --time-limit 1s > /dev/null ) 2>&1 | tail -2
  echo "--- row12: -P restart_rate=NaN|inf|-1|1e400 (lacam)"
  for v in NaN inf -1 1e400; do $M solve inst/swap.json -a lacam -P restart_rate=$v > o12 2>/dev/null; echo -n "$v: rc=$? lines=$(wc -l < o12); "; done; echo
  echo "--- row13: --time-limit 5000"
  $M solve inst/swap.json -a lacam --time-limit 5000 2>&1 >/dev/null | head -2; echo "(end of stderr)"
  echo "--- also: missing output dir; file named twice"
  rm -rf nd; $M batch inst -a lacam --out nd/sub/r.jsonl --progress off 2>&1 | head -2
  $M batch inst/swap.json inst/swap.json -a lacam --out d.jsonl 2>&1 | head -1; rm -f d.jsonl
done

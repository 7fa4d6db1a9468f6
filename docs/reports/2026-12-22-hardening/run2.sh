#!/bin/bash
# Round 2 of issue 24: before/after of the rows this round changed.
# B = main before round 2 (merge 8a9b1ec), N = this round's binary.
# The big maps: /tmp/big/open{2048,4096}.{map,scen} as made by run.sh's round (open maps,
# 300-agent random scenarios); swap.json is data/examples/swap.json.
B=${B:-/tmp/h2/marrt-base}
N=${N:-/tmp/h2/marrt-new}
W=/tmp/h2/run2; rm -rf $W; mkdir -p $W; cd $W
cp "$(dirname "$0")/../../../data/examples/swap.json" . 2>/dev/null || cp /work/wt/harden2/data/examples/swap.json .
T="/usr/bin/time -f rc=%x,wall=%es,maxrss=%MKB"
cat > job7.json <<'JOB'
{"sources": [{"files": ["swap.json"]}], "configs": [{"algorithm": "seq", "time_limit": "10ms"}], "repetitions": 10000000}
JOB
echo "machine: $(nproc) cores; $(uptime)"
for bin in B N; do
  M=${!bin}; echo "===== $bin $M"
  echo "--- row10: run job7.json (10^7 tasks) --out /dev/full: peak memory before the first line"
  ( ulimit -v 8000000; $T $M run job7.json --out /dev/full --progress off ) 2>&1 | tail -1
  for n in 2048 4096; do
    echo "--- row4: $n^2 open, 300 agents, lacam, --time-limit 2s, batch (one task)"
    rm -f r4.jsonl; ( timeout 120 $T $M batch /tmp/big/open$n.scen --agents 300 -a lacam --time-limit 2s --threads 1 --out r4.jsonl --progress off ) 2>&1 | tail -1
    grep -o '"status":"[a-z]*"\|"time_ms":[0-9.]*\|"num_agents":[0-9a-z]*' r4.jsonl | tr '\n' ' '; echo
  done
  echo "--- row4: SIGTERM 0.3 s into a 4096^2 300-agent batch (--time-limit 30s): during the load"
  rm -f r4t.jsonl; $M batch /tmp/big/open4096.scen --agents 300 -a lacam --time-limit 30s --threads 1 --out r4t.jsonl --progress off 2>/dev/null & pid=$!
  sleep 0.3; t0=$(date +%s.%N); kill -TERM $pid; wait $pid; rc=$?; t1=$(date +%s.%N); echo "rc=$rc, signal to exit: $(awk "BEGIN{print $t1-$t0}") s"
  echo "--- row2/3: solve - < /dev/zero (ulimit -v 6 GB, timeout 30 s)"
  ( ulimit -v 6000000; timeout 30 $T $M solve - -a seq < /dev/zero > /dev/null ) 2>&1 | tail -2
  echo "--- row2/3: validate swap.json - < /dev/zero (ulimit -v 6 GB, timeout 30 s)"
  ( ulimit -v 6000000; timeout 30 $T $M validate swap.json - < /dev/zero > /dev/null ) 2>&1 | tail -2
done
echo "--- N only: --resume of the 10^7-task job over 1 000 000 done lines (ended by SIGTERM at 30 s)"
$N run job7.json --out r10.jsonl --progress off --threads 1 2>/dev/null & pid=$!
while [ ! -f r10.jsonl ] || [ $(wc -l < r10.jsonl) -lt 1000000 ]; do sleep 1; done; kill -TERM $pid; wait $pid
head -1000000 r10.jsonl > r10b.jsonl; mv r10b.jsonl r10.jsonl; echo "lines: $(wc -l < r10.jsonl)"
( timeout -s TERM 30 $T $N run job7.json --out r10.jsonl --resume --progress off --threads 1 ) 2>&1 | tail -3
echo "lines after: $(wc -l < r10.jsonl), distinct keys: $(grep -o '"key":"[^"]*"' r10.jsonl | sort -u | wc -l)"

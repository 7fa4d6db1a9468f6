#!/usr/bin/env bash
# The 10k ladder: each (map, seed, agents) instance solved by every configuration named in
# CONFIGS, two processes at once (one per core), 30 s each, one thread each.
# Usage: ladder.sh OUT_DIR SCEN_DIR "MAPS" "SEEDS" "SIZES" "CONFIGS"
# CONFIGS: any of new05 new08 old05 lacam lacam3 fast05
# Writes OUT_DIR/CONFIG/MAP-sSEED-N.{out,time}: the solver's output and /usr/bin/time's
# "wall_s peak_kb exit" line.
set -u
out=$1 scen=$2 maps=$3 seeds=$4 sizes=$5 configs=$6
limit=${LIMIT:-30}
new=${NEW:-/tmp/s10k/bin/marrt-new}
old=${OLD:-/tmp/s10k/bin/marrt-old}
mai=/work/shared/movingai
mkdir -p "$out"; jobs=$out/jobs.txt
: > "$jobs"
for m in $maps; do for s in $seeds; do for n in $sizes; do for c in $configs; do
  mkdir -p "$out/$c"
  o=$out/$c/$m-s$s-$n
  [ -s "$o.time" ] && continue
  map=$mai/$m/$m.map sc=$scen/$m-10000-s$s.scen
  case $c in
    new05) cmd="$new solve --map $map --scen $sc --agents $n --separation 0.5 --threads 1 --time-limit ${limit}s" ;;
    new08) cmd="$new solve --map $map --scen $sc --agents $n --separation 0.8 --threads 1 --time-limit ${limit}s" ;;
    old05) cmd="$old solve --map $map --scen $sc --agents $n --separation 0.5 --threads 1 --time-limit ${limit}s" ;;
    fast05) cmd="$new solve --map $map --scen $sc --agents $n --separation 0.5 --threads 1 --time-limit ${limit}s -a lacam -P guide=false -P draws=1 -P anytime=false" ;;
    lacam) cmd="/work/peers/lacam -m $map -i $sc -N $n -t $limit -o $o.out.txt" ;;
    lacam3) cmd="/work/peers/lacam3 -m $map -i $sc -N $n -t $limit --no-multi-thread -o $o.out.txt" ;;
  esac
  echo "/usr/bin/time -o $o.time -f '%e %M %x' $cmd > $o.out 2> $o.err" >> "$jobs"
done; done; done; done
cd /tmp && xargs -P 2 -I{} -d '\n' sh -c '{}' < "$jobs"

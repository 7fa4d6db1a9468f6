#!/bin/sh
# capruns.sh BENCH OUT: equal-cap runs, 1xC, 2xC, 1x2C per instance and seed
B=$1; OUT=$2
S=/work/shared/movingai
for inst in "warehouse-10-20-10-2-1 random-1 1000 3000000" "warehouse-10-20-10-2-1 random-2 1000 3000000" "den312d random-1 750 3000000"; do
  set -- $inst; m=$1; sc=$2; n=$3; c=$4
  for seed in 1 2 3; do
    for tc in "1 $c" "2 $c" "1 $((2*c))"; do
      set -- $tc
      echo "$m $sc $n seed $seed threads $1 cap $2 $(nice -n 5 $B $S/$m/$m.map $S/$m/$m-$sc.scen $n 0.5 $1 600 $2 seed=$seed 2>/dev/null)" >> $OUT
    done
  done
done

#!/bin/bash
# lacam-retime's cheap configuration (no guide paths, one draw) at 0.8 on rungs of the seed-1
# ladder scenarios, 90 s, two runs at once: the tail of each result line (its stats: how long
# each attempt ran and what its plan cost) in OUT/MAP-N.tail, wall and peak in OUT/MAP-N.time.
# Usage: MARRT=marrt OUT=dir SCEN=scenario-dir phases08.sh  (scenarios: marrt gen --agents 10000 --seed 1)
B=${MARRT:?a binary}; O=${OUT:?an output folder}; S=${SCEN:?the scenario folder}
mkdir -p "$O"
for inst in "Berlin_1_256 2000" "den520d 2000" "warehouse-20-40-10-2-2 2000" "Berlin_1_256 4000" "den520d 4000" "warehouse-20-40-10-2-2 6000" "Berlin_1_256 6000" "warehouse-20-40-10-2-2 10000"; do
  set -- $inst
  echo "/usr/bin/time -f '%e %M' -o $O/$1-$2.time $B solve --map ../shared/movingai/$1/$1.map --scen $S/$1-10000-s1.scen --agents $2 --separation 0.8 --threads 1 --time-limit 90s -a lacam-retime -P guide=false -P draws=1 2>/dev/null | tail -c 1200 > $O/$1-$2.tail"
done | xargs -P 2 -I{} -d '\n' sh -c '{}'

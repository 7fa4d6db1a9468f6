#!/usr/bin/env bash
# native_try at scale: lacam-retime's cheap first-plan configuration at 0.8 with native_try on and off, side by side.
out=$1; shift
mkdir -p $out
M=/work/shared/movingai
jobs=$out/jobs.txt; : > $jobs
for m in Berlin_1_256 den520d warehouse-20-40-10-2-2; do for n in "$@"; do for nt in true false; do
 o=$out/$m-$n-nt$nt
 echo "/usr/bin/time -o $o.time -f '%e %M %x' /tmp/s3/bin/marrt-a2 solve --map $M/$m/$m.map --scen /tmp/s3/scen/$m-10000-s1.scen --agents $n --separation 0.8 --threads 1 --time-limit 30s -a lacam-retime -P guide=false -P draws=1 -P anytime=false -P native_try=$nt > $o.out 2> $o.err" >> $jobs
done; done; done
xargs -P 2 -I{} -d '\n' sh -c '{}' < $jobs

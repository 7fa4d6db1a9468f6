#!/usr/bin/env bash
# lacam3 on ab.sh's four instances, 10 s, once with its own multi-threading and once without,
# one solve at a time; prints each one's sum_of_loss.
# Usage (from the repository's root): lacam3.sh LACAM3 OUT_DIR
set -u
l3=$1 out=$2; mkdir -p "$out"
D=data/movingai
inst=("warehouse-10-20-10-2-1 random-1 1000" "warehouse-10-20-10-2-1 random-2 1000"
      "den312d random-1 750" "empty-32-32 random-1 500")
for i in "${inst[@]}"; do
  set -- $i; map=$D/$1/$1.map scen=$D/$1/$1-$2.scen n=$3 tag=$1-$2-$3
  for mt in single multi; do
    flag=(); [ $mt = single ] && flag=(--no-multi-thread)
    "$l3" -m "$map" -i "$scen" -N "$n" -t 10 "${flag[@]}" -o "$out/$tag-$mt.txt" > /dev/null 2>&1
    echo "$tag $mt $(grep -E '^(solved|sum_of_loss)=' "$out/$tag-$mt.txt" | tr '\n' ' ')"
  done
done

#!/bin/bash
# A/B of first plans: runs `A solve ARGS` and `B solve ARGS` in turn, ROUNDS times, and prints
# each run's cost and first_solution_ms and the ratio A/B of the pair.
# Usage: ab-first.sh A B ROUNDS -- solve arguments...
A=$1 B=$2 R=$3; shift 4
for r in $(seq $R); do
  a=$($A solve "$@" 2>/dev/null | head -c 2000 | grep -o '"cost":[0-9]*\|"first_solution_ms":[0-9.]*' | tr '\n' ' ')
  b=$($B solve "$@" 2>/dev/null | head -c 2000 | grep -o '"cost":[0-9]*\|"first_solution_ms":[0-9.]*' | tr '\n' ' ')
  echo "$a | $b" | awk '{split($2,x,":"); split($5,y,":"); printf "%s  ratio %.3f\n", $0, x[2]/y[2]}'
done

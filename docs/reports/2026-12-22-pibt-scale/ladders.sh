#!/bin/bash
# The ladders of this report: seed 1 with auto at 0.5, LaCAM and auto at 0.8; seed 2 with
# auto at 0.5 and LaCAM; two processes at once, 30 s, one thread
# (../2026-12-22-scale10k/ladder.sh). Usage (from the repository's root):
# NEW=marrt OUT=dir SCEN=scenario-dir ladders.sh, SCEN holding MAP-10000-sS.scen from
# `marrt gen --map M --agents 10000 --seed S`.
L=docs/reports/2026-12-22-scale10k/ladder.sh
O=${OUT:?an output folder}; S=${SCEN:?the scenario folder}; export NEW=${NEW:?a binary}
log() { echo "$(date -u +%H:%M:%S) $* | $(cut -d' ' -f1-3 /proc/loadavg)" >> "$O/phases.txt"; }
mkdir -p "$O"
log "seed 1 start"
$L "$O/out" "$S" "Berlin_1_256 den520d warehouse-20-40-10-2-2" 1 "2000 4000 6000 8000 10000" "new05 lacam new08"
log "seed 2 start"
$L "$O/out" "$S" "Berlin_1_256 den520d warehouse-20-40-10-2-2" 2 "2000 4000 6000 8000 10000" "new05 lacam"
log "done"

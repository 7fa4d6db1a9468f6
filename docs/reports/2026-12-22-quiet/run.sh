#!/usr/bin/env bash
# Every measurement of this report, one phase after another on the otherwise idle machine.
# Usage (from the repository's root): docs/reports/2026-12-22-quiet/run.sh MARRT OUT_DIR
# with /work/peers/lacam and /work/peers/lacam3 built by ../shared/tools/build-lacam{,3}.sh.
# PHASES (default "threads auto1000 protocol ladders") runs only the phases named.
set -u
m=$1 out=$2; here=docs/reports/2026-12-22-quiet; mkdir -p "$out"
phases=${PHASES:-threads auto1000 protocol ladders}
on() { case " $phases " in *" $1 "*) return 0 ;; *) return 1 ;; esac; }
log() { echo "$(date -u +%H:%M:%S) $* | $(cut -d' ' -f1-3 /proc/loadavg)" | tee -a "$out/phases.txt"; }
if on threads; then
log "threads: start"
"$here/threads.sh" "$m" /work/peers/lacam3 "$out/threads"
fi
if on auto1000; then
log "auto at 1000 agents: start"
"$m" run "$here/auto1000.json" --out "$out/auto1000.jsonl" --progress off 2> "$out/auto1000.err"
fi
if on protocol; then
log "the scale protocol at 0.5 and 0.8: start"
scripts/scale-protocol.sh --only marrt --marrt "$m" "$out/protocol" > "$out/protocol.log" 2>&1
fi
on ladders || { log "done"; exit 0; }
log "ladders: scenarios"
mkdir -p "$out/scen"
for map in Berlin_1_256 den520d warehouse-20-40-10-2-2; do for s in 1 2; do
  "$m" gen --map "/work/shared/movingai/$map/$map.map" --agents 10000 --seed $s \
    --out "$out/scen/$map-10000-s$s.scen" 2>> "$out/gen.err"
done; done
log "ladders: seed 1 (auto 0.5, LaCAM, auto 0.8, lacam3)"
L=docs/reports/2026-12-22-scale10k/ladder.sh
NEW=$m $L "$out/ladder" "$out/scen" "Berlin_1_256 den520d warehouse-20-40-10-2-2" 1 \
  "2000 4000 6000 8000 10000" "new05 lacam new08 lacam3"
log "ladders: seed 2 (auto 0.5, LaCAM)"
NEW=$m $L "$out/ladder" "$out/scen" "Berlin_1_256 den520d warehouse-20-40-10-2-2" 2 \
  "2000 4000 6000 8000 10000" "new05 lacam"
log "done"

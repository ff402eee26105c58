#!/bin/bash
# The before/after run of this directory's README: mask (bench-foundation --mask-only) and converter (bench-convert
# at 1024^3), before and after interleaved round by round, the load average before each run in its log line.
# BEFORE: binaries of main 4c1248b with only the bench commits (--mask-only; the converter child's TBB workers);
# ORIG: main's own bench-convert (its converter child ran on one core); AFTER: this branch.
set -e
OUT=${OUT:-$(dirname "$0")}
B=${BEFORE:-/tmp/maskspeed-before-bin}
A=${AFTER:-/tmp/maskspeed-after-bin}
DIR=${DIR:-/tmp}
log() { echo "$(date -u +%H:%M:%S) load $(cut -d' ' -f1-3 /proc/loadavg) $*" | tee -a "$OUT/run.log"; }
for r in 1 2 3; do
  log "mask before round $r"; "$B/pvcast-bench-foundation" --all --mask-only --repeat 5 > "$OUT/mask_before_$r.json"
  log "mask after round $r"; "$A/pvcast-bench-foundation" --all --mask-only --repeat 5 > "$OUT/mask_after_$r.json"
done
for r in 1 2 3; do
  log "convert before round $r"; "$B/pvcast-bench-convert-fixed" --sizes 1024 --dir "$DIR" > "$OUT/convert_before_$r.json"
  log "convert after round $r"; "$A/pvcast-bench-convert" --sizes 1024 --dir "$DIR" > "$OUT/convert_after_$r.json"
done
log "convert orig (main's bench, one-core child)"; "$B/pvcast-bench-convert" --sizes 1024 --dir "$DIR" > "$OUT/convert_orig_1.json"
log done

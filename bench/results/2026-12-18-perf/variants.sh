#!/bin/bash
# usage: variants.sh BIN... ; prints the Vulkan frame seconds of each variant per binary, interleaved
T=/work/wt/perf/build/tgv7/tgv7.steps/step-00001.pvb
S=${SIZE:-128}
for v in "--skip hdda" "--skip mask" "--skip none" "--skip hdda --reconstruction linear" "--skip hdda --dvr on"; do
  for B in "$@"; do
    l=$(cut -d' ' -f1 /proc/loadavg)
    out=$(nice -n -20 $B render $T --width $S --height $S --backend ${BACKEND:-vulkan} --device llvmpipe $v -v -o /tmp/perf-x/o.png 2>&1)
    f=$(echo "$out" | grep -E "^render" | sed -E 's/.*: ([0-9.]+) s, ([0-9]+) samples, ([0-9]+) Newton seeds, ([0-9]+) tube hits/\1 s \2 samples \3 seeds \4 hits/')
    echo "$(basename $(dirname $B))/$(basename $B) [$v] load $l: $f"
  done
done

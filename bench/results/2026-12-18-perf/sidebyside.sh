#!/bin/bash
# Base and new binaries alternately, per backend and case: the viewer bench's frame API rows and the viewer itself.
cd /work/wt/perf
out=/tmp/perf-x/sbs; mkdir -p $out
for backend in vulkan cpu; do
  for c in stuart tgv; do
    for v in base new; do
      B=/tmp/perf-$v-bin
      args="--datasets stuart"
      [ $c = tgv ] && args="--datasets stuart --dims 16 --container tgv-t7-128^3=build/tgv7/tgv7.steps/step-00001.pvb"
      echo "$(date +%T) $backend $c $v load $(cut -d' ' -f1-3 /proc/loadavg)" >> $out/log
      nice -n -20 $B/pvcast-bench-viewer $args --paged-dims 0 --repeat 1 --orbit-frames 10 --orbit-degrees 30 \
        --backend $backend --viewer $B/pvcast > $out/$backend-$c-$v.json 2>> $out/log
    done
  done
done
echo "$(date +%T) done load $(cut -d' ' -f1-3 /proc/loadavg)" >> $out/log

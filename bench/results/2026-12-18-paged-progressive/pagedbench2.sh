#!/bin/bash
# Vulkan, cache 1024, the pair twice, interleaved.
for rep in 1 2; do
for b in /work/wt/before /work/main; do
  echo "== vulkan cache 1024 $b load $(cut -d' ' -f1-3 /proc/loadavg)"
  nice -n 5 $b/build/bin/pvcast-bench-viewer --datasets stuart --dims 32 --paged-container /tmp/t512.pvb --orbit-frames 1 \
     --repeat 3 --backend vulkan --size 512 --host-cache 1024 2>&1 >pb2-$rep-$([ $b = /work/main ] && echo after || echo before).json | grep -v "^pass" | grep paged
done; done

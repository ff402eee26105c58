#!/bin/bash
# Side-by-side: main before the change (/work/wt/before) and after (/work/main), paged tornado 512^3 under 64 MiB.
for backend in cpu vulkan; do
for cache in 256 1024; do
for b in /work/wt/before /work/main; do
  echo "== $backend cache $cache $b load $(cut -d' ' -f1-3 /proc/loadavg)"
  nice -n 5 $b/build/bin/pvcast-bench-viewer --datasets stuart --dims 32 --paged-container /tmp/t512.pvb --orbit-frames 1 \
     --repeat 3 --backend $backend --size 512 --host-cache $cache 2>&1 >pb-$backend-$cache-$([ $b = /work/main ] && echo after || echo before).json | grep -v "^pass" | grep paged
done; done; done

#!/bin/bash
cd /work/main
for b in cpu vulkan; do
  echo "== $b load $(cut -d' ' -f1-3 /proc/loadavg)"
  build/bin/pvcast-bench-viewer --datasets stuart --dims 16 --cylinder /tmp/cylinder.pvb --paged-dims 0 --repeat 1 \
    --orbit-frames 10 --orbit-degrees 30 --backend $b --viewer build/bin/pvcast > $b.json 2> $b.err
  grep -v "^pass" $b.err | tail -4
done

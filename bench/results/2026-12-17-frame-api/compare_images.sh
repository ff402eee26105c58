#!/bin/bash
# Renders every data set with the old and the new binary on each path, compares the PNG bytes.
# OLD: a build of the commit to compare against (here 97177c6, before the layering); run in an empty folder.
OLD=${OLD:-/tmp/old/build/bin/pvcast} NEW=${NEW:-$(dirname "$0")/../../../build/bin/pvcast}
fail=0
for ds in stuart moving-center tornado abc borromean; do
  for bin in OLD NEW; do
    B=${!bin}
    $B convert $ds --dims 48 48 48 -q -o $ds-$bin.pvb
  done
  for bin in OLD NEW; do
    B=${!bin}
    $B render $ds --dims 48 48 48 --width 160 --height 120 --backend cpu -q -o $ds-$bin-cpu.png
    $B render $ds --dims 48 48 48 --width 160 --height 120 --backend vulkan --device llvmpipe -q -o $ds-$bin-vk.png
    $B render $ds-$bin.pvb --width 160 --height 120 --backend cpu -q -o $ds-$bin-pvbcpu.png
    $B render $ds-$bin.pvb --width 160 --height 120 --backend vulkan -q -o $ds-$bin-pvbvk.png
    $B render $ds-$bin.pvb --width 160 --height 120 --backend cpu --vram-budget 3.3 -q -o $ds-$bin-pagedcpu.png
    $B render $ds-$bin.pvb --width 160 --height 120 --backend vulkan --vram-budget 3.3 -q -o $ds-$bin-pagedvk.png
    $B render $ds --dims 48 48 48 --width 160 --height 120 --backend cpu --dvr on --skip none --tubes sphere -q -o $ds-$bin-dvr.png
  done
  $OLD extract $ds-OLD.pvb -q -o $ds-OLD.vtk; $NEW extract $ds-NEW.pvb -q -o $ds-NEW.vtk; cmp -s $ds-OLD.vtk $ds-NEW.vtk && echo "$ds lines from the containers: identical" || { echo "$ds: lines differ"; fail=1; }
  for k in cpu vk pvbcpu pvbvk pagedcpu pagedvk dvr; do
    cmp -s $ds-OLD-$k.png $ds-NEW-$k.png && echo "$ds $k: identical" || { echo "$ds $k: DIFFER"; fail=1; }
  done
done
exit $fail

#!/bin/sh
# Side by side: main's binary (BASE) and this branch's (NEW), mask and hdda, alternating, 512^2 far view, CPU backend.
# usage: sidebyside.sh BASE NEW REPEATS container.pvb...
BASE=$1 NEW=$2 R=$3; shift 3
for f in "$@"; do
  for r in $(seq "$R"); do
    for b in base new; do
      bin=$BASE; [ $b = new ] && bin=$NEW
      for m in mask hdda; do
        line=$("$bin" render "$f" --width 512 --height 512 --backend cpu --skip $m -v -o /tmp/hddapay-sbs-$b-$m.png 2>&1 | grep '^render')
        echo "$(basename "$f") $b $m load $(cut -d' ' -f1 /proc/loadavg): $line"
      done
    done
    cmp -s /tmp/hddapay-sbs-base-mask.png /tmp/hddapay-sbs-new-hdda.png && cmp -s /tmp/hddapay-sbs-base-mask.png /tmp/hddapay-sbs-base-hdda.png \
      && cmp -s /tmp/hddapay-sbs-base-mask.png /tmp/hddapay-sbs-new-mask.png && echo "$(basename "$f") images identical" || echo "$(basename "$f") IMAGES DIFFER"
  done
done

#!/usr/bin/env bash
# The TGV data set script refuses bad options of its own (--samples, --end, --every) and the runner's with one line and
# exit 2, before it simulates anything.
set -uo pipefail
script="$(dirname "$0")/../datasets/tgv/make_dataset.sh"
source "$(dirname "$0")/dataset_expect.sh"
expect "--samples must be an even number" --samples 127
expect "--samples must be an even number" --samples 4
expect "--samples needs a value" --samples
expect "--end must be a time from 0 to 100" --end -1
expect "--end must be a time from 0 to 100" --end x
expect "--every must divide --end" --every 0.3
expect "--every must divide --end" --every 10
expect "--level must match [3-8]" --level 9
expect "unknown option '--size'" --size 64
PVCAST=/nonexistent "$script" --check --level 5 --samples 64 --end 2 --every 0.5 -o /tmp/t.pvb ||
  { echo "FAIL: good options refused"; fail=1; }
exit "$fail"

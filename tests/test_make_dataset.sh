#!/usr/bin/env bash
# The data set scripts (cylinder, and the sphere through the same datasets/gerris_run.sh) refuse bad options with one line and exit 2, before it simulates anything.
set -uo pipefail
script="$(dirname "$0")/../datasets/cylinder/make_dataset.sh"
source "$(dirname "$0")/dataset_expect.sh"
expect "--level must match [4-8]" --level 99
expect "--level must match [4-8]" --level 2
expect "--level must match [4-8]" --level x
expect "--level needs a value" --level
expect "unknown option '--size'" --size 640x80
expect "--jobs must be an integer from 1 to 256" --jobs 0
expect "--jobs must be an integer from 1 to 256" --jobs 9999
expect "-o names a directory" -o /tmp
expect "does not exist" -o /nonexistent-dir/c.pvb
expect "unknown option '--levle'" --levle 6
# Good options pass the check (and --check stops there: nothing is simulated).
PVCAST=/nonexistent "$script" --check --level 6 --jobs 2 -o /tmp/c.pvb || { echo "FAIL: good options refused"; fail=1; }
exit "$fail"

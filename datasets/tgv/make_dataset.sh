#!/usr/bin/env bash
# Simulates the Taylor-Green vortex at Re = 1600 with gerris3D, samples (u, v, w) on a uniform lattice symmetric about
# the box's mid-planes every 0.25 over t = 0 .. 10, turns each snapshot's text into a NRRD the moment it is complete
# (the text is deleted: it never piles up), converts the series with w = Da into tgv.pvb (an index and one container
# per step) and compares the dissipation rate with the published curve's peak.
# Usage: make_dataset.sh [--level N] [--samples N] [--end T] [--every DT] [--jobs N] [--out FILE] [--work DIR] [--quiet]
# Repeated runs reuse the work directory (keyed on the parameters): a finished simulation is not run again, an
# interrupted one resumes from its last restart snapshot, and the series conversion keeps the steps it made before.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"

name=tgv solver=gerris3D level=6 levels="[3-8]"
source "$here/../gerris_run.sh"
# MPI_Init loads hwloc, whose OpenGL probe asks an X server for its GPUs and prints "Authorization required" without one.
export HWLOC_COMPONENTS=-gl

# This data set's own options; the rest are the runner's (parse_options).
samples=128 end=10 every=0.25
rest=()
while [ $# -gt 0 ]; do
  case "$1" in
    --samples|--end|--every)
      [ $# -ge 2 ] && [ -n "$2" ] || { echo "tgv: $1 needs a value (see the usage line in datasets/tgv/make_dataset.sh)" >&2; exit 2; }
      case "$1" in --samples) samples="$2" ;; --end) end="$2" ;; --every) every="$2" ;; esac
      shift 2 ;;
    *) rest+=("$1"); shift ;;
  esac
done
[[ "$samples" =~ ^[1-9][0-9]{0,3}$ ]] && [ "$samples" -ge 8 ] && [ "$samples" -le 1024 ] && [ $((samples % 2)) -eq 0 ] ||
  { echo "tgv: --samples must be an even number of lattice nodes per axis from 8 to 1024, got '$samples'" >&2; exit 2; }
number='^([0-9]+([.][0-9]*)?|[.][0-9]+)$'
[[ "$end" =~ $number ]] && awk -v e="$end" 'BEGIN { exit !(e > 0 && e <= 100) }' ||
  { echo "tgv: --end must be a time from 0 to 100, got '$end'" >&2; exit 2; }
[[ "$every" =~ $number ]] && awk -v e="$end" -v d="$every" 'BEGIN { n = e / d; exit !(d > 0 && n >= 2 && n <= 10000 && n == int(n + 1e-9)) }' ||
  { echo "tgv: --every must divide --end into 2 to 10000 intervals, got '$every' (end $end)" >&2; exit 2; }
parse_options ${rest[@]+"${rest[@]}"}

steps="$(awk -v e="$end" -v d="$every" 'BEGIN { printf "%d", e / d + 1.5 }')"
# The sample lattice: node i at -pi + (i + 1/2) h, h = 2 pi / samples, symmetric about the mid-planes x, y, z = 0, as
# the flow is (v(Rx) = R v(x) for the reflections R about them). At samples = 2^level they are the cell centres.
spacing="$(awk -v n="$samples" 'BEGIN { printf "%.17g", 2 * 3.14159265358979323846 / n }')"
origin="$(awk -v n="$samples" 'BEGIN { printf "%.17g", -3.14159265358979323846 + 3.14159265358979323846 / n }')"
restart="$(awk -v e="$end" 'BEGIN { r = e / 10; printf "%g", r < 0.25 ? e : r }')"
# One more output interval than the last sample time: the event at t = end then fires before the run stops.
stop="$(awk -v e="$end" -v d="$every" 'BEGIN { printf "%.9g", e + d / 100 }')"
cells=$((1 << level))
say "level $level: ${cells}^3 cells; ${samples}^3 samples every $every over t = 0 .. $end ($steps snapshots)"
work="${work:-$root/build/datasets/tgv-level${level}-s${samples}}"
mkdir -p "$work/snapshots"
cd "$work"

# The simulation's own record of how far it got: the energy history's last time.
latest_output() { awk '{ t = $3 } END { if (t != "") print t }' energy.txt 2>/dev/null || true; }
fresh_start() { rm -f snap-*.txt energy*.txt enstrophy*.txt snapshots/*.nrrd; }
# A restarted Gerris writes its histories and snapshots again from the restart time on: keep the histories before it,
# drop the text snapshots it will write again, and give the restart file the box size in full (Gerris prints L with
# six digits, which would break the periodicity by 1e-6).
before_resume() {
  local f t
  for f in energy enstrophy; do [ -e "$f.txt" ] && mv "$f.txt" "$f-before-$1.txt"; done
  # Text snapshots before the restart time are complete (a restart snapshot is written after them); the rest is
  # written again.
  for f in snap-*.txt; do
    [ -e "$f" ] || continue
    t="${f#snap-}"; t="${t%.txt}"
    if awk -v a="$t" -v b="$1" 'BEGIN { exit !(a + 0 < b - 1e-9) }'; then convert_snapshot "$f"; else rm -f "$f"; fi
  done
  sed -i 's/\( L = \)6\.28319\b/\16.283185307179586/' "snapshot-$1.gfs"
  return 0
}
# The MPI partition writes L with six digits again.
after_partition() { sed -i 's/\( L = \)6\.28319\b/\16.283185307179586/' "$1"; }

sed -e "s/@LEVEL@/$level/" -e "s/@END@/$stop/" -e "s/@EVERY@/$every/" -e "s/@RESTART@/$restart/" "$here/tgv.gfs.in" > one-box.gfs.new
awk -v n="$samples" -v o="$origin" -v h="$spacing" 'BEGIN { for (k = 0; k < n; k++) for (j = 0; j < n; j++)
  for (i = 0; i < n; i++) printf "%.9g %.9g %.9g\n", o + i * h, o + j * h, o + k * h }' > points.txt.new
# Eight boxes of half the size (rootlevel 1), the same mesh: the runner's partition into MPI ranks needs several boxes.
# Gerris opens the points file while it reads the simulation, so the split runs beside a copy of the new one.
rm -rf split && mkdir split && cp points.txt.new split/points.txt
(cd split && "$solver" -s 1 ../one-box.gfs.new) > sim.gfs.new
rm -rf split
sed -i 's/\( L = \)6\.28319\b/\16.283185307179586/' sim.gfs.new
adopt_parameters sim.gfs points.txt
mv one-box.gfs.new one-box.gfs

q=()
[ "$quiet" -eq 0 ] || q=(--quiet)
# A text snapshot is complete once Gerris has opened the next one (it closes a file when it opens the next) or has
# exited; each complete one becomes snapshots/snap-T.nrrd (a tenth of the text's size) and its text is deleted.
convert_snapshot() {
  local t="${1#snap-}"
  t="${t%.txt}"
  "$pvcast" convert "$1" --dims "$samples" "$samples" "$samples" --origin "$origin" "$origin" "$origin" \
    --spacing "$spacing" "$spacing" "$spacing" -q -o "snapshots/snap-$t.nrrd" || return 1
  rm -f "$1"
}
stream_snapshots() {  # $1: "all" once the solver has exited, else all but the newest
  local files f
  mapfile -t files < <(ls snap-*.txt 2>/dev/null | sort)
  [ "$1" = all ] || files=("${files[@]:0:$((${#files[@]} > 0 ? ${#files[@]} - 1 : 0))}")
  for f in ${files[@]+"${files[@]}"}; do convert_snapshot "$f" || return 1; done
  # A resumed run needs only the newest restart snapshot that a later output proves complete: keep two.
  local old
  mapfile -t old < <(ls snapshot-*.gfs 2>/dev/null | sort -V | head -n -2)
  [ ${#old[@]} -eq 0 ] || rm -f "${old[@]}"
}
snapshot_count() { ls snapshots/snap-*.nrrd 2>/dev/null | wc -l; }

sim_start=$SECONDS
if [ -e complete ] && [ "$(snapshot_count)" -eq "$steps" ]; then
  say "reusing the finished simulation in $work"
else
  rm -f complete
  # The stream runs beside the solver, at the solver's priority, polling for finished snapshots.
  ( while sleep 5; do
      stream_snapshots newest-open || { echo "tgv: streaming snapshots stopped; they are converted when the solver ends" >&2; exit 1; }
    done ) &
  streamer=$!
  trap 'kill "$streamer" 2>/dev/null || true' EXIT
  simulate "level 6: about 25 minutes on 2 idle cores; level 7: about 5 hours"
  kill "$streamer" 2>/dev/null || true
  wait "$streamer" 2>/dev/null || true
  trap - EXIT
  stream_snapshots all
  n="$(snapshot_count)"
  if [ "$n" -ne "$steps" ]; then
    echo "tgv: the simulation left $n of $steps snapshots; see $work/gerris.log" >&2
    exit 1
  fi
  touch complete
  say "simulated in $((SECONDS - sim_start)) s"
fi

/usr/bin/python3 "$here/dissipation.py" "$work" >&2 || true
conv_start=$SECONDS
"$pvcast" convert 'snapshots/snap-*.nrrd' --series --dt "$every" --w Da -o "$out" "${q[@]}"
say "wrote $out ($steps steps of ${samples}^3, w = Da) in $((SECONDS - conv_start)) s"
say "disk: $(du -sh snapshots | cut -f1) of NRRD snapshots in $work/snapshots, $(du -sh "${out%.pvb}.steps" | cut -f1) for the series"

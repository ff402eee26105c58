#!/usr/bin/env bash
# Simulates 2D flow past a cylinder with Gerris and converts its (u, v) samples into the space-time cylinder.pvb.
# Usage: make_dataset.sh [--level N] [--jobs N] [--out FILE] [--work DIR] [--quiet]
# Repeated runs reuse the work directory (keyed on the parameters): a finished simulation is not run again,
# and an interrupted one resumes from its last complete snapshot.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"

name=cylinder solver=gerris2D level=6 levels="[4-8]"
source "$here/../gerris_run.sh"
parse_options "$@"

# The grid is the solver's own: the 8 x 1 unit boxes at level L have 2^L cells per unit, and the samples are
# their centres x0 + (i + 1/2) / 2^L, so no sample is interpolated across cells.
cellsPerUnit=$((1 << level))
nx=$((8 * cellsPerUnit)) ny=$cellsPerUnit
# The time step: a shed vortex convects downstream at about 0.85 U (Williamson 1996) and never faster than the
# free stream U = 1, so with dt = h / U it moves at most one cell h = 2^-L per slice, and trilinear
# interpolation in t follows one vortex instead of blending two displaced ones. 2^-L is exact in binary, so
# the slices' times are too. The window is the paper's, t = 5 .. 15, after shedding has started (t ~ 5).
step="$(awk -v c="$cellsPerUnit" 'BEGIN { printf "%.9g", 1 / c }')"
start=5 stop=15
frames=$(((stop - start) * cellsPerUnit + 1))
end="$(awk -v s="$stop" -v d="$step" 'BEGIN { printf "%.9g", s + d / 2 }')"  # past 15, before the next step
say "level $level: h = 1/$cellsPerUnit = $step; vortices convect at <= U = 1, so dt = h / U = $step moves a vortex at most one cell per slice"
say "grid: ${nx}x${ny} cell centres x ${frames} slices (t = $start .. $stop every $step)"
work="${work:-$root/build/datasets/cylinder-level${level}}"
mkdir -p "$work"
cd "$work"

frame_files() { ls loc-*.txt 2>/dev/null | sort; }
latest_output() { local f; f="$(frame_files | tail -n 1)"; [ -z "$f" ] || { f="${f#loc-}"; echo "${f%.txt}"; }; }
fresh_start() { rm -f loc-*.txt; }
before_resume() { :; }

# The parameter file, points and solid define the run: when any of them changed, the old steps are stale.
sed -e "s/@END@/$end/" -e "s/@LEVEL@/$level/" -e "s/@START@/$start/" -e "s/@STEP@/$step/" \
  "$here/cylinder.gfs.in" > sim.gfs.new
# The level's cell centres in [-0.5, 7.5] x [-0.5, 0.5] (exact in binary; Gerris also drops points on the top or
# right boundary, which cell centres never touch).
awk -v nx="$nx" -v ny="$ny" -v c="$cellsPerUnit" 'BEGIN { for (j = 0; j < ny; j++) for (i = 0; i < nx; i++)
  printf "%.9g %.9g 0\n", -0.5 + (i + 0.5) / c, -0.5 + (j + 0.5) / c }' > points.txt.new
# The cylinder x^2 + y^2 = 0.0625^2: the 0.25-radius tube that Gerris' `shapes` makes, scaled by 1/4.
shapes -n 256 ellipse | awk 'BEGIN { CONVFMT = OFMT = "%.10g" } NR == 1 { nv = $1 }
  NR > 1 && NR <= nv + 1 { $1 *= 0.25; $2 *= 0.25 } { print }' > cylinder.gts.new
adopt_parameters sim.gfs points.txt cylinder.gts

sim_start=$SECONDS
if [ -e complete ] && [ "$(frame_files | wc -l)" -eq "$frames" ]; then
  say "reusing the finished simulation in $work"
else
  rm -f complete
  simulate "about 10 minutes on 2 idle cores"
  n="$(frame_files | wc -l)"
  if [ "$n" -ne "$frames" ]; then
    echo "cylinder: the simulation wrote $n of $frames steps; see $work/gerris.log" >&2
    exit 1
  fi
  touch complete
  say "simulated in $((SECONDS - sim_start)) s"
fi

# v = (u, v, 1) in space-time (x, y, t) with w = a, as in the paper's Fig. 5.
q=()
[ "$quiet" -eq 0 ] || q=(--quiet)
conv_start=$SECONDS
"$pvcast" convert --time-series "$work/loc-*.txt" --dt "$step" --w a -o "$out" "${q[@]}"
say "wrote $out (${nx}x${ny}x${frames}, t = $start .. $stop) in $((SECONDS - conv_start)) s"
say "disk: $(du -sh "$work" | cut -f1) of simulation output in $work, $(du -sh "$out" | cut -f1) for $(basename "$out")"
# The summary: the lines `pvcast extract` finds with the default strength criterion, and how smooth their
# corelines are (street_summary.py: RMS distance from a running quadratic, in cells, near 0 when smooth).
lines="${out%.pvb}.vtk"
ext_start=$SECONDS
"$pvcast" extract "$out" -o "$lines" "${q[@]}"
say "extracted $lines in $((SECONDS - ext_start)) s"
[ "$quiet" -eq 1 ] || /usr/bin/python3 "$here/street_summary.py" "$lines" --cell "$step" >&2

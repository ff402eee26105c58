#!/usr/bin/env bash
# Simulates the 3D wake of a slowly turning sphere at Re = 100 with gerris3D and converts the last step of its
# (u, v, w) samples into sphere.pvb. Usage: make_dataset.sh [--level N] [--jobs N] [--out FILE] [--work DIR] [--quiet]
# Repeated runs reuse the work directory (keyed on the parameters): a finished simulation is not run again,
# and an interrupted one resumes from its last complete snapshot.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"

name=sphere solver=gerris3D level=6 levels="[6-8]"
source "$here/../gerris_run.sh"
parse_options "$@"

# The samples are the level's own cell centres x0 + (i + 1/2) / 2^L in the uniform wake box
# [-0.125, 0.3125) x [-0.125, 0.125)^2 (D = 0.125): 28 x 16 x 16 at level 6, 56 x 32 x 32 at level 7. The
# refined region adds a margin of two cells on every side.
cellsPerUnit=$((1 << level))
nx=$((7 * cellsPerUnit / 16)) ny=$((cellsPerUnit / 4))
margin="$(awk -v c="$cellsPerUnit" 'BEGIN { printf "%.9g", 2 / c }')"
# At Re = 100 the wake settles within about 15 D / U = 1.9; the run ends at 20 D / U = 2.5, and the wake is
# sampled every 1/8 over the last half time unit (its change between samples shows how steady it is).
# Cost: about 1,000 fine-cell steps per time unit at level 7, 16x less work at level 6.
stop=2.5 start=2 step=0.125
end="$(awk -v s="$stop" 'BEGIN { printf "%.9g", s + 0.01 }')"
frames=5
say "level $level: D = 0.125 = $((cellsPerUnit / 8)) cells; wake box ${nx}x${ny}x${ny} cell centres; t = 0 .. $stop"
work="${work:-$root/build/datasets/sphere-level${level}}"
mkdir -p "$work"
cd "$work"

frame_files() { ls wake-*.txt 2>/dev/null | sort; }
# The probe writes every step: its last line is the latest time the run has reached.
latest_output() { cat probe.txt 2>/dev/null | awk '$1 !~ /^#/ { t = $1 } END { if (t != "") print t }'; }
fresh_start() { rm -f wake-*.txt axis.txt probe.txt probe-before-*.txt forces.txt forces-before-*.txt; }
# A restarted Gerris rewrites its history files from the snapshot's time on: keep the parts before it.
before_resume() {
  local f
  for f in probe.txt forces.txt; do [ -e "$f" ] && mv "$f" "${f%.txt}-before-$1.txt"; done
  return 0
}

sed -e "s/@END@/$end/" -e "s/@LEVEL@/$level/" -e "s/@START@/$start/" -e "s/@STEP@/$step/" -e "s/@STOP@/$stop/" -e "s/@MARGIN@/$margin/g" \
  "$here/sphere.gfs.in" > sim.gfs.new
awk -v nx="$nx" -v ny="$ny" -v c="$cellsPerUnit" 'BEGIN { for (k = 0; k < ny; k++) for (j = 0; j < ny; j++)
  for (i = 0; i < nx; i++) printf "%.9g %.9g %.9g\n", -0.125 + (i + 0.5) / c, -0.125 + (j + 0.5) / c,
  -0.125 + (k + 0.5) / c }' > points-wake.txt.new
echo "0.25 0 0" > points-probe.txt.new  # 2 D behind the sphere's centre, on the axis
awk 'BEGIN { for (i = 0; i <= 400; i++) printf "%.9g 0 0\n", 0.0625 + i / 1024 }' > points-axis.txt.new
adopt_parameters sim.gfs points-wake.txt points-probe.txt points-axis.txt

sim_start=$SECONDS
if [ -e complete ] && [ "$(frame_files | wc -l)" -eq "$frames" ]; then
  say "reusing the finished simulation in $work"
else
  rm -f complete
  simulate "level 6: about 12 minutes on 2 busy cores; level 7: about 2 hours"
  n="$(frame_files | wc -l)"
  if [ "$n" -ne "$frames" ]; then
    echo "sphere: the simulation wrote $n of $frames wake steps; see $work/gerris.log" >&2
    exit 1
  fi
  touch complete
  say "simulated in $((SECONDS - sim_start)) s"
fi

/usr/bin/python3 "$here/wake_summary.py" "$work" >&2 || true
q=()
[ "$quiet" -eq 0 ] || q=(--quiet)
last="$(frame_files | tail -n 1)"
conv_start=$SECONDS
"$pvcast" convert "$work/$last" --w a -o "$out" "${q[@]}"
say "wrote $out (${nx}x${ny}x${ny}, $last) in $((SECONDS - conv_start)) s"
say "disk: $(du -sh "$work" | cut -f1) of simulation output in $work, $(du -sh "$out" | cut -f1) for $(basename "$out")"
# The summary: the lines `pvcast extract` finds with the default strength criterion (the eddy's core and the
# swirling axis are vortex corelines).
lines="${out%.pvb}.vtk"
"$pvcast" extract "$out" -o "$lines" "${q[@]}"

#!/usr/bin/env bash
# Simulates 2D flow past a cylinder with Gerris and converts its (u, v) samples into the space-time cylinder.pvb.
# Usage: make_dataset.sh [--size 640x80|380x47|NXxNY] [--level N] [--jobs N] [--out FILE] [--work DIR] [--quiet]
# Repeated runs reuse the work directory (keyed on the parameters): a finished simulation is not run again,
# and an interrupted one resumes from its last complete snapshot.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"

size=640x80 level=6 jobs="$(nproc)" out="$root/cylinder.pvb" work="" quiet=0
pvcast="${PVCAST:-$root/build/bin/pvcast}"
bad() { echo "cylinder: $*" >&2; exit 2; }
check_only=0  # --check: validate the options and stop (./run does this before it builds)
[ "${1:-}" != "--check" ] || { check_only=1; shift; }
while [ $# -gt 0 ]; do
  case "$1" in
    --size|--level|--jobs|--out|-o|--work)
      [ $# -ge 2 ] && [ -n "$2" ] || bad "$1 needs a value (see the usage line in $0)"
      case "$1" in
        --size) size="$2" ;; --level) level="$2" ;; --jobs) jobs="$2" ;; --out|-o) out="$2" ;; --work) work="$2" ;;
      esac
      shift 2 ;;
    -q|--quiet) quiet=1; shift ;;
    *) bad "unknown option '$1' (see the usage line in $0)" ;;
  esac
done
# Every value is checked before anything runs: a typo must not start an hour of simulation.
[[ "$size" =~ ^([1-9][0-9]{0,8})x([1-9][0-9]{0,8})$ ]] || bad "--size must be NXxNY (positive integers), got '$size'"
nx="${BASH_REMATCH[1]}" ny="${BASH_REMATCH[2]}"
[ "$nx" -ge 2 ] && [ "$ny" -ge 2 ] || bad "--size needs at least 2x2, got '$size'"
[ "$nx" -le 4096 ] && [ "$ny" -le 4096 ] || bad "--size allows at most 4096 points per axis, got '$size'"
# Below level 4 a cell (1/16) is as wide as the cylinder's radius: the solid is not resolved at all.
[[ "$level" =~ ^[4-9]$ ]] || bad "--level must be 4..9 (Gerris refinement of the unit boxes), got '$level'"
[[ "$jobs" =~ ^[1-9][0-9]{0,2}$ ]] && [ "$jobs" -le 256 ] || bad "--jobs must be an integer from 1 to 256, got '$jobs'"
[ ! -d "$out" ] || bad "-o names a directory: '$out'"
[ -d "$(dirname "$out")" ] || bad "-o: the directory of '$out' does not exist"
[ "$check_only" -eq 0 ] || exit 0
command -v gerris2D >/dev/null || { echo "cylinder: gerris2D not found (./run dataset cylinder installs it)" >&2; exit 1; }
[ -x "$pvcast" ] || { echo "cylinder: $pvcast not found; build first (./run build)" >&2; exit 1; }
out="$(realpath -m "$out")"

# The paper's 100 slices: t = 5.1 .. 15.0 every 0.1, after shedding has started (t ~ 5). The run ends a
# little past 15, or rounding can lose the last step.
start=5.1 step=0.1 frames=100 end=15.01
work="${work:-$root/build/datasets/cylinder-${nx}x${ny}-level${level}}"
mkdir -p "$work"
cd "$work"

say() { [ "$quiet" -eq 1 ] || echo "cylinder: $*" >&2; }
tty=0
[ "$quiet" -eq 0 ] && [ -t 2 ] && tty=1

# The parameter file, points and solid define the run: when any of them changed, the old steps are stale.
sed -e "s/@END@/$end/" -e "s/@LEVEL@/$level/" -e "s/@START@/$start/" -e "s/@STEP@/$step/" \
  "$here/cylinder.gfs.in" > sim.gfs.new
# Cell centres of the domain [-0.5, 7.5] x [-0.5, 0.5]: Gerris silently drops points on the top or right boundary.
awk -v nx="$nx" -v ny="$ny" 'BEGIN { for (j = 0; j < ny; j++) for (i = 0; i < nx; i++)
  printf "%.9g %.9g 0\n", -0.5 + (i + 0.5) * 8 / nx, -0.5 + (j + 0.5) / ny }' > points.txt.new
# The cylinder x^2 + y^2 = 0.0625^2: the 0.25-radius tube that Gerris' `shapes` makes, scaled by 1/4.
shapes -n 256 ellipse | awk 'BEGIN { CONVFMT = OFMT = "%.10g" } NR == 1 { nv = $1 }
  NR > 1 && NR <= nv + 1 { $1 *= 0.25; $2 *= 0.25 } { print }' > cylinder.gts.new
for f in sim.gfs points.txt cylinder.gts; do
  if ! cmp -s "$f" "$f.new"; then
    [ -e "$f" ] && say "parameters changed; starting the simulation over in $work"
    rm -f loc-*.txt snapshot-*.gfs complete sim.gfs points.txt cylinder.gts
  fi
done
for f in sim.gfs points.txt cylinder.gts; do mv "$f.new" "$f"; done

frame_files() { ls loc-*.txt 2>/dev/null | sort; }

# The newest snapshot that a later step file proves complete (steps come before the snapshot of their time).
resume_point() {
  local last_frame snap t best=""
  last_frame="$(frame_files | tail -n 1)"
  [ -n "$last_frame" ] || return 0
  last_frame="${last_frame#loc-}"; last_frame="${last_frame%.txt}"
  for snap in $(ls snapshot-*.gfs 2>/dev/null | sort -V); do
    t="${snap#snapshot-}"; t="${t%.gfs}"
    awk -v a="$t" -v b="$last_frame" 'BEGIN { exit !(a + 0 < b + 0) }' && best="$snap"
  done
  echo "$best"
}

simulate() {
  local input=sim.gfs from=0 resume
  resume="$(resume_point)"
  if [ -n "$resume" ]; then
    input="$resume"
    from="${resume#snapshot-}"; from="${from%.gfs}"
    say "resuming the simulation from t = $from ($resume)"
  else
    rm -f loc-*.txt snapshot-*.gfs
  fi
  local cmd=(gerris2D "$input")
  # Two MPI ranks are about 1.4x faster than one; Gerris splits the 8 boxes into per-rank parts first.
  if [ "$jobs" -gt 1 ] && command -v mpirun >/dev/null; then
    gerris2D -b "$jobs" "$input" > parallel.gfs
    local root_flag=()
    [ "$(id -u)" -ne 0 ] || root_flag=(--allow-run-as-root)
    cmd=(mpirun "${root_flag[@]}" --oversubscribe -np "$jobs" gerris2D parallel.gfs)
  fi
  say "simulating t = $from .. 15 at level $level on $jobs core(s), sampling ${nx}x${ny} points (a few minutes)"
  # OutputTime lines ("step: N t: T ...") drive the progress line; the rest of stderr goes to the log.
  "${cmd[@]}" 2>&1 >gerris.out | awk -v tty="$tty" -v end=15 '
    $1 == "step:" && $3 == "t:" { if (tty) printf "\rcylinder: simulating t = %5.2f / %g (%3.0f%%)", $4, end, 100 * $4 / end > "/dev/stderr"; next }
    { print > "gerris.log" }
    END { if (tty) printf "\n" > "/dev/stderr" }'
  local rc="${PIPESTATUS[0]}"
  if [ "$rc" -ne 0 ]; then
    echo "cylinder: gerris2D failed (exit $rc); see $work/gerris.log" >&2
    exit 1
  fi
  local n
  n="$(frame_files | wc -l)"
  if [ "$n" -ne "$frames" ]; then
    echo "cylinder: the simulation wrote $n of $frames steps; see $work/gerris.log" >&2
    exit 1
  fi
  touch complete
}

if [ -e complete ] && [ "$(frame_files | wc -l)" -eq "$frames" ]; then
  say "reusing the finished simulation in $work"
else
  rm -f complete
  simulate
fi

# v = (u, v, 1) in space-time (x, y, t) with w = a, as in the paper's Fig. 5.
q=()
[ "$quiet" -eq 0 ] || q=(--quiet)
"$pvcast" convert --time-series "$work/loc-*.txt" --dt "$step" --w a -o "$out" "${q[@]}"
say "wrote $out (${nx}x${ny}x${frames}, t = $start .. 15)"

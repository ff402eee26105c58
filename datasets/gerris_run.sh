# Resumable Gerris runs with a progress line, sourced by the data sets' make_dataset.sh scripts.
# After parse_options, the caller sets stop (the end time) and work, runs in
# $work, and defines:
#   latest_output()   the latest simulated time the run's output files prove (empty when there are none)
#   fresh_start()     removes the outputs of an earlier run before starting from t = 0
#   before_resume()   keeps whatever a restarted Gerris would overwrite (may do nothing)
# and may define after_partition FILE, run on the per-rank partition of the input before it runs.

# The data sets' shared command line: the caller sets name, solver, level (its default), levels (a regex of the
# allowed ones) and root; sets level, jobs, out, work, quiet, pvcast and tty, and checks the tools.
parse_options() {
  jobs="$(nproc)" out="$root/$name.pvb" work="" quiet=0
  pvcast="${PVCAST:-$root/build/bin/pvcast}"
  bad() { echo "$name: $*" >&2; exit 2; }
  local check_only=0  # --check: validate the options and stop (./run does this before it builds)
  [ "${1:-}" != "--check" ] || { check_only=1; shift; }
  while [ $# -gt 0 ]; do
    case "$1" in
      --level|--jobs|--out|-o|--work)
        [ $# -ge 2 ] && [ -n "$2" ] || bad "$1 needs a value (see the usage line in datasets/$name/make_dataset.sh)"
        case "$1" in
          --level) level="$2" ;; --jobs) jobs="$2" ;; --out|-o) out="$2" ;; --work) work="$2" ;;
        esac
        shift 2 ;;
      -q|--quiet) quiet=1; shift ;;
      *) bad "unknown option '$1' (see the usage line in datasets/$name/make_dataset.sh)" ;;
    esac
  done
  # Every value is checked before anything runs: a typo must not start an hour of simulation.
  [[ "$level" =~ ^${levels}$ ]] || bad "--level must match ${levels} (Gerris refinement of the unit boxes), got '$level'"
  [[ "$jobs" =~ ^[1-9][0-9]{0,2}$ ]] && [ "$jobs" -le 256 ] || bad "--jobs must be an integer from 1 to 256, got '$jobs'"
  [ ! -d "$out" ] || bad "-o names a directory: '$out'"
  [ -d "$(dirname "$out")" ] || bad "-o: the directory of '$out' does not exist"
  [ "$check_only" -eq 0 ] || exit 0
  command -v "$solver" >/dev/null || { echo "$name: $solver not found (./run dataset $name installs it)" >&2; exit 1; }
  [ -x "$pvcast" ] || { echo "$name: $pvcast not found; build first (./run build)" >&2; exit 1; }
  out="$(realpath -m "$out")"
  tty=0
  [ "$quiet" -eq 0 ] && [ -t 2 ] && tty=1
  return 0
}

say() { [ "$quiet" -eq 1 ] || echo "$name: $*" >&2; }

# The newest snapshot that a later output proves complete: Gerris writes the snapshot of time T before it
# simulates past T, so a later output line means the snapshot file was written in full.
resume_point() {
  local last snap t best=""
  last="$(latest_output)"
  [ -n "$last" ] || return 0
  for snap in $(ls snapshot-*.gfs 2>/dev/null | sort -V); do
    t="${snap#snapshot-}"; t="${t%.gfs}"
    awk -v a="$t" -v b="$last" 'BEGIN { exit !(a + 0 < b + 0) }' && best="$snap"
  done
  echo "$best"
}

# Runs sim.gfs from t = 0, or from the newest complete snapshot, to the end; `estimate` is said beforehand.
simulate() {
  local estimate="$1" input=sim.gfs from=0 resume
  resume="$(resume_point)"
  if [ -n "$resume" ]; then
    input="$resume"
    from="${resume#snapshot-}"; from="${from%.gfs}"
    say "resuming the simulation from t = $from ($resume)"
    before_resume "$from"
  else
    rm -f snapshot-*.gfs
    fresh_start
  fi
  local cmd=("$solver" "$input")
  # Two MPI ranks are about 1.4x faster than one; Gerris splits the boxes into per-rank parts first. A restart
  # snapshot's cell data goes with it only with -d: without, the resumed run would start from a zero field.
  if [ "$jobs" -gt 1 ] && command -v mpirun >/dev/null; then
    local data=()
    [ "$input" = sim.gfs ] || data=(-d)
    "$solver" "${data[@]}" -b "$jobs" "$input" > parallel.gfs
    # The partition prints parameters with six digits: a data set may need them in full again.
    if declare -F after_partition >/dev/null; then after_partition parallel.gfs; fi
    local root_flag=()
    [ "$(id -u)" -ne 0 ] || root_flag=(--allow-run-as-root)
    cmd=(mpirun "${root_flag[@]}" --oversubscribe -np "$jobs" "$solver" parallel.gfs)
  fi
  say "simulating t = $from .. $stop on $jobs core(s) ($estimate)"
  # OutputTime lines ("step: N t: T ...") drive the progress line; the rest of stderr goes to the log.
  "${cmd[@]}" 2>&1 >gerris.out | awk -v tty="$tty" -v end="$stop" -v name="$name" '
    $1 == "step:" && $3 == "t:" { if (tty) printf "\r%s: simulating t = %6.2f / %g (%3.0f%%)", name, $4, end, 100 * $4 / end > "/dev/stderr"; next }
    { print > "gerris.log" }
    END { if (tty) printf "\n" > "/dev/stderr" }'
  local rc="${PIPESTATUS[0]}"
  if [ "$rc" -ne 0 ]; then
    echo "$name: $solver failed (exit $rc); see $work/gerris.log" >&2
    exit 1
  fi
}

# Writes sim.gfs.new and friends' .new files first; when any differs from the run's, the old outputs are stale.
adopt_parameters() {
  local f stale=0
  for f in "$@"; do cmp -s "$f" "$f.new" || stale=1; done
  if [ "$stale" -eq 1 ]; then
    [ -e sim.gfs ] && say "parameters changed; starting the simulation over in $work"
    rm -f snapshot-*.gfs complete "$@"
    fresh_start
  fi
  for f in "$@"; do mv "$f.new" "$f"; done
}

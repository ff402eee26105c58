#!/usr/bin/env bash
# Runs a command under an X server of its own, for the tests that need a display (`pvcast view`, pvpython).
# Xvfb picks a free display itself (-displayfd) and reports it, so servers started side by side (ctest -j, or other
# users of the machine) never race for one number the way `xvfb-run -a` does, where two searches can pick the same
# display and one client is left connecting to a server that is not there (issue 21: "bad X server connection").
# -noreset keeps the server up between clients (pvpython opens and closes the display more than once), and the
# server is stopped and waited for before this script exits. Exits 77 (ctest's skip code) without Xvfb or xauth.
# Usage: own_xvfb.sh COMMAND [ARGS...]   (the command's exit status is this script's)
set -uo pipefail
# A sanitizer runtime preloaded for the test (./run test --sanitize) is for the command alone: Xvfb, xauth and the
# rest are not test subjects, and LeakSanitizer would report their own never-freed memory.
preload="${LD_PRELOAD-}"
unset LD_PRELOAD
for p in Xvfb xauth mcookie; do
  command -v "$p" >/dev/null || { echo "SKIP: $p is not installed (Debian: xvfb, xauth)"; exit 77; }
done
dir="$(mktemp -d -t pvcast-xvfb.XXXXXX)" || exit 1
server=""
stop() {
  if [ -n "$server" ]; then
    kill "$server" 2>/dev/null
    wait "$server" 2>/dev/null
  fi
  rm -rf "$dir"
}
trap stop EXIT
trap 'exit 143' TERM INT

# One cookie for this server alone: the server reads every cookie in its -auth file whatever display it names,
# while a client looks its display up, so the client's file is written once the number is known.
cookie="$(mcookie)"
XAUTHORITY="$dir/server" xauth -q add :0 . "$cookie" 2>/dev/null
mkfifo "$dir/display"
Xvfb -displayfd 3 -screen 0 1280x1024x24 -nolisten tcp -noreset -auth "$dir/server" \
  3>"$dir/display" >"$dir/log" 2>&1 &
server=$!
if ! read -r -t 60 n <"$dir/display" || [ -z "$n" ]; then
  echo "own_xvfb: Xvfb did not start: $(tail -n 3 "$dir/log")" >&2
  exit 1
fi
XAUTHORITY="$dir/client" xauth -q add ":$n" . "$cookie" 2>/dev/null
if [ -n "$preload" ]; then
  DISPLAY=":$n" XAUTHORITY="$dir/client" LD_PRELOAD="$preload" "$@"
else
  DISPLAY=":$n" XAUTHORITY="$dir/client" "$@"
fi

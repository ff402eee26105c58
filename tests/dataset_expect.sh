# Sourced by the data set scripts' option tests: expect MESSAGE ARGS... runs "$script" ARGS... and requires exit 2
# and one line on stderr containing MESSAGE (PVCAST points nowhere, so nothing could be simulated); a miss sets fail.
fail=0
expect() {
  local want="$1"; shift
  local err rc
  err="$(PVCAST=/nonexistent "$script" "$@" 2>&1 >/dev/null)"; rc=$?
  if [ "$rc" -ne 2 ] || [ "$(printf '%s\n' "$err" | wc -l)" -ne 1 ] || [[ "$err" != *"$want"* ]]; then
    echo "FAIL: make_dataset.sh $* -> exit $rc: $err (wanted exit 2 and '$want')"; fail=1
  fi
}

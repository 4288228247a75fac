#!/usr/bin/env bash
# with_weston.sh COMMAND [ARGS...]: runs COMMAND with WAYLAND_DISPLAY naming a
# private headless weston (its own 0700 XDG_RUNTIME_DIR, desktop-shell, 800x600)
# and no DISPLAY, then stops weston. Exit status: COMMAND's, or 77 (ctest's
# SKIP_RETURN_CODE) when weston or its headless backend is not installed.
set -u
command -v weston >/dev/null || { echo "with_weston: no weston: skipped"; exit 77; }
runtime=$(mktemp -d /tmp/mosaic-weston-XXXXXX) || exit 2  # mktemp -d makes it 0700
socket="mosaic-$$"
XDG_RUNTIME_DIR="$runtime" weston --backend=headless-backend.so --socket="$socket" --width=800 --height=600 --idle-time=0 \
  >"$runtime/weston.log" 2>&1 &
weston_pid=$!
cleanup() {
  kill "$weston_pid" 2>/dev/null && wait "$weston_pid" 2>/dev/null
  rm -rf "$runtime"
}
trap cleanup EXIT
for _ in $(seq 250); do  # up to 5 s
  [ -S "$runtime/$socket" ] && break
  if ! kill -0 "$weston_pid" 2>/dev/null; then
    echo "with_weston: weston did not start: skipped"
    cat "$runtime/weston.log"
    exit 77
  fi
  sleep 0.02
done
[ -S "$runtime/$socket" ] || { echo "with_weston: no socket from weston"; cat "$runtime/weston.log"; exit 2; }
env -u DISPLAY XDG_RUNTIME_DIR="$runtime" WAYLAND_DISPLAY="$socket" "$@"

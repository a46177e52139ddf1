#!/usr/bin/env bash
# Runs a command under its own Xvfb server, robustly on a loaded machine:
#   with_xvfb.sh COMMAND [ARGS...]
# - Xvfb chooses a free display itself and reports it on a pipe only once it accepts
#   connections (-displayfd), so there is no race for a display number with other tests and no
#   guessing how long the server takes to start (xvfb-run -a sleeps a fixed time, and a client
#   started before the server answered failed with "bad X server connection");
# - the display is checked to answer (xdpyinfo, when installed) before the command runs;
# - when the command still fails with an X connection error, it is run once more on a fresh
#   server; any other failure is the command's own and is returned as is.
set -u
[ $# -ge 1 ] || { echo "usage: with_xvfb.sh COMMAND [ARGS...]" >&2; exit 2; }
XVFB=${XVFB:-Xvfb}
command -v "$XVFB" > /dev/null || { echo "with_xvfb.sh: $XVFB not found (apt-get install xvfb)" >&2; exit 2; }

work=$(mktemp -d "${TMPDIR:-/tmp}/sphlub_xvfb.XXXXXX")
server=""
cleanup() {
  if [ -n "$server" ]; then kill "$server" 2> /dev/null; wait "$server" 2> /dev/null; fi
  rm -rf "$work"
}
trap cleanup EXIT

start_server() {
  rm -f "$work/display"
  mkfifo "$work/display"
  "$XVFB" -displayfd 3 -screen 0 1280x1024x24 -nolisten tcp -noreset \
    3> "$work/display" 2> "$work/xvfb.log" &
  server=$!
  # the display number arrives when the server is ready; give up after 60 s
  local n=""
  if ! read -r -t 60 n < "$work/display" || [ -z "$n" ]; then
    echo "with_xvfb.sh: Xvfb did not report a display within 60 s:" >&2
    cat "$work/xvfb.log" >&2
    return 1
  fi
  export DISPLAY=":$n"
  if command -v xdpyinfo > /dev/null; then
    for _ in $(seq 1 50); do
      xdpyinfo > /dev/null 2>&1 && return 0
      sleep 0.2
    done
    echo "with_xvfb.sh: display $DISPLAY does not answer" >&2
    return 1
  fi
}

stop_server() {
  kill "$server" 2> /dev/null
  wait "$server" 2> /dev/null
  server=""
}

for attempt in 1 2; do
  if ! start_server; then
    stop_server
    [ "$attempt" = 2 ] && exit 1
    continue
  fi
  "$@" 2>&1 | tee "$work/out"
  rc=${PIPESTATUS[0]}
  stop_server
  [ "$rc" = 0 ] && exit 0
  if [ "$attempt" = 1 ] && grep -qiE "bad X server connection|cannot open display|could not connect to display" "$work/out"; then
    echo "with_xvfb.sh: X connection failed on $DISPLAY; retrying once on a fresh server" >&2
    continue
  fi
  exit "$rc"
done

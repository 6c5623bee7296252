#!/usr/bin/env bash
# Runs a command under its own Xvfb (ParaView 5.11 from Debian is an X-only
# build). Like `xvfb-run -a`, but safe when many start at once (ctest -j,
# other users of this machine): picks a random free display number, checks
# that *its* Xvfb owns it, retries otherwise. -noreset: without it Xvfb
# resets whenever its last client disconnects, and a process connecting
# during the reset (MPI ranks probing OpenGL one after another) fails with
# "bad X server connection".
#   xvfb_run.sh COMMAND [ARGS...]
set -u
xvfb_pid=
cleanup() { [ -n "$xvfb_pid" ] && kill "$xvfb_pid" 2>/dev/null; wait "$xvfb_pid" 2>/dev/null; }
trap cleanup EXIT
trap 'exit 130' INT TERM
for attempt in $(seq 1 30); do
  n=$(( 100 + (RANDOM * 32768 + RANDOM + $$) % 5000 ))
  [ -e "/tmp/.X${n}-lock" ] && continue
  Xvfb ":$n" -screen 0 ${BVHV_XVFB_SCREEN:-1280x1024x24} -nolisten tcp -noreset >/dev/null 2>&1 &
  xvfb_pid=$!
  for _ in $(seq 1 100); do
    if ! kill -0 "$xvfb_pid" 2>/dev/null; then break; fi
    if [ -S "/tmp/.X11-unix/X$n" ] && [ "$(tr -d ' \n' < "/tmp/.X${n}-lock" 2>/dev/null)" = "$xvfb_pid" ]; then
      export DISPLAY=":$n"
      unset XAUTHORITY
      "$@"
      exit $?
    fi
    sleep 0.05
  done
  kill "$xvfb_pid" 2>/dev/null; wait "$xvfb_pid" 2>/dev/null; xvfb_pid=
done
echo "xvfb_run.sh: could not start Xvfb" >&2
exit 1

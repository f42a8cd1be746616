#!/usr/bin/env bash
# Runs a command and prints how long it took, so that CI's log says where the
# time goes: scripts/timed.sh NAME COMMAND [ARGS...] (exits with the command's status).
name="$1"
shift
t0=$(date +%s)
"$@"
rc=$?
echo "time: '$name' took $(( $(date +%s) - t0 )) s"
exit "$rc"

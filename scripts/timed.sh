#!/usr/bin/env bash
# Runs a command and prints how long it took, in wall time and in CPU time
# (user + system of everything it ran), so that CI's log says where the time
# goes and which steps leave a core idle:
#   scripts/timed.sh NAME COMMAND [ARGS...]   (exits with the command's status)
name="$1"
shift
tf=$(mktemp)
# `times` (a builtin: in this shell, not a subshell, so that it counts this
# shell's children) prints its own and its children's user and system times.
cpu_seconds() { awk 'NR == 2 { split($1, u, "m"); split($2, s, "m"); printf "%.0f", u[1] * 60 + u[2] + s[1] * 60 + s[2] }' "$1"; }
times >"$tf"
cpu0=$(cpu_seconds "$tf")
t0=$(date +%s)
"$@"
rc=$?
wall=$(($(date +%s) - t0))
times >"$tf"
cpu1=$(cpu_seconds "$tf")
rm -f "$tf"
echo "time: '$name' took $wall s (CPU $((cpu1 - cpu0)) s)"
exit "$rc"

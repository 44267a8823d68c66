#!/bin/sh
# bench/replay_instructions.sh [--without PREDICATES] FILE -- the machine instructions of a
# recorded lockstep run's ticks
#
# Replays FILE (written by bench/record_ticks.py) once under valgrind's callgrind, counting only
# the instructions executed inside batch:tick_all/4 (bench/callgrind_shim.c switches the count
# on and off around each call), and prints them per agent-tick with the replay's commands hash.
# Unlike a time, the count does not depend on what else the machine is doing: two versions of
# prolog/cognitive.pl compare on the same file to within the count's own spread, up to 0.7 %
# between repeated runs of one version (a run takes about 4 s per 1,000 agent-ticks). With --without, a comma-separated list of Module:Name/Arity, the calls of those
# predicates inside the ticks are not counted (nested ones neither): the difference from the
# plain count is what they cost, less a few hundred instructions a call for the wrapper that
# pauses the count (bench/replay_ticks.pl; the wrapper makes each call deterministic, and the
# commands hash says whether that changed a decision); a predicate never called inside the ticks (one
# compiled inline where it is called, cognitive.pl's inline_goal/1) is refused, not counted as free. The replay collects garbage before each
# call of the ticks, so neither count includes the collector's work. Needs valgrind, a C
# compiler and SWI-Prolog's headers (Debian: valgrind, gcc, swi-prolog-nox).
set -eu
usage="usage: bench/replay_instructions.sh [--without Module:Name/Arity[,...]] FILE"
without=
if [ $# -eq 3 ] && [ "$1" = "--without" ]; then without=$2; shift 2; fi
if [ $# -ne 1 ]; then echo "$usage" >&2; exit 2; fi
case $1 in -*) echo "$usage" >&2; exit 2 ;; esac
file=$1
[ -r "$file" ] || { echo "bench/replay_instructions.sh: cannot read $file" >&2; exit 2; }
for tool in valgrind cc swipl; do
    command -v "$tool" >/dev/null 2>&1 || { echo "bench/replay_instructions.sh: needs $tool (Debian: apt-get install valgrind gcc swi-prolog-nox)" >&2; exit 2; }
done
here=$(cd "$(dirname "$0")" && pwd)
plbase=$(swipl --dump-runtime-variables | sed -n 's/^PLBASE="\(.*\)";$/\1/p')
[ -r "$plbase/include/SWI-Prolog.h" ] || { echo "bench/replay_instructions.sh: no SWI-Prolog.h under $plbase/include" >&2; exit 2; }
[ -r /usr/include/valgrind/callgrind.h ] || { echo "bench/replay_instructions.sh: no valgrind/callgrind.h (Debian: valgrind)" >&2; exit 2; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cc -shared -fPIC -O2 -I"$plbase/include" -o "$tmp/callgrind_shim.so" "$here/callgrind_shim.c"
QLKB_REPLAY_SHIM="$tmp/callgrind_shim.so" QLKB_REPLAY_WITHOUT="$without" valgrind --tool=callgrind --instr-atstart=no --collect-atstart=no \
    --cache-sim=no --callgrind-out-file="$tmp/callgrind.out" swipl "$here/replay_ticks.pl" "$file" 1 \
    >"$tmp/replay.txt" 2>"$tmp/valgrind.txt" || {
        if grep -q -- "--without" "$tmp/valgrind.txt"; then grep -- "--without" "$tmp/valgrind.txt" >&2; exit 2; fi
        cat "$tmp/valgrind.txt" "$tmp/replay.txt" >&2; exit 1; }
ticks=$(sed -n 's/^.*: \([0-9,]*\) agent-ticks in.*$/\1/p' "$tmp/replay.txt" | tr -d ,)
hash=$(sed -n 's/^run 1: .*commands hash \([0-9a-f]*\)$/\1/p' "$tmp/replay.txt")
total=$(sed -n 's/^==[0-9]*== Collected : \([0-9]*\)$/\1/p' "$tmp/valgrind.txt")
[ -n "$ticks" ] && [ -n "$total" ] && [ -n "$hash" ] || { cat "$tmp/valgrind.txt" "$tmp/replay.txt" >&2; exit 1; }
awk -v t="$total" -v n="$ticks" -v h="$hash" -v f="$file" -v w="$without" 'BEGIN {
    if (w != "") w = " without " w
    printf "%s: %d agent-ticks, %.0f instructions inside batch:tick_all/4%s, %.0f an agent-tick; commands hash %s\n", f, n, t, w, t / n, h }'

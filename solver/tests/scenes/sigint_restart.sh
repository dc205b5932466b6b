#!/usr/bin/env bash
# sigint_restart.sh REACTOR3D SCENE OUTDIR
# SIGINT stops a run after the current cycle with a checkpoint and exit code 1; --restart from
# that checkpoint continues (here for 5 more cycles, then --stop-after ends it).
set -u
exe=$1 scene=$2 out=$3
rm -rf "$out" && mkdir -p "$out"
"$exe" run "$scene" -o "$out" --threads 1 2>"$out/../sigint.err" &
pid=$!
for _ in $(seq 1 200); do # wait until it cycles (energy lines after cycle 0)
    [ "$(cat "$out/energy.jsonl" 2>/dev/null | wc -l)" -ge 2 ] && break
    sleep 0.05
done
kill -INT $pid
wait $pid
rc=$?
err=$(cat "$out/../sigint.err")
fail() { echo "FAIL: $*"; echo "--- stderr:"; echo "$err"; exit 1; }
[ $rc -eq 1 ] || fail "exit code $rc after SIGINT, expected 1"
echo "$err" | grep -q "stopped by SIGINT at t = .* s (cycle [0-9]*); checkpoint written" ||
    fail "no 'stopped by SIGINT' message"
[ -f "$out/checkpoint.h5" ] && [ -f "$out/results.h5" ] || fail "checkpoint or results missing"
cycle=$(echo "$err" | sed -n 's/.*stopped by SIGINT at t = .* s (cycle \([0-9]*\)).*/\1/p')
"$exe" run --restart "$out/checkpoint.h5" --stop-after $((cycle + 5)) 2>"$out/../restart.err" \
    >"$out/../restart.out"
rc=$?
err=$(cat "$out/../restart.err")
report=$(cat "$out/../restart.out")
[ $rc -eq 1 ] || fail "restart: exit code $rc, expected 1 (--stop-after)"
echo "$err" | grep -q "restart from .*checkpoint.h5 at t .* s, cycle $cycle" ||
    fail "restart did not start at cycle $cycle"
echo "$err" | grep -q "stopped as asked (--stop-after) at t = .* s (cycle $((cycle + 5)))" ||
    fail "restart did not run to cycle $((cycle + 5))"
# The stopped segment is measured like a whole run: peak memory, time by phase, FOM of its 5 cycles.
echo "$report" | grep -q "^peak RSS [0-9.]* MB ([0-9]* bytes per tet)$" ||
    fail "no peak RSS line on stdout after --stop-after: $report"
echo "$report" | grep -q "^elements: kinematics, strength, EOS, forces " ||
    fail "no time by phase on stdout after --stop-after"
[ "$(echo "$report" | tail -n 1 | grep -c "^FOM tets=[0-9]* cycles=5 threads=[0-9]* wall_s=")" = 1 ] ||
    fail "the last stdout line is not the FOM line of the 5 cycles: $(echo "$report" | tail -n 1)"
echo "ok: SIGINT at cycle $cycle, restarted and continued to cycle $((cycle + 5))"

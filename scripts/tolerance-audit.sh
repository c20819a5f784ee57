#!/usr/bin/env bash
# The tolerance audit: every numeric assertion of the C++ tests against what it measured. Builds
# the tests in BUILD (default build-audit) with GYMSIM_TOLERANCE_AUDIT=ON
# (tests/support/tolerance_audit.h logs each EXPECT/ASSERT_NEAR, _LT, _LE, _GT, _GE), runs them,
# and writes BUILD/tolerance-audit.txt: one line per assertion with the call that had the least
# room, its measured value and bound and the room between them (NEAR: tolerance / |a - b|; LT,
# LE: bound / left side; GT, GE: left side / bound), the most room first. Room of 1e3 and more is
# a tolerance orders above the numerics: tighten it or say why (docs/testing.md). Comparisons of
# signed quantities (a pole below 0) have no such ratio and are listed last as "signed".
# A BUILD other than build-audit is configured back to GYMSIM_TOLERANCE_AUDIT=OFF at the end.
# Usage: scripts/tolerance-audit.sh [BUILD]   (after scripts/setup.sh; ~10 min on 2 cores with a
# built BUILD, ~30 min from nothing)
set -euo pipefail
cd "$(dirname "$0")/.."
build=$(realpath -m "${1:-build-audit}")
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DGYMSIM_TOLERANCE_AUDIT=ON > /dev/null
cmake --build "$build" -j "$(nproc)" >&2
log="$build/tolerance-audit.log"
rm -f "$log"
# the C++ tests only: the scripts' and Python's checks log nothing; a failing test still leaves
# its table (and the script's exit status)
rc=0
(cd "$build" && GYMSIM_AUDIT_LOG="$log" ctest -j "$(nproc)" \
  -E '^(Install|Python|Docs|Layout|Tree|RobotClasses)\.|^Sweep\.Mpi' >&2) || rc=$?
python3 - "$log" "$build/tolerance-audit.txt" "$PWD/" <<'PY'
import math, sys
log, out, root = sys.argv[1:]

def room(kind, measured, bound):
    """how far inside its bound a call was; None for a comparison of signed quantities"""
    if kind in ('GT', 'GE'):
        return measured / bound if measured > 0 and bound > 0 else None
    if measured < 0 or bound <= 0:
        return None
    return bound / measured if measured > 0 else math.inf

tightest = {}  # (where, kind) -> [room, measured, bound, calls]
for line in open(log):
    where, kind, measured, bound = line.split()
    measured, bound = float(measured), float(bound)
    r = room(kind, measured, bound)
    key = (where.replace(root, ''), kind if r is not None else kind + ' signed')
    t = tightest.setdefault(key, [r, measured, bound, 0])
    t[3] += 1
    if r is not None and r < t[0]:
        t[:3] = [r, measured, bound]
rows = sorted(tightest.items(), key=lambda kv: (kv[1][0] is None, -(kv[1][0] or 0)))
with open(out, 'w') as f:
    f.write('assertion kind measured bound calls room\n')
    for (where, kind), (r, measured, bound, calls) in rows:
        shown = 'signed' if r is None else f'{r:.3g}'
        f.write(f'{where} {kind.split()[0]} {measured:.3g} {bound:.3g} {calls} {shown}\n')
loose = sum(1 for _, (r, *_) in rows if r is not None and r >= 1e3)
exact = sum(1 for _, (r, *_) in rows if r == math.inf)
print(f'tolerance-audit: {len(rows)} assertions, {loose} with room of 1e3 and more ({exact} of '
      f'them compare equal values), table: {out}')
PY
if [ "$build" != "$PWD/build-audit" ]; then
  cmake -S . -B "$build" -DGYMSIM_TOLERANCE_AUDIT=OFF > /dev/null
fi
exit "$rc"

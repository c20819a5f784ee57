#!/usr/bin/env bash
# The tolerance audit: every numeric assertion of the C++ tests against what it measured. Builds
# the tests in BUILD (default build-audit) with GYMSIM_TOLERANCE_AUDIT=ON
# (tests/support/tolerance_audit.h logs each EXPECT/ASSERT_NEAR, _LT, _LE, _GT, _GE), runs them,
# and writes BUILD/tolerance-audit.txt: one line per assertion, its largest measured error (NEAR:
# |a - b|; LT, LE: the left side) against its bound, and their ratio, the loosest first. A ratio
# of 1e3 and more is a tolerance orders above the numerics: tighten it or say why (docs/testing.md).
# GT and GE lines list the smallest left side against the right.
# Usage: scripts/tolerance-audit.sh [BUILD]   (after scripts/setup.sh; ~15 min on 2 cores)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build-audit}
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DGYMSIM_TOLERANCE_AUDIT=ON > /dev/null
cmake --build "$build" -j "$(nproc)" >&2
log="$PWD/$build/tolerance-audit.log"
rm -f "$log"
# the C++ tests only: the scripts' and Python's checks log nothing
(cd "$build" && GYMSIM_AUDIT_LOG="$log" ctest -j "$(nproc)" -E '^(Install|Python|Docs|Layout|Format|Tree)\.' >&2)
python3 - "$log" "$PWD/$build/tolerance-audit.txt" "$PWD/" <<'PY'
import math, sys
log, out, root = sys.argv[1:]
worst = {}
for line in open(log):
    where, kind, measured, bound = line.split()
    measured, bound = float(measured), float(bound)
    key = (where.replace(root, ''), kind)
    if key not in worst:
        worst[key] = [measured, bound, 0]
    w = worst[key]
    w[2] += 1
    if kind in ('GT', 'GE'):
        w[0] = min(w[0], measured)
    elif measured >= w[0]:
        w[0], w[1] = measured, bound
def ratio(kind, m, b):
    if kind in ('GT', 'GE'):
        return m / b if b > 0 else math.nan
    return b / m if m > 0 else math.inf
rows = sorted(((ratio(key[1], v[0], v[1]),) + key + tuple(v) for key, v in worst.items()),
              key=lambda r: (r[2] in ('GT', 'GE'), 0 if math.isnan(r[0]) else -r[0]))
with open(out, 'w') as f:
    f.write('assertion kind measured bound calls bound/measured\n')
    for r, where, kind, m, b, n in rows:
        f.write(f'{where} {kind} {m:.3g} {b:.3g} {n} {r:.3g}\n')
loose = sum(1 for r in rows if r[2] not in ('GT', 'GE') and r[0] >= 1e3)
print(f'tolerance-audit: {len(rows)} assertions, {loose} with a bound 1e3x or more above the '
      f'largest error measured (exact ones included): {out}')
PY

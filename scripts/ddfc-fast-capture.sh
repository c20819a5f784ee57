#!/usr/bin/env bash
# Reproduces the table "Fast capture within 100 N m" of docs/ddfc.md: DDFC with
# ddfc.u_max = 100 from SAMPLES random starts around each case's own start (q and qd1 as the
# scenario has them, qd2 and qd3 uniform on the ranges below), 300 s each, for the shipped
# design and for the faster variants; median / 90th percentile / max time to step_norm < 1e-6
# and max |u| over the starts.
# Usage: scripts/ddfc-fast-capture.sh [SAMPLES] [SEED]   (after scripts/setup.sh; ~35 min on 2
# cores at 100 samples; ROWS=REGEX runs only the rows whose label matches, e.g. ROWS='case II')
set -euo pipefail
cd "$(dirname "$0")/.."
g=build/tools/gymsim
samples=${1:-100}
seed=${2:-1}
out=${OUT:-runs/ddfc-fast-capture}
mkdir -p "$out"
row() {  # label scenario qd2-range qd3-range [--set ...]
  local label=$1 scenario=$2 v1=$3 v2=$4 f
  shift 4
  [[ -z "${ROWS:-}" || "$label" =~ $ROWS ]] || return 0
  f="$out/$(echo "$label" | tr -c 'A-Za-z0-9.\n' '-').csv"
  $g sweep "models/scenarios/$scenario" --vary "initial.qvel.1=$v1" --vary "initial.qvel.2=$v2" \
    --samples "$samples" --seed "$seed" --duration 300 --set ddfc.u_max=100 "$@" -o "$f" \
    2>/dev/null >&2
  python3 - "$label" "$f" <<'PY'
import csv, statistics, sys
label, path = sys.argv[1:]
rows = list(csv.DictReader(open(path)))
t = sorted(float(r["time_to_converge"]) for r in rows if r["converged"] == "1")
u = max(float(r["max_abs_u"]) for r in rows)
pct = lambda q: t[min(len(t) - 1, int(q * len(t)))]
print(f"| {label} | {len(t)}/{len(rows)} | "
      + (f"{statistics.median(t):.1f} s | {pct(0.9):.1f} s | {t[-1]:.1f} s |" if t else "- | - | - |")
      + f" {u:.0f} |")
PY
}
echo "| case, design | converged in 300 s | median | 90th percentile | max | max abs u [N m] |"
echo "|---|---|---|---|---|---|"
c1="ddfc-grm1-case1.xml -1:1 2.5:4"
o67="--set ddfc.orbit_qd1=6.7 --set ddfc.orbit_guess=-0.383,4.425"
sched="--set ddfc.fast_radius=0.3 --set ddfc.fast_below=0.05 --set ddfc.fast_leave=0.2"
row "GRM-I case I, shipped (radial 0.8, tau 5 ms, orbit qd1 7.483, eps 2)" $c1
row "GRM-I case I, orbit at qd1 6.7" $c1 $o67
row "GRM-I case I, + tau 10 ms, radial 0.6" $c1 $o67 --set ddfc.tau=0.01 --set ddfc.radius=0.6
row "GRM-I case I, + eps 2.25 and the schedule without redesign" $c1 $o67 --set ddfc.tau=0.01 \
  --set ddfc.radius=0.6 --set ddfc.epsilon=2.25 $sched --set ddfc.fast_redesign=0
row "GRM-I case I, + the fast stage (0.3) designed where it takes over" \
  ddfc-grm1-case1-fast.xml -1:1 2.5:4 --set ddfc.fast_radius=0.3
row "GRM-I case I, ddfc-grm1-case1-fast.xml (the fast stage at 0.1)" ddfc-grm1-case1-fast.xml \
  -1:1 2.5:4
c2="ddfc-grm1-case2.xml 18.292:20.292 -19:-17.5"
row "GRM-I case II, shipped (radial 0.9, eps 1)" $c2
row "GRM-I case II, tau 10 ms" $c2 --set ddfc.tau=0.01
row "GRM-I case II, tau 10 ms, eps 2" $c2 --set ddfc.tau=0.01 --set ddfc.epsilon=2
row "GRM-I case II, ddfc-grm1-case2-fast.xml (+ the schedule to 0.8 below 0.003)" \
  ddfc-grm1-case2-fast.xml 18.292:20.292 -19:-17.5
g2="ddfc-grm2.xml 8.3:10.3 -7.04:-5.54"
row "GRM-II, shipped (Table 4 poles, eps 1.5)" $g2
row "GRM-II, tau 10 ms" $g2 --set ddfc.tau=0.01
row "GRM-II, tau 10 ms, schedule to 0.6 below 0.01 without redesign" $g2 --set ddfc.tau=0.01 \
  --set ddfc.fast_radius=0.6 --set ddfc.fast_below=0.01 --set ddfc.fast_leave=0.05 \
  --set ddfc.fast_redesign=0
row "GRM-II, the same with redesign" $g2 --set ddfc.tau=0.01 --set ddfc.fast_radius=0.6 \
  --set ddfc.fast_below=0.01 --set ddfc.fast_leave=0.05
row "GRM-II, ddfc-grm2-fast.xml (tau 10 ms, poles 0.7/0.72 +- 0.1i, eps 1, schedule to 0.6)" \
  ddfc-grm2-fast.xml 8.3:10.3 -7.04:-5.54

#!/usr/bin/env bash
# Reproduces the DDFC results table of docs/ddfc.md: each row runs one scenario
# with one variant of the design and prints its time to converge (the summary's time_to_converge:
# step_norm < 1e-6 at every crossing from then on), the peak torque and the fixed point the run
# settled on.
# Usage: scripts/ddfc-experiments.sh   (after scripts/setup.sh; ~1 minute)
set -euo pipefail
cd "$(dirname "$0")/.."
g=build/tools/gymsim
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
off1="--set=initial.qpos=-3.141592653589793,0.01,0.01 --set=initial.qvel=7.493,-0.2682233231022236,4.393192015319024"
row() {  # scenario | label | args...
  local scenario=$1 label=$2
  shift 2
  if ! $g run "models/scenarios/$scenario" "$@" --out "$tmp/r" >"$tmp/s.json" 2>"$tmp/err"; then
    if [ ! -s "$tmp/s.json" ]; then
      echo "| $scenario | $label | refused: $(tail -1 "$tmp/err" | cut -c9-140)... | | |"
      return
    fi
  fi
  python3 - "$tmp" "$scenario" "$label" <<'PY'
import json, sys
tmp, scenario, label = sys.argv[1:]
s = json.load(open(f"{tmp}/s.json"))
fp = s["fixed_point"] or []
if s["converged"] and fp:
    where = "(%.4f, %.4f, %.4f)" % tuple(fp[3:6])
elif s["status"] == "ok" and fp and abs(fp[3] - s["controller_summary"]["orbit"]["x0"][3]) > 1:
    where = "escaped (qd1 = %.2f at the end)" % fp[3]
else:
    where = "%s, step_norm %.2g at the end" % (s["status"], s["step_norm"] or float("nan"))
converged = s["converged"] and s["time_to_converge"] is not None
t = "%.1f s" % s["time_to_converge"] if converged else "no (%.0f s run)" % s["duration"]
print(f"| {scenario} | {label} | {t} | {s['max_abs_u']:.0f} | {where} |")
PY
}
echo "| scenario | variant | time to converge | max abs u [N m] | settled qd (qd1, qd2, qd3) |"
echo "|---|---|---|---|---|"
row ddfc-grm2.xml "Table 4 (first four poles, eps 1.5)"
row ddfc-grm2.xml "radial 0.8, eps 1.5" --set ddfc.gains=radial --set ddfc.radius=0.8
row ddfc-grm2.xml "literal paper design" --set ddfc.design=paper
row ddfc-grm1-case1.xml "Table 2 poles (first four), eps 2" --set ddfc.gains=poles
row ddfc-grm1-case1.xml "Table 2 poles, from 0.01 off the orbit" --set ddfc.gains=poles $off1
row ddfc-grm1-case1.xml "radial 0.8 (shipped)"
row ddfc-grm1-case1.xml "radial 0.8, from 0.01 off the orbit" $off1
row ddfc-grm1-case1.xml "LQR Q = I, R = 1e-6 I, eps 0.5" --set ddfc.gains=lqr --set ddfc.epsilon=0.5
row ddfc-grm1-case1.xml "LQR R = 1e-4 I" --set ddfc.gains=lqr --set ddfc.lqr_r=1e-4
row ddfc-grm1-case2.xml "Table 2 poles (first four), eps 5" --set ddfc.gains=poles --set ddfc.epsilon=5
row ddfc-grm1-case2.xml "radial 0.9, eps 5" --set ddfc.epsilon=5
row ddfc-grm1-case2.xml "radial 0.9, eps 1 (shipped)"
row ddfc-grm1-case2.xml "radial 0.8, eps 1" --set ddfc.radius=0.8
row ddfc-grm1-case2.xml "LQR R = 1e-4 I, eps 1" --set ddfc.gains=lqr --set ddfc.lqr_r=1e-4

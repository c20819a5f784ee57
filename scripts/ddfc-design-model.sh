#!/usr/bin/env bash
# Reproduces the tables "Design on one model, run on another" of docs/ddfc.md: the DDFC design of
# Table 2 case I made on the nominal GRM-I (ddfc.design_model), run on plants whose links' masses,
# centres of mass and moments of inertia are off, from case I's own start, for 300 s.
#   one at a time   each of the 9 numbers at 0.9, 0.95, 1, 1.05 and 1.1 times its value
#   all at once     SAMPLES random plants, each of the 9 uniform within +-5 %, then +-10 %; the
#                   +-5 % plants with LQR gains (R = 1e-4 I); the +-10 % plants with the design
#                   made on each plant itself
#   why             the +-5 % and +-10 % plants by the spectral radius of the nominal law's linear
#                   loop on each (controller_summary.on_plant of a run of 0 s)
# The centre of mass varies along the link (com.2: the other two are 0), the moment about the
# hinge axis (inertia.1: the others do not enter the planar motion).
# Usage: scripts/ddfc-design-model.sh [SAMPLES]   (after scripts/setup.sh; ~45 min on 2 cores)
set -euo pipefail
cd "$(dirname "$0")/.."
g=build/tools/gymsim
samples=${1:-200}
out=${OUT:-runs/ddfc-design-model}
mkdir -p "$out"
scenario=models/scenarios/ddfc-grm1-case1.xml
nominal="--set ddfc.design_model=../gymnast-grm1.xml"
# link, mass [kg], com.2 [m], inertia.1 [kg m^2] (models/gymnast-grm1.xml)
links="link1 6.06 -0.299 0.193
link2 33.4 -0.245 1.8
link3 20.7 -0.377 1.56"
# NAME=LO:HI for the value v off by +-f (LO < HI for a negative v too)
range() { python3 -c "v, f = $2, $3; a, b = sorted((v * (1 - f), v * (1 + f))); print(f'$1={a!r}:{b!r}')"; }
axes() {  # f -> the 9 --vary of the random plants
  while read -r link m c i; do
    echo "--vary $(range model.$link.mass "$m" "$1") --vary $(range model.$link.com.2 "$c" "$1")" \
      "--vary $(range model.$link.inertia.1 "$i" "$1")"
  done <<<"$links"
}
times() {  # label csv: the time to converge at each grid point
  python3 - "$1" "$2" <<'PY'
import csv, sys
label, path = sys.argv[1:]
cells = [f"{float(r['time_to_converge']):.1f} s" if r["converged"] == "1"
         else "no" if r["status"] == "ok" else r["status"] for r in csv.DictReader(open(path))]
print(f"| {label} | " + " | ".join(cells) + " |")
PY
}
summary() {  # label csv
  python3 - "$1" "$2" <<'PY'
import csv, statistics, sys
label, path = sys.argv[1:]
rows = list(csv.DictReader(open(path)))
t = sorted(float(r["time_to_converge"]) for r in rows if r["converged"] == "1")
why = {"ok": "not converged in 300 s", "error": "design refused"}
bad = [why.get(r["status"], r["status"]) for r in rows if r["converged"] != "1"]
print(f"| {label} | {len(t)}/{len(rows)} | "
      + (f"{statistics.median(t):.1f} s | {t[-1]:.1f} s |" if t else "- | - |")
      + f" {', '.join(f'{bad.count(s)} {s}' for s in sorted(set(bad)))} |")
PY
}
radii() {  # label csv: converged plants by the nominal law's linear radius on each
  python3 - "$1" "$2" "$g" "$scenario" <<'PY'
import csv, json, subprocess, sys, tempfile
from concurrent.futures import ThreadPoolExecutor
label, path, g, scenario = sys.argv[1:]
rows = list(csv.DictReader(open(path)))
names = [k for k in rows[0] if k.startswith("model.")]
def radius(r):
    sets = [a for n in names for a in ("--set", f"{n}={r[n]}")]
    with tempfile.TemporaryDirectory() as d:
        p = subprocess.run([g, "run", scenario, "--set", "ddfc.design_model=../gymnast-grm1.xml",
                            *sets, "--duration", "0", "--out", d + "/r"], capture_output=True,
                           check=True)
    return json.loads(p.stdout)["controller_summary"]["on_plant"].get("spectral_radius")
with ThreadPoolExecutor(2) as pool:
    rs = list(pool.map(radius, rows))
bins = [("< 0.85", lambda x: x < 0.85), ("0.85-0.9", lambda x: 0.85 <= x < 0.9),
        ("0.9-0.95", lambda x: 0.9 <= x < 0.95), ("0.95-1", lambda x: 0.95 <= x < 1),
        (">= 1", lambda x: x >= 1)]
cells = []
for name, inside in bins + [("no orbit", None)]:
    sel = [r for r, x in zip(rows, rs) if (x is None if inside is None else x is not None and inside(x))]
    cells.append(f"{sum(r['converged'] == '1' for r in sel)}/{len(sel)}")
print(f"| {label} | " + " | ".join(cells) + " |")
PY
}
echo "| one number off | x 0.9 | x 0.95 | x 1 | x 1.05 | x 1.1 |"
echo "|---|---|---|---|---|---|"
while read -r link m c i; do
  for p in "mass $m" "com.2 $c" "inertia.1 $i"; do
    set -- $p
    grid=$(python3 -c "v = $2; a, b = sorted((0.9 * v, 1.1 * v)); print(f'{a!r}:{b!r}:5')")
    f="$out/one-$link-$1.csv"
    $g sweep $scenario $nominal --vary "model.$link.$1=$grid" --duration 300 -o "$f" 2>/dev/null >&2
    times "$link $1" "$f"
  done
done <<<"$links"
echo
echo "| plants | converged | median time | max time | the others |"
echo "|---|---|---|---|---|"
for f in 0.05 0.1; do
  $g sweep $scenario $nominal $(axes $f) --samples "$samples" --duration 300 \
    -o "$out/all-$f.csv" 2>/dev/null >&2
  summary "all 9 within +-$(python3 -c "print(round($f * 100))") %, nominal design" "$out/all-$f.csv"
done
$g sweep $scenario $nominal --set ddfc.gains=lqr --set ddfc.lqr_r=1e-4 $(axes 0.05) \
  --samples "$samples" --duration 300 -o "$out/lqr-0.05.csv" 2>/dev/null >&2
summary "all 9 within +-5 %, nominal design with LQR gains (R = 1e-4 I)" "$out/lqr-0.05.csv"
$g sweep $scenario $(axes 0.1) --samples "$samples" --duration 300 -o "$out/own-0.1.csv" \
  2>/dev/null >&2
summary "all 9 within +-10 %, each plant's own design" "$out/own-0.1.csv"
echo
echo "| plants | radius < 0.85 | 0.85-0.9 | 0.9-0.95 | 0.95-1 | >= 1 | no orbit at qd1 = 7.483 |"
echo "|---|---|---|---|---|---|---|"
radii "all 9 within +-5 %, nominal design" "$out/all-0.05.csv"
radii "all 9 within +-10 %, nominal design" "$out/all-0.1.csv"

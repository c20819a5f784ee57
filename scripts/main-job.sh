#!/usr/bin/env bash
# The main job: the free GRM-I giant swing (paper 1, Fig. 2a) end to end.
# Results land in runs/free-grm1-case1/ (trajectory.csv, sections.csv, summary.json).
set -euo pipefail
cd "$(dirname "$0")/.."
build/tools/gymsim shoot models/gymnast-grm1.xml --qd1 7.483
build/tools/gymsim run models/scenarios/free-grm1-case1.xml --out runs/free-grm1-case1
# Its figures (runs/free-grm1-case1/figures/), then DDFC on GRM-II (paper 1, sec. 5.2, Table 4):
# beside the free motion from the same start, t = 40-64 s, where DDFC captures the swing and the
# free motion stays chaotic (24 s, under 2 MB); the settled swing (t = 110-120 s) as a
# stick-figure video, and one settled period as a stick diagram.
build/tools/gymsim plot runs/free-grm1-case1
mkdir -p renders
build/tools/gymsim render models/scenarios/ddfc-grm2.xml --from 40 --duration 64 \
  --compare-set controller=none --size 1280x720 --fps 30 --crf 30 --trail 3 --plots none \
  -o renders/ddfc-grm2-compare.mp4
build/tools/gymsim render models/scenarios/ddfc-grm2.xml --from 110 --duration 120 --style stick \
  -o renders/ddfc-grm2-stick.mp4
build/tools/gymsim stick models/scenarios/ddfc-grm2.xml --duration 130 -o renders/ddfc-grm2-stick.png

#!/usr/bin/env bash
# The main job: the free GRM-I giant swing (paper 1, Fig. 2a) end to end.
# Results land in runs/free-grm1-case1/ (trajectory.csv, sections.csv, summary.json).
set -euo pipefail
cd "$(dirname "$0")/.."
build/tools/gymsim shoot models/gymnast-grm1.xml --qd1 7.483
build/tools/gymsim run models/scenarios/free-grm1-case1.xml --out runs/free-grm1-case1
# Its figures (runs/free-grm1-case1/figures/), then DDFC on GRM-II (paper 1, sec. 5.2), which
# settles near t = 113 s: the last 20 s as a video and one settled period as a stick diagram.
build/tools/gymsim plot runs/free-grm1-case1
mkdir -p renders
build/tools/gymsim render models/scenarios/ddfc-grm2.xml --duration 130 --from 110 -o renders/ddfc-grm2-settled.mp4
build/tools/gymsim stick models/scenarios/ddfc-grm2.xml --duration 130 -o renders/ddfc-grm2-stick.png

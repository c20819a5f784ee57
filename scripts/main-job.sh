#!/usr/bin/env bash
# The main job: the free GRM-I giant swing (paper 1, Fig. 2a) end to end.
# Results land in runs/free-grm1-case1/ (trajectory.csv, sections.csv, summary.json).
set -euo pipefail
cd "$(dirname "$0")/.."
build/tools/gymsim shoot models/gymnast-grm1.xml --qd1 7.483
build/tools/gymsim run models/scenarios/free-grm1-case1.xml --out runs/free-grm1-case1

#!/usr/bin/env bash
# Sets up, builds and runs the main job on the shipped default scenarios: every controller of
# each scenario in both modes (the paper's cases on the control-oriented model and on the
# full vehicle, the transition and the back-transition, the certified hover), printing the
# barrier and the requirements verdict of each flight; outputs under out/ (or $1): one folder per flight with
# trajectory.csv, result.json and verdict.json, and summary.json. About 5 s after the build
# on 2 cores (flights two at a time, tricert run --jobs).
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/setup-debian.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)"
./build/tricert run scenarios/paper_case1.toml scenarios/paper_case2.toml \
  scenarios/paper_case2_variance.toml scenarios/paper_case1_full_hover.toml \
  scenarios/paper_case1_full.toml scenarios/transition.toml scenarios/back_transition.toml \
  scenarios/hover_certify.toml \
  --out "${1:-out}"

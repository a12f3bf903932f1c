#!/usr/bin/env bash
# Sets up, builds and runs the main job on the shipped default scenarios: every gain set of
# each paper case in both modes, printing each verdict; outputs under out/ (or $1).
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/setup-debian.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)"
./build/tricert run scenarios/paper_case1.toml scenarios/paper_case2.toml \
  scenarios/paper_case2_variance.toml --out "${1:-out}"

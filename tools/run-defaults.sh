#!/usr/bin/env bash
# Sets up, builds and runs the main job: `tricert report` on the shipped default
# (scenarios/default_report.toml): the paper's Case 1 (IAOBS tool-tuned, IAOBS_PAPER, BS, PID; control-oriented
# plant and full vehicle) and Case 2, the transition and the back-transition, the gain
# conditions, the roll-channel interval proof and the 10,000-run Case 2 campaign, written
# to out/ (or $1): result.json (the verdicts and their evidence), index.html, junit.xml,
# plots/, and each flight's and stage's own files. Exits with the report's verdict (0 every
# deciding requirement passed, 1 one failed, 3 inconclusive or not run).
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/setup-debian.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)"
./build/tricert report scenarios/default_report.toml --out "${1:-out}"

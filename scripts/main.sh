#!/usr/bin/env bash
# Quick start, first command: install what is missing, build, and run the main job —
# for now `contactfusion fuse` on the shipped example, printing the fused contacts.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
./build/predictor/contactfusion fuse config/examples/two_contacts.jsonl --config config/integrator.yaml "$@"

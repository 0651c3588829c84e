#!/usr/bin/env bash
# Quick start, first command: install what is missing, build, and run the main job — the
# validation experiment (paper Table I) on the built-in scenario. Extra arguments go to
# `contactfusion validate` (e.g. --seeds 1-5, --scenario FILE.yaml, --report DIR).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
./build/bin/contactfusion validate --jobs 2 "$@"

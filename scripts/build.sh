#!/usr/bin/env bash
# Installs missing Debian packages, then configures and builds contactfusion in build/.
# Used by main.sh and test.sh; safe to run again (incremental).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
jobs=$(nproc 2>/dev/null || echo 2)
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release > build.log 2>&1 || { cat build.log; echo "build: cmake configure failed (log: build.log)" >&2; exit 1; }
cmake --build build -j "$jobs" >> build.log 2>&1 || { tail -50 build.log; echo "build: compilation failed (log: build.log)" >&2; exit 1; }
echo "build: ok (build/, log: build.log)"

#!/usr/bin/env bash
# The server under a long run: scripts/soak.sh [MINUTES] (default 10). Builds the command if
# needed; the report and logs go to soak-report/ (scripts/soak.py says what is checked).
set -euo pipefail
cd "$(dirname "$0")/.."
minutes=${1:-10}
[ -x build/bin/contactfusion ] || bash scripts/build.sh
exec python3 scripts/soak.py "$PWD/build/bin/contactfusion" "$minutes" "$PWD/soak-report"

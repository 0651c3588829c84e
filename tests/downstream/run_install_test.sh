#!/bin/sh
# install.downstream: installs the build tree into a fresh prefix, builds tests/downstream
# against the installed package, and runs the installed command from outside the clone.
# Usage: run_install_test.sh BUILD_DIR WORK_DIR CMAKE
set -eu
build=$1 work=$2 cmake=$3
src=$(cd "$(dirname "$0")" && pwd)
rm -rf "$work"
mkdir -p "$work"
prefix=$work/prefix
"$cmake" --install "$build" --prefix "$prefix" > "$work/install.log"
"$cmake" -S "$src" -B "$work/downstream" -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_BUILD_TYPE=Release > "$work/configure.log" 2>&1 \
  || { cat "$work/configure.log"; exit 1; }
"$cmake" --build "$work/downstream" -j 2 > "$work/build.log" 2>&1 || { tail -40 "$work/build.log"; exit 1; }
"$work/downstream/fuse_two_batches"
"$work/downstream/load_service" "$prefix/share/contactfusion/config/service.yaml"
# The installed binary, run from a folder outside the clone, finds its built-in data itself.
cd "$work"
"$prefix/bin/contactfusion" validate --help > validate_help.txt
grep -q -- "--scenario" validate_help.txt
"$prefix/bin/contactfusion" fuse "$prefix/share/contactfusion/config/examples/two_contacts.jsonl" --strict > fuse.json
grep -q '"centroid"' fuse.json
"$prefix/bin/contactfusion" replay "$prefix/share/contactfusion/config/examples/readings.jsonl" > replay.json
grep -q '"link":"finger1_distal"' replay.json
# The example controller builds against the installed client library and runs (no server here).
"$cmake" -S "$prefix/share/contactfusion/config/examples/controller" -B "$work/controller" -DCMAKE_PREFIX_PATH="$prefix" \
  -DCMAKE_BUILD_TYPE=Release > "$work/controller_configure.log" 2>&1 || { cat "$work/controller_configure.log"; exit 1; }
"$cmake" --build "$work/controller" -j 2 > "$work/controller_build.log" 2>&1 || { tail -40 "$work/controller_build.log"; exit 1; }
CYCLONEDDS_URI="file://$prefix/share/contactfusion/config/cyclonedds_loopback.xml" \
  "$work/controller/example_controller" --namespace /install_test --domain 14 --seconds 0.3 > controller.txt || true
grep -q "no contactfusion server on namespace /install_test" controller.txt
echo "install test: ok"

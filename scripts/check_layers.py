#!/usr/bin/env python3
"""The layout's two rules, checked on the source tree (CTest runs both).

check_layers.py ROOT
    every #include "contactfusion/<module>/..." in a library folder names a module that the
    folder's CMake target links (the table below is the same as the link lines); tests and
    benchmarks may include anything, and nothing includes them.
check_layers.py ROOT --outside-references
    no file of the project sends its reader outside the repository (to the developers' own
    notes): the only allowed mention is the CMake default of the third-party robot models.
"""
import pathlib
import re
import subprocess
import sys

# folder (longest prefix first) -> (module name in include paths, modules it may include)
LAYERS = [
    ("fusion/common/", "common", {"common"}),
    ("fusion/", "fusion", {"common", "fusion"}),
    ("scene/sim/", "sim", {"common", "scene", "sim"}),
    ("scene/", "scene", {"common", "scene"}),
    ("predictor/generators/", "generators", {"common", "fusion", "scene", "generators"}),
    ("predictor/prediction/", "prediction", {"common", "fusion", "scene", "generators", "prediction"}),
    ("predictor/grasp/", "grasp", {"common", "fusion", "scene", "generators", "prediction", "grasp"}),
    ("predictor/io/", "io", {"common", "fusion", "scene", "generators", "prediction", "io"}),
    # DDS stands alone (the client links it without the fusion); the server is the service on it.
    ("predictor/dds/", "dds", {"dds"}),
    ("predictor/client/", "client", {"dds", "client"}),
    ("predictor/server/", "server", {"common", "fusion", "scene", "generators", "prediction", "io", "dds", "server"}),
    ("predictor/validation/", "validation",
     {"common", "fusion", "scene", "sim", "generators", "prediction", "grasp", "io", "validation"}),
    ("predictor/cli/", "cli",
     {"common", "fusion", "scene", "sim", "generators", "prediction", "grasp", "io", "validation", "dds", "server", "client",
      "cli"}),
]
INCLUDE = re.compile(r'^\s*#\s*include\s*[<"]([^">]+)[">]', re.M)


def tracked(root):
    out = subprocess.run(["git", "-C", str(root), "ls-files", "--cached", "--others", "--exclude-standard"],
                         capture_output=True, text=True, check=True).stdout
    return [p for p in out.splitlines() if (root / p).is_file()]


def check_layers(root):
    problems = []
    for rel in tracked(root):
        if not rel.endswith((".hpp", ".cpp", ".h", ".cc")):
            continue
        text = (root / rel).read_text(errors="replace")
        layer = next((l for l in LAYERS if rel.startswith(l[0])), None)
        for inc in INCLUDE.findall(text):
            if layer is not None and (inc.startswith("tests/") or inc.startswith("test_utils") or "bench/" in inc):
                problems.append(f"{rel}: includes test code '{inc}'")
            m = re.match(r"contactfusion/([a-z_]+)/", inc)
            if layer is None or m is None:
                continue
            if m.group(1) not in layer[2]:
                problems.append(f"{rel}: the {layer[1]} layer includes '{inc}' (it may include: "
                                f"{', '.join(sorted(layer[2]))})")
    return problems


OUTSIDE = re.compile(r"\.\./shared|\bshared/(robots|paper)|\b(DESIGN|STYLE|PITFALLS|VALIDATION|ROS2_WIRE)\.md")


def check_references(root):
    problems = []
    for rel in tracked(root):
        if rel.endswith((".png", ".stl", ".dae", ".obj", ".jsonl")) or rel == "scripts/check_layers.py":
            continue
        try:
            lines = (root / rel).read_text().splitlines()
        except UnicodeDecodeError:
            continue
        for n, line in enumerate(lines, 1):
            if not OUTSIDE.search(line):
                continue
            # The one allowed mention: where the tests look for third-party models by default.
            if rel == "CMakeLists.txt" and "CONTACTFUSION_ROBOTS_DIR" in line:
                continue
            problems.append(f"{rel}:{n}: points outside the repository: {line.strip()}")
    return problems


def self_test():
    """A throw-away git tree where fusion/ includes scene/: the check must report it."""
    import tempfile
    with tempfile.TemporaryDirectory() as d:
        root = pathlib.Path(d)
        (root / "fusion/src").mkdir(parents=True)
        (root / "fusion/src/bad.cpp").write_text('#include "contactfusion/scene/robot_model.hpp"\n')
        (root / "scene/src").mkdir(parents=True)
        (root / "scene/src/ok.cpp").write_text('#include "contactfusion/common/error.hpp"\n')
        subprocess.run(["git", "init", "-q", str(root)], check=True)
        problems = check_layers(root)
    if len(problems) == 1 and "fusion/src/bad.cpp: the fusion layer includes" in problems[0]:
        print("self-test: ok")
        return 0
    print("self-test: expected one problem in fusion/src/bad.cpp, got", problems)
    return 1


def main():
    if sys.argv[1:] == ["--self-test"]:
        return self_test()
    root = pathlib.Path(sys.argv[1]).resolve()
    if "--outside-references" in sys.argv[2:]:
        problems, ok = check_references(root), "references: ok"
    else:
        problems, ok = check_layers(root), "layers: ok"
    for p in problems:
        print(p)
    if problems:
        print(f"{len(problems)} problem(s)")
        return 1
    print(ok)
    return 0


if __name__ == "__main__":
    sys.exit(main())

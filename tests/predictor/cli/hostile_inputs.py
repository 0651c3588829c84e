#!/usr/bin/env python3
"""A corpus of bad and extreme inputs, as a hostile user would give them, across fuse, replay,
inspect, render and validate. Each must end with a clear error (exit 1, 2 or 3) whose message
names the file, line, key or option, within 60 s, without a signal, and without touching any
file it was not asked to write (protected files keep their bytes; no temporary is left).
These are other inputs than the ones that found the defects (those have unit tests); the
classes are the same: uncaught exceptions, deep nesting, unbounded work, lost data, silent
wrong results, paths outside the folders allowed.

usage: hostile_inputs.py CONTACTFUSION SOURCE_DIR WORK_DIR"""
import hashlib
import os
import re
import shutil
import subprocess
import sys

cf, src, work = sys.argv[1], sys.argv[2], sys.argv[3]
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
os.chdir(work)
examples = os.path.join(src, "config", "examples")
readings = os.path.join(examples, "readings.jsonl")
records = os.path.join(examples, "two_contacts.jsonl")
reduced = os.path.join(src, "tests", "predictor", "validation", "data", "validation_reduced.yaml")


def write(name, text, mode="w"):
    with open(name, mode) as f:
        f.write(text)
    return name


def digest(path):
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()


# Files that must keep their bytes whatever the commands do.
shutil.copy(readings, "in.jsonl")
shutil.copy(records, "records.jsonl")
os.link("in.jsonl", "in_hardlink.jsonl")
os.symlink("records.jsonl", "records_alias.jsonl")
write("existing.json", "keep me\n")
write("existing.png", "keep me too\n")
protected = ["in.jsonl", "records.jsonl", "existing.json", "existing.png"]
before = {p: digest(p) for p in protected}

plug = '{"event": "plug", "source": "ft", "stamp_ns": 0, "settings": {"type": "regular", "ttl": 0.01}}'
cases = [
    # (name, arguments, regex the error must match)
    ("fuse: a stamp beyond int64 as a float", ["fuse", write("f1.jsonl", plug + '\n{"event": "tick", "stamp_ns": 1e19}\n')],
     r"f1\.jsonl:2: stamp_ns"),
    ("fuse: a negative stamp below int64", ["fuse", write("f2.jsonl", '{"event": "tick", "stamp_ns": -9223372036854775809}\n')],
     r"f2\.jsonl:1: (stamp_ns|not valid JSON)"),
    ("fuse: objects nested 40 deep", ["fuse", write("f3.jsonl", '{"event": "tick", "stamp_ns": 1, "x": ' + '{"a": ' * 40 + '1' + '}' * 40 + '}\n')],
     r"f3\.jsonl:1: nested deeper than 32"),
    ("fuse: a likelihood given as text, strict", ["fuse", "--strict", write("f4.jsonl", plug + '\n{"source": "ft", "stamp_ns": 1, "type": "regular", "hypotheses": [{"p": [0.4, 0.1, 0.8], "l": "0.5"}]}\n')],
     r"f4\.jsonl:2: hypotheses\[0\]\.l"),
    ("fuse: a folder as the config", ["fuse", "--config", ".", records], r"\.: is a folder"),
    ("fuse: a device as the config", ["fuse", "--config", "/dev/urandom", records], r"/dev/urandom: is a device"),
    ("fuse: a limit of zero", ["fuse", "--set", "integrator.limits.max_voxels=0", records], r"limits\.max_voxels: got 0"),
    ("fuse: output over the input through a symbolic link", ["fuse", "records.jsonl", "--output", "records_alias.jsonl"],
     r"records_alias\.jsonl: is the input"),
    ("fuse: --output and --ply the same file", ["fuse", records, "--output", "same.ply", "--ply", "same.ply"], r"same\.ply: named by two"),
    ("fuse: a failing run keeps the existing output", ["fuse", write("f8.jsonl", "{not json}\n"), "--output", "existing.json"],
     r"f8\.jsonl:1: not valid JSON"),
    ("fuse: an octomap into a missing folder", ["fuse", records, "--octomap", "no/such/dir/space.bt"], r"no/such/dir/space\.bt"),
    ("fuse: an octomap of an unknown kind", ["fuse", records, "--octomap", "space.vtk"], r"--octomap space\.vtk"),
    ("replay: a wrench with two force components", ["replay", write("r1.jsonl", '{"type": "wrench", "stamp_ns": 1, "force": [1, 2], "torque": [0, 0, 0]}\n')],
     r"r1\.jsonl:1: force"),
    ("replay: a quaternion of norm 0.5", ["replay", write("r2.jsonl", '{"type": "object_pose", "stamp_ns": 5, "object": "box", "position": [0.6, 0, 0.75], "orientation": [0, 0, 0, 0.5]}\n')],
     r"r2\.jsonl:1: orientation: got a quaternion of norm 0\.5"),
    ("replay: a covariance of 35 numbers", ["replay", write("r3.jsonl", '{"type": "object_pose", "stamp_ns": 5, "object": "box", "position": [0.6, 0, 0.75], "orientation": [0, 0, 0, 1], "covariance": [' + ", ".join(["0"] * 35) + ']}\n')],
     r"r3\.jsonl:1: covariance"),
    ("replay: a number beyond double range in a tactile pad", ["replay", write("r4.jsonl", '{"type": "tactile", "stamp_ns": 5, "pads": [[1e999]]}\n')],
     r"r4\.jsonl:1: not valid JSON"),
    ("replay: a depth image of -3 pixels", ["replay", write("r5.jsonl", '{"type": "depth", "stamp_ns": 5, "width": -3, "height": 2, "raw": "d.raw"}\n')],
     r"r5\.jsonl:1: width: got -3"),
    ("replay: a depth image 10^12 pixels wide", ["replay", write("r6.jsonl", '{"type": "depth", "stamp_ns": 5, "width": 1000000000000, "height": 2, "raw": "d.raw"}\n')],
     r"r6\.jsonl:1: width: got 1000000000000"),
    ("replay: a depth file outside the readings' folder", ["replay", write("r7.jsonl", '{"type": "depth", "stamp_ns": 5, "width": 2, "height": 2, "png": "/etc/passwd"}\n')],
     r"r7\.jsonl:1: png: '/etc/passwd' is outside"),
    ("replay: --record over the input through a hard link", ["replay", "in.jsonl", "--record", "in_hardlink.jsonl"], r"in_hardlink\.jsonl: is the input"),
    ("replay: --output and --record the same file", ["replay", readings, "--output", "both.json", "--record", "./both.json"], r"both\.json: named by both"),
    ("replay: a plug whose settings are not YAML", ["replay", write("r8.jsonl", '{"type": "plug", "stamp_ns": 1, "source": "extra", "settings": "{ttl: [}"}\n')],
     r"r8\.jsonl:1"),
    ("replay: a line of 70 MB", ["replay", write("r9.jsonl", '{"type": "tare", "stamp_ns": 1, "x": "' + "x" * (70 << 20) + '"}\n')],
     r"r9\.jsonl:1: .*(64 MiB|longer)"),
    ("inspect: /dev/zero as the robot's URDF", ["inspect", write("z.yaml", "robot:\n  urdfs:\n    - file: /dev/zero\n")],
     r"/dev/zero: is a device"),
    ("inspect: a mesh climbing out of the model folder", ["inspect", write("m.urdf", '<robot name="r"><link name="a"><visual><geometry><mesh filename="../../../../../../../etc/hostname"/></geometry></visual></link></robot>')],
     r"m\.urdf: link 'a' visual: mesh '\.\./.*' is /etc/hostname, outside the folders"),
    ("inspect: a package path escaping its package", ["inspect", "--package-path", work, write("p.urdf", '<robot name="r"><link name="a"><visual><geometry><mesh filename="package://x/../../../../../../etc/hostname"/></geometry></visual></link></robot>')],
     r"p\.urdf: link 'a' visual: mesh 'package://x/.*(outside the folders|not found)"),
    ("inspect: XML nested 5,000 deep", ["inspect", write("deep.urdf", '<robot name="r"><link name="a"/>' + "<g>" * 5000 + "</g>" * 5000 + "</robot>")],
     r"deep\.urdf: XML elements nested deeper than 256"),
    ("inspect: a cylinder of negative length", ["inspect", write("c.urdf", '<robot name="r"><link name="a"><collision><geometry><cylinder radius="0.1" length="-2"/></geometry></collision></link></robot>')],
     r"c\.urdf: link 'a' collision: cylinder length -2"),
    ("inspect: an infinite joint limit", ["inspect", write("l.urdf", '<robot name="r"><link name="a"/><link name="b"/><joint name="j" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/><limit lower="-inf" upper="1" effort="1" velocity="1"/></joint></robot>')],
     r"l\.urdf: malformed URDF: .*joint \[j\]"),
    ("inspect: a joint name that is not UTF-8", ["inspect", write("u.urdf", b'<robot name="r"><link name="a"/><link name="b"/><joint name="j\xc3\x28" type="fixed"><parent link="a"/><child link="b"/></joint></robot>', "wb")],
     r"u\.urdf: joint 'j.*not valid UTF-8"),
    ("inspect: max_mesh_triangles of zero", ["inspect", write("t.yaml", "robot:\n  urdfs:\n    - file: " + os.path.join(src, "config/robots/builtin/arm.urdf") + "\n  max_mesh_triangles: 0\n")],
     r"max_mesh_triangles: got 0"),
    ("inspect: a joint value of infinity", ["inspect", os.path.join(src, "config/robots/builtin.yaml"), "--joints", "joint2=inf"], r"joint 'joint2'"),
    ("render: a field of view of -5", ["render", "--output", "r.png", "--fov", "-5"], r"--fov: got -5"),
    ("render: an eye at infinity", ["render", "--output", "r.png", "--eye", "inf", "0", "0"], r"--eye/--target"),
    ("render: a sphere of negative radius", ["render", "--output", "r.png", "--objects", write("s.yaml", "objects:\n  - name: s\n    sphere: -0.1\n    pose: {xyz: [0.7, 0, 0.8], rpy: [0, 0, 0]}\n")],
     r"s\.yaml: objects\[0\] \('s'\)\.sphere: expected a radius > 0"),
    ("render: an object mesh outside the scene's folders", ["render", "--output", "r.png", "--objects", write("o.yaml", "objects:\n  - name: o\n    mesh: /etc/hostname\n    pose: {xyz: [0.7, 0, 0.8], rpy: [0, 0, 0]}\n")],
     r"o\.yaml: objects\[0\] \('o'\)\.mesh: .*outside the folders"),
    ("render: into a missing folder", ["render", "--output", "no/such/dir/r.png", "--width", "16", "--height", "16"], r"no/such/dir/r(_ids)?\.png"),
    ("validate: seeds with spaces", ["validate", "--seeds", "1 - 2", "--no-progress"], r"--seeds: got '1 - 2'"),
    ("validate: a URDF as the scenario", ["validate", "--scenario", os.path.join(src, "config/robots/builtin/arm.urdf"), "--no-progress"],
     r"arm\.urdf:1: .*expected a mapping"),
    ("validate: more seeds than the scenario allows", ["validate", "--scenario", write("v.yaml", open(reduced).read().replace("../../../../", os.path.join(src, "")) + "max_seeds: 2\n"), "--seeds", "1-3", "--no-progress"],
     r"at most 2 seeds: the scenario's max_seeds"),
    ("validate: --report under a regular file", ["validate", "--scenario", reduced, "--report", "existing.json/report", "--no-progress"],
     r"--report existing\.json/report"),
    ("validate: --jobs of a million", ["validate", "--scenario", reduced, "--jobs", "1000000", "--no-progress"], r"--jobs: expected 1\.\.64"),
]

failures = 0
for name, args, pattern in cases:
    try:
        p = subprocess.run([cf] + args, capture_output=True, timeout=60)
    except subprocess.TimeoutExpired:
        print(f"FAIL {name}: no answer within 60 s")
        failures += 1
        continue
    err = p.stderr.decode("utf-8", "replace")
    problems = []
    if p.returncode < 0 or p.returncode >= 128:
        problems.append(f"killed by a signal (exit {p.returncode})")
    elif p.returncode not in (1, 2, 3):
        problems.append(f"exit {p.returncode}, expected an error (1, 2 or 3)")
    if not re.search(pattern, err):
        problems.append(f"message does not match /{pattern}/: {err.strip()[:300]!r}")
    if problems:
        failures += 1
        print(f"FAIL {name}: " + "; ".join(problems))
    else:
        print(f"ok   {name}: {err.strip().splitlines()[-1][:160]}")

for p in protected:
    if digest(p) != before[p]:
        failures += 1
        print(f"FAIL {p} was changed")
left = [f for f in os.listdir(".") if ".partial" in f]
if left:
    failures += 1
    print(f"FAIL temporary files left: {left}")
print(f"hostile inputs: {len(cases)} cases, {failures} failures")
if failures == 0:
    print("hostile inputs: ok")
sys.exit(1 if failures else 0)

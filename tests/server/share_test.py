#!/usr/bin/env python3
"""Multi-robot sharing (paper §VII): robot A's server sees (range only) and shares its
hypothesis batches; robot B's server feels (no range of its own) and fuses A's with
--share-from. A's camera watches the same touches as B (A reads B's joint states and depth
images by remapping; its world is B's: the identity base pose). Passes when B's contacts carry
A's evidence (source "a/range") with sharing and never without, B's measuring contacts are
stronger with it (mean total likelihood), and B's recording replays bit for bit.

share_test.py CONTACTFUSION SCENARIO WORKDIR DOMAIN
"""
import json
import os
import pathlib
import shutil
import signal
import subprocess
import sys
import time

HERE = pathlib.Path(__file__).resolve().parent


def one_run(binary, scenario, work, domain, share, env):
    record, received = work / f"b_record_{share}.jsonl", work / f"b_received_{share}.jsonl"
    shutil.rmtree(str(record) + ".depth", ignore_errors=True)  # serve --record refuses to overwrite an earlier run's images
    a = subprocess.Popen([binary, "serve", "--namespace", "/a", "--domain", domain, "--config", str(HERE / "data/share_camera.yaml"),
                          "--share", "--markers-rate", "0", "--remap", "joint_states:=/b/joint_states",
                          "--remap", "depth/image:=/b/depth/image"],
                         stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, env=env)
    b_args = [binary, "serve", "--namespace", "/b", "--domain", domain, "--config", str(HERE / "data/share_feeling.yaml"),
              "--markers-rate", "0", "--record", str(record)]
    if share:
        b_args += ["--share-from", "/a=0,0,0,0,0,0"]
    b = subprocess.Popen(b_args, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, env=env)
    try:
        time.sleep(1.0)
        # Real time, not --fast: --fast paces the robot by B's cycles only, so A must keep up with
        # depth images coming faster than the camera's rate. Two failures in the loaded suite
        # (106 batches received, none in a contact) fit A falling behind by more than the
        # entries' ttl; not reproduced since, so B's whole log is printed if it happens again.
        robot = subprocess.run([binary, "simrobot", "--scenario", scenario, "--touches", "2", "--namespace", "/b",
                                "--domain", domain, "--output", str(received), "--wait", "20"],
                               capture_output=True, text=True, env=env, timeout=600)
        print(robot.stdout)
        if robot.returncode != 0:
            print(robot.stderr)
            return None
    finally:
        time.sleep(0.3)
        for p in (a, b):
            p.send_signal(signal.SIGINT)
        _, a_err = a.communicate(timeout=60)
        _, b_err = b.communicate(timeout=60)
    print("A:", a_err.strip().splitlines()[0] if a_err.strip() else "")
    print("B:", "\n   ".join(l for l in b_err.splitlines() if "shared" in l or "cycles published" in l or "a/" in l))
    if a.returncode != 0 or b.returncode != 0:
        print(f"FAIL: servers exited {a.returncode}, {b.returncode}")
        return None
    cycles = [json.loads(l) for l in received.read_text().splitlines() if l.strip()]
    rep = subprocess.run([binary, "replay", str(record), "--config", str(HERE / "data/share_feeling.yaml"),
                          "--output", str(work / f"b_replay_{share}.json")],
                         capture_output=True, text=True, env=env)
    replayed = json.loads((work / f"b_replay_{share}.json").read_text())["cycles"] if rep.returncode in (0, 3) else []
    same = len(replayed) == len(cycles) and all(
        {k: e[k] for k in ("stamp_ns", "contacts", "events")} == g for g, e in zip(cycles, replayed))
    contacts = [c for cyc in cycles for c in cyc["contacts"]]
    with_a = sum(1 for c in contacts if "a/range" in c["sources"])
    mean = sum(c["total_likelihood"] for c in contacts) / len(contacts) if contacts else 0.0
    if share and with_a == 0:  # what B's fusion did with A's batches: its whole log
        print("B's log:\n" + b_err)
    print(f"share={share}: {len(cycles)} cycles, {len(contacts)} contacts, {with_a} with A's evidence, "
          f"mean total likelihood {mean:.3f}; replay of B's recording {'equal' if same else 'DIFFERS'}")
    return {"with_a": with_a, "mean": mean, "same": same, "contacts": len(contacts)}


def main():
    binary, scenario, workdir, domain = sys.argv[1:5]
    work = pathlib.Path(workdir)
    work.mkdir(parents=True, exist_ok=True)
    env = dict(os.environ)
    config = pathlib.Path(binary).resolve().parent.parent / "share/contactfusion/config/cyclonedds_loopback.xml"
    env.setdefault("CYCLONEDDS_URI", "file://" + str(config))
    off = one_run(binary, scenario, work, domain, False, env)
    on = one_run(binary, scenario, work, domain, True, env)
    if not off or not on:
        print("FAIL: a run failed")
        return 1
    ok = on["with_a"] > 0 and off["with_a"] == 0 and on["mean"] > off["mean"] and on["same"] and off["same"]
    print(f"mean total likelihood of B's contacts: {off['mean']:.3f} alone, {on['mean']:.3f} with A's evidence "
          f"({on['mean'] / off['mean'] if off['mean'] else 0:.2f}x)")
    print("share test: ok" if ok else "FAIL")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())

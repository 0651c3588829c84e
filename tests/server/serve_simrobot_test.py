#!/usr/bin/env python3
"""serve + simrobot as two processes over loopback DDS; then replay of the server's own
--record. Passes when every cycle the robot received equals, field for field and bit for
bit (both sides print doubles as their shortest exact decimal), the cycle replay computes,
none is missing, and the server stopped cleanly on SIGINT.

serve_simrobot_test.py CONTACTFUSION SCENARIO WORKDIR DOMAIN [--touches N]
"""
import json
import os
import pathlib
import shutil
import signal
import subprocess
import sys
import time


def run(binary, scenario, workdir, domain, touches="2", serve_prefix=(), robot_prefix=(), serve_env=None, robot_env=None):
    """serve and simrobot (each under its command prefix and environment), then the replay
    comparison; returns the exit status."""
    work = pathlib.Path(workdir)
    work.mkdir(parents=True, exist_ok=True)
    record, received, replayed = work / "record.jsonl", work / "received.jsonl", work / "replay.json"
    for p in (record, received, replayed):
        if p.exists():
            p.unlink()
    # An earlier run's depth images: serve --record refuses to overwrite them.
    shutil.rmtree(work / "record.jsonl.depth", ignore_errors=True)
    env = dict(os.environ)
    config = pathlib.Path(binary).resolve().parent.parent / "share/contactfusion/config/cyclonedds_loopback.xml"
    env.setdefault("CYCLONEDDS_URI", "file://" + str(config))
    ns = "/serve_test"
    serve = subprocess.Popen([*serve_prefix, binary, "serve", "--namespace", ns, "--domain", domain, "--record", str(record)],
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=serve_env or env)
    try:
        robot = subprocess.run([*robot_prefix, binary, "simrobot", "--scenario", scenario, "--touches", touches, "--fast",
                                "--namespace", ns, "--domain", domain, "--output", str(received), "--wait", "20"],
                               capture_output=True, text=True, env=robot_env or env, timeout=600)
        print(robot.stdout)
        print(robot.stderr, file=sys.stderr)
        if robot.returncode != 0:
            print(f"FAIL: simrobot exited {robot.returncode}")
            return 1
    finally:
        time.sleep(0.3)
        serve.send_signal(signal.SIGINT)
        out, err = serve.communicate(timeout=60)
    print(out)
    print(err, file=sys.stderr)
    if serve.returncode != 0:
        print(f"FAIL: serve exited {serve.returncode} after SIGINT")
        return 1
    rep = subprocess.run([binary, "replay", str(record), "--output", str(replayed)], capture_output=True, text=True)
    if rep.returncode != 0:
        print(f"FAIL: replay of the record exited {rep.returncode}: {rep.stderr}")
        return 1
    expected = json.loads(replayed.read_text())["cycles"]
    got = [json.loads(line) for line in received.read_text().splitlines() if line.strip()]
    if not got:
        print("FAIL: the robot received no cycle")
        return 1
    mismatches = 0
    for i, (g, e) in enumerate(zip(got, expected)):
        e = {k: e[k] for k in ("stamp_ns", "contacts", "events")}
        if g != e:
            mismatches += 1
            if mismatches <= 3:
                print(f"cycle {i} differs:\n  received {json.dumps(g)[:400]}\n  replay   {json.dumps(e)[:400]}")
    contacts = sum(len(c["contacts"]) for c in got)
    print(f"{len(got)} cycles received, {len(expected)} replayed, {mismatches} differ; {contacts} contacts")
    if len(got) != len(expected) or mismatches or contacts == 0:
        print("FAIL")
        return 1
    print("serve/simrobot: ok")
    return 0


def main():
    binary, scenario, workdir, domain = sys.argv[1:5]
    touches = sys.argv[sys.argv.index("--touches") + 1] if "--touches" in sys.argv else "2"
    return run(binary, scenario, workdir, domain, touches)


if __name__ == "__main__":
    sys.exit(main())

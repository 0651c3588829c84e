#!/usr/bin/env python3
"""Three processes over loopback: `contactfusion serve` (Cyclone DDS), a Fast DDS peer and
`contactfusion simrobot` (Cyclone). The peer's joint state must be accepted by the server
(seen in the server's diagnostics, which the peer reads), and every contact array the peer
decodes must equal what the Cyclone-side robot decoded, cycle for cycle.

fastdds_interop_test.py CONTACTFUSION FASTDDS_PEER SCENARIO WORKDIR DOMAIN
"""
import json
import os
import pathlib
import signal
import subprocess
import sys
import time


def main():
    binary, peer_binary, scenario, workdir, domain = sys.argv[1:6]
    work = pathlib.Path(workdir)
    work.mkdir(parents=True, exist_ok=True)
    peer_out, robot_out = work / "fastdds_contacts.jsonl", work / "cyclone_contacts.jsonl"
    env = dict(os.environ)
    config = pathlib.Path(binary).resolve().parent.parent / "share/contactfusion/config/cyclonedds_loopback.xml"
    env.setdefault("CYCLONEDDS_URI", "file://" + str(config))
    ns = "/interop"
    serve = subprocess.Popen([binary, "serve", "--namespace", ns, "--domain", domain],
                             stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, env=env)
    peer = subprocess.Popen([peer_binary, domain, ns, str(peer_out), "joint2=0.5", "joint4=1.5"],
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=env)
    ok = False
    try:
        line = ""
        deadline = time.time() + 60
        while time.time() < deadline:
            line = peer.stdout.readline()
            if not line or "accepted" in line:
                break
        print(line.strip())
        if "accepted" not in line:
            print("FAIL: the server never reported the Fast DDS joint state as accepted")
            return 1
        robot = subprocess.run([binary, "simrobot", "--scenario", scenario, "--touches", "1", "--fast", "--namespace", ns,
                                "--domain", domain, "--output", str(robot_out), "--wait", "20"],
                               capture_output=True, text=True, env=env, timeout=600)
        print(robot.stdout)
        if robot.returncode != 0:
            print(f"FAIL: simrobot exited {robot.returncode}: {robot.stderr}")
            return 1
        time.sleep(1.0)
        ok = True
    finally:
        peer.send_signal(signal.SIGINT)
        rest, _ = peer.communicate(timeout=30)
        print(rest)
        serve.send_signal(signal.SIGINT)
        _, err = serve.communicate(timeout=30)
        print(err, file=sys.stderr)
    if not ok:
        return 1
    if peer.returncode != 0:
        print(f"FAIL: the Fast DDS peer exited {peer.returncode}")
        return 1
    fast = [json.loads(l) for l in peer_out.read_text().splitlines() if l.strip()]
    cyclone = [json.loads(l) for l in robot_out.read_text().splitlines() if l.strip()]
    # The peer was subscribed before the robot started: it saw every cycle the robot saw.
    first = cyclone[0]["stamp_ns"] if cyclone else None
    fast = [c for c in fast if first is not None and c["stamp_ns"] >= first]
    # Cycles of an earlier phase can share the first stamp (several cycles at one stamp, e.g.
    # plug events): align the two sequences where they agree best, then compare one to one.
    def differences(offset):
        return sum(1 for a, b in zip(fast[offset:], cyclone) if a != b)
    offset = min(range(0, max(0, len(fast) - len(cyclone)) + 1), key=differences)
    fast = fast[offset:offset + len(cyclone)]
    differ = differences(0)
    contacts = sum(len(c["contacts"]) for c in fast)
    print(f"{len(fast)} cycles decoded by Fast DDS, {len(cyclone)} by Cyclone, {differ} differ; {contacts} contacts")
    if not cyclone or len(fast) != len(cyclone) or differ or contacts == 0:
        print("FAIL")
        return 1
    print("fastdds interop: ok")
    return 0


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/env python3
"""serve and simrobot on two hosts: two network namespaces joined by a veth pair, each side's
Cyclone DDS pinned to its end of the link with the other end as its peer. The same check as
serve_simrobot_test.py (the contacts received equal a replay of the server's recording).
Exits 77 (CTest: skipped) with a message where network namespaces cannot be made (not root,
or a container that forbids them).

netns_test.py CONTACTFUSION SCENARIO WORKDIR DOMAIN
"""
import os
import pathlib
import subprocess
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import serve_simrobot_test  # noqa: E402

CONFIG = ("<CycloneDDS><Domain><General><Interfaces><NetworkInterface name=\"{iface}\"/></Interfaces>"
          "<AllowMulticast>false</AllowMulticast></General><Discovery><Peers><Peer address=\"{peer}\"/></Peers>"
          "<ParticipantIndex>auto</ParticipantIndex><MaxAutoParticipantIndex>20</MaxAutoParticipantIndex>"
          "</Discovery></Domain></CycloneDDS>")


def sh(*args):
    return subprocess.run(list(args), capture_output=True, text=True)


def main():
    binary, scenario, workdir, domain = sys.argv[1:5]
    tag = str(os.getpid() % 10000)
    a, b, va, vb = f"cfsrv{tag}", f"cfbot{tag}", f"cfa{tag}", f"cfb{tag}"
    subnet = f"10.{200 + int(tag) % 50}.{int(tag) % 250}"
    if os.geteuid() != 0:
        print("netns test: skipped: network namespaces need root")
        return 77
    made = sh("ip", "netns", "add", a)
    if made.returncode != 0:
        print(f"netns test: skipped: cannot create a network namespace here ({made.stderr.strip()})")
        return 77
    try:
        steps = [("ip", "netns", "add", b),
                 ("ip", "link", "add", va, "type", "veth", "peer", "name", vb),
                 ("ip", "link", "set", va, "netns", a), ("ip", "link", "set", vb, "netns", b),
                 ("ip", "-n", a, "addr", "add", f"{subnet}.1/24", "dev", va),
                 ("ip", "-n", b, "addr", "add", f"{subnet}.2/24", "dev", vb),
                 ("ip", "-n", a, "link", "set", va, "up"), ("ip", "-n", b, "link", "set", vb, "up"),
                 ("ip", "-n", a, "link", "set", "lo", "up"), ("ip", "-n", b, "link", "set", "lo", "up")]
        for step in steps:
            r = sh(*step)
            if r.returncode != 0:
                print(f"netns test: skipped: '{' '.join(step)}' failed: {r.stderr.strip()}")
                return 77
        ping = sh("ip", "netns", "exec", b, "ping", "-c", "1", "-W", "2", f"{subnet}.1")
        print(f"link {subnet}.1 <-> {subnet}.2: {'up' if ping.returncode == 0 else 'ping failed (may be absent)'}")
        serve_env = dict(os.environ, CYCLONEDDS_URI=CONFIG.format(iface=va, peer=f"{subnet}.2"))
        robot_env = dict(os.environ, CYCLONEDDS_URI=CONFIG.format(iface=vb, peer=f"{subnet}.1"))
        rc = serve_simrobot_test.run(binary, scenario, workdir, domain, "1",
                                     serve_prefix=("ip", "netns", "exec", a), robot_prefix=("ip", "netns", "exec", b),
                                     serve_env=serve_env, robot_env=robot_env)
        if rc == 0:
            print("netns test: ok (server and robot in two network namespaces)")
        return rc
    finally:
        sh("ip", "netns", "del", a)
        sh("ip", "netns", "del", b)


if __name__ == "__main__":
    sys.exit(main())

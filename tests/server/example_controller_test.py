#!/usr/bin/env python3
"""The example controller beside `contactfusion serve` and `contactfusion simrobot` (one touch,
--fast): it finds the server, tares, and prints a stop at a confident contact.

example_controller_test.py CONTACTFUSION EXAMPLE_CONTROLLER SCENARIO DOMAIN
"""
import os
import pathlib
import signal
import subprocess
import sys


def main():
    binary, controller, scenario, domain = sys.argv[1:5]
    env = dict(os.environ)
    config = pathlib.Path(binary).resolve().parent.parent / "share/contactfusion/config/cyclonedds_loopback.xml"
    env.setdefault("CYCLONEDDS_URI", "file://" + str(config))
    ns = "/example"
    serve = subprocess.Popen([binary, "serve", "--namespace", ns, "--domain", domain],
                             stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=env)
    ctl = subprocess.Popen([controller, "--namespace", ns, "--domain", domain, "--seconds", "25"], stdout=subprocess.PIPE, text=True, env=env)
    try:
        line = ctl.stdout.readline()
        print(line.strip())
        if "server found" not in line:
            print("FAIL: the controller did not find the server")
            return 1
        robot = subprocess.run([binary, "simrobot", "--scenario", scenario, "--touches", "1", "--fast", "--namespace", ns,
                                "--domain", domain, "--wait", "20"], capture_output=True, text=True, env=env, timeout=300)
        print(robot.stdout)
    finally:
        ctl.send_signal(signal.SIGTERM)
        out, _ = ctl.communicate(timeout=30)
        serve.send_signal(signal.SIGINT)
        serve.communicate(timeout=30)
    print(out)
    if "stop at" not in out or "confidence" not in out:
        print("FAIL: no stop at a confident contact")
        return 1
    print("example controller: ok")
    return 0


if __name__ == "__main__":
    sys.exit(main())

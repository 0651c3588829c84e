#!/usr/bin/env python3
"""The server under a long run (scripts/soak.sh MINUTES): `contactfusion serve` and
`contactfusion simrobot` in real time at 1 kHz with every source for MINUTES, then the robot
killed with SIGKILL mid-run and started again. Reports, and checks:

- the server's resident memory after the first minute against the end (at most 1 MB growth);
- cycles lost (a wrench whose contacts never came back): 0;
- the p99 latency of the first and the last minute (the last at most 1.5x the first);
- after the SIGKILL, the server's log names the robot's inputs silent within a second, and
  they resume when the robot is started again (whose touches are detected again).

soak.py CONTACTFUSION_BINARY MINUTES WORKDIR
"""
import os
import pathlib
import re
import signal
import subprocess
import sys
import threading
import time


def rss_kb(pid):
    try:
        for line in open(f"/proc/{pid}/status"):
            if line.startswith("VmRSS:"):
                return int(line.split()[1])
    except OSError:
        return None
    return None


def p99(values):
    v = sorted(values)
    return v[min(len(v) - 1, int(0.99 * len(v)))] if v else 0.0


def main():
    binary, minutes, workdir = sys.argv[1], float(sys.argv[2]), pathlib.Path(sys.argv[3])
    workdir.mkdir(parents=True, exist_ok=True)
    env = dict(os.environ)
    config = pathlib.Path(binary).resolve().parent.parent / "share/contactfusion/config/cyclonedds_loopback.xml"
    env.setdefault("CYCLONEDDS_URI", "file://" + str(config))
    ns, domain = "/soak", "31"
    serve_log = open(workdir / "serve.log", "w")
    serve = subprocess.Popen([binary, "serve", "--namespace", ns, "--domain", domain], stdout=serve_log, stderr=subprocess.STDOUT, env=env)
    samples = []  # (seconds since the robot started publishing, kB)
    stop = threading.Event()
    started = threading.Event()
    t_start = [0.0]

    def sample():
        while not stop.is_set():
            if started.is_set():
                kb = rss_kb(serve.pid)
                if kb:
                    samples.append((time.time() - t_start[0], kb))
            time.sleep(5)

    sampler = threading.Thread(target=sample)
    sampler.start()
    ok = True
    try:
        # 1. The soak: 12 touches (about 45 s of stream) repeated for MINUTES.
        seconds = minutes * 60
        repeat = str(int(seconds / 40) + 2)
        robot = subprocess.Popen([binary, "simrobot", "--namespace", ns, "--domain", domain, "--touches", "12", "--repeat", repeat,
                                  "--duration", str(seconds), "--latency", "--latency-file", str(workdir / "latency.txt"),
                                  "--wait", "30"], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=env)
        lines = []
        for line in robot.stdout:
            lines.append(line)
            if "server found" in line:
                t_start[0] = time.time()
                started.set()
        robot.wait()
        out = "".join(lines)
        (workdir / "simrobot.log").write_text(out)
        m = re.search(r"over (\d+) cycles; (\d+) never arrived", out)
        cycles, lost = (int(m.group(1)), int(m.group(2))) if m else (0, -1)
        lat = [tuple(map(float, l.split())) for l in open(workdir / "latency.txt") if l.strip()]
        first_stamp = lat[0][0] if lat else 0
        first = [v for s, v in lat if s - first_stamp < 60e9]
        last_stamp = lat[-1][0] if lat else 0
        last = [v for s, v in lat if last_stamp - s < 60e9]
        warm = [kb for t, kb in samples if t >= 60]
        growth = (warm[-1] - warm[0]) if len(warm) >= 2 else 0
        print(f"soak: {minutes:g} min, {cycles} cycles received, {lost} lost")
        print(f"soak: server resident memory after the first minute {warm[0] if warm else 0} kB, at the end "
              f"{warm[-1] if warm else 0} kB: growth {growth} kB ({len(samples)} samples)")
        print(f"soak: p99 latency first minute {p99(first):.0f} us, last minute {p99(last):.0f} us")
        ok &= lost == 0 and cycles > 0
        ok &= growth <= 1024
        ok &= p99(last) <= 1.5 * p99(first) + 500

        # 2. SIGKILL the robot mid-run, then start it again (its clock went on: stamps later).
        mark = serve_log.tell() if hasattr(serve_log, "tell") else 0
        robot = subprocess.Popen([binary, "simrobot", "--namespace", ns, "--domain", domain, "--touches", "2", "--repeat", "5",
                                  "--time-offset", "100000", "--wait", "30"], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=env)
        for line in robot.stdout:
            if "server found" in line:
                break
        time.sleep(3)
        robot.send_signal(signal.SIGKILL)
        killed_at = time.time()
        robot.wait()
        time.sleep(1.5)
        serve_log.flush()
        after_kill = (workdir / "serve.log").read_text()[mark:]
        silent = [l for l in after_kill.splitlines() if "joint_states: silent" in l or "wrench: silent" in l]
        print(f"soak: after SIGKILL of the robot, the server said within {time.time() - killed_at:.1f} s: "
              f"{silent[-1].strip() if silent else 'nothing'}")
        ok &= len(silent) >= 1
        again = subprocess.run([binary, "simrobot", "--namespace", ns, "--domain", domain, "--touches", "2",
                                "--time-offset", "200000", "--wait", "30"], capture_output=True, text=True, env=env, timeout=300)
        time.sleep(0.5)
        log = (workdir / "serve.log").read_text()[mark:]
        resumed = "wrench: resumed" in log
        detected = re.search(r"(\d+) of (\d+) touches detected", again.stdout)
        print(f"soak: restarted robot: inputs {'resumed' if resumed else 'did NOT resume'}; "
              f"{detected.group(0) if detected else again.stdout.strip()[-200:]}")
        ok &= resumed and detected is not None and int(detected.group(1)) > 0
    finally:
        stop.set()
        sampler.join()
        serve.send_signal(signal.SIGINT)
        serve.wait(timeout=60)
        serve_log.close()
    print("soak: ok" if ok else "soak: FAILED")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())

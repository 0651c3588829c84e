#!/usr/bin/env python3
"""replay streams: a cycle comes out of its standard output while its standard input is still
open, and closing the input ends it with exit 0. The readings are written into a pipe that stays
open; the test waits for the first cycle however long the start takes (seconds in a normal
build, more under a sanitizer), rather than killing replay after a fixed time.

usage: replay_pipe_test.py CONTACTFUSION READINGS.jsonl"""
import os
import selectors
import subprocess
import sys
import time

cf, readings = sys.argv[1], sys.argv[2]
with open(readings) as f:
    head = "".join(f.readlines()[:30])
p = subprocess.Popen([cf, "replay", "-"], stdin=subprocess.PIPE, stdout=subprocess.PIPE)
p.stdin.write(head.encode())
p.stdin.flush()
# Raw reads of the pipe: select() sees only what is still in it, so a buffered readline would
# keep a cycle that arrived with the line before it out of sight until the deadline.
sel = selectors.DefaultSelector()
sel.register(p.stdout, selectors.EVENT_READ)
deadline = time.monotonic() + 300
out = b""
while time.monotonic() < deadline and b"stamp_ns" not in out:
    if not sel.select(timeout=1.0):
        if p.poll() is not None:
            break
        continue
    chunk = os.read(p.stdout.fileno(), 65536)
    if not chunk:
        break
    out += chunk
if b"stamp_ns" not in out:
    p.kill()
    sys.exit(f"replay pipe: no cycle on standard output while its input is open (exit {p.poll()})")
p.stdin.close()  # the end of the input ends replay
p.stdout.read()
rc = p.wait(timeout=300)
if rc != 0:
    sys.exit(f"replay pipe: exit {rc} once its input closed")
print("replay pipe: a cycle came while the input was open; exit 0 once it closed: streamed")

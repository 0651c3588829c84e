#!/usr/bin/env python3
"""Writes config/examples/two_contacts.jsonl: 10 ms of recorded hypothesis batches for
`contactfusion fuse` (format: predictor/io/README.md).

A hand touches an object at A with its first fingertip and at B with its second. The wrist
F/T generator (1 kHz, single-contact) sees one resultant and spreads its unit mass along a
noisy stretch of the line of action through A; the tactile pads (100 Hz) see both A and B;
the motion-support generator (500 Hz) predicts contact around A; a Null source marks the
robot base on the table once. Seeded, so the file is reproducible byte for byte.
"""
import json
import random

rng = random.Random(2014)
A = (0.400, 0.100, 0.800)
B = (0.430, 0.050, 0.805)
FORCE_A = (0.0, 0.0, -4.0)
lines = []

def record(obj):
    lines.append(json.dumps(obj, separators=(", ", ": ")))

def r4(x):
    return round(x, 4)

# The sources, plugged at the start with their settings (those config/integrator.yaml
# declares), so the file fuses on its own: `contactfusion fuse config/examples/two_contacts.jsonl`.
SOURCES = {
    "base": {"type": "null", "ttl": ".inf", "silence_timeout": ".inf"},
    "ft": {"type": "regular", "ttl": 0.01, "silence_timeout": 0.005, "single_contact": True},
    "motion": {"type": "support", "ttl": 0.01, "silence_timeout": 0.05},
    "tactile": {"type": "regular", "ttl": 0.02, "silence_timeout": 0.05, "gating": False},
}
for name, settings in SOURCES.items():
    record({"event": "plug", "source": name, "stamp_ns": 0, "settings": settings})

# The base sits on the table around the origin: one Null batch, kept forever.
record({"source": "base", "type": "null", "stamp_ns": 0, "hypotheses": [
    {"p": [r4(x * 0.005), r4(y * 0.005), 0.0025], "l": 1.0} for x in range(-3, 3) for y in range(-3, 3)]})

for ms in range(1, 11):
    stamp = ms * 1_000_000
    if ms % 10 == 1:  # tactile at 100 Hz
        taxels = []
        for c, peak in ((A, 0.9), (B, 0.6)):
            for i in (-1, 0, 1):
                for j in (-1, 0, 1):
                    v = peak * (0.35 if (i or j) else 1.0)
                    taxels.append({"p": [r4(c[0] + 0.0034 * i), r4(c[1] + 0.0034 * j), c[2]], "l": round(v, 3)})
        record({"source": "tactile", "type": "regular", "stamp_ns": stamp - 500_000, "hypotheses": taxels})
    if ms % 2 == 0:  # motion support at 500 Hz: the surface facing the motion around A
        record({"source": "motion", "type": "support", "stamp_ns": stamp - 200_000, "hypotheses": [
            {"p": [r4(A[0] + 0.005 * i), r4(A[1] + 0.005 * j), A[2]], "l": 0.3} for i in (-1, 0, 1) for j in (-1, 0, 1)]})
    # F/T: 12 candidate points along the line of action, with sensor noise, Σ p = 1.
    n = 12
    pts = []
    for k in range(n):
        t = (k - n / 2) * 0.0025
        pts.append({"p": [r4(A[0] + rng.gauss(0, 0.002)), r4(A[1] + rng.gauss(0, 0.002)), r4(A[2] + t)],
                    "l": round(1.0 / n, 6), "force": [round(f + rng.gauss(0, 0.2), 3) for f in FORCE_A]})
    record({"source": "ft", "type": "regular", "stamp_ns": stamp, "hypotheses": pts})

with open("config/examples/two_contacts.jsonl", "w") as f:
    f.write("\n".join(lines) + "\n")
print(f"wrote {len(lines)} records")

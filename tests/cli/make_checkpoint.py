#!/usr/bin/env python3
"""Leaves in OUT the results of a short run of APP (its ARGS), with its checkpoint.bin then
damaged as KIND says: "truncated" (its first half) or "other_version" (the format digit of its
magic changed, as a checkpoint of another cgc would have it).

Usage: make_checkpoint.py APP OUT KIND ARGS..."""
import subprocess
import sys

app, out, kind, args = sys.argv[1], sys.argv[2], sys.argv[3], sys.argv[4:]
subprocess.run([app, *args, "-output_dir", out], check=True, stdout=subprocess.DEVNULL)
path = out + "/checkpoint.bin"
with open(path, "rb") as f:
    data = f.read()
if kind == "truncated":
    data = data[: len(data) // 2]
elif kind == "other_version":
    assert data.startswith(b"cgc checkpoint 5"), data[:16]
    data = b"cgc checkpoint 9" + data[16:]
else:
    sys.exit(f"make_checkpoint.py: unknown kind {kind}")
with open(path, "wb") as f:
    f.write(data)

#!/usr/bin/env python3
"""The Python receiver printed in haptics/README.md, run against the trainer: it must decode every packet the
trainer sends, in order, with the values of the recorded cues.

usage: readme_receiver_test.py PAVTRAINER README.md WORKDIR
"""
import json
import os
import re
import socket
import struct
import subprocess
import sys


def f32(x):
    return struct.unpack("<f", struct.pack("<f", x))[0]


def main():
    exe, readme, work = sys.argv[1:4]
    os.makedirs(work, exist_ok=True)
    blocks = re.findall(r"```python\n(.*?)```", open(readme).read(), re.S)
    assert len(blocks) == 1, "haptics/README.md must hold exactly one python block"
    script = os.path.join(work, "receiver.py")
    open(script, "w").write(blocks[0])
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as probe:  # a free port
        probe.bind(("127.0.0.1", 0))
        port = probe.getsockname()[1]
    # stdout to a file: a pipe nobody reads while the trainer flies would fill and stall the receiver.
    decoded = open(os.path.join(work, "decoded.jsonl"), "w+")
    rx = subprocess.Popen([sys.executable, script, str(port)], stdout=decoded, stderr=subprocess.PIPE, text=True)
    assert rx.stderr.readline().strip() == "listening"
    session = os.path.join(work, "readme.json")
    fly = subprocess.run([exe, "fly", "--scenario", "paper-headon", "--duration", "6", "--haptics", "force",
                          "--haptics-udp", "127.0.0.1:%d" % port, "--pace", "10", "--record", session,
                          "--overwrite"], capture_output=True, text=True, timeout=120)
    assert fly.returncode == 0, fly.stderr
    rx.wait(timeout=30)
    decoded.seek(0)
    packets = [json.loads(line) for line in decoded.read().splitlines()]
    frames = json.load(open(session))["frames"]
    assert len(packets) == len(frames) + 1, (len(packets), len(frames))
    device_force = json.load(open(session))["header"]["scenario"]["haptics"]["device_force"]
    active = 0
    for i, (p, f) in enumerate(zip(packets, frames)):
        assert p["seq"] == i
        assert p["t"] == f["t"]
        e = f["extra"]
        want = [f32(f32(e["haptics.cue_pitch"] * device_force)), f32(-e["haptics.cue_roll"] * device_force),
                f32(e["haptics.cue_throttle"] * device_force)]
        assert p["force"] == want, (i, p["force"], want)
        active += bool(p["flags"] & 4)
    assert packets[-1]["flags"] & 8 and packets[-1]["seq"] == len(frames)
    assert active > 100, active  # the approach was felt
    print("decoded %d packets (%d active), values as recorded" % (len(packets), active))


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""Whether a key stalls the window's frame: issue 21's run (gamma_correction at 1280x720, 150
frames, a lecture key every 10 frames from frame 40) under a private Xvfb on lavapipe, ROUNDS
times, each round's exit-line median and max and their ratio (the target: max <= 3x median).
With a second binary the two alternate round by round, so that both see the same machine.

usage: tools/key_stalls.py [BINARY [OTHER_BINARY]] [--rounds N]   (default build/halfway, 3)
"""
import json
import os
import subprocess
import sys

KEYS = "b:40,g:50,g:60,g:70,g:80,t:90,t:100,a:110,a:120,]:130,[:140"
HERE = os.path.dirname(os.path.abspath(__file__))
SCENE = os.path.join(HERE, "..", "scenes", "gamma_correction.json")


def start_xvfb():
    read, write = os.pipe()
    server = subprocess.Popen(
        ["Xvfb", "-displayfd", str(write), "-screen", "0", "1920x1080x24", "-nolisten", "tcp"],
        pass_fds=[write], stderr=subprocess.DEVNULL)
    os.close(write)
    with os.fdopen(read) as lines:
        display = ":" + lines.readline().strip()
    return server, display


def run(binary, display):
    env = dict(os.environ, DISPLAY=display,
               VK_ICD_FILENAMES="/usr/share/vulkan/icd.d/lvp_icd.x86_64.json")
    out = subprocess.run([binary, "window", SCENE, "--width", "1280", "--height", "720",
                          "--no-vsync", "--frames", "150", "--keys", KEYS],
                         env=env, capture_output=True, text=True, check=True).stdout
    line = json.loads(out.strip().splitlines()[-1])["frame_ms"]
    return line["median"], line["max"]


def main():
    args = sys.argv[1:]
    rounds = 3
    if "--rounds" in args:
        at = args.index("--rounds")
        rounds = int(args[at + 1])
        del args[at:at + 2]
    binaries = args or [os.path.join(HERE, "..", "build", "halfway")]
    server, display = start_xvfb()
    try:
        for round_ in range(rounds):
            for binary in binaries:
                median, worst = run(binary, display)
                print(f"round {round_ + 1} {binary}: median {median:.2f} ms, max {worst:.2f} ms, "
                      f"max/median {worst / median:.2f}")
    finally:
        server.terminate()
        server.wait()


if __name__ == "__main__":
    main()

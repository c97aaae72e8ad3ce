#!/usr/bin/env python3
"""Prints docs/accuracy.md's table: `halfway compare` of the two lecture scenes in every
output mode at 640×360, each row from the compare's --report.

usage: tools/accuracy_table.py [BUILD_DIR]   (default build; lavapipe pinned as in the tests)
"""
import json
import os
import subprocess
import sys
import tempfile

MODES = [
    "--gamma off",
    "--gamma srgb",
    "--gamma shader",
    "--gamma shader --transfer power",
    "--gamma shader --transfer srgb-sqrt",
    "--gamma shader --transfer srgb-poly",
    "--gamma shader --transfer srgb-near",
    "--gamma compute --intermediate rgba32f",
    "--gamma compute --intermediate rgba16f",
    "--gamma compute --intermediate rgba8",
    "--gamma compute --transfer srgb-sqrt --intermediate rgba32f",
    "--gamma compute --transfer srgb-poly --intermediate rgba32f",
    "--gamma compute --transfer srgb-near --intermediate rgba32f",
    "--texture-decode after-filter",
]


def main():
    build = sys.argv[1] if len(sys.argv) > 1 else "build"
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    env = dict(os.environ, VK_ICD_FILENAMES="/usr/share/vulkan/icd.d/lvp_icd.x86_64.json")
    print("| scene | options | codes max | codes mean | > 1 code | PSNR dB "
          "| radiance rel. p99.9 (max of RGB) | rel. max |")
    print("|---|---|---|---|---|---|---|---|")
    with tempfile.TemporaryDirectory() as tmp:
        report = os.path.join(tmp, "report.json")
        for scene in ("gamma_correction", "advanced_lighting"):
            for mode in MODES:
                command = [os.path.join(build, "halfway"), "compare",
                           os.path.join(root, "scenes", scene + ".json"),
                           "--width", "640", "--height", "360", *mode.split(),
                           "--report", report]
                result = subprocess.run(command, env=env, capture_output=True, text=True)
                if result.returncode not in (0, 4):
                    sys.exit(f"accuracy_table: {' '.join(command)}: {result.stderr.strip()}")
                with open(report) as f:
                    r = json.load(f)
                print(f"| {scene} | `{mode}` | {r['code_max']} | {r['code_mean']:.4f} "
                      f"| {100 * r['share_over_one_code']:.4f}% | {r['psnr']:.2f} "
                      f"| {max(r['relative_p999']):.2e} | {max(r['relative_max']):.2e} |")


if __name__ == "__main__":
    main()

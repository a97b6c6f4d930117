#!/usr/bin/env python3
"""The actuator force at which the palm closes on the nominal object and the thesis's two
variations (thesis section III-D: f_a ≈ 15, 8 and 25 N in its simulation), found by bisection on
`flexgrip prbm`. docs/validation.md uses it on the default and the calibrated thesis gripper.

    scripts/palm-onsets.py [--study FILE] [--flexgrip build/app/flexgrip]
"""
import argparse
import json
import subprocess

OBJECTS = {  # Appendix C, mm: (x_o, y_o, x_1, y_1, ..., x_5, y_5)
    "nominal": [0, -102.0, -4.8, 1.5, -2.9, -4.0, 4.8, 1.5, 2.9, -4.0, 0, 5.0],
    "variation 1": [0, -102.0, -4.8, 1.5, -2.3, -3.2, 3.8, 1.2, 3.5, -4.9, 0, 6.0],
    "variation 2": [0, -102.0, -5.7, 1.8, -2.3, -3.2, 5.7, 1.8, 2.3, -3.2, 0, 6.0],
}
THESIS = {"nominal": 15.0, "variation 1": 8.0, "variation 2": 25.0}


def palm(exe, study, x, fa):
    args = [exe, "--json"] + (["--study", study] if study else []) + [
        "prbm", "--x", ",".join(str(v) for v in x) + " mm", "--u", f"0,0,{fa} N"]
    j = json.loads(subprocess.run(args, check=True, capture_output=True, text=True).stdout)
    return j["in_contact"][4], j["contact_forces"][4]


def onset(exe, study, x, lo=0.5, hi=60.0):
    if palm(exe, study, x, lo)[0]:
        return f"closed at {lo} N"
    if not palm(exe, study, x, hi)[0]:
        return f"open up to {hi} N"
    while hi - lo > 0.05:
        mid = 0.5 * (lo + hi)
        if palm(exe, study, x, mid)[0]:
            hi = mid
        else:
            lo = mid
    return f"{0.5 * (lo + hi):.1f} N"


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--study", default="")
    p.add_argument("--flexgrip", default="build/app/flexgrip")
    a = p.parse_args()
    print("| object | palm closes at (flexgrip) | thesis simulation |")
    print("|---|---:|---:|")
    for name, x in OBJECTS.items():
        print(f"| {name} | {onset(a.flexgrip, a.study, x)} | ≈ {THESIS[name]:.0f} N |")


if __name__ == "__main__":
    main()

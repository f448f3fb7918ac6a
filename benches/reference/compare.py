"""Compare Pinocchio's tool transforms, Jacobians and singular values (the JSON written by
`reference --sanity FILE`) with jaclab's, at the same poses.

Usage: python3 compare.py SANITY.json JACLAB_BINARY
Prints the largest absolute difference per quantity; exits 1 if any exceeds 1e-12.
"""

import json
import subprocess
import sys

TOL = 1e-12


def jaclab(binary, *args):
    out = subprocess.run([binary, *args, "--format", "json"], check=True, capture_output=True, text=True)
    return json.loads(out.stdout)


def maxdiff(a, b):
    fa = [x for row in a for x in (row if isinstance(row, list) else [row])]
    fb = [x for row in b for x in (row if isinstance(row, list) else [row])]
    if len(fa) != len(fb):
        return float("inf")
    return max(abs(x - y) for x, y in zip(fa, fb))


def main():
    sanity_path, binary = sys.argv[1], sys.argv[2]
    with open(sanity_path) as f:
        pin = json.load(f)
    worst = 0.0
    for robot, ref in pin.items():
        q = ",".join(repr(x) for x in ref["q"][0])
        spatial = jaclab(binary, "jacobian", "--robot", robot, "--kind", "spatial", "--q", q)
        geometric = jaclab(binary, "jacobian", "--robot", robot, "--kind", "geometric", "--q", q)
        analysis = jaclab(binary, "analyze", "--robot", robot, "--q", q)
        rows = [
            ("base_from_tool", ref["base_from_tool"], spatial["base_from_tool"]),
            ("spatial (WORLD)", ref["spatial"], spatial["jacobian"]),
            ("geometric (LOCAL_WORLD_ALIGNED)", ref["geometric"], geometric["jacobian"]),
            ("singular values", ref["singular_values"][0], analysis["singular_values"]),
        ]
        for what, a, b in rows:
            d = maxdiff(a, b)
            worst = max(worst, d)
            print(f"# sanity {robot:5s} {what:32s} max |pinocchio - jaclab| = {d:.3g}")
    print(f"# sanity: {'agree' if worst <= TOL else 'DISAGREE'} (worst {worst:.3g}, tolerance {TOL:g})")
    return 0 if worst <= TOL else 1


if __name__ == "__main__":
    sys.exit(main())

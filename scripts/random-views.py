#!/usr/bin/env python3
"""Every shadow method against the ray tracer on random views of the sample scenes.

For each scene and light kind, `shadowkit scene` writes the scene; then, per trial, the first
camera moves to a random point looking at a random target near the centre, and a point light
to a random position (spot and directional lights keep theirs). Each method's mask is
compared with rt's (`shadowkit compare`); the table shows differing pixels per view, and the
worst per method at the end. Not a test (the views are random); a way to look for cases the
fixed sample views miss.

  python3 scripts/random-views.py build/tools/shadowkit --scenes cubes,robots --seed 1
"""
import argparse
import json
import math
import os
import random
import subprocess
import tempfile

METHODS = [("sv-zfail", ["--method", "sv-zfail"]), ("cc", ["--method", "cc"]),
           ("cc-both", ["--method", "cc", "--cc", "both"]),
           ("cc-discrete", ["--method", "cc", "--cc", "discrete"]),
           ("hybrid", ["--method", "hybrid", "--shadow-map", "1024"]),
           ("cc-hybrid", ["--method", "cc-hybrid", "--shadow-map", "1024"]), ("izb", ["--method", "izb"])]


def normalized(v):
    length = math.sqrt(sum(x * x for x in v))
    return [x / length for x in v]


def cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def look_at(eye, target):
    """A glTF node matrix (column-major world_from_camera) looking from eye at target."""
    back = normalized([e - t for e, t in zip(eye, target)])
    up = [1.0, 0.0, 0.0] if abs(back[1]) > 0.99 else [0.0, 1.0, 0.0]
    right = normalized(cross(up, back))
    up = cross(back, right)
    return right + [0.0] + up + [0.0] + back + [0.0] + list(eye) + [1.0]


def differing(cli, a, b):
    out = subprocess.run([cli, "compare", a, b], capture_output=True, text=True).stdout
    return int(out.strip().splitlines()[-1].split()[0])


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("cli", help="the shadowkit binary")
    parser.add_argument("--scenes", default="cubes,cage,tree,corridor,robots,knot")
    parser.add_argument("--trials", type=int, default=2, help="random views per scene and light")
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--size", default="160x120")
    parser.add_argument("--keep", help="write the views and masks into this directory")
    args = parser.parse_args()
    rng = random.Random(args.seed)
    worst = {}
    with tempfile.TemporaryDirectory() as scratch:
        tmp = args.keep or scratch
        os.makedirs(tmp, exist_ok=True)
        for scene in args.scenes.split(","):
            for kind in ("point", "spot", "directional"):
                base = os.path.join(tmp, f"{scene}_{kind}.gltf")
                subprocess.run([args.cli, "scene", scene, "--light", kind, "-o", base],
                               check=True, capture_output=True)
                with open(base) as f:
                    gltf = json.load(f)
                camera = next(n for n in gltf["nodes"] if n.get("camera") == 0)
                radius = 0.6 * math.sqrt(sum(x * x for x in camera["matrix"][12:15]))
                for trial in range(args.trials):
                    view = json.loads(json.dumps(gltf))
                    for node in view["nodes"]:
                        if node.get("camera") == 0:
                            eye = [rng.uniform(-radius, radius), rng.uniform(0.05, 0.8) * radius,
                                   rng.uniform(-radius, radius)]
                            target = [rng.uniform(-0.3, 0.3) * radius, rng.uniform(0, 0.3) * radius,
                                      rng.uniform(-0.3, 0.3) * radius]
                            node["matrix"] = look_at(eye, target)
                        if kind == "point" and "extensions" in node:
                            node["translation"] = [rng.uniform(-0.6, 0.6) * radius,
                                                   rng.uniform(0.1, 0.9) * radius,
                                                   rng.uniform(-0.6, 0.6) * radius]
                    path = os.path.join(tmp, f"{scene}_{kind}_{trial}.gltf")
                    with open(path, "w") as f:
                        json.dump(view, f)
                    reference = path + ".rt.png"
                    subprocess.run([args.cli, "render", path, "--method", "rt", "--size", args.size,
                                    "--mask", reference], check=True, capture_output=True)
                    row = f"{scene:9s} {kind:11s} {trial}:"
                    for name, flags in METHODS:
                        mask = f"{path}.{name}.png"
                        run = subprocess.run([args.cli, "render", path, *flags, "--size", args.size,
                                              "--mask", mask], capture_output=True, text=True)
                        if run.returncode != 0:
                            row += f" {name}=error({run.stderr.strip()[:60]})"
                            continue
                        n = differing(args.cli, reference, mask)
                        worst[name] = max(worst.get(name, 0), n)
                        row += f" {name}={n}"
                    print(row, flush=True)
    print("worst differing pixels per method:", worst)


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""Writes the issue-11 mixed scenes: real CGAL demo meshes of several kinds,
each scaled to one bounding-box diagonal and centred, 25 copies of each, in
the torus container and in a box.

  bench/make_mixed_scene.py OUT_DIR [--diagonal D] [--count N] [--box-fill F] [MESH.off ...]

OUT_DIR receives the scaled meshes, mixed_torus.json (container
data/scenes/torus_container.off: tube 0.4 wide, volume 0.389) and
mixed_box.json (a cube in which all candidates together hold F of the volume).
The defaults make the torus scene's 175 candidates about half the torus's
volume, so its 30 % target asks for ~60 % of the candidate volume placed.
"""
import argparse
import json
import math
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
# Spindly (anchor, cactus, dino), knotted (knot1), holed (eight, rotor), hollow-ish (spool).
DEFAULT_MESHES = ["anchor", "cactus", "dino", "eight", "knot1", "rotor", "spool"]


def read_off(path):
    """Vertices and faces of an OFF/COFF file (colour columns ignored)."""
    lines = [l.split("#")[0].split() for l in open(path)]
    lines = [l for l in lines if l]
    head = lines[0]
    if head[0].endswith("OFF"):
        counts, k = (head[1:], 1) if len(head) > 1 else (lines[1], 2)
    else:
        counts, k = head, 1
    nv, nf = int(counts[0]), int(counts[1])
    verts = [tuple(map(float, lines[k + i][:3])) for i in range(nv)]
    faces = []
    for i in range(nf):
        row = lines[k + nv + i]
        n = int(row[0])
        faces.append(tuple(map(int, row[1:1 + n])))
    return verts, faces


def volume(verts, faces):
    total = 0.0
    for f in faces:
        a = verts[f[0]]
        for j in range(1, len(f) - 1):
            b, c = verts[f[j]], verts[f[j + 1]]
            total += (a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0])
                      + a[2] * (b[0] * c[1] - b[1] * c[0])) / 6.0
    return total


def normalized(verts, diagonal):
    lo = [min(v[a] for v in verts) for a in range(3)]
    hi = [max(v[a] for v in verts) for a in range(3)]
    centre = [(lo[a] + hi[a]) / 2 for a in range(3)]
    s = diagonal / math.dist(lo, hi)
    return [tuple(s * (v[a] - centre[a]) for a in range(3)) for v in verts], s


def write_off(path, verts, faces):
    with open(path, "w") as out:
        out.write(f"OFF\n{len(verts)} {len(faces)} 0\n")
        for v in verts:
            out.write(" ".join(repr(x) for x in v) + "\n")
        for f in faces:
            out.write(f"{len(f)} " + " ".join(map(str, f)) + "\n")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("out")
    ap.add_argument("--diagonal", type=float, default=0.33)
    ap.add_argument("--count", type=int, default=25)
    ap.add_argument("--box-fill", type=float, default=0.6)
    ap.add_argument("meshes", nargs="*")
    a = ap.parse_args()
    paths = a.meshes or [os.path.join(ROOT, "data", "cgal", m + ".off") for m in DEFAULT_MESHES]
    os.makedirs(a.out, exist_ok=True)
    objects, total = [], 0.0
    for p in paths:
        if not os.path.isfile(p):
            sys.exit(f"make_mixed_scene: {p} missing (run data/fetch_cgal_meshes.sh first)")
        verts, faces = read_off(p)
        verts, _ = normalized(verts, a.diagonal)
        name = os.path.splitext(os.path.basename(p))[0] + ".off"
        write_off(os.path.join(a.out, name), verts, faces)
        v = volume(verts, faces)
        total += a.count * v
        objects.append({"mesh": name, "count": a.count})
    torus = os.path.join(ROOT, "data", "scenes", "torus_container.off")
    side = (total / a.box_fill) ** (1.0 / 3.0)
    box = os.path.join(a.out, "box.off")
    h = side / 2
    corners = [(x, y, z) for x in (-h, h) for y in (-h, h) for z in (-h, h)]
    quads = [(0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (2, 3, 7, 6), (0, 2, 6, 4), (1, 5, 7, 3)]
    write_off(box, corners, [t for q in quads for t in ((q[0], q[1], q[2]), (q[0], q[2], q[3]))])
    for name, container in (("mixed_torus.json", torus), ("mixed_box.json", box)):
        with open(os.path.join(a.out, name), "w") as out:
            json.dump({"container": os.path.relpath(container, a.out), "objects": objects}, out, indent=2)
            out.write("\n")
    print(f"make_mixed_scene: {len(objects)} meshes x {a.count}, diagonal {a.diagonal}, candidate volume "
          f"{total:.4g} ({100 * total / 0.389176294:.1f} % of the torus), box side {side:.4g}")


if __name__ == "__main__":
    main()

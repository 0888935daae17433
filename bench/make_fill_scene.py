#!/usr/bin/env python3
"""Writes the `ipack fill` benchmark scene: a certified layout of real CGAL
demo meshes on a jittered grid with some cells left empty, and a fill scene of
the same meshes at a third of the size.

  bench/make_fill_scene.py OUT_DIR [--items N] [--empty F] [--seed S] [--count C]

OUT_DIR receives
  big/*.off      the layout's meshes, each scaled to bounding-box diagonal 0.8
                 and centred on its box's centre
  small/*.off    the fill objects, diagonal 0.8 / 3
  box.off        the container: the grid's box, cells of side 1
  layout.json    N items (ipack.layout/1), one per occupied cell
  fill.json      the fill scene: {"layout": "layout.json", "objects": [...]}, C copies of each small mesh

The layout is built without the solver: each item sits at its cell's centre
moved by at most 0.05 along each axis and randomly turned about its box's
centre, so it lies inside a ball of radius 0.4 + 0.05·√3 < 0.5 inside its
cell. Balls of different cells are disjoint, hence so are the items, and
every item is inside the container: `ipack validate layout.json` passes.
A fraction F of the cells (default 0.1) is empty; every cell also leaves
the room between the meshes and their balls, and the balls leave free balls
of radius 0.37 at the grid's corners.
"""
import argparse
import json
import math
import os
import random
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, HERE)
from make_mixed_scene import normalized, read_off, write_off  # noqa: E402

BIG = ["bunny00", "armadillo", "bear", "dino", "elephant", "homer", "triceratops", "knot1"]
SMALL = ["bunny00", "eight", "joint", "rotor", "spool", "cactus"]
DIAGONAL = 0.8
JITTER = 0.05


def random_rotation(rng):
    """A uniform random rotation (Shoemake's quaternion), as a 3x3 list."""
    u1, u2, u3 = rng.random(), rng.random(), rng.random()
    a, b = math.sqrt(1 - u1), math.sqrt(u1)
    w, x, y, z = a * math.sin(2 * math.pi * u2), a * math.cos(2 * math.pi * u2), \
        b * math.sin(2 * math.pi * u3), b * math.cos(2 * math.pi * u3)
    return [[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]]


def write_meshes(out, sub, names, diagonal):
    os.makedirs(os.path.join(out, sub), exist_ok=True)
    files = []
    for name in names:
        path = os.path.join(ROOT, "data", "cgal", name + ".off")
        if not os.path.isfile(path):
            path = os.path.join("/work/main/data/cgal", name + ".off")
        if not os.path.isfile(path):
            sys.exit(f"make_fill_scene: {name}.off missing from data/cgal (run data/fetch_cgal_meshes.sh first)")
        verts, faces = read_off(path)
        verts, _ = normalized(verts, diagonal)
        write_off(os.path.join(out, sub, name + ".off"), verts, faces)
        files.append(f"{sub}/{name}.off")
    return files


def grid_dims(cells):
    side = round(cells ** (1.0 / 3.0))
    nz = math.ceil(cells / (side * side))
    return side, side, nz


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("out")
    ap.add_argument("--items", type=int, default=1000)
    ap.add_argument("--empty", type=float, default=0.1)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--count", type=int, default=200, help="copies of each small mesh in fill.json")
    a = ap.parse_args()
    rng = random.Random(a.seed)
    os.makedirs(a.out, exist_ok=True)
    big = write_meshes(a.out, "big", BIG, DIAGONAL)
    small = write_meshes(a.out, "small", SMALL, DIAGONAL / 3)

    nx, ny, nz = grid_dims(math.ceil(a.items / (1 - a.empty)))
    cells = [(i, j, k) for k in range(nz) for j in range(ny) for i in range(nx)]
    occupied = sorted(rng.sample(range(len(cells)), a.items))
    items = []
    for n, c in enumerate(occupied):
        centre = [cells[c][d] + 0.5 + rng.uniform(-JITTER, JITTER) for d in range(3)]
        items.append({"id": n, "mesh": rng.choice(big), "rotation": random_rotation(rng), "translation": centre})

    corners = [(x, y, z) for z in (0, nz) for y in (0, ny) for x in (0, nx)]
    faces = [(0, 2, 1), (1, 2, 3), (4, 5, 6), (5, 7, 6), (0, 1, 4), (1, 5, 4),
             (2, 6, 3), (3, 6, 7), (0, 4, 2), (2, 4, 6), (1, 3, 5), (3, 7, 5)]  # outward
    write_off(os.path.join(a.out, "box.off"), corners, faces)
    layout = {"format": "ipack.layout/1", "container": {"mesh": "box.off"}, "items": items, "unplaced": [],
              "stats": {"coverage": 0, "container_volume": nx * ny * nz, "packed_volume": 0, "seconds": 0,
                        "seed": a.seed}}
    with open(os.path.join(a.out, "layout.json"), "w") as out:
        json.dump(layout, out, indent=1)
        out.write("\n")
    with open(os.path.join(a.out, "fill.json"), "w") as out:
        json.dump({"layout": "layout.json", "objects": [{"mesh": m, "count": a.count} for m in small]}, out, indent=2)
        out.write("\n")
    print(f"make_fill_scene: {a.items} items on a {nx} x {ny} x {nz} grid ({len(cells) - a.items} cells empty), "
          f"{len(small)} small meshes x {a.count} in fill.json")


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""A layout of real meshes on a jittered grid, independent of the solver
(bench/holes_bench.sh; issue 12's 1,000-object layout).

  make_grid_layout.py MESH OUT_DIR [N_PER_AXIS] [EMPTY_SHARE] [SEED]

Writes OUT_DIR/box.off (the container) and OUT_DIR/layout.json: N³ cells of
side 2.2·R (R the mesh's bounding radius about its vertex box centre), each
holding one copy turned uniformly at random and shifted by at most 0.08·R per
axis, except a random EMPTY_SHARE of the cells (default 0.1), left empty. The
bounding balls (radius R) are then ≥ 0.04·R apart, so no two copies can touch
and none touches the wall whatever the turn; `ipack validate` certifies it.
"""
import json
import math
import os
import random
import shutil
import sys


def read_off_vertices(path):
    with open(path) as f:
        tokens = []
        for line in f:
            line = line.split('#')[0].strip()
            if line:
                tokens.extend(line.split())
    assert tokens[0] == 'OFF', path
    n = int(tokens[1])
    return [tuple(float(t) for t in tokens[4 + 3 * i:7 + 3 * i]) for i in range(n)]


def random_rotation(rng):
    # Uniform quaternion (Shoemake).
    u1, u2, u3 = rng.random(), rng.random(), rng.random()
    a, b = math.sqrt(1 - u1), math.sqrt(u1)
    x, y, z, w = a * math.sin(2 * math.pi * u2), a * math.cos(2 * math.pi * u2), b * math.sin(2 * math.pi * u3), b * math.cos(2 * math.pi * u3)
    return [[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]]


def main():
    mesh, out = sys.argv[1], sys.argv[2]
    n = int(sys.argv[3]) if len(sys.argv) > 3 else 10
    empty = float(sys.argv[4]) if len(sys.argv) > 4 else 0.1
    rng = random.Random(int(sys.argv[5]) if len(sys.argv) > 5 else 1)
    os.makedirs(out, exist_ok=True)
    shutil.copy(mesh, os.path.join(out, 'item.off'))
    v = read_off_vertices(mesh)
    lo = [min(p[k] for p in v) for k in range(3)]
    hi = [max(p[k] for p in v) for k in range(3)]
    c = [(lo[k] + hi[k]) / 2 for k in range(3)]
    radius = max(math.dist(p, c) for p in v)
    cell, jitter = 2.2 * radius, 0.08 * radius
    side = n * cell
    with open(os.path.join(out, 'box.off'), 'w') as f:
        f.write('OFF\n8 12 0\n')
        for i in range(8):
            f.write('%r %r %r\n' % (side if i & 1 else 0.0, side if i & 2 else 0.0, side if i & 4 else 0.0))
        for t in [(0, 2, 1), (1, 2, 3), (4, 5, 6), (5, 7, 6), (0, 1, 4), (1, 5, 4),
                  (2, 6, 3), (3, 6, 7), (0, 4, 2), (2, 4, 6), (1, 3, 5), (3, 7, 5)]:
            f.write('3 %d %d %d\n' % t)
    items = []
    for k in range(n):
        for j in range(n):
            for i in range(n):
                r = random_rotation(rng)
                shift = [rng.uniform(-jitter, jitter) for _ in range(3)]
                if rng.random() < empty:
                    continue
                centre = [(idx + 0.5) * cell + s for idx, s in zip((i, j, k), shift)]
                # x = R·v + t with the vertex box centre c at the cell's centre.
                t = [centre[a] - sum(r[a][b] * c[b] for b in range(3)) for a in range(3)]
                items.append({'id': len(items), 'mesh': 'item.off', 'rotation': r, 'translation': t})
    layout = {'format': 'ipack.layout/1', 'container': {'mesh': 'box.off'}, 'items': items, 'unplaced': [],
              'stats': {'coverage': 0, 'container_volume': 0, 'packed_volume': 0, 'seconds': 0, 'seed': 1}}
    with open(os.path.join(out, 'layout.json'), 'w') as f:
        json.dump(layout, f, indent=1)
    print('%d items of %s, cell %.6g, box side %.6g' % (len(items), os.path.basename(mesh), cell, side))


if __name__ == '__main__':
    main()

#!/usr/bin/env python3
"""Reference scales for `ipack grow` of an object in a sphere-like container.

In a ball of radius R every orientation is equivalent, so the largest scale of a rigid
object is R / rho, rho the radius of the minimal enclosing ball of its vertices (Welzl).
The faceted container lies between its inscribed ball (radius r_in, the nearest face plane
from the centre) and its circumscribed ball (radius R, the farthest vertex), so its true
optimum lies in [r_in / rho, R / rho]. Both radii are measured from the origin, where
`ipack shapes sphere` centres its mesh.

usage: analytic_bounds.py CONTAINER.off OBJECT.off  ->  prints "rho r_in R lower upper"
"""
import random
import sys


def read_off(path):
    tokens = []
    with open(path) as f:
        for line in f:
            line = line.split('#', 1)[0].split()
            tokens.extend(line)
    assert tokens[0] == 'OFF', path
    nv, nf = int(tokens[1]), int(tokens[2])
    p = 4
    verts = [tuple(float(t) for t in tokens[p + 3 * i:p + 3 * i + 3]) for i in range(nv)]
    p += 3 * nv
    faces = []
    for _ in range(nf):
        k = int(tokens[p])
        faces.append([int(t) for t in tokens[p + 1:p + 1 + k]])
        p += 1 + k
    return verts, faces


def sub(a, b): return (a[0] - b[0], a[1] - b[1], a[2] - b[2])
def dot(a, b): return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
def cross(a, b): return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def solve3(m, r):
    """Cramer's rule for a 3x3 system; None when singular."""
    det = dot(m[0], cross(m[1], m[2]))
    if abs(det) < 1e-300:
        return None
    cols = list(zip(*m))
    out = []
    for i in range(3):
        c = [list(col) for col in cols]
        c[i] = list(r)
        mm = list(zip(*c))
        out.append(dot(mm[0], cross(mm[1], mm[2])) / det)
    return tuple(out)


def ball_of(support):
    """Smallest ball with all support points (<= 4) on its boundary."""
    if not support:
        return (0.0, 0.0, 0.0), -1.0
    a = support[0]
    if len(support) == 1:
        return a, 0.0
    # centre = a + sum x_i (p_i - a), in the affine hull of the support.
    d = [sub(p, a) for p in support[1:]]
    k = len(d)
    # Gram system: 2 d_i . (c - a) = |d_i|^2 with c - a = sum_j x_j d_j.
    g = [[2 * dot(d[i], d[j]) for j in range(k)] for i in range(k)]
    rhs = [dot(d[i], d[i]) for i in range(k)]
    while len(g) < 3:  # pad to 3x3 with identity rows
        n = len(g)
        for row in g:
            row.append(0.0)
        g.append([0.0] * n + [1.0] + [0.0] * (2 - n))
        rhs.append(0.0)
    for row in g:
        del row[3:]
    x = solve3([tuple(r) for r in g], tuple(rhs))
    if x is None:
        return None
    c = a
    for j in range(k):
        c = (c[0] + x[j] * d[j][0], c[1] + x[j] * d[j][1], c[2] + x[j] * d[j][2])
    return c, dot(sub(c, a), sub(c, a)) ** 0.5


def inside(ball, p):
    c, r = ball
    return r >= 0 and dot(sub(p, c), sub(p, c)) ** 0.5 <= r * (1 + 1e-12) + 1e-15


def welzl(points):
    pts = list(dict.fromkeys(points))
    random.Random(1).shuffle(pts)

    def mb(n, support):
        ball = ball_of(support)
        if len(support) == 4 or ball is None:
            return ball
        for i in range(n):
            if not inside(ball, pts[i]):
                ball = mb(i, support + [pts[i]])
        return ball

    sys.setrecursionlimit(10000)
    # Move-to-front keeps the recursion shallow; a plain loop over the points is enough here.
    ball = ((0.0, 0.0, 0.0), -1.0)
    for i in range(len(pts)):
        if not inside(ball, pts[i]):
            ball = mb(i, [pts[i]])
    return ball


def main():
    cv, cf = read_off(sys.argv[1])
    ov, _ = read_off(sys.argv[2])
    centre, rho = welzl(ov)
    assert all(inside((centre, rho * (1 + 1e-9)), p) for p in ov)
    big_r = max(dot(v, v) ** 0.5 for v in cv)
    r_in = float('inf')
    for f in cf:
        n = cross(sub(cv[f[1]], cv[f[0]]), sub(cv[f[2]], cv[f[0]]))
        r_in = min(r_in, abs(dot(n, cv[f[0]])) / dot(n, n) ** 0.5)
    print(f"{rho:.9g} {r_in:.9g} {big_r:.9g} {r_in / rho:.9g} {big_r / rho:.9g}")


if __name__ == '__main__':
    main()

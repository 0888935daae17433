#!/usr/bin/env python3
"""Writes the seed corpora under tests/fuzz/corpus/<harness>/ (run from anywhere).

Each reader gets a few small valid files (the shapes its format allows) and a
few slightly broken ones (truncated, bad index, lying counts, wrong types), so
that the fuzzer starts next to every branch of the parser. Files are tiny on
purpose: libFuzzer mutates small inputs much faster. Re-running rewrites them.
"""
import json
import os
import struct

HERE = os.path.dirname(os.path.abspath(__file__))

TETRA_V = [(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1)]
TETRA_F = [(0, 2, 1), (0, 1, 3), (0, 3, 2), (1, 2, 3)]


def put(harness, name, data):
    d = os.path.join(HERE, "corpus", harness)
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, name), "wb") as f:
        f.write(data if isinstance(data, bytes) else data.encode())


def off_files():
    v = "".join("%g %g %g\n" % p for p in TETRA_V)
    f = "".join("3 %d %d %d\n" % t for t in TETRA_F)
    put("off", "tetra.off", "OFF\n4 4 6\n" + v + f)
    put("off", "comments_one_line_header.off", "# c\nOFF 4 4 0 # counts\n" + v + "\n" + f)
    put("off", "coff_rgba.off", "COFF\n4 4 0\n" + "".join("%g %g %g 255 0 0 255\n" % p for p in TETRA_V) + f)
    put("off", "noff_quad.off", "NOFF\n5 2 0\n0 0 0 0 0 1\n1 0 0 0 0 1\n1 1 0 0 0 1\n0 1 0 0 0 1\n.5 .5 1e-3 0 0 1\n4 0 1 2 3\n3 0 1 4\n")
    put("off", "bad_index.off", "OFF\n4 4 6\n" + v + "3 0 1 7\n3 0 1 3\n3 0 3 2\n3 1 2 3\n")
    put("off", "truncated.off", "OFF\n4 4 6\n" + v + "3 0 2 1\n3 0")
    put("off", "lying_count.off", "OFF\n2000000000 1 0\n0 0 0\n")
    put("off", "nan.off", "OFF\n3 1 0\nnan 0 0\n1 0 0\n0 1e400 0\n3 0 1 2\n")


def obj_files():
    v = "".join("v %g %g %g\n" % p for p in TETRA_V)
    put("obj", "tetra.obj", "# t\n" + v + "".join("f %d %d %d\n" % tuple(i + 1 for i in t) for t in TETRA_F))
    put("obj", "slashes_negative.obj", v + "vt 0 0\nvn 0 0 1\ng a\ns off\nf 1/1/1 3/1/1 2/1/1\nf -4//1 -3//1 -1//1\nf 1 4 3\nf 2 3 4\n")
    put("obj", "bad.obj", v + "f 1 2 0\nf 1 2 99\nv 1 2\n")
    put("obj", "polygon.obj", v + "v 2 2 2\nf 1 2 3 4 5\n")


def stl_files():
    def facet(t):
        return "facet normal 0 0 0\n outer loop\n" + "".join(
            "  vertex %g %g %g\n" % TETRA_V[i] for i in t) + " endloop\nendfacet\n"
    body = "".join(facet(t) for t in TETRA_F)
    put("stl_ascii", "tetra.stl", "solid t\n" + body + "endsolid t\n")
    put("stl_ascii", "two_solids.stl", "solid a\n" + body + "endsolid a\nsolid b\n" + facet(TETRA_F[0]) + "endsolid b\n")
    put("stl_ascii", "truncated.stl", "solid t\n" + facet(TETRA_F[0]) + "facet normal 0 0 0\n outer loop\n  vertex 0 0")
    put("stl_ascii", "quad_loop.stl", "solid q\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 1 1 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid\n")
    put("stl_ascii", "bad_token.stl", "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 x\nendloop\nendfacet\nendsolid\n")

    def binary(tris, header=b"binary tetra"):
        out = header.ljust(80, b" ") + struct.pack("<I", len(tris))
        for t in tris:
            out += struct.pack("<3f", 0, 0, 0)
            for i in t:
                out += struct.pack("<3f", *TETRA_V[i])
            out += b"\0\0"
        return out
    put("stl_binary", "tetra.stl", binary(TETRA_F))
    put("stl_binary", "solid_header.stl", binary(TETRA_F, b"solid facet looks ascii"))
    nan = bytearray(binary(TETRA_F[:1]))
    nan[84 + 12:84 + 16] = struct.pack("<f", float("nan"))
    put("stl_binary", "nan.stl", bytes(nan))
    put("stl_binary", "empty_count.stl", b"\0" * 80 + struct.pack("<I", 0))


def ply_files():
    head = "ply\nformat %s 1.0\ncomment c\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
    face = "element face 4\nproperty list uchar int vertex_indices\nend_header\n"
    v = "".join("%g %g %g\n" % p for p in TETRA_V)
    f = "".join("3 %d %d %d\n" % t for t in TETRA_F)
    put("ply_ascii", "tetra.ply", head % "ascii" + face + v + f)
    put("ply_ascii", "extra_props.ply",
        "ply\nformat ascii 1.0\nobj_info x\nelement vertex 4\nproperty double x\nproperty double y\nproperty double z\n"
        "property uchar red\nelement face 4\nproperty list uint8 int32 vertex_index\nproperty list uchar float tex\n"
        "element edge 1\nproperty int a\nproperty int b\nend_header\n" +
        "".join("%g %g %g 7\n" % p for p in TETRA_V) + "".join("3 %d %d %d 2 0.5 0.5\n" % t for t in TETRA_F) + "0 1\n")
    put("ply_ascii", "bad_index.ply", head % "ascii" + face + v + "3 0 1 9\n" + f)
    put("ply_ascii", "truncated.ply", head % "ascii" + face + v + "3 0 1")
    put("ply_ascii", "face_first.ply", "ply\nformat ascii 1.0\nelement face 1\nproperty list uchar int vertex_indices\n"
        "element vertex 3\nproperty float x\nproperty float y\nproperty float z\nend_header\n3 0 1 2\n0 0 0\n1 0 0\n0 1 0\n")

    def binary(endian, fmt):
        e = "<" if endian == "little" else ">"
        out = (head % ("binary_%s_endian" % endian)).replace("float", fmt[0]) + face
        out = out.encode()
        for p in TETRA_V:
            out += struct.pack(e + "3" + fmt[1], *p)
        for t in TETRA_F:
            out += struct.pack(e + "B3i", 3, *t)
        return out
    put("ply_binary", "tetra_le_float.ply", binary("little", ("float", "f")))
    put("ply_binary", "tetra_be_double.ply", binary("big", ("double", "d")))
    put("ply_binary", "truncated_le.ply", binary("little", ("float", "f"))[:-7])
    put("ply_binary", "big_list_count.ply", binary("little", ("float", "f")).replace(b"\x03\x00\x00\x00\x00", b"\xff\x00\x00\x00\x00", 1))


def threemf_model(vertices, triangles, extra=""):
    """The 3D/3dmodel.model part: fuzz_3mf packs it into a 3MF zip itself."""
    verts = "".join('<vertex x="%g" y="%g" z="%g"/>' % p for p in vertices)
    tris = "".join('<triangle v1="%d" v2="%d" v3="%d"/>' % t for t in triangles)
    return ('<?xml version="1.0" encoding="UTF-8"?>\n<model unit="millimeter" xml:lang="en-US" '
            'xmlns="http://schemas.microsoft.com/3dmanufacturing/core/2015/02"><resources>'
            '<object id="1" type="model"><mesh><vertices>%s</vertices><triangles>%s</triangles></mesh></object>%s'
            '</resources><build><item objectid="1"/></build></model>' % (verts, tris, extra))


def threemf_files():
    put("3mf", "tetra.model", threemf_model(TETRA_V, TETRA_F))
    put("3mf", "bad_index.model", threemf_model(TETRA_V, TETRA_F[:3] + [(1, 2, 9)]))
    put("3mf", "no_triangles.model", threemf_model(TETRA_V, []))
    put("3mf", "components.model", threemf_model(TETRA_V, TETRA_F,
        '<object id="2" type="model"><components><component objectid="1" transform="1 0 0 0 1 0 0 0 1 5 0 0"/>'
        '</components></object>').replace('<item objectid="1"/>', '<item objectid="2" transform="1 0 0 0 1 0 0 0 1 0 0 1"/>'))


def layout_files():
    item = lambda i, t: {"id": i, "mesh": "cube.off", "rotation": [[1, 0, 0], [0, 1, 0], [0, 0, 1]], "translation": t}
    full = {"format": "ipack.layout/1", "container": {"mesh": "box.off"},
            "items": [item(0, [0.1, 0.2, 0.3]), item(1, [-0.5, 1e-300, 5e-324])],
            "unplaced": [{"mesh": "cube.off", "count": 3}],
            "stats": {"coverage": 0.25, "container_volume": 8, "packed_volume": 2, "seconds": 1.5,
                      "seed": 18446744073709551615}}
    put("layout", "full.json", json.dumps(full, indent=1))
    put("layout", "minimal.json", '{"format":"ipack.layout/1","container":{"mesh":"b.off"},"items":[]}')
    bad = dict(full, items=[dict(item(0, [0, 0, 0]), rotation=[[1, 0], [0, 1, 0], [0, 0, 1]])])
    put("layout", "bad_rotation.json", json.dumps(bad))
    put("layout", "bad_types.json", '{"format":"ipack.layout/1","container":{"mesh":7},"items":[{"id":1.5}],'
        '"stats":{"seed":-1,"coverage":1e999}}')
    put("layout", "truncated.json", json.dumps(full)[:150])


def scene_files():
    put("scene", "scene.json", json.dumps({"container": "box.off", "objects": [
        {"mesh": "cube.off", "count": 40}, {"mesh": "/abs/bunny.off", "count": 5}],
        "seed": 1, "time_limit": 120, "params": {"initial_coverage": 0.3, "iterations": 4}}, indent=1))
    put("scene", "minimal.json", '{"container":"c.off","objects":[{"mesh":"m.off"}]}')
    put("scene", "bad_count.json", '{"container":"c.off","objects":[{"mesh":"m.off","count":1.5},'
        '{"mesh":"m.off","count":"3"}],"seed":-1,"time_limit":"x"}')
    put("scene", "bad_params.json", '{"container":"c.off","objects":[{"mesh":"m.off"}],'
        '"params":{"initial_coverage":7,"seeed":1,"lloyd_rounds":1e300}}')
    put("scene", "not_object.json", '[{"container":"c.off"}]')
    # The two kinds without a container: `ipack fill` and strip packing.
    put("scene", "fill.json", '{"layout":"layout.json","objects":[{"mesh":"m.off","count":3}],"work_limit":500}')
    put("scene", "strip.json", '{"footprint":[2,1.5],"max_height":3,"objects":[{"mesh":"m.off","rotation":"z"}]}')
    put("scene", "two_kinds.json", '{"layout":"l.json","container":"c.off","max_height":2,"objects":[{"mesh":"m.off"}]}')


if __name__ == "__main__":
    off_files()
    obj_files()
    stl_files()
    ply_files()
    threemf_files()
    layout_files()
    scene_files()

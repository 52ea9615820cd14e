#!/usr/bin/python3
# synthetic_pair: writes the synthetic mesh pairs of scripts/bench/hausdorff as binary PLY (float32, so that
# every tool reads the same coordinates). Two closed tori (major radius 60 mm, minor 15 mm) with different
# smooth bumps of about half a millimetre, on grids offset by half a cell, so no vertex of one lies on the
# other: the situation of a predicted bone against a scanned one.
#   usage: synthetic_pair.py nu nv a.ply b.ply   (nu * nv vertices each, 2 nu nv triangles)
import math
import struct
import sys
from array import array


def torus(path, nu, nv, shift, bumps):
    xyz = array("f")
    for i in range(nu):
        u = 2 * math.pi * (i + shift) / nu
        cu, su = math.cos(u), math.sin(u)
        for j in range(nv):
            v = 2 * math.pi * (j + shift) / nv
            r = 15 + bumps(u, v)
            rr = 60 + r * math.cos(v)
            xyz.extend((rr * cu, rr * su, r * math.sin(v)))
    with open(path, "wb") as f:
        f.write(("ply\nformat binary_little_endian 1.0\nelement vertex %d\nproperty float x\n"
                 "property float y\nproperty float z\nelement face %d\n"
                 "property list uchar int vertex_indices\nend_header\n" % (nu * nv, 2 * nu * nv)).encode())
        xyz.tofile(f)
        tri = struct.Struct("<Biii")
        buf = bytearray()
        for i in range(nu):
            i1 = (i + 1) % nu
            for j in range(nv):
                j1 = (j + 1) % nv
                a, b, c, d = i * nv + j, i1 * nv + j, i1 * nv + j1, i * nv + j1
                buf += tri.pack(3, a, b, c)
                buf += tri.pack(3, a, c, d)
        f.write(buf)


nu, nv = int(sys.argv[1]), int(sys.argv[2])
torus(sys.argv[3], nu, nv, 0.0,
      lambda u, v: 0.6 * math.sin(7 * u) * math.cos(3 * v) + 0.3 * math.sin(13 * u + 2 * v))
torus(sys.argv[4], nu, nv, 0.5,
      lambda u, v: 0.6 * math.sin(7 * u + 0.2) * math.cos(3 * v) + 0.25 * math.cos(11 * u - v))

#!/usr/bin/python3
"""VTK output of `granmod info --vtk` checked with a real XML parser (xml.etree).

Builds a dense, slightly overlapping triangular packing in a tilted and rotated periodic cell
(native format), runs `granmod info PACKING --vtk PREFIX --json FILE`, then checks:
  - every DataArray's length against NumberOfPoints / NumberOfVerts / NumberOfLines / NumberOfPolys
    times its NumberOfComponents, connectivity and offsets consistent, Points 3 per point;
  - every contact line has exactly the contact's branch length (periodic images drawn to ghost
    points, never across the box) and no line is longer than the contact distance R_p + R_q;
  - the number of contacts against an independent brute-force minimum-image count here, and the
    JSON `info` against the same count.
Usage: check_vtk.py GRANMOD_BINARY
"""
import json
import math
import os
import random
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET

import numpy as np


def make_packing(path):
    rng = random.Random(7)
    m = 12
    e1 = np.array([1.0, 0.0])
    e2 = np.array([0.5, math.sqrt(3.0) / 2.0])
    angle = 0.3
    rot = np.array([[math.cos(angle), -math.sin(angle)], [math.sin(angle), math.cos(angle)]])
    h = rot @ np.column_stack([m * e1, m * e2])  # columns: cell vectors a, b
    ids, radii, pos = [], [], []
    for i in range(m):
        for j in range(m):
            x = i * e1 + j * e2 + np.array([rng.uniform(-0.01, 0.01), rng.uniform(-0.01, 0.01)])
            x = rot @ x
            # Some centres moved by lattice vectors: the reader must not need wrapped input.
            x = x + h @ np.array([rng.choice([-1, 0, 0, 1]), rng.choice([0, 0, 2])])
            ids.append(1000 - (i * m + j))
            radii.append(0.5 + rng.uniform(-0.01, 0.03))
            pos.append(x)
    with open(path, "w") as f:
        f.write("granmod-packing 1\n# check_vtk.py: dense triangular packing\n")
        f.write("cell {!r} {!r} {!r} {!r}\n".format(h[0, 0], h[0, 1], h[1, 0], h[1, 1]))
        f.write("particles {}\ncolumns id radius x y rotation density\n".format(len(ids)))
        for k in range(len(ids)):
            f.write("{} {!r} {!r} {!r} 0 1\n".format(ids[k], radii[k], pos[k][0], pos[k][1]))
        f.write("end\n")
    return h, np.array(radii), np.array(pos)


def brute_force_contacts(h, radii, pos):
    hinv = np.linalg.inv(h)
    count = 0
    n = len(radii)
    for p in range(n):
        d = pos[p + 1:] - pos[p]
        s = d @ hinv.T
        s -= np.round(s)
        best = np.full(len(d), np.inf)
        for a in (-1, 0, 1):
            for b in (-1, 0, 1):
                v = (s + np.array([a, b])) @ h.T
                best = np.minimum(best, np.hypot(v[:, 0], v[:, 1]))
        count += int(np.sum(radii[p] + radii[p + 1:] - best > 0.0))
    return count


def check_piece(piece, name):
    counts = {k: int(piece.get("NumberOf" + k, "0")) for k in ("Points", "Verts", "Lines", "Strips", "Polys")}
    cells = counts["Verts"] + counts["Lines"] + counts["Strips"] + counts["Polys"]
    arrays = {}
    for section, items in (("PointData", counts["Points"]), ("CellData", cells)):
        for block in piece.findall(section):
            for da in block.findall("DataArray"):
                comps = int(da.get("NumberOfComponents", "1"))
                values = [float(v) for v in (da.text or "").split()]
                assert len(values) == items * comps, (name, section, da.get("Name"), len(values), items, comps)
                arrays[da.get("Name")] = np.array(values).reshape(items, comps) if comps > 1 else np.array(values)
    pts = piece.find("Points/DataArray")
    assert pts.get("NumberOfComponents") == "3", name
    xyz = np.array([float(v) for v in pts.text.split()])
    assert len(xyz) == 3 * counts["Points"], (name, len(xyz))
    xyz = xyz.reshape(-1, 3)
    assert np.all(xyz[:, 2] == 0.0), name
    topo = {}
    for tag in ("Verts", "Lines", "Polys"):
        block = piece.find(tag)
        if block is None:
            assert counts[tag] == 0, (name, tag)
            continue
        conn = np.array([int(v) for v in block.find("DataArray[@Name='connectivity']").text.split()])
        offs = np.array([int(v) for v in block.find("DataArray[@Name='offsets']").text.split()])
        assert len(offs) == counts[tag], (name, tag, len(offs))
        assert len(offs) == 0 or offs[-1] == len(conn), (name, tag)
        assert np.all(np.diff(np.concatenate([[0], offs])) > 0), (name, tag)
        assert len(conn) == 0 or (conn.min() >= 0 and conn.max() < counts["Points"]), (name, tag)
        topo[tag] = (conn, offs)
    return counts, arrays, xyz, topo


def main():
    granmod = sys.argv[1]
    with tempfile.TemporaryDirectory() as tmp:
        packing = os.path.join(tmp, "dense.gmp")
        h, radii, pos = make_packing(packing)
        prefix = os.path.join(tmp, "out")
        out = subprocess.run([granmod, "info", packing, "--vtk", prefix, "--json", prefix + ".json"],
                             capture_output=True, text=True)
        assert out.returncode == 0, out.stderr
        expected = brute_force_contacts(h, radii, pos)
        assert expected > 300, expected  # the test packing must be dense
        info = json.load(open(prefix + ".json"))["info"]
        assert info["contacts"] == expected, (info["contacts"], expected)
        assert info["particles"] == len(radii)

        roots = {}
        for part in ("particles", "contacts", "cell"):
            root = ET.parse(prefix + "_" + part + ".vtp").getroot()
            assert root.get("type") == "PolyData" and root.get("version") == "1.0", part
            pieces = root.findall("PolyData/Piece")
            assert len(pieces) == 1, part
            roots[part] = check_piece(pieces[0], part)

        counts, arrays, xyz, topo = roots["particles"]
        assert counts["Points"] == len(radii) and counts["Verts"] == len(radii)
        assert sorted(arrays["radius"]) == sorted(radii.tolist())
        hinv = np.linalg.inv(h)
        frac = xyz[:, :2] @ hinv.T
        assert np.all(frac > -1e-9) and np.all(frac < 1 + 1e-9), "particles are wrapped into the cell"

        counts, arrays, xyz, topo = roots["contacts"]
        assert counts["Lines"] == expected
        conn, offs = topo["Lines"]
        assert np.all(offs == 2 * np.arange(1, expected + 1))
        seg = xyz[conn[1::2], :2] - xyz[conn[0::2], :2]
        seglen = np.hypot(seg[:, 0], seg[:, 1])
        assert np.allclose(seglen, arrays["length"], rtol=0, atol=1e-9), "line length = contact length"
        reach = arrays["radius"][conn[0::2]] + arrays["radius"][conn[1::2]]
        assert np.all(seglen < reach + 1e-12), "no line longer than the contact distance"
        ghosts = int(np.sum(arrays["ghost"]))
        assert ghosts > 10, "the dense packing has contacts across the periodic boundary"
        assert counts["Points"] == len(radii) + ghosts
        assert np.allclose(np.linalg.norm(arrays["normal"][:, :2], axis=1), 1.0)

        counts, arrays, xyz, topo = roots["cell"]
        assert counts["Polys"] == 1 and counts["Points"] == 4
        assert np.allclose(xyz[2, :2], h[:, 0] + h[:, 1])
    print("check_vtk: ok ({} contacts, {} across the boundary)".format(expected, ghosts))


if __name__ == "__main__":
    main()

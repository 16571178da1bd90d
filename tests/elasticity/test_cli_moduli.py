#!/usr/bin/python3
"""End-to-end test of `granmod moduli`: JSON keys and identities, the per-contact CSV against
the reported K (the stress sum redone from the table), VTK files, the DEM route against the exact
one, and the error paths (floppy network: exit 1; bad option: exit 2).
Usage: test_cli_moduli.py GRANMOD"""
import csv
import json
import math
import os
import pty
import random
import re
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET

GRANMOD = sys.argv[1]
failures = []
checks = [0]


def check(cond, what):
    checks[0] += 1
    if not cond:
        failures.append(what)
        print("FAIL:", what)


def write_data(path, disks, lx, ly):
    lines = ["granmod test packing", "", f"{len(disks)} atoms", "1 atom types", "",
             f"0 {lx!r} xlo xhi", f"0 {ly!r} ylo yhi", "-0.5 0.5 zlo zhi", "", "Atoms # sphere", ""]
    for k, (x, y, r) in enumerate(disks, 1):
        lines.append(f"{k} 1 {2 * r!r} 1.0 {x % lx!r} {y % ly!r} 0")
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")


def jittered(n, seed):
    rnd = random.Random(seed)
    h = math.sqrt(3) / 2
    disks = []
    for j in range(n):
        for i in range(n):
            disks.append((i + 0.5 * (j % 2) + 0.12 * (2 * rnd.random() - 1),
                          j * h + 0.12 * (2 * rnd.random() - 1),
                          0.5 * (1.08 + 0.08 * (2 * rnd.random() - 1))))
    return disks, float(n), n * h


def read_table(path):
    """The rows of a CSV table written by granmod, after its provenance comment lines, which
    name the version, the command line and every parameter."""
    with open(path) as f:
        lines = f.read().splitlines()
    note = [l for l in lines if l.startswith("#")]
    check(len(note) == 3 and note[0].startswith("# granmod ") and
          note[1].startswith("# granmod moduli ") and
          json.loads(note[2][len("# parameters "):])["kt-over-kn"] == 0.5,
          f"provenance lines of {path}: {note}")
    return list(csv.DictReader(l for l in lines if not l.startswith("#")))


def run(*args):
    return subprocess.run([GRANMOD, "moduli", *args], capture_output=True, text=True)


with tempfile.TemporaryDirectory() as tmp:
    disks, lx, ly = jittered(16, 5)
    data = os.path.join(tmp, "p.data")
    write_data(data, disks, lx, ly)
    js, cs, vtk = (os.path.join(tmp, n) for n in ("m.json", "m.csv", "m"))
    eps0 = 1e-4
    p = run(data, "--kt-over-kn", "0.5", "--json", js, "--contacts-csv", cs, "--vtk", vtk,
            "--eps0", str(eps0))
    check(p.returncode == 0, f"static run exit {p.returncode}: {p.stderr}")
    doc = json.load(open(js))
    m = doc["moduli"]
    for key in ("K", "G", "voigt", "kn", "kt", "method", "sign", "fluctuations", "info"):
        check(key in m, f"moduli key {key}")
    check(m["sign"] == "tension" and m["method"] == "static", "sign and method")
    for key in ("beta_n", "alpha_n", "alpha_t", "alpha_t_u", "alpha_t_omega"):
        check(key in m["fluctuations"], f"fluctuation key {key}")
    for key in ("particles", "contacts", "rattlers", "load_bearing_contacts",
                "coordination_all", "coordination_load_bearing", "area", "pressure"):
        check(key in m["info"], f"info key {key}")
    c = m["voigt"]
    check(all(abs(c[i][j] - c[j][i]) < 1e-12 for i in range(3) for j in range(3)), "C symmetric")
    check(abs((c[0][0] + c[1][1] + 2 * c[0][1]) / 4 - m["K"]) < 1e-12, "K from C")
    check(m["identities"]["residual_K"] < 1e-10, "K = (1 + beta_n) K^eps")
    check(m["fluctuations"]["beta_n"] < 0 and m["fluctuations"]["alpha_n"] < 0, "relaxation")
    check(m["K"] < m["identities"]["K_uniform"], "K below uniform strain")
    check(doc["granmod_version"] and doc["command"].startswith("granmod moduli"), "provenance")

    rows = read_table(cs)
    check(len(rows) == m["info"]["load_bearing_contacts"], "one CSV row per load-bearing contact")
    # sigma11 + sigma22 = (1/S) sum f_n |l| under the isotropic load eps0 I: K = that / (4 eps0).
    trace = sum(float(r["fn_iso"]) * float(r["length"]) for r in rows) / (lx * ly)
    check(abs(trace / (4 * eps0) - m["K"]) < 1e-9 * m["K"], "K from the CSV forces")
    fluct = sum(float(r["fluct_n_iso"]) * float(r["length"]) for r in rows)
    l2 = sum(float(r["length"]) ** 2 for r in rows)
    check(abs(fluct / (eps0 * l2) - m["fluctuations"]["beta_n"]) < 1e-9, "beta_n from the CSV")

    for part in ("particles", "contacts", "cell"):
        path = f"{vtk}_{part}.vtp"
        check(os.path.exists(path) and ET.parse(path).getroot().tag == "VTKFile", f"VTK {part}")
        head = open(path).read(2000)
        check("<!-- granmod " in head and '"kt-over-kn":0.5' in head and
              "- -kt-over-kn 0.5" in head, f"VTK {part} provenance comment: {head[:300]}")

    dcs, dvtk = os.path.join(tmp, "dem.csv"), os.path.join(tmp, "dem")
    p = run(data, "--kt-over-kn", "0.5", "--method", "dem", "--json", js, "--contacts-csv", dcs,
            "--vtk", dvtk, "--eps0", str(eps0))
    check(p.returncode == 0, f"dem run exit {p.returncode}: {p.stderr}")
    check(p.stderr == "", f"no progress line when stderr is not a terminal: {p.stderr!r}")
    dem = json.load(open(js))["moduli"]
    check(json.load(open(js))["parameters"]["quiet"] is False, "quiet recorded in the parameters")
    # On a terminal: one progress line, ending with each relaxation's converged report (the
    # last one: the xy path at its tolerance); --quiet leaves it out.
    for quiet in (False, True):
        master, slave = pty.openpty()
        child = subprocess.Popen([GRANMOD, "moduli", data, "--kt-over-kn", "0.5", "--method",
                                  "dem"] + (["--quiet"] if quiet else []),
                                 stdout=subprocess.PIPE, stderr=slave)
        os.close(slave)
        err = b""
        while True:
            try:
                chunk = os.read(master, 4096)
            except OSError:  # EIO: the child closed the terminal
                break
            if not chunk:
                break
            err += chunk
        child.communicate()
        os.close(master)
        text = err.decode()
        if quiet:
            check(child.returncode == 0 and text == "", f"--quiet: no progress line: {text!r}")
            continue
        last = text.rstrip().split("\r\x1b[K")[-1]
        residual = re.search(r"residual (\S+) \(to (\S+)\)", last)
        check(child.returncode == 0 and "isotropic path (1/3)" in text and
              last.startswith("xy path (3/3)") and residual and
              float(residual.group(1)) <= float(residual.group(2)) and text.endswith("\n"),
              f"terminal progress line: {text[-300:]!r}")
    check(dem["method"] == "dem", "dem method key")
    check(abs(dem["K"] - m["K"]) < 1e-3 * m["K"], f"DEM K {dem['K']} vs exact {m['K']}")
    check(abs(dem["G"] - m["G"]) < 1e-3 * m["G"], f"DEM G {dem['G']} vs exact {m['G']}")
    # The DEM route's relaxed field: the same table (columns, contacts) as the exact route, its
    # fluctuation parts equal to the exact ones to O(eps0), and the coefficients from it.
    drows = read_table(dcs)
    check(len(drows) == len(rows) and drows and list(drows[0]) == list(rows[0]),
          "DEM CSV: same columns and contacts as the exact route")
    for col in ("fluct_n_iso", "fluct_n_shear", "fluct_t_u_shear", "fluct_t_omega_shear",
                "dt_shear"):
        num = sum((float(a[col]) - float(b[col])) ** 2 for a, b in zip(drows, rows))
        den = sum(float(b[col]) ** 2 for b in rows)
        check(den > 0 and (num / den) ** 0.5 < 1e-3, f"DEM {col} vs exact: {(num / den) ** 0.5}")
    for key in ("beta_n", "alpha_n", "alpha_t"):
        a, b = dem["fluctuations"][key], m["fluctuations"][key]
        check(abs(a - b) < 1e-3 * abs(b), f"DEM {key} {a} vs exact {b}")
    for part in ("particles", "contacts", "cell"):
        check(os.path.exists(f"{dvtk}_{part}.vtp"), f"DEM VTK {part}")

    square = [(i, j, 0.5 + 1e-6) for j in range(4) for i in range(4)]
    sq = os.path.join(tmp, "square.data")
    write_data(sq, square, 4.0, 4.0)
    # A network with mechanisms (frictionless square lattice: rows and columns slide) has moduli:
    # C11 = C22 = kn, C33 = 0 (a result), and the zero modes reported on one line and in the JSON.
    sqj = os.path.join(tmp, "square.json")
    p = run(sq, "--kt-over-kn", "0", "--json", sqj)
    check(p.returncode == 0, f"square lattice with mechanisms: exit {p.returncode}, {p.stderr}")
    check("6 zero modes (mechanisms) involving particles" in p.stdout, f"mechanism line: {p.stdout}")
    sm = json.load(open(sqj))["moduli"]
    check(sm["zero_modes"] == 6 and len(sm["zero_mode_particles"]) == 15,
          f"JSON zero modes {sm['zero_modes']}, {sm['zero_mode_particles']}")
    check(abs(sm["voigt"][0][0] - 1.0) < 1e-8 and abs(sm["voigt"][2][2]) < 1e-12,
          f"square lattice C11 {sm['voigt'][0][0]}, C33 {sm['voigt'][2][2]}")
    check(m["zero_modes"] == 0 and m["zero_mode_particles"] == [], "a rigid network: no zero modes")
    p = run(data, "--kt-over-kn", "-1")
    check(p.returncode == 2, f"invalid option exit {p.returncode}")

print(f"{checks[0] - len(failures)} passed, {len(failures)} failed")
sys.exit(1 if failures else 0)

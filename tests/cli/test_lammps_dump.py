#!/usr/bin/python3
"""LAMMPS dumps read by granmod: dumps that the real `lmp` writes and granmod's own trajectories.

LAMMPS (tests/data/lammps/in.dump) reads the jammed fixture, shears it into a triclinic box
(xy = 4.5 and -4.5) or not, writes it with write_data and dumps it at steps 0, 5, 10 in three
column layouts (id type radius x y z ...; ys diameter xs id mass; xu yu diameter id ix iy).
`granmod info` on every dump frame 0 gives the same particles, contacts, rattlers and (to
round-off) pressure and area as on the data file; the last frame (the default) the same as the
data file LAMMPS writes at step 10. Then `granmod run --trajectory x.dump` is read back: frame 0
is the start packing, the last frame the final one. Exit 77 (skip) without /usr/bin/lmp.

Usage: test_lammps_dump.py GRANMOD DATA_DIR
"""
import json
import os
import subprocess
import sys
import tempfile

GRANMOD, DATA = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
LMP = "/usr/bin/lmp"
EXACT = ("particles", "contacts", "rattlers", "load_bearing_contacts", "load_bearing_particles")
failures = []


def check(cond, what):
    if not cond:
        failures.append(what)
        print("FAIL:", what)


def info(path, *extra):
    with tempfile.NamedTemporaryFile(suffix=".json") as js:
        p = subprocess.run([GRANMOD, "info", path, "--json", js.name, *extra],
                           capture_output=True, text=True)
        check(p.returncode == 0, f"info {path} {extra}: exit {p.returncode}: {p.stderr.strip()}")
        return json.load(open(js.name))["info"] if p.returncode == 0 else None


def same(a, b, what):
    if a is None or b is None:
        return
    for k in EXACT:
        check(a[k] == b[k], f"{what}: {k} {a[k]} != {b[k]}")
    for k in ("area", "pressure", "area_fraction"):
        check(abs(a[k] - b[k]) <= 1e-12 * abs(b[k]), f"{what}: {k} {a[k]} != {b[k]}")


if not os.access(LMP, os.X_OK):
    print(f"{LMP} not found: skipped")
    sys.exit(77)

with tempfile.TemporaryDirectory() as tmp:
    jammed = os.path.join(DATA, "lammps", "jammed", "jammed.data")
    for name, xy in (("ortho", "0"), ("tilted", "4.5"), ("negative", "-4.5")):
        out = os.path.join(tmp, name)
        p = subprocess.run([LMP, "-in", os.path.join(DATA, "lammps", "in.dump"), "-var", "data",
                            jammed, "-var", "xy", xy, "-var", "out", out, "-log", "none",
                            "-screen", "none"], capture_output=True, text=True, cwd=tmp)
        check(p.returncode == 0, f"lmp {name}: exit {p.returncode}: {p.stdout[-500:]}")
        if p.returncode != 0:
            continue
        start, end = info(out + ".data"), info(out + "_end.data")
        check(start is not None and start["contacts"] > 1000, f"{name}: contacts in the fixture")
        for layout in "abc":
            dump = f"{out}_{layout}.dump"
            same(info(dump, "--frame", "0"), start, f"{name} {layout} frame 0")
            same(info(dump, "--frame", "-3"), start, f"{name} {layout} frame -3")
            same(info(dump), end, f"{name} {layout} last frame")
        p = subprocess.run([GRANMOD, "info", out + "_a.dump", "--frame", "3"],
                           capture_output=True, text=True)
        check(p.returncode == 2 and p.stdout == "" and "the dump has 3 frames" in p.stderr
              and p.stderr.count("\n") == 1, f"{name}: --frame 3: {p.returncode} {p.stderr!r}")
    # moduli and theory read dumps too (same K as from the data file).
    ortho = os.path.join(tmp, "ortho")
    ks = []
    for path in (ortho + ".data", ortho + "_b.dump"):
        js = os.path.join(tmp, "m.json")
        p = subprocess.run([GRANMOD, "moduli", path, "--frame", "0", "--kt-over-kn", "0.5", "--json", js],
                           capture_output=True, text=True)
        check(p.returncode == 0, f"moduli {path}: {p.stderr.strip()}")
        ks.append(json.load(open(js))["moduli"]["K"] if p.returncode == 0 else None)
    check(None not in ks and abs(ks[0] - ks[1]) < 1e-9 * abs(ks[0]), f"moduli K: {ks}")
    p = subprocess.run([GRANMOD, "theory", ortho + "_c.dump", "--kt-over-kn", "0.5", "--methods", "uniform"],
                       capture_output=True, text=True)
    check(p.returncode == 0, f"theory on a dump: {p.stderr.strip()}")

    # A dump without radius or diameter: the missing column is named.
    bare = os.path.join(tmp, "bare.dump")
    with open(ortho + "_a.dump") as f, open(bare, "w") as g:
        for line in f:
            g.write(line.replace("ITEM: ATOMS id type radius", "ITEM: ATOMS id type rad"))
    p = subprocess.run([GRANMOD, "info", bare], capture_output=True, text=True)
    check(p.returncode == 2 and "ATOMS: no 'radius' or 'diameter' column" in p.stderr,
          f"missing column: {p.returncode} {p.stderr!r}")

    # granmod's own trajectory read back.
    traj, final = os.path.join(tmp, "x.dump"), os.path.join(tmp, "final.gmp")
    p = subprocess.run([GRANMOD, "run", ortho + ".data", "--steps", "20", "--every", "10",
                        "--trajectory", traj, "-o", final], capture_output=True, text=True)
    check(p.returncode == 0, f"run --trajectory: {p.stderr.strip()}")
    if p.returncode == 0:
        same(info(traj, "--frame", "0"), info(ortho + ".data"), "trajectory frame 0")
        same(info(traj), info(final), "trajectory last frame")

print(f"{len(failures)} failures")
sys.exit(1 if failures else 0)

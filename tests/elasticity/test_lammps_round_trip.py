#!/usr/bin/python3
"""Packings through the real LAMMPS (`lmp`): a round trip keeps every contact, and a packing
that LAMMPS made itself has moduli.

1. Packings prepared by granmod at Gamma_lb = 3.5 (frictional route), 4 and 5 are read and written
   by `lmp` (read_data, write_data): the contact count, the rattlers and the exact K and G are
   unchanged (docs/formats.md, "Contacts": strictly positive overlap from the stored centres).
2. A frictional packing jammed by LAMMPS (gran/hooke/history, 600 disks) has exact moduli,
   reported with its zero modes (none or some), and `theory --methods exact` agrees.
3. A honeycomb lattice written by `lmp`: the CLI reports its gear mode and gives the closed-form
   moduli (derived in tests/elasticity/test_mechanisms.cpp).

Usage: test_lammps_round_trip.py GRANMOD   (exit 77: skipped when /usr/bin/lmp is absent)
"""
import json
import math
import os
import subprocess
import sys
import tempfile

GRANMOD = sys.argv[1]
LMP = "/usr/bin/lmp"
if not os.path.exists(LMP):
    print("lmp not installed: skipped")
    sys.exit(77)

failures = []
checks = [0]


def check(cond, what):
    checks[0] += 1
    if not cond:
        failures.append(what)
        print("FAIL:", what)


def granmod(*args):
    return subprocess.run([GRANMOD, *args], capture_output=True, text=True, timeout=300)


def lammps(workdir, script):
    with open(os.path.join(workdir, "in.lmp"), "w") as f:
        f.write(script)
    p = subprocess.run([LMP, "-in", "in.lmp", "-log", "none", "-screen", "none"], cwd=workdir,
                       capture_output=True, text=True, timeout=300)
    if p.returncode != 0:
        raise RuntimeError(f"lmp failed: {p.stdout[-2000:]} {p.stderr[-2000:]}")


HEAD = "dimension 2\nunits lj\natom_style sphere\nboundary p p p\n"


def info(path):
    out = os.path.join(os.path.dirname(path), os.path.basename(path) + ".json")
    p = granmod("info", path, "--json", out)
    assert p.returncode == 0, p.stderr
    return json.load(open(out))["info"]


def moduli(path, kt="0.5", extra=()):
    out = os.path.join(os.path.dirname(path), os.path.basename(path) + ".moduli.json")
    p = granmod("moduli", path, "--kt-over-kn", kt, "--json", out, *extra)
    return p, (json.load(open(out))["moduli"] if p.returncode == 0 else None)


with tempfile.TemporaryDirectory() as tmp:
    # 1. Round trips of prepared packings.
    for gamma in ("3.5", "4", "5"):
        src = os.path.join(tmp, f"g{gamma}.data")
        p = granmod("prepare", "--particles", "400", "--seed", "3", "--target-coordination", gamma,
                    "-o", src)
        check(p.returncode == 0, f"prepare {gamma}: {p.stderr}")
        back = os.path.join(tmp, f"g{gamma}_lmp.data")
        lammps(tmp, HEAD + f"read_data {os.path.basename(src)}\nwrite_data {os.path.basename(back)}\n")
        a, b = info(src), info(back)
        for key in ("contacts", "rattlers", "load_bearing_contacts"):
            check(a[key] == b[key], f"Gamma {gamma}: {key} {a[key]} -> {b[key]} through lmp")
        pa, ma = moduli(src)
        pb, mb = moduli(back)
        check(pa.returncode == 0 and pb.returncode == 0, f"moduli {gamma}: {pa.stderr} {pb.stderr}")
        if ma and mb:
            for key in ("K", "G"):
                check(abs(ma[key] - mb[key]) < 1e-9 * abs(ma[key]),
                      f"Gamma {gamma}: {key} {ma[key]} -> {mb[key]} through lmp")

    # 2. A frictional packing jammed by LAMMPS itself.
    n = 600
    side = math.sqrt(n * math.pi * (74.0 / 36.0) / 8.0 / 0.6)
    lammps(tmp, HEAD + f"""atom_modify map array
comm_modify vel yes
newton off
region box block 0 {side} 0 {side} -0.5 0.5
create_box 2 box
create_atoms 1 random {n // 2} 977 NULL
create_atoms 2 random {n // 2} 978 NULL
set type 1 diameter {5.0 / 6.0}
set type 2 diameter {7.0 / 6.0}
set group all density/disc 1.0
pair_style gran/hooke/history 1.0 0.5 0.5 0.0 0.5 0
pair_coeff * *
neighbor 0.3 bin
neigh_modify delay 0 every 1 check yes
timestep 0.02
fix integ all nve/sphere disc
fix twod all enforce2d
fix damp all viscous 0.05
compute pv all pressure NULL virial
variable press equal (c_pv[1]+c_pv[2])/2.0
run 10000
fix comp all deform 1 x erate -1.0e-4 y erate -1.0e-4 remap x
fix stop all halt 200 v_press > 4.0e-3 error continue
run 200000
unfix stop
unfix comp
fix damp all viscous 0.2
run 30000
write_data friction.data
""")
    fric = os.path.join(tmp, "friction.data")
    p, m = moduli(fric)
    check(p.returncode == 0, f"moduli of a LAMMPS frictional packing: {p.stderr}")
    if m:
        check(m["K"] > 0 and m["G"] > 0, f"LAMMPS packing: K {m['K']} G {m['G']}")
        check(m["zero_modes"] == len(m["zero_mode_particles"]) == 0 or
              (m["zero_modes"] > 0 and len(m["zero_mode_particles"]) > 0),
              f"zero modes reported consistently: {m['zero_modes']}, {m['zero_mode_particles']}")
        t = granmod("theory", fric, "--kt-over-kn", "0.5", "--methods", "exact", "--json",
                    os.path.join(tmp, "t.json"))
        check(t.returncode == 0, f"theory exact: {t.stderr}")
        if t.returncode == 0:
            te = json.load(open(os.path.join(tmp, "t.json")))["theory"]["exact"]
            check(abs(te["K"] - m["K"]) < 1e-12 * m["K"] and te["zero_modes"] == m["zero_modes"],
                  "theory --methods exact and moduli agree")

    # 3. A honeycomb lattice of equal disks, written by lmp: the gear mode is reported, the
    # moduli are the closed form (K = kn / (2 sqrt 3), G = kn kt / (sqrt 3 (kn + kt))).
    a = math.sqrt(3.0)
    sites = [(0.0, 0.0), (a / 2, 0.5), (a / 2, 1.5), (0.0, 2.0)]
    atoms = [(i * a + x, j * 3.0 + y) for j in range(3) for i in range(4) for x, y in sites]
    hexfile = os.path.join(tmp, "honeycomb.data")
    with open(hexfile, "w") as f:
        f.write(f"honeycomb\n\n{len(atoms)} atoms\n1 atom types\n\n0 {4 * a!r} xlo xhi\n"
                f"0 9.0 ylo yhi\n-0.5 0.5 zlo zhi\n\nAtoms # sphere\n\n")
        for k, (x, y) in enumerate(atoms):
            f.write(f"{k + 1} 1 {1.0 + 1e-6!r} 1.0 {x!r} {y!r} 0\n")
    lammps(tmp, HEAD + "read_data honeycomb.data\nwrite_data honeycomb_lmp.data\n")
    p, m = moduli(os.path.join(tmp, "honeycomb_lmp.data"))
    check(p.returncode == 0, f"honeycomb: {p.stderr}")
    if m:
        check(m["zero_modes"] >= 1 and len(m["zero_mode_particles"]) == len(atoms),
              f"honeycomb gear mode: {m['zero_modes']} modes, {len(m['zero_mode_particles'])}")
        check("zero mode" in p.stdout and "mechanisms" in p.stdout, f"text line: {p.stdout}")
        check(abs(m["K"] - 1 / (2 * a)) < 1e-8 and abs(m["G"] - 0.5 / (a * 1.5)) < 1e-8,
              f"honeycomb K {m['K']} G {m['G']}")

print(f"{checks[0] - len(failures)} passed, {len(failures)} failed")
sys.exit(1 if failures else 0)

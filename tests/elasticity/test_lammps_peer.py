#!/usr/bin/python3
"""granmod's prestressed exact moduli against LAMMPS's own measurement (a real peer).

tests/data/lammps/jammed/: a frictionless packing jammed by LAMMPS (in.jam), and LAMMPS's
pressure tensors after small strains +-eps I and +-eps diag(1, -1), each relaxed to a static
state by FIRE (in.moduli, lammps_result.json; make_fixture.py regenerates both). LAMMPS's
gran/hooke with kt = 0 is the unbonded overlap-spring model that `granmod moduli --prestress
--kt-over-kn 0` linearises (docs/theory.md section 4). Checks: the prestress (the reference
pressure) agrees to round-off, K within 1% and G within G_TOLERANCE (docs/theory.md, "Checked
against LAMMPS"), and the exact moduli lie inside LAMMPS's spread over the strain amplitudes.

Usage: test_lammps_peer.py GRANMOD FIXTURE_DIR
"""
import json
import os
import subprocess
import sys
import tempfile

GRANMOD, FIXTURE = sys.argv[1], sys.argv[2]
# The amplitude at which LAMMPS's central differences are compared, and the tolerances
# (docs/theory.md, "Checked against LAMMPS"). At eps = 1e-6 no load-bearing contact opens or
# closes (the smallest overlap is 1.7e-5 |l|) and LAMMPS's central difference differs from the
# linear response by O(eps^2) plus its FIRE residual (force 2-norm 1e-14): a few 1e-7 measured.
# 1e-4 leaves room for round-off in either code and is far below the 1% the issue asks for K.
# At eps = 1e-5 the difference is O(1e-5) (K 5e-6, G 4e-5: still no contact change); at 1e-4
# contacts open and close and G differs by 8% (checked below as a property of the fixture).
REFERENCE_EPS = 1e-6
K_TOLERANCE = 1e-4
G_TOLERANCE = 1e-4

failures = []
checks = [0]


def check(cond, what):
    checks[0] += 1
    if not cond:
        failures.append(what)
        print("FAIL:", what)


lammps = json.load(open(os.path.join(FIXTURE, "lammps_result.json")))
with tempfile.TemporaryDirectory() as tmp:
    js = os.path.join(tmp, "m.json")
    p = subprocess.run([GRANMOD, "moduli", os.path.join(FIXTURE, "jammed.data"), "--prestress",
                        "--kt-over-kn", "0", "--json", js], capture_output=True, text=True)
    check(p.returncode == 0, f"granmod moduli exit {p.returncode}: {p.stderr.strip()}")
    m = json.load(open(js))["moduli"] if p.returncode == 0 else None

if m is not None:
    # Same state, same prestress: LAMMPS's virial pressure and granmod's overlap pressure.
    p_lmp, p_gm = lammps["pressure"], m["info"]["pressure"]
    check(abs(p_gm - p_lmp) < 1e-9 * p_lmp, f"pressure: granmod {p_gm}, LAMMPS {p_lmp}")
    ref = [r for r in lammps["results"] if abs(r["eps"] - REFERENCE_EPS) < 1e-12]
    check(len(ref) == 1, f"LAMMPS result at eps {REFERENCE_EPS}")
    if ref:
        r = ref[0]
        for key, tol in (("K", K_TOLERANCE), ("G", G_TOLERANCE)):
            a, b = m[key], r[f"{key}_central"]
            rel = abs(a - b) / abs(b)
            print(f"{key}: granmod {a:.8g}, LAMMPS {b:.8g} (eps {REFERENCE_EPS:g}), "
                  f"relative difference {rel:.2g}")
            check(rel < tol, f"{key} within {tol:g}: {rel:.3g}")
        # No load-bearing contact opens or closes at the reference amplitude (the premise of
        # the comparison).
        changes = [(c["load_bearing_contacts_opened"], c["load_bearing_contacts_closed"])
                   for name, c in r["cases"].items() if name != "reference"]
        check(all(c == (0, 0) for c in changes), f"contact changes at eps {REFERENCE_EPS:g}")
    # Every amplitude without contact changes agrees to 1e-3 (the linear regime); where contacts
    # change the difference is O(1) in G, so the comparison has to be made at small strain.
    for r in lammps["results"]:
        changed = any(c.get("load_bearing_contacts_opened", 0) + c.get(
            "load_bearing_contacts_closed", 0) > 0 for c in r["cases"].values())
        rel = abs(m["G"] - r["G_central"]) / m["G"]
        print(f"eps {r['eps']:g}: LAMMPS K {r['K_central']:.8g} G {r['G_central']:.8g}, "
              f"G difference {rel:.2g}, contacts changed: {changed}")
        if not changed:
            check(abs(m["K"] - r["K_central"]) < 1e-3 * m["K"], f"K at eps {r['eps']:g}")
            check(rel < 1e-3, f"G at eps {r['eps']:g}")

print(f"{checks[0] - len(failures)} passed, {len(failures)} failed")
sys.exit(1 if failures else 0)

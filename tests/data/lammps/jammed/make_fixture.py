#!/usr/bin/python3
"""Regenerates the LAMMPS peer fixture of granmod's prestressed exact moduli (README.md here).

  make_fixture.py [--lmp /usr/bin/lmp] [--jam] [--eps 1e-3,1e-4,1e-5,1e-6]
      --jam: re-jam the packing with in.jam first (writes jammed.data); then run in.moduli on
      jammed.data at every strain amplitude and write lammps_result.json.
  make_fixture.py --check EPS [--lmp ...]
      re-run in.moduli at one amplitude on the committed jammed.data (in a temporary folder) and
      check that K and G reproduce the committed lammps_result.json (exit 0), or exit 1.
      Exit 77 (ctest SKIP_RETURN_CODE) when lmp is absent.

K and G follow granmod's definitions (docs/theory.md section 3): sigma11 + sigma22 =
2K (eps11 + eps22), sigma11 - sigma22 = 2G (eps11 - eps22), with sigma = -(LAMMPS pressure
tensor), from the central differences of E = +-eps I and E = +-eps diag(1, -1); the one-sided
values (+eps only) are kept too.
"""
import argparse
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
RESULT = os.path.join(HERE, "lammps_result.json")
CASES = ("reference", "iso_plus", "iso_minus", "shear_plus", "shear_minus")
# Relative tolerance of the --check re-run (same LAMMPS, serial: identical up to the last digits
# of the FIRE trajectory; the moduli are differences of pressures of order 1e-3 relative).
CHECK_TOLERANCE = 1e-6


def run_lmp(lmp, workdir, inp, variables, log):
    cmd = [lmp, "-in", inp, "-log", log, "-screen", "none"]
    for k, v in variables.items():
        cmd += ["-var", k, str(v)]
    subprocess.run(cmd, cwd=workdir, check=True)


def lammps_version(log):
    with open(log) as f:
        first = f.readline()
    m = re.match(r"LAMMPS \((.*)\)", first.strip())
    return m.group(1) if m else first.strip()


def read_cases(path):
    rows = {}
    with open(path) as f:
        for line in f:
            if line.startswith("#") or not line.strip():
                continue
            eps, name, sx, sy, pxx, pyy, pxy, contacts, fnorm, iters = line.split()
            rows[name] = {
                "sx": float(sx),
                "sy": float(sy),
                "pxx": float(pxx),
                "pyy": float(pyy),
                "pxy": float(pxy),
                "contacts": int(float(contacts)),
                "force_norm": float(fnorm),
                "fire_iterations": int(float(iters)),
            }
    missing = [c for c in CASES if c not in rows]
    if missing:
        raise SystemExit(f"{path}: cases missing: {missing}")
    return rows


def read_state(path):
    """ids, radii, centres and the orthogonal box (lx, ly) of a 2D write_data file."""
    with open(path) as f:
        lines = f.read().split("\n")
    box = {}
    for line in lines[:20]:
        w = line.split()
        if len(w) == 4 and w[2] in ("xlo", "ylo"):
            box[w[2]] = float(w[1]) - float(w[0])
        if len(w) >= 4 and w[3] == "xy":
            raise SystemExit(f"{path}: tilted box not expected")
    start = next(k for k, l in enumerate(lines) if l.startswith("Atoms")) + 2
    rows = []
    for line in lines[start:]:
        if not line.strip():
            break
        w = line.split()
        rows.append((int(w[0]), 0.5 * float(w[2]), float(w[4]), float(w[5])))
    rows.sort()
    a = np.array(rows)
    return a[:, 0].astype(int), a[:, 1], a[:, 2:4], np.array([box["xlo"], box["ylo"]])


def contact_set(path):
    """Pairs (i < j, by position in id order) with positive overlap, and the particles with at
    least 3 contacts after repeated removal (granmod's kt = 0 rattler rule)."""
    _, r, x, box = read_state(path)
    d = x[None, :, :] - x[:, None, :]
    d -= box * np.round(d / box)
    dist = np.sqrt((d ** 2).sum(axis=2))
    touch = np.triu(dist < r[:, None] + r[None, :], k=1)
    pairs = set(zip(*np.nonzero(touch)))
    alive = np.ones(len(r), dtype=bool)
    adj = touch | touch.T
    while True:
        counts = (adj & alive[None, :]).sum(axis=1)
        drop = alive & (counts < 3)
        if not drop.any():
            break
        alive &= ~drop
    return pairs, alive


def contact_changes(workdir):
    """Load-bearing contacts of the reference that opened, and pairs of load-bearing particles
    that closed, in each strained case."""
    ref, alive = contact_set(os.path.join(workdir, "case_reference.data"))
    out = {}
    for case in CASES[1:]:
        pairs, _ = contact_set(os.path.join(workdir, f"case_{case}.data"))
        lb = {(i, j) for (i, j) in pairs | ref if alive[i] and alive[j]}
        out[case] = {"opened": len((ref - pairs) & lb), "closed": len((pairs - ref) & lb)}
    return out


def moduli(rows, eps):
    """K and G (tension positive) from the pressure tensors of the five cases."""

    def tr(r):
        return r["pxx"] + r["pyy"]

    def dev(r):
        return r["pxx"] - r["pyy"]

    ref = rows["reference"]
    return {
        "K_central": -(tr(rows["iso_plus"]) - tr(rows["iso_minus"])) / (8.0 * eps),
        "G_central": -(dev(rows["shear_plus"]) - dev(rows["shear_minus"])) / (8.0 * eps),
        "K_plus": -(tr(rows["iso_plus"]) - tr(ref)) / (4.0 * eps),
        "G_plus": -(dev(rows["shear_plus"]) - dev(ref)) / (4.0 * eps),
        "K_minus": (tr(rows["iso_minus"]) - tr(ref)) / (4.0 * eps),
        "G_minus": (dev(rows["shear_minus"]) - dev(ref)) / (4.0 * eps),
    }


def measure(lmp, eps, workdir):
    shutil.copy(os.path.join(HERE, "in.moduli"), workdir)
    if os.path.abspath(workdir) != HERE:
        shutil.copy(os.path.join(HERE, "jammed.data"), workdir)
    out = f"moduli_{eps:g}.txt"
    log = f"log.moduli_{eps:g}"
    run_lmp(lmp, workdir, "in.moduli", {"eps": f"{eps:.17g}", "out": out, "dump": 1}, log)
    rows = read_cases(os.path.join(workdir, out))
    for case, change in contact_changes(workdir).items():
        rows[case]["load_bearing_contacts_opened"] = change["opened"]
        rows[case]["load_bearing_contacts_closed"] = change["closed"]
    entry = {"eps": eps, **moduli(rows, eps), "cases": rows}
    return entry, lammps_version(os.path.join(workdir, log))


def regenerate(args):
    if args.jam:
        run_lmp(args.lmp, HERE, "in.jam", {}, "log.jam")
    amplitudes = [float(e) for e in args.eps.split(",")]
    results, version = [], ""
    with tempfile.TemporaryDirectory() as tmp:
        for eps in amplitudes:
            entry, version = measure(args.lmp, eps, tmp)
            results.append(entry)
            changes = [(entry["cases"][c]["load_bearing_contacts_opened"],
                        entry["cases"][c]["load_bearing_contacts_closed"]) for c in CASES[1:]]
            print(f"eps {eps:g}: K {entry['K_central']:.8g}  G {entry['G_central']:.8g}  "
                  f"load-bearing contacts (opened, closed) {changes}")
    ref = results[0]["cases"]["reference"]
    doc = {
        "lammps_version": version,
        "command": "tests/data/lammps/jammed/make_fixture.py " + " ".join(sys.argv[1:]),
        "inputs": ["in.jam", "in.moduli"],
        "data": "jammed.data",
        "model": {"pair_style": "gran/hooke", "kn": 1.0, "kt": 0.0, "xmu": 0.0,
                  "dimension": 2},
        "sign": "tension",
        "definitions": "K = d(sigma11 + sigma22) / (4 eps) under E = eps I, "
                       "G = d(sigma11 - sigma22) / (4 eps) under E = eps diag(1, -1), "
                       "sigma = -(LAMMPS pressure tensor, virial only)",
        "pressure": 0.5 * (ref["pxx"] + ref["pyy"]),
        "stress_reference": {"xx": -ref["pxx"], "yy": -ref["pyy"], "xy": -ref["pxy"]},
        "contacts_reference": ref["contacts"],
        "results": results,
    }
    with open(RESULT, "w") as f:
        json.dump(doc, f, indent=2)
        f.write("\n")
    print(f"wrote {RESULT}")


def check(args):
    if not os.access(args.lmp, os.X_OK):
        print(f"{args.lmp} not found: skipped")
        return 77
    eps = float(args.check)
    with open(RESULT) as f:
        committed = json.load(f)
    match = [r for r in committed["results"] if abs(r["eps"] - eps) <= 1e-12 * eps]
    if not match:
        print(f"no committed result at eps {eps:g}")
        return 1
    with tempfile.TemporaryDirectory() as tmp:
        entry, version = measure(args.lmp, eps, tmp)
    ok = True
    for key in ("K_central", "G_central"):
        a, b = entry[key], match[0][key]
        rel = abs(a - b) / abs(b)
        print(f"{key}: re-run {a:.10g}, committed {b:.10g}, relative difference {rel:.2g}")
        ok = ok and rel <= CHECK_TOLERANCE
    print(f"LAMMPS {version} (committed: {committed['lammps_version']})")
    return 0 if ok else 1


def main():
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--lmp", default="/usr/bin/lmp")
    ap.add_argument("--jam", action="store_true", help="re-jam the packing (in.jam) first")
    ap.add_argument("--eps", default="1e-3,1e-4,1e-5,1e-6",
                    help="strain amplitudes, comma separated")
    ap.add_argument("--check", metavar="EPS", help="re-run one amplitude and compare")
    args = ap.parse_args()
    if args.check:
        return check(args)
    regenerate(args)
    return 0


if __name__ == "__main__":
    sys.exit(main())

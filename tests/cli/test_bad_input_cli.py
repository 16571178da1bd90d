#!/usr/bin/python3
"""Bad input to the granmod CLI, table-driven (issue 27).

Each case: argv, the exit code, a regex the one stderr line must match. Every case also checks
that the files present before are unchanged and that no new file is left behind. A few good
cases at the end (a run of 0 steps from a checkpoint, shells that hold the whole network,
centres billions of cell lengths out) check that what used to crash, hang or go wrong works.
Usage: test_bad_input_cli.py GRANMOD_BINARY FIXTURE_DIR
"""
import hashlib
import json
import os
import re
import shutil
import struct
import subprocess
import sys
import tempfile

GRANMOD = os.path.abspath(sys.argv[1])
FIXTURES = os.path.abspath(sys.argv[2])
JAMMED = os.path.join(FIXTURES, "lammps", "jammed", "jammed.data")
failures = []


def run(args, cwd, timeout=120):
    return subprocess.run([GRANMOD] + args, cwd=cwd, capture_output=True, text=True,
                          timeout=timeout, errors="replace")


def check(name, cond, detail=""):
    if not cond:
        failures.append("{}: {}".format(name, detail))


def snapshot(cwd):
    out = {}
    for root, _, files in os.walk(cwd):
        for f in files:
            path = os.path.join(root, f)
            with open(path, "rb") as fh:
                out[os.path.relpath(path, cwd)] = hashlib.sha256(fh.read()).hexdigest()
    return out


def write(cwd, name, text):
    with open(os.path.join(cwd, name), "w") as f:
        f.write(text)


NATIVE_HEAD = "granmod-packing 1\ncell 5 0 0 5\nparticles 2\ncolumns id radius x y rotation density\n"
LAMMPS_HEAD = ("title\n\n2 atoms\n1 atom types\n\n0 5 xlo xhi\n0 5 ylo yhi\n-0.5 0.5 zlo zhi\n\n"
               "Atoms # sphere\n\n")
LONG = "7" * 5000


def fnv1a(data):
    h = 1469598103934665603  # the checkpoint format's basis (dem/checkpoint.cpp)
    for b in data:
        h = ((h ^ b) * 0x100000001b3) & 0xFFFFFFFFFFFFFFFF
    return h


def corrupt_checkpoint(src, dst):
    """The checkpoint with a negative first radius and a right checksum."""
    data = bytearray(open(src, "rb").read())
    pos = len(b"GRANMOD-CHECKPOINT\0") + 4
    (n,) = struct.unpack_from("<Q", data, pos)
    pos += 8 + 8 * n + 8  # ids, then the radius array's length
    struct.pack_into("<d", data, pos, -1.0)
    struct.pack_into("<Q", data, len(data) - 8, fnv1a(bytes(data[:-8])))
    open(dst, "wb").write(bytes(data))


def make_inputs(tmp):
    r = run(["generate", "-n", "300", "--seed", "2", "-o", "gas.data"], tmp)
    check("setup generate", r.returncode == 0, r.stderr)
    r = run(["run", "gas.data", "--steps", "10", "--checkpoint", "ck.bin", "-q", "-o", "ran.data"],
            tmp)
    check("setup checkpoint", r.returncode == 0, r.stderr)
    shutil.copy(JAMMED, os.path.join(tmp, "jammed.data"))
    r = run(["prepare", "-n", "400", "-g", "4.5", "--seed", "3", "-q", "-o", "p400.data"], tmp)
    check("setup prepare", r.returncode == 0, r.stderr)
    corrupt_checkpoint(os.path.join(tmp, "ck.bin"), os.path.join(tmp, "bad.ck"))
    os.mkdir(os.path.join(tmp, "adir"))
    configs = {
        "kn_string": 'kn = "1000"', "kn_bool": "kn = true", "kn_array": "kn = [1, 2]",
        "restitution_string": 'restitution = "0.5"', "reorder_real": "reorder_every = 2.5",
        "reorder_zero": "reorder_every = 0", "reorder_negative": "reorder_every = -3",
        "bonded_string": 'bonded = "true"', "strain_string": 'strain_rate = "0 0 0 0"',
        "servo_gain_only": "servo_gain = 2.0", "kn_nan": "kn = nan",
    }
    for name, text in configs.items():
        write(tmp, name + ".toml", text + "\n")
    studies = {
        "shells_wrap": "[theory]\nshells = [4294967297]", "friction_nan": "[prepare]\nfriction = nan",
        "force_inf": "[prepare]\nforce_tolerance = inf", "ktkn_inf": "[prepare]\nkt_over_kn = inf",
    }
    for name, text in studies.items():
        write(tmp, name + ".study.toml", text + "\n")
    write(tmp, "id0.gmp", NATIVE_HEAD + "0 0.5 1 1 0 1\n2 0.5 3 3 0 1\nend\n")
    write(tmp, "idneg.gmp", NATIVE_HEAD + "1 0.5 1 1 0 1\n-2 0.5 3 3 0 1\nend\n")
    write(tmp, "subnormal.gmp", NATIVE_HEAD + "1 0.5 1 1 0 1\n2 2e-320 3 3 0 1\nend\n")
    write(tmp, "subnormal.data", LAMMPS_HEAD + "1 1 1 1 1 1 0\n2 1 4e-320 1 3 3 0\n")
    write(tmp, "huge.gmp", NATIVE_HEAD.replace("particles 2", "particles 200000000")
          + "1 0.5 1 1 0 1\nend\n" + "# padding\n" * 40)
    write(tmp, "huge.data", LAMMPS_HEAD.replace("2 atoms", "200000000 atoms") + "1 1 1 1 1 1 0\n")
    write(tmp, "escape.gmp", NATIVE_HEAD + "1 0.5 1 \x1b[2J 0 1\n2 0.5 3 3 0 1\nend\n")
    write(tmp, "long.data", LAMMPS_HEAD.replace("1 atom types", "1 atom types\n\x07" + LONG))


RUN = ["run", "gas.data", "-q", "-o", "out.data"]
CASES = [
    # step counts: clamped silently or overflowing before
    ("steps 1e23", RUN + ["--steps", "1e23"], 2, r"--steps: must be >= 0 and an integer up to 9223372036854775807 \(got '1e23'\)"),
    ("steps 2^63", RUN + ["--steps", "9223372036854775808"], 2, r"--steps: must be >= 0 and an integer"),
    ("steps negative", RUN + ["--steps", "-1"], 2, r"--steps: must be >= 0 and an integer"),
    ("steps overflow resume", ["run", "--resume", "ck.bin", "--steps", "9223372036854775800", "-o",
                               "out.data"], 2, r"checkpoint is at step 10.*2\^63 - 1"),
    ("every 1e23", RUN + ["--steps", "5", "--trajectory", "t.dump", "--every", "1e23"], 2,
     r"--every: must be >= 1 and an integer"),
    # option values
    ("dt subnormal", RUN + ["--steps", "5", "--dt", "1e-320"], 2, r"--dt.*magnitude at least"),
    ("kt-over-kn abc", ["theory", "jammed.data", "--kt-over-kn", "abc"], 2,
     r"--kt-over-kn.*must be a number \(got 'abc'\)"),
    ("strain-rate nan", RUN + ["--steps", "5", "--strain-rate", "nan", "0", "0", "0"], 2,
     r"--strain-rate.*finite"),
    ("resume directory", ["run", "--resume", "adir", "--steps", "5", "-o", "out.data"], 2,
     r"^granmod: error: checkpoint adir: is a directory$"),
    ("resume bad content", ["run", "--resume", "bad.ck", "--steps", "5", "-o", "out.data"], 2,
     r"checkpoint bad\.ck: state: particle \d+ has invalid radius -1"),
    # options that would be ignored
    ("keep-prestress alone", RUN + ["--steps", "5", "--keep-prestress"], 2,
     r"--keep-prestress needs --bonded"),
    ("servo-gain alone", RUN + ["--steps", "5", "--servo-gain", "2"], 2,
     r"--servo-gain needs --pressure"),
    ("config servo_gain alone", RUN + ["--steps", "5", "--config", "servo_gain_only.toml"], 2,
     r"--servo-gain needs --pressure"),
    ("prepare friction frictionless", ["prepare", "gas.data", "-g", "4.5", "--friction", "0.3",
                                       "-q", "-o", "p.data"], 2,
     r"--friction applies to the frictional route only"),
    # run --config: every value type- and range-checked, the key and the file named
    ("config kn string", RUN + ["--steps", "5", "--config", "kn_string.toml"], 2,
     r"kn_string\.toml: kn must be a number"),
    ("config kn bool", RUN + ["--steps", "5", "--config", "kn_bool.toml"], 2,
     r"kn_bool\.toml: kn must be a number"),
    ("config kn array", RUN + ["--steps", "5", "--config", "kn_array.toml"], 2,
     r"kn_array\.toml: kn must be a number"),
    ("config kn nan", RUN + ["--steps", "5", "--config", "kn_nan.toml"], 2,
     r"kn_nan\.toml: kn = nan must be finite"),
    ("config restitution string", RUN + ["--steps", "5", "--config", "restitution_string.toml"], 2,
     r"restitution must be a number"),
    ("config reorder real", RUN + ["--steps", "5", "--config", "reorder_real.toml"], 2,
     r"reorder_every must be an integer >= 1"),
    ("config reorder zero", RUN + ["--steps", "5", "--config", "reorder_zero.toml"], 2,
     r"reorder_every must be an integer >= 1"),
    ("config reorder negative", RUN + ["--steps", "5", "--config", "reorder_negative.toml"], 2,
     r"reorder_every must be an integer >= 1"),
    ("config bonded string", RUN + ["--steps", "5", "--config", "bonded_string.toml"], 2,
     r"bonded must be true or false"),
    ("config strain_rate string", RUN + ["--steps", "5", "--config", "strain_string.toml"], 2,
     r"strain_rate must be an array of 4 finite numbers"),
    ("config directory", RUN + ["--steps", "5", "--config", "adir"], 2, r"adir: cannot open \(is a directory\)"),
    # study
    ("study shells wrap", ["study", "--config", "shells_wrap.study.toml", "-o", "res"], 2,
     r"shells_wrap\.study\.toml:2: theory\.shells must be at most 2147483647"),
    ("study friction nan", ["study", "--config", "friction_nan.study.toml", "-o", "res"], 2,
     r"prepare\.friction must be a finite number"),
    ("study force_tolerance inf", ["study", "--config", "force_inf.study.toml", "-o", "res"], 2,
     r"prepare\.force_tolerance must be a finite number"),
    ("study kt_over_kn inf", ["study", "--config", "ktkn_inf.study.toml", "-o", "res"], 2,
     r"prepare\.kt_over_kn must be a finite number"),
    ("study -o file", ["study", "-o", "gas.data", "--no-report", "-q"], 2,
     r"-o: cannot create directory 'gas\.data': 'gas\.data' is not a directory"),
    # packing files
    ("native id 0", ["info", "id0.gmp"], 2, r"id0\.gmp:5: id 0 is not positive"),
    ("native id negative", ["run", "idneg.gmp", "--steps", "1", "-o", "x.data"], 2,
     r"idneg\.gmp:6: id -2 is not positive"),
    ("native radius subnormal", ["info", "subnormal.gmp"], 2,
     r"subnormal\.gmp:6: radius '2e-320' is subnormal"),
    ("lammps diameter subnormal", ["info", "subnormal.data"], 2,
     r"subnormal\.data:13: Atoms: diameter '4e-320' is not a positive finite number"),
    ("native 2e8 particles", ["info", "huge.gmp"], 2, r"huge\.gmp:6: .*truncated file\?"),
    ("lammps 2e8 atoms", ["info", "huge.data"], 2, r"huge\.data:12: .*of 200000000 declared atoms"),
    ("control characters escaped", ["info", "escape.gmp"], 2,
     r"escape\.gmp:5: value '\\x1b\[2J' is not a number$"),
    ("long line quoted short", ["info", "long.data"], 2,
     r"long\.data:5: header: unrecognised line '\\x07" + "7" * 59 + r"\.\.\.'$"),
    # shells of nearly (not all of) the network, solved once per seed: refused, not hours
    ("shell:20 nearly whole", ["theory", "jammed.data", "--methods", "shell:20"], 2,
     r"shell:20: subassemblies of up to \d+ of the \d+ load-bearing particles but not all"),
    # an integration that explodes with finite values
    ("unstable run", ["run", "jammed.data", "--steps", "300", "--dt", "300", "-q", "-o", "u.data"], 1,
     r"the run became unstable by step \d+: particle \d+ moves"),
]


def test_cases(tmp):
    for name, argv, code, pattern in CASES:
        before = snapshot(tmp)
        r = run(argv, tmp)
        lines = r.stderr.splitlines()
        check(name, r.returncode == code, "exit {} (want {}): {!r}".format(r.returncode, code, r.stderr))
        check(name, len(lines) == 1, "want one stderr line, got {!r}".format(r.stderr))
        check(name, re.search(pattern, r.stderr.rstrip("\n")) is not None,
              "{!r} does not match {!r}".format(r.stderr, pattern))
        check(name, "\x1b" not in r.stderr and "\x07" not in r.stderr, "raw control character")
        check(name, len(r.stderr) < 400, "message of {} characters".format(len(r.stderr)))
        after = snapshot(tmp)
        check(name, after == before, "files changed: {}".format(
            sorted(set(after.items()) ^ set(before.items()))))


def moduli_k(tmp, packing):
    r = run(["moduli", packing, "--kt-over-kn", "0.5", "--json", packing + ".json"], tmp)
    check("moduli " + packing, r.returncode == 0, r.stderr)
    if r.returncode != 0:
        return {"info": {"contacts": None}, "K": float("nan"), "G": float("nan")}
    with open(os.path.join(tmp, packing + ".json")) as f:
        return json.load(f)["moduli"]


def native_copy(tmp, src, dst, cells):
    """A LAMMPS file of granmod as a native file with every centre moved by cells (a + b), written exactly
    (21 significant digits: the low parts)."""
    from decimal import Decimal, getcontext
    getcontext().prec = 40
    lines = open(os.path.join(tmp, src)).read().splitlines()
    lo, hi = (float(v) for v in next(l for l in lines if l.endswith("xlo xhi")).split()[:2])
    lx = Decimal(hi - lo)  # the reader's cell: a double, exactly
    rows = []
    start = next(i for i, l in enumerate(lines) if l.startswith("Atoms")) + 2
    for l in lines[start:]:
        f = l.split()
        if len(f) != 10:
            break
        radius = float(f[2]) / 2
        x = Decimal(f[4]) + (int(f[7]) + cells) * lx
        y = Decimal(f[5]) + (int(f[8]) + cells) * lx
        rows.append("{} {!r} {} {} 0 1".format(f[0], radius, format(x, ".21g"), format(y, ".21g")))
    write(tmp, dst, "granmod-packing 1\ncell {!r} 0 0 {!r}\nparticles {}\n"
          "columns id radius x y rotation density\n{}\nend\n".format(
              float(lx), float(lx), len(rows), "\n".join(rows)))


def test_good(tmp):
    # a run of 0 steps from a checkpoint (a segfault after writing -o)
    r = run(["run", "--resume", "ck.bin", "--steps", "0", "-o", "zero.data"], tmp)
    check("resume steps 0", r.returncode == 0 and "now at step 10" in r.stdout, r.stdout + r.stderr)
    check("resume steps 0 output", os.path.exists(os.path.join(tmp, "zero.data")))
    # shells that hold the whole network: solved once (did not finish on 500 disks)
    r = run(["theory", "p400.data", "--methods", "shell:20,pair_shell:20,exact"], tmp)
    check("shell:20", r.returncode == 0, r.stderr)
    check("shell:20 note", "note: shell_20: " in r.stdout and "more shells change nothing" in r.stdout,
          r.stdout)
    rows = {l.split()[0]: l.split() for l in r.stdout.splitlines() if l.strip().startswith(("shell", "pair"))}
    for key in ("shell_20", "pair_shell_20"):
        ok = key in rows and abs(float(rows[key][-3]) - 1) < 2e-4 and abs(float(rows[key][-1]) - 1) < 2e-4
        check(key + " is the exact response", ok, r.stdout)
    # centres 2^32 cell lengths out: the same contacts and moduli (wrong image shifts before)
    native_copy(tmp, "p400.data", "near.gmp", 0)
    native_copy(tmp, "p400.data", "far.gmp", 4294967295)
    near, far = moduli_k(tmp, "near.gmp"), moduli_k(tmp, "far.gmp")
    check("far centres contacts", near["info"]["contacts"] == far["info"]["contacts"],
          (near["info"]["contacts"], far["info"]["contacts"]))
    check("far centres K", abs(near["K"] - far["K"]) < 1e-6 * near["K"], (near["K"], far["K"]))
    check("far centres G", abs(near["G"] - far["G"]) < 1e-6 * near["G"], (near["G"], far["G"]))


def main():
    with tempfile.TemporaryDirectory() as tmp:
        make_inputs(tmp)
        test_cases(tmp)
        test_good(tmp)
    if failures:
        print("\n".join(failures))
        print("{} failure(s)".format(len(failures)))
        sys.exit(1)
    print("test_bad_input_cli: ok ({} cases)".format(len(CASES)))


if __name__ == "__main__":
    main()

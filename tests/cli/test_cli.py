#!/usr/bin/python3
"""End-to-end tests of the granmod CLI (generate, info, --version, --help, bad input, threads).

Every bad input must give exit code 2, exactly one line on stderr of the form
`granmod: error: <file>:<line>: <problem>` (file and line where they exist), nothing on stdout
that claims success, and no output file left behind.
Usage: test_cli.py GRANMOD_BINARY FIXTURE_DIR
"""
import csv
import json
import os
import signal
import subprocess
import sys
import tempfile
import time

GRANMOD = os.path.abspath(sys.argv[1])
FIXTURES = os.path.abspath(sys.argv[2])
failures = []


def run(args, cwd):
    return subprocess.run([GRANMOD] + args, cwd=cwd, capture_output=True, text=True, timeout=60)


def check(name, cond, detail=""):
    if not cond:
        failures.append("{}: {}".format(name, detail))


def expect_error(name, args, cwd, must_contain, outputs=(), code=2):
    r = run(args, cwd)
    lines = r.stderr.splitlines()
    check(name, r.returncode == code, "exit code {} (want {}), stderr {!r}".format(r.returncode, code, r.stderr))
    check(name, len(lines) == 1, "want one stderr line, got {!r}".format(r.stderr))
    check(name, r.stderr.startswith("granmod: error: "), repr(r.stderr))
    for s in must_contain:
        check(name, s in r.stderr, "{!r} not in {!r}".format(s, r.stderr))
    for o in outputs:
        check(name, not os.path.exists(os.path.join(cwd, o)), "output {} left behind".format(o))
    leftovers = [f for f in os.listdir(cwd) if ".tmp-" in f]
    check(name, not leftovers, "temporaries left: {}".format(leftovers))


def lines_of(path):
    with open(path) as f:
        return f.read().split("\n")


def packing_lines(cwd, name):
    """The lines of a native packing file without its comments (provenance, command line)."""
    return [l for l in lines_of(os.path.join(cwd, name)) if not l.startswith("#")]


def write(cwd, name, lines):
    with open(os.path.join(cwd, name), "w") as f:
        f.write("\n".join(lines))
    return name


def line_number(lines, prefix):
    """1-based number of the first line starting with prefix."""
    return next(i + 1 for i, l in enumerate(lines) if l.startswith(prefix))


def test_good_paths(tmp):
    r = run(["--version"], tmp)
    check("version", r.returncode == 0 and r.stdout.startswith("granmod ") and "git" in r.stdout, r.stdout)
    for sub in ("generate", "info"):
        r = run([sub, "--help"], tmp)
        check(sub + " --help", r.returncode == 0 and "Usage" in r.stdout, r.stdout + r.stderr)
    r = run(["--help"], tmp)
    check("--help", r.returncode == 0 and "generate" in r.stdout and "info" in r.stdout, r.stdout)

    r = run(["generate", "--particles", "300", "--seed", "4", "--radius-cv", "0.2", "-o", "gas.data"], tmp)
    check("generate lammps", r.returncode == 0 and os.path.exists(os.path.join(tmp, "gas.data")), r.stderr)
    r = run(["generate", "-n", "300", "--seed", "4", "--radius-cv", "0.2", "-o", "gas.gmp"], tmp)
    check("generate native", r.returncode == 0, r.stderr)
    r = run(["generate", "-n", "300", "--seed", "4", "--radius-cv", "0.2", "--format", "native", "-o", "gas2.out"], tmp)
    check("generate --format", r.returncode == 0, r.stderr)
    with open(os.path.join(tmp, "gas.gmp")) as a, open(os.path.join(tmp, "gas2.out")) as b:
        # Same seed, same packing (the comment lines hold the command line, which differs).
        strip = lambda text: [l for l in text.split("\n") if not l.startswith("#")]
        check("same seed same packing", strip(a.read()) == strip(b.read()))
    r = run(["generate", "-n", "50", "--truncate", "0.8,1.2", "--aspect-ratio", "2", "--area-fraction", "0.3",
             "--mean-diameter", "2", "-o", "t.data"], tmp)
    check("generate options", r.returncode == 0, r.stderr)

    infos = []
    for f in ("gas.data", "gas.gmp"):
        r = run(["info", f, "--json", f + ".json"], tmp)
        check("info " + f, r.returncode == 0 and "particles 300" in r.stdout, r.stdout + r.stderr)
        with open(os.path.join(tmp, f + ".json")) as j:
            infos.append(json.load(j))
    a, b = infos[0]["info"], infos[1]["info"]
    for key in ("particles", "contacts", "rattlers", "load_bearing_contacts"):
        check("lammps and native agree on " + key, a[key] == b[key], (a[key], b[key]))
    for key in ("area", "area_fraction", "mean_diameter"):
        check("lammps and native agree on " + key, abs(a[key] - b[key]) <= 1e-12 * abs(b[key]), (a[key], b[key]))
    check("gas area fraction", abs(b["area_fraction"] - 0.5) < 1e-12, b["area_fraction"])
    check("gas has no contacts", b["contacts"] == 0)
    check("means over no contacts are null", all(b[k] is None for k in (
        "branch_mean_over_diameter", "branch_sq_mean_over_diameter_sq", "fabric",
        "fabric_anisotropy", "orientation_density")), b)
    doc = infos[1]
    for key in ("granmod_version", "git_revision", "force_loops", "command", "parameters", "sign",
                "info"):
        check("info json key " + key, key in doc)
    check("force loops named", doc["force_loops"] in ("avx512", "avx2", "portable"),
          doc["force_loops"])
    check("command line", doc["command"] == "granmod info gas.gmp --json gas.gmp.json", doc["command"])
    # A recorded command replays: flags are written bare (`-q` as `--quiet`, not `--quiet true`,
    # which the parser refuses) and recorded as booleans in the parameters.
    r = run(["prepare", "gas.data", "-g", "5", "-q", "--json", "p5.json", "-o", "p5.data"], tmp)
    check("prepare", r.returncode == 0, r.stderr)
    rec = json.load(open(os.path.join(tmp, "p5.json")))
    check("recorded flag", " --quiet " in rec["command"] + " " and "--quiet true" not in rec["command"],
          rec["command"])
    check("flag parameters", rec["parameters"].get("quiet") is True and
          rec["parameters"].get("newton-polish") is False, rec["parameters"])
    os.remove(os.path.join(tmp, "p5.json"))
    r = run(rec["command"].split()[1:], tmp)
    check("replay of the recorded command", r.returncode == 0, r.stderr)
    again = json.load(open(os.path.join(tmp, "p5.json")))
    check("replay gives the same packing", again["prepare"]["pressure"] == rec["prepare"]["pressure"],
          (again["prepare"]["pressure"], rec["prepare"]["pressure"]))
    # The packing file records the version and the command; the checkpoint of a preparation
    # resumes as a run with the prepared law.
    title = lines_of(os.path.join(tmp, "p5.data"))[0]
    check("prepare title", title.startswith("granmod ") and " prepare: Gamma_lb " in title and
          "| granmod prepare gas.data" in title, title)
    # moduli and theory write the same per-contact table (moduli's for the strain eps0, theory's
    # per unit strain); under uniform strain E = I the relative displacement is the branch vector.
    r = run(["moduli", "p5.data", "--kt-over-kn", "0.5", "--eps0", "1e-4", "--contacts-csv", "m5.csv"], tmp)
    check("moduli --contacts-csv", r.returncode == 0, r.stderr)
    r = run(["theory", "p5.data", "--kt-over-kn", "0.5", "--methods", "uniform,pf,exact", "--contacts-csv", "t5"], tmp)
    check("theory --contacts-csv", r.returncode == 0, r.stderr)
    tables = {}
    for name in ("m5.csv", "t5_uniform.csv", "t5_pf.csv", "t5_exact.csv"):
        with open(os.path.join(tmp, name)) as f:
            lines = f.read().splitlines()
        note = [l for l in lines if l.startswith("#")]
        check(f"{name}: provenance comment lines (version, command, parameters)",
              len(note) == 3 and note[0].startswith("# granmod ") and
              note[1].startswith("# granmod " + ("moduli" if name[0] == "m" else "theory")) and
              note[2].startswith("# parameters {"), note)
        tables[name] = list(csv.DictReader(l for l in lines if not l.startswith("#")))
    check("same columns in the moduli and theory tables",
          list(tables["m5.csv"][0]) == list(tables["t5_uniform.csv"][0]) == list(tables["t5_pf.csv"][0]),
          (list(tables["m5.csv"][0]), list(tables["t5_pf.csv"][0])))
    check("same contacts", [(a["p_id"], a["q_id"]) for a in tables["m5.csv"]] ==
          [(b["p_id"], b["q_id"]) for b in tables["t5_uniform.csv"]])
    check("theory's exact table: moduli's per unit strain (moduli writes it at eps0 = 1e-4)",
          list(tables["t5_exact.csv"][0]) == list(tables["m5.csv"][0]) and
          [(a["p_id"], a["q_id"]) for a in tables["t5_exact.csv"]] ==
          [(b["p_id"], b["q_id"]) for b in tables["m5.csv"]] and
          all(abs(1e-4 * float(a[k]) - float(b[k])) <= 1e-9 * max(abs(float(b[k])), 1e-12)
              for a, b in zip(tables["t5_exact.csv"], tables["m5.csv"])
              for k in ("dn_iso", "dt_shear", "fluct_n_shear", "fn_iso")),
          (tables["t5_exact.csv"][0], tables["m5.csv"][0]))
    check("uniform strain: dn = |l|, no fluctuations",
          all(abs(float(row["dn_iso"]) - float(row["length"])) <= 1e-12 * float(row["length"]) and
              float(row["fluct_n_iso"]) == 0.0 and float(row["fluct_t_omega_shear"]) == 0.0
              for row in tables["t5_uniform.csv"]))
    r = run(["prepare", "gas.data", "-g", "5", "-q", "--checkpoint", "p5.ck", "-o", "p5c.data"], tmp)
    check("prepare --checkpoint", r.returncode == 0, r.stderr)
    r = run(["run", "--resume", "p5.ck", "--steps", "10", "-q", "-o", "p5r.data", "--json", "p5r.json"],
            tmp)
    check("run --resume of a prepared checkpoint", r.returncode == 0 and "ran 10 steps" in r.stdout,
          r.stdout + r.stderr)
    # run --json: the summary and the settings the run ran with (from the checkpoint's note here,
    # which the command line does not show)
    summary = json.load(open(os.path.join(tmp, "p5r.json")))
    check("run --json", summary["run"]["steps"] == 10 and summary["run"]["resumed_from"] == "p5.ck" and
          summary["run"]["settings"]["kt"] == 0.0 and summary["run"]["settings"]["dt"] > 0 and
          "granmod_version" in summary and summary["command"].startswith("granmod run --resume"),
          summary)
    # A multi-value option is recorded once with its values, and the recorded command replays.
    r = run(["run", "p5.data", "--steps", "20", "--strain-rate", "0", "1e-5", "0", "0", "-q",
             "-o", "p5s.data"], tmp)
    title = lines_of(os.path.join(tmp, "p5s.data"))[0]
    check("recorded --strain-rate", r.returncode == 0 and
          " --strain-rate 0 1e-5 0 0 " in title + " " and title.count("--strain-rate") == 1, title)
    first = packing_lines(tmp, "p5s.data")
    r = run(title.split(" | ", 1)[1].split(";")[0].split()[1:], tmp)
    check("replay of the recorded run", r.returncode == 0 and packing_lines(tmp, "p5s.data") == first,
          r.stderr)
    # The preparation reports the contacts, rattlers and Gamma_lb of the file it writes, as
    # `info` reads them back (near Gamma_lb = 4 the refinement's compensated centres decide
    # contacts of overlap ~1e-16).
    r = run(["prepare", "gas.data", "-g", "4", "-q", "--json", "p4.json", "-o", "p4.gmp"], tmp)
    check("prepare 4", r.returncode == 0, r.stderr)
    r = run(["info", "p4.gmp", "--json", "i4.json"], tmp)
    check("info of the prepared file", r.returncode == 0, r.stderr)
    prep = json.load(open(os.path.join(tmp, "p4.json")))["prepare"]
    back = json.load(open(os.path.join(tmp, "i4.json")))["info"]
    for key in ("contacts", "rattlers", "coordination_load_bearing"):
        check("prepare and info agree on " + key, prep[key] == back[key], (prep[key], back[key]))
    # --prestress takes the prepared state for a frictionless equilibrium of its overlap springs
    # and warns when it is not one (a packing prepared with friction keeps no tangential forces).
    r = run(["moduli", "p4.gmp", "--kt-over-kn", "0.5", "--prestress", "--json", "m4p.json"], tmp)
    check("prestress of a frictionless packing: no warning", r.returncode == 0 and r.stderr == "",
          r.stderr)
    imbalance = json.load(open(os.path.join(tmp, "m4p.json")))["moduli"]["prestress_imbalance"]
    check("prestress_imbalance of a frictionless packing", imbalance < 1e-6, imbalance)
    r = run(["prepare", "gas.data", "-g", "3.6", "-q", "-o", "p36.gmp"], tmp)
    check("prepare 3.6 (with friction)", r.returncode == 0, r.stderr)
    r = run(["moduli", "p36.gmp", "--kt-over-kn", "0.5", "--prestress"], tmp)
    check("prestress of a frictional packing: a one-line warning", r.returncode == 0 and
          r.stderr.startswith("granmod: warning: p36.gmp: --prestress:") and
          "not in equilibrium" in r.stderr and len(r.stderr.splitlines()) == 1, r.stderr)
    # A preparation cut short (here by its step budget) leaves its progress file; the same
    # command with a budget that suffices goes on from it to the packing of an uninterrupted run.
    cut = ["prepare", "gas.data", "-g", "4", "-q", "--progress-file", "p4.progress"]
    r = run(cut + ["--max-steps", "6000", "-o", "p4cut.gmp"], tmp)
    check("prepare cut short", r.returncode == 1 and
          "the same command goes on from the progress file p4.progress" in r.stderr and
          len(r.stderr.splitlines()) == 1, r.stderr)
    check("progress file kept", os.path.exists(os.path.join(tmp, "p4.progress")))
    r = run(cut + ["--json", "p4r.json", "-o", "p4r.gmp"], tmp)
    check("prepare resumed", r.returncode == 0 and "resumed from p4.progress after" in r.stdout,
          r.stdout + r.stderr)
    check("progress file removed", not os.path.exists(os.path.join(tmp, "p4.progress")))
    check("resumed preparation is bitwise the uninterrupted one", packing_lines(tmp, "p4r.gmp") == packing_lines(tmp, "p4.gmp"))
    resumed = json.load(open(os.path.join(tmp, "p4r.json")))["prepare"]
    check("resumed in the report", resumed["resumed"] and resumed["resumed_trials"] >= 1 and
          resumed["fire_steps"] == prep["fire_steps"], (resumed["resumed_trials"], resumed["fire_steps"]))
    r = run(cut + ["--max-steps", "6000", "-o", "p4cut.gmp"], tmp)
    expect_error("progress file of another preparation",
                 ["prepare", "gas.data", "-g", "4.2", "-q", "--progress-file", "p4.progress", "-o", "x.gmp"],
                 tmp, ["p4.progress", "written by another preparation", "target 4 there, 4.2 here"],
                 ["x.gmp"])
    check("parameters", doc["parameters"].get("kn") == 1 and doc["parameters"].get("bins") == 18, doc["parameters"])

    # The LAMMPS-written fixture: 6 disks, none touching.
    r = run(["info", os.path.join(FIXTURES, "lammps", "triclinic.data")], tmp)
    check("info fixture", r.returncode == 0 and "particles 6" in r.stdout and "with velocities" in r.stdout, r.stdout)


def test_bad_input(tmp):
    good = lines_of(os.path.join(FIXTURES, "lammps", "ortho.data"))
    outputs = ("out.json", "out_particles.vtp", "out_contacts.vtp", "out_cell.vtp")
    info = lambda f: ["info", f, "--json", "out.json", "--vtk", "out"]
    atoms = line_number(good, "Atoms")
    first = atoms + 2  # first atom row (atom id 1)
    assert good[first - 1].startswith("1 1 1 3 ")

    expect_error("missing file", info("nofile.data"), tmp, ["nofile.data: cannot open"], outputs)
    write(tmp, "empty.data", [""])
    expect_error("empty file", info("empty.data"), tmp, ["empty.data: file is empty"], outputs)
    expect_error("directory as input", info("."), tmp, ["cannot open"], outputs)

    t = good[:first + 1]  # header plus two of five atoms
    write(tmp, "truncated.data", t)
    expect_error("truncated", info("truncated.data"), tmp,
                 ["truncated.data:{}:".format(len(t)), "after 2 of 5 declared atoms"], outputs)

    m = list(good)
    m[first] = m[first].replace("3.5", "3.5x", 1)
    write(tmp, "malformed.data", m)
    expect_error("malformed number", info("malformed.data"), tmp,
                 ["malformed.data:{}:".format(first + 1), "'3.5x' is not a number"], outputs)

    m = list(good)
    m[first] = "2 1 1.4 2.14"
    write(tmp, "columns.data", m)
    expect_error("too few columns", info("columns.data"), tmp,
                 ["columns.data:{}:".format(first + 1), "expected 7 or 10 columns"], outputs)

    m = list(good)
    m[atoms - 1] = "Atoms # full"
    write(tmp, "style.data", m)
    expect_error("wrong atom_style", info("style.data"), tmp,
                 ["style.data:{}:".format(atoms), "atom_style 'full'", "need sphere"], outputs)

    for bad in ("nan", "-1", "0", "inf"):
        m = list(good)
        f = m[first].split()
        f[2] = bad  # diameter of atom 2
        m[first] = " ".join(f)
        write(tmp, "radius.data", m)
        expect_error("diameter " + bad, info("radius.data"), tmp,
                     ["radius.data:{}:".format(first + 1),
                      "Atoms: diameter '{}' is not a positive finite number (atom id 2)".format(bad)], outputs)

    m = list(good)
    m[first + 1] = "2" + m[first + 1][1:]  # atom 3 becomes a second atom 2
    write(tmp, "dup.data", m)
    expect_error("duplicate id", info("dup.data"), tmp,
                 ["dup.data:{}:".format(first + 2), "duplicate atom id 2", "first on line {}".format(first + 1)],
                 outputs)

    m = list(good)
    xline = line_number(m, "0 10 xlo xhi")
    m[xline - 1] = "0 1.3 xlo xhi"
    write(tmp, "small.data", m)
    expect_error("box smaller than the largest diameter", info("small.data"), tmp,
                 ["small.data:{}:".format(xline), "not larger than the largest diameter 1.4", "atom id 2"],
                 outputs)

    m = list(good)
    zline = line_number(m, "-0.5 0.5 zlo zhi")
    m[zline - 1] = "0.1 0.5 zlo zhi"
    write(tmp, "z.data", m)
    expect_error("z range", info("z.data"), tmp, ["z.data:{}:".format(zline), "must contain z = 0"], outputs)

    m = list(good)
    m[first] = m[first].replace(" 2 0 0 0 0", " 2 0.5 0 0 0", 1)
    write(tmp, "z2.data", m)
    expect_error("z not 0", info("z2.data"), tmp, ["z2.data:{}:".format(first + 1), "needs z = 0"], outputs)

    # Native format.
    r = run(["generate", "-n", "20", "--seed", "2", "-o", "small.gmp"], tmp)
    check("generate small.gmp", r.returncode == 0, r.stderr)
    nat = lines_of(os.path.join(tmp, "small.gmp"))
    row = line_number(nat, "columns") + 1
    m = list(nat)
    f = m[row + 2].split()
    f[1] = "nan"
    m[row + 2] = " ".join(f)
    write(tmp, "nan.gmp", m)
    expect_error("native nan radius", info("nan.gmp"), tmp,
                 ["nan.gmp:{}:".format(row + 3), "radius 'nan' is not a positive finite number"], outputs)
    write(tmp, "cut.gmp", nat[:row + 5])
    expect_error("native truncated", info("cut.gmp"), tmp, ["cut.gmp:", "truncated"], outputs)
    m = list(nat)
    m[row + 4] = m[row].split()[0] + " " + " ".join(m[row + 4].split()[1:])
    write(tmp, "dup.gmp", m)
    expect_error("native duplicate id", info("dup.gmp"), tmp,
                 ["dup.gmp:{}:".format(row + 5), "duplicate particle id", "first on line {}".format(row + 1)], outputs)
    m = list(nat)
    m[0] = "granmod-packing 9"
    write(tmp, "v9.gmp", m)
    expect_error("native version", info("v9.gmp"), tmp, ["v9.gmp:1:", "unsupported format version '9'"], outputs)

    # moduli options that would be ignored are refused
    expect_error("moduli --relaxation with the static method",
                 ["moduli", "p5.data", "--kt-over-kn", "0.5", "--relaxation", "damped"], tmp,
                 ["--relaxation applies to --method dem"])
    expect_error("moduli --damping without damped relaxation",
                 ["moduli", "p5.data", "--kt-over-kn", "0.5", "--method", "dem", "--damping", "0.1"],
                 tmp, ["--damping applies to --relaxation damped"])
    # A computation that cannot be done names the input file too.
    expect_error("moduli of a gas", ["moduli", "gas.gmp", "--kt-over-kn", "0.5", "--json", "x.json"],
                 tmp, ["gas.gmp: no load-bearing particles"], ["x.json"], code=1)
    # Usage errors.
    expect_error("unknown option", ["info", "gas.gmp", "--bogus"], tmp, ["--bogus"])
    expect_error("unknown option generate", ["generate", "-n", "10", "--frobnicate", "3", "-o", "x.data"], tmp,
                 ["--frobnicate"], ["x.data"])
    # Out-of-range values of options whose absence means "the default": refused, not silently
    # replaced by the default.
    for sub, opt, value, want in (
            ("prepare", "--friction", "-0.3", "must be >= 0"),
            ("prepare", "--max-steps", "0", "must be >= 1"),
            ("prepare", "--force-tolerance", "-1", "must be > 0"),
            ("prepare", "--start-area-fraction", "1.5", "must be in (0, 1]"),
            ("prepare", "--threads", "0", "must be >= 1"),
            ("run", "--dt", "-0.1", "must be > 0"),
            ("run", "--restitution", "0", "must be in (0, 1]"),
            ("run", "--restitution", "2", "must be in (0, 1]"),
            ("run", "--pressure", "-1", "must be >= 0"),
            ("run", "--every", "-3", "must be >= 1"),
            ("run", "--damping", "1", "must be in [0, 1)")):
        args = [sub, "p5.data", opt, value, "-o", "x.data"]
        args += ["-g", "5"] if sub == "prepare" else ["--steps", "10"]
        expect_error("{} {} {}".format(sub, opt, value), args, tmp, [opt, want, value], ["x.data"])
    expect_error("run --every without --trajectory",
                 ["run", "p5.data", "--steps", "10", "--every", "5", "-o", "x.data"], tmp,
                 ["--every", "--trajectory"], ["x.data"])
    expect_error("run --restitution with --damping",
                 ["run", "p5.data", "--steps", "10", "--damping", "0.1", "--restitution", "0.5",
                  "-o", "x.data"], tmp, ["--restitution", "--damping"], ["x.data"])
    expect_error("generate --seed -1", ["generate", "-n", "10", "--seed", "-1", "-o", "x.data"], tmp,
                 ["--seed", "must be an integer from 0 to 18446744073709551615 (got -1)"], ["x.data"])
    expect_error("generate --seed 2^64", ["generate", "-n", "10", "--seed", "18446744073709551616", "-o",
                 "x.data"], tmp, ["--seed", "must be an integer"], ["x.data"])
    expect_error("theory duplicate method", ["theory", "p5.data", "--methods", "uniform,shell:1-2,shell:2",
                 "--json", "t.json"], tmp, ["--methods: 'shell:2' given twice"], ["t.json"])
    expect_error("study --particles 0", ["study", "--particles", "0", "-o", "st"], tmp,
                 ["--particles", "must be >= 1"], ["st"])
    write(tmp, "bad.toml", ["dt = -0.1"])
    expect_error("run --config dt", ["run", "p5.data", "--steps", "10", "--config", "bad.toml", "-o", "x.data"],
                 tmp, ["bad.toml: dt = -0.1 must be > 0"], ["x.data"])
    # A run that blows up (time step far too large) fails and writes no final state.
    expect_error("unstable run", ["run", "p5.data", "--steps", "200", "--dt", "100", "-o", "x.data"], tmp,
                 ["the run became unstable", "time step 100"], ["x.data"], code=1)
    expect_error("no subcommand", [], tmp, ["subcommand"])
    expect_error("unknown subcommand", ["frobnicate"], tmp, ["frobnicate"])
    expect_error("bad option value", ["generate", "-n", "ten", "-o", "x.data"], tmp, ["ten"], ["x.data"])
    expect_error("-o into a missing directory", ["generate", "-n", "10", "-o", "nodir/x.data"], tmp,
                 ["nodir/x.data", "does not exist"])
    check("no nodir created", not os.path.exists(os.path.join(tmp, "nodir")))
    expect_error("--json into a missing directory", ["info", "gas.gmp", "--json", "nodir/i.json"], tmp,
                 ["does not exist"])
    expect_error("unknown extension", ["generate", "-n", "10", "-o", "x.xyz"], tmp, ["--format"], ["x.xyz"])
    expect_error("impossible gas", ["generate", "-n", "10", "--area-fraction", "0.95", "-o", "x.data"], tmp,
                 ["area fraction"], ["x.data"])
    expect_error("bad truncation", ["generate", "-n", "10", "--truncate", "1.5", "-o", "x.data"], tmp,
                 ["--truncate"], ["x.data"])


def interrupt(args, cwd, sig, wait_for, writes=1):
    """Starts granmod and sends sig once the file `wait_for` has been written `writes` times (a
    new modification time or size each); returns (exit code, stderr), or None when the command
    ended before the signal."""
    p = subprocess.Popen([GRANMOD] + args, cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                         text=True)
    path = os.path.join(cwd, wait_for)
    seen, last = 0, None
    deadline = time.time() + 60
    while seen < writes and p.poll() is None and time.time() < deadline:
        try:
            st = os.stat(path)
            now = (st.st_mtime_ns, st.st_size)
            if now != last:
                seen, last = seen + 1, now
        except FileNotFoundError:
            pass
        time.sleep(0.002)
    if p.poll() is not None:
        p.communicate()
        return None
    p.send_signal(sig)
    _, err = p.communicate(timeout=60)
    return p.returncode, err


def test_signals(tmp):
    """SIGINT and SIGTERM end long runs with a one-line error and leave what resumes them."""
    r = run(["generate", "-n", "3000", "--seed", "2", "-o", "big.data"], tmp)
    check("generate big", r.returncode == 0, r.stderr)
    prep = ["prepare", "big.data", "-g", "4.6", "-q", "--progress-file", "big.progress"]
    r = run(["prepare", "big.data", "-g", "4.6", "-q", "-o", "big_ref.gmp"], tmp)
    check("uninterrupted preparation", r.returncode == 0, r.stderr)
    # SIGINT once the progress file holds a trial (its second write), i.e. inside a later trial
    got = interrupt(prep + ["-o", "big_cut.gmp"], tmp, signal.SIGINT, "big.progress", writes=2)
    if got is None:
        print("test_cli: the preparation ended before SIGINT; signal test skipped")
        return
    code, err = got
    check("SIGINT ends the preparation", code == 1 and "interrupted" in err and
          "big.progress" in err and len(err.splitlines()) == 1, (code, err))
    r = run(prep + ["-o", "big_res.gmp"], tmp)
    check("resumed after SIGINT", r.returncode == 0 and "resumed from big.progress after" in r.stdout
          and "after 0 trials" not in r.stdout, r.stdout + r.stderr)
    check("resumed after SIGINT: the uninterrupted packing", packing_lines(tmp, "big_res.gmp") ==
          packing_lines(tmp, "big_ref.gmp"))
    # a run: SIGTERM leaves a checkpoint from which --resume goes on
    got = interrupt(["run", "big_ref.gmp", "--steps", "100000000", "-q", "--checkpoint", "run.ck",
                     "--checkpoint-every", "200", "-o", "run.data"], tmp, signal.SIGTERM, "run.ck")
    check("SIGTERM ends the run", got is not None and got[0] != 0 and
          len(got[1].splitlines()) == 1, got)
    r = run(["run", "--resume", "run.ck", "--steps", "10", "-q", "-o", "run2.data"], tmp)
    check("resume after SIGTERM", r.returncode == 0 and "ran 10 steps" in r.stdout, r.stdout + r.stderr)


def test_threads_beside_busy_cpus(tmp):
    """Beside a busy loop on every CPU the default thread count drops (issue 27); an explicit
    --threads is kept."""
    cpus = os.cpu_count() or 1
    if cpus < 2:
        return
    r = run(["generate", "-n", "1500", "--seed", "5", "-o", "busy_gas.data"], tmp)
    check("busy: generate", r.returncode == 0, r.stderr)
    env = {k: v for k, v in os.environ.items() if k != "OMP_NUM_THREADS"}
    loops = [subprocess.Popen(["timeout", "60", "sh", "-c", "while :; do :; done"]) for _ in range(cpus)]
    try:
        time.sleep(0.3)
        for name, extra, fewest in (("explicit", ["--threads", str(cpus)], cpus), ("default", [], None)):
            out = "busy_{}.json".format(name)
            r = subprocess.run([GRANMOD, "run", "busy_gas.data", "--steps", "4000", "--quiet",
                                "-o", "busy_out.data", "--json", out] + extra,
                               cwd=tmp, capture_output=True, text=True, timeout=120, env=env)
            check("busy: run " + name, r.returncode == 0, r.stderr)
            if r.returncode != 0:
                continue
            doc = json.load(open(os.path.join(tmp, out)))["run"]
            check("busy: threads " + name, doc["threads"] == cpus, str(doc))
            if fewest is None:
                check("busy: default gives up threads", doc["fewest_threads"] < cpus, str(doc))
                check("busy: summary", "while other processes kept the CPUs busy" in r.stdout, r.stdout)
            else:
                check("busy: explicit keeps its threads", doc["fewest_threads"] == fewest, str(doc))
    finally:
        for p in loops:
            p.terminate()  # timeout passes SIGTERM on to the loop (SIGKILL would orphan it)
            p.wait()


def main():
    with tempfile.TemporaryDirectory() as tmp:
        test_good_paths(tmp)
        test_bad_input(tmp)
        test_signals(tmp)
        test_threads_beside_busy_cpus(tmp)
    if failures:
        print("\n".join(failures))
        print("{} failure(s)".format(len(failures)))
        sys.exit(1)
    print("test_cli: ok")


if __name__ == "__main__":
    main()

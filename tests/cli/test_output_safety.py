#!/usr/bin/python3
"""What a granmod command guarantees about the files it reads and writes (docs/cli.md, "What a
command guarantees"), one check per sentence.

The table CASES holds, per case, the argv, the exit code, a regex for the one stderr line (it
names the option or file) and the files the command may change or create; every other file that
existed before is byte-identical afterwards and no other file (temporaries included) appears.
The test_* functions after it check the sentences that need more than one command.
Usage: test_output_safety.py GRANMOD_BINARY
"""
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time

GRANMOD = os.path.abspath(sys.argv[1])
failures = []


def run(args, cwd, timeout=120):
    return subprocess.run([GRANMOD] + args, cwd=cwd, capture_output=True, text=True, timeout=timeout)


def check(name, cond, detail=""):
    if not cond:
        failures.append("{}: {}".format(name, detail))


def snapshot(cwd):
    """Every file under cwd, hidden ones included: its bytes (a symbolic link: its target)."""
    files = {}
    for root, dirs, names in os.walk(cwd):
        for n in names + [d for d in dirs if os.path.islink(os.path.join(root, d))]:
            p = os.path.join(root, n)
            rel = os.path.relpath(p, cwd)
            if os.path.islink(p):
                files[rel] = ("link", os.readlink(p))
            else:
                with open(p, "rb") as f:
                    files[rel] = f.read()
    return files


def unwritable_directory(tmp):
    """A directory this process cannot create files in: a read-only one, or for root (whom
    permissions do not stop) /sys; None when there is none."""
    if os.geteuid() != 0:
        d = os.path.join(tmp, "readonly")
        os.makedirs(d, exist_ok=True)
        os.chmod(d, 0o555)
        return d
    try:
        open("/sys/granmod-output-safety-probe", "w").close()
        os.remove("/sys/granmod-output-safety-probe")
        return None
    except OSError:
        return "/sys" if os.path.isdir("/sys") else None


def setup(tmp):
    for args in (["generate", "-n", "300", "--seed", "4", "-o", "gas.gmp"],
                 ["prepare", "gas.gmp", "-g", "5", "-q", "--checkpoint", "p.ck", "-o", "p.data"]):
        r = run(args, tmp)
        if r.returncode != 0:
            sys.exit("test_output_safety: setup failed: {} {}".format(args, r.stderr))
    os.link(os.path.join(tmp, "p.data"), os.path.join(tmp, "hl.data"))
    os.symlink("p.data", os.path.join(tmp, "sl.data"))
    os.mkdir(os.path.join(tmp, "sub"))
    with open(os.path.join(tmp, "run.toml"), "w") as f:
        f.write("kn = 1\n")


def cases(unwritable):
    prep = ["prepare", "gas.gmp", "-g", "5", "-q"]
    run10 = ["run", "p.data", "--steps", "10", "-q"]
    same = lambda a, b, shown: r"^granmod: error: {} and {} are the same file \({}\)$".format(
        re.escape(a), re.escape(b), re.escape(shown))
    missing = lambda role, path, d: r"^granmod: error: {}: cannot write '{}': directory '{}' does not exist$".format(
        re.escape(role), re.escape(path), re.escape(d))
    rows = [
        # Output paths may not coincide with each other...
        ("-o and --progress-file", prep + ["-o", "a.gmp", "--progress-file", "a.gmp"], 2,
         same("-o", "--progress-file", "a.gmp"), ()),
        ("--checkpoint and --progress-file", prep + ["-o", "b.gmp", "--checkpoint", "X", "--progress-file", "X"], 2,
         same("--checkpoint", "--progress-file", "X"), ()),
        ("run -o and --checkpoint", run10 + ["--checkpoint", "x.data", "-o", "x.data"], 2,
         same("-o", "--checkpoint", "x.data"), ()),
        ("info --vtk and --json", ["info", "p.data", "--vtk", "v", "--json", "v_cell.vtp"], 2,
         same("--json", "--vtk", "v_cell.vtp"), ()),
        ("theory --contacts-csv and --json", ["theory", "p.data", "--methods", "uniform,shell:2",
         "--contacts-csv", "t", "--json", "t_shell_2.csv"], 2, same("--json", "--contacts-csv", "t_shell_2.csv"), ()),
        # ... or with an input:
        ("prepare -o the input", prep[:1] + ["gas.gmp", "-g", "5", "-o", "gas.gmp"], 2,
         same("-o", "the input packing", "gas.gmp"), ()),
        ("info --json the input", ["info", "p.data", "--json", "p.data"], 2,
         same("--json", "the input packing", "p.data"), ()),
        ("moduli --json the input", ["moduli", "p.data", "--kt-over-kn", "0.5", "--json", "p.data"], 2,
         same("--json", "the input packing", "p.data"), ()),
        ("theory --json the input", ["theory", "p.data", "--json", "p.data"], 2,
         same("--json", "the input packing", "p.data"), ()),
        ("run --json the input", run10 + ["--json", "p.data", "-o", "out.data"], 2,
         same("--json", "the input packing", "p.data"), ()),
        ("run --trajectory the input", run10 + ["--trajectory", "p.data", "-o", "out.data"], 2,
         same("--trajectory", "the input packing", "p.data"), ()),
        ("run -o the --resume checkpoint", ["run", "--resume", "p.ck", "--steps", "10", "-o", "p.ck",
         "--format", "native"], 2, same("-o", "--resume", "p.ck"), ()),
        ("run -o the in-place checkpoint", ["run", "--resume", "p.ck", "--checkpoint", "p.ck", "--steps", "10",
         "-o", "p.ck", "--format", "native"], 2, same("-o", "--checkpoint", "p.ck"), ()),
        ("run -o the --config", run10 + ["--config", "run.toml", "--format", "native", "-o", "run.toml"], 2,
         same("-o", "--config", "run.toml"), ()),
        # compared resolved: hard links, symbolic links, other spellings of a path not there yet
        ("hard link", ["info", "p.data", "--json", "hl.data"], 2,
         same("--json", "the input packing", "hl.data and p.data"), ()),
        ("symbolic link", ["moduli", "p.data", "--kt-over-kn", "0.5", "--contacts-csv", "sl.data"], 2,
         same("--contacts-csv", "the input packing", "sl.data and p.data"), ()),
        ("another spelling", prep + ["-o", "new.gmp", "--json", "sub/../new.gmp"], 2,
         same("-o", "--json", "new.gmp and sub/../new.gmp"), ()),
        # Every output location is checked before the work starts.
        ("missing directory -o", ["generate", "-n", "10", "-o", "nodir/x.data"], 2,
         missing("-o", "nodir/x.data", "nodir"), ()),
        ("missing directory --json: -o not written", run10 + ["-o", "out.data", "--json", "nodir/r.json"], 2,
         missing("--json", "nodir/r.json", "nodir"), ()),
        ("missing directory --checkpoint", prep + ["-o", "c.gmp", "--checkpoint", "nodir/c.ck"], 2,
         missing("--checkpoint", "nodir/c.ck", "nodir"), ()),
        ("missing directory --trajectory", run10 + ["-o", "out.data", "--trajectory", "nodir/t.dump"], 2,
         missing("--trajectory", "nodir/t.dump", "nodir"), ()),
        ("missing directory --vtk", ["moduli", "p.data", "--kt-over-kn", "0.5", "--vtk", "nodir/m"], 2,
         missing("--vtk", "nodir/m_particles.vtp", "nodir"), ()),
        ("missing directory --contacts-csv", ["theory", "p.data", "--contacts-csv", "nodir/t"], 2,
         missing("--contacts-csv", "nodir/t_uniform.csv", "nodir"), ()),
        ("output is a directory", ["info", "p.data", "--json", "sub"], 2,
         r"^granmod: error: --json: cannot write 'sub': is a directory$", ()),
        ("output is a device", ["info", "p.data", "--json", "/dev/null"], 2,
         r"^granmod: error: --json: cannot write '/dev/null': not a regular file$", ()),
        ("study -o a file", ["study", "-o", "gas.gmp", "--no-report"], 2,
         r"^granmod: error: -o: cannot create directory 'gas\.gmp': 'gas\.gmp' is not a directory$", ()),
    ]
    if unwritable:
        u = unwritable
        rows += [
            ("unwritable --json: -o not written", run10 + ["-o", "out.data", "--json", u + "/r.json"], 2,
             r"^granmod: error: --json: cannot write '{}': directory '{}' is not writable \(.+\)$".format(
                 re.escape(u + "/r.json"), re.escape(u)), ()),
            ("unwritable -o", prep + ["-o", u + "/x.gmp", "--json", "x.json"], 2,
             r"^granmod: error: -o: cannot write '{}': directory '{}' is not writable".format(
                 re.escape(u + "/x.gmp"), re.escape(u)), ()),
            ("unwritable study -o", ["study", "-o", u + "/st", "--no-report"], 2,
             r"^granmod: error: -o: cannot write in '{}': directory '{}' is not writable".format(
                 re.escape(u + "/st"), re.escape(u)), ()),
        ]
    else:
        print("test_output_safety: no unwritable directory here; those cases skipped")
    rows += [
        # --resume CK --checkpoint CK is the normal resume: the checkpoint is input and output.
        ("resume in place", ["run", "--resume", "p.ck", "--checkpoint", "p.ck", "--steps", "10", "-q",
         "-o", "r.data"], 0, r"^$", ("p.ck", "r.data")),
    ]
    return rows


def test_table(tmp, unwritable):
    for name, argv, code, pattern, may_change in cases(unwritable):
        before = snapshot(tmp)
        r = run(argv, tmp)
        after = snapshot(tmp)
        check(name, r.returncode == code, "exit code {} (want {}), stderr {!r}".format(r.returncode, code, r.stderr))
        lines = r.stderr.splitlines()
        check(name, len(lines) <= 1 and re.search(pattern, r.stderr.rstrip("\n")),
              "stderr {!r} does not match {!r}".format(r.stderr, pattern))
        for f in sorted(set(before) | set(after)):
            if f in may_change:
                continue
            if f not in after:
                check(name, False, "{} removed".format(f))
            elif f not in before:
                check(name, False, "{} left behind".format(f))
            elif before[f] != after[f]:
                check(name, False, "{} changed".format(f))
        for f in may_change:
            check(name, f in after, "{} not written".format(f))


def vtk_lines(path):
    """The lines of a VTK file but its provenance lines (the command line and the parameters,
    in the XML comment), and those provenance lines."""
    with open(path) as f:
        lines = f.read().split("\n")
    note = [l for l in lines if l.startswith("granmod run ") or l.startswith("parameters {")]
    return [l for l in lines if l not in note], note


def compare_trajectories(name, a, b):
    """Directory a and b hold the same trajectory files: dumps byte-identical, VTK files but
    for their provenance lines."""
    fa, fb = sorted(os.listdir(a)), sorted(os.listdir(b))
    check(name + ": same files", fa == fb, (fa, fb))
    for f in set(fa) & set(fb):
        pa, pb = os.path.join(a, f), os.path.join(b, f)
        if f.endswith(".data"):  # the final state; its title line holds the command line
            with open(pa) as x, open(pb) as y:
                check(name + ": " + f, x.read().split("\n")[1:] == y.read().split("\n")[1:])
        elif f.endswith((".dump", ".series")):
            with open(pa, "rb") as x, open(pb, "rb") as y:
                check(name + ": " + f + " byte-identical", x.read() == y.read())
        elif f.endswith((".pvd", ".vtp")):
            (la, na), (lb, nb) = vtk_lines(pa), vtk_lines(pb)
            check(name + ": " + f + " identical but for the provenance", la == lb and len(na) == len(nb) == 2,
                  (len(la), len(lb), na, nb))


def test_resumed_trajectory(tmp):
    """A resumed run continues its trajectory: it ends as the uninterrupted run's."""
    for ext in (".dump", ".pvd", ".series"):
        full, half = os.path.join(tmp, "full" + ext), os.path.join(tmp, "half" + ext)
        os.mkdir(full)
        os.mkdir(half)
        base = ["--every", "20", "-q", "--trajectory", "t" + ext]
        r = run(["run", "../p.data", "--steps", "200", "-o", "end.data"] + base, full)
        check("uninterrupted run " + ext, r.returncode == 0, r.stderr)
        r = run(["run", "../p.data", "--steps", "100", "--checkpoint", "ck", "-o", "mid.data"] + base, half)
        check("first half " + ext, r.returncode == 0, r.stderr)
        if r.returncode != 0:
            continue
        shutil.copy(os.path.join(half, "ck"), os.path.join(tmp, "ck100" + ext))
        os.remove(os.path.join(half, "mid.data"))
        r = run(["run", "--resume", "ck", "--steps", "100", "--checkpoint", "ck", "-o", "end.data"] + base, half)
        check("second half " + ext, r.returncode == 0, r.stderr)
        os.remove(os.path.join(half, "ck"))
        compare_trajectories("resumed " + ext, full, half)
        # resumed again from the earlier checkpoint: the frames after it are written again, once
        r = run(["run", "--resume", "../ck100" + ext, "--steps", "100", "-o", "end.data"] + base, half)
        check("resumed from an earlier checkpoint " + ext, r.returncode == 0, r.stderr)
        compare_trajectories("resumed from an earlier checkpoint " + ext, full, half)


def interrupt(args, cwd, wait_for=None, seconds=1.0):
    """Starts granmod, sends SIGINT once `wait_for` exists (or after `seconds`); returns
    (exit code, stderr), or None when the command ended first."""
    p = subprocess.Popen([GRANMOD] + args, cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                         text=True)
    deadline = time.time() + (60 if wait_for else seconds)
    while p.poll() is None and time.time() < deadline:
        if wait_for and os.path.exists(os.path.join(cwd, wait_for)):
            break
        time.sleep(0.01)
    if p.poll() is not None:
        p.communicate()
        return None
    p.send_signal(signal.SIGINT)
    _, err = p.communicate(timeout=60)
    return p.returncode, err


def test_interrupted_run(tmp):
    """SIGINT on run writes the checkpoint (and the trajectory so far), leaves -o as it was,
    and the resumed trajectory is the uninterrupted one's."""
    d = os.path.join(tmp, "sigint")
    os.mkdir(d)
    with open(os.path.join(d, "out.data"), "w") as f:
        f.write("previous\n")
    got = interrupt(["run", "../p.data", "--steps", "100000000", "-q", "--every", "2000", "--trajectory",
                     "t.dump", "--checkpoint", "i.ck", "--checkpoint-every", "3000", "--json", "i.json",
                     "-o", "out.data"], d, wait_for="i.ck")
    check("SIGINT during the run", got is not None, "the run ended first")
    if got is None:
        return
    code, err = got
    m = re.fullmatch(r"granmod: error: interrupted at step (\d+) \(-o out\.data left as it was\); "
                     r"resume with --resume i\.ck\n", err)
    check("SIGINT: exit 1 and one line naming the checkpoint", code == 1 and m, (code, err))
    with open(os.path.join(d, "out.data")) as f:
        check("SIGINT leaves -o as it was", f.read() == "previous\n")
    summary = json.load(open(os.path.join(d, "i.json")))["run"]
    check("SIGINT: the summary says stopped", summary["stopped"] and m and summary["step"] == int(m.group(1)),
          summary)
    if not m:
        return
    step = int(m.group(1))
    target = (step // 2000 + 2) * 2000
    r = run(["run", "--resume", "i.ck", "--steps", str(target - step), "-q", "--every", "2000", "--trajectory",
             "t.dump", "-o", "out.data"], d)
    check("resumed after SIGINT", r.returncode == 0, r.stderr)
    u = os.path.join(tmp, "sigint_ref")
    os.mkdir(u)
    r = run(["run", "../p.data", "--steps", str(target), "-q", "--every", "2000", "--trajectory", "t.dump",
             "-o", "out.data"], u)
    check("uninterrupted reference", r.returncode == 0, r.stderr)
    for f in ("i.ck", "i.json"):
        os.remove(os.path.join(d, f))
    compare_trajectories("resumed after SIGINT", u, d)
    # without --checkpoint: nothing to resume from, and -o is still left as it was
    got = interrupt(["run", "../p.data", "--steps", "100000000", "-q", "-o", "out2.data"], d, seconds=0.5)
    check("SIGINT without --checkpoint", got is not None and got[0] == 1 and
          re.fullmatch(r"granmod: error: interrupted at step \d+ \(no --checkpoint given: the state is not "
                       r"saved; -o out2\.data left as it was\)\n", got[1]) and
          not os.path.exists(os.path.join(d, "out2.data")), got)


def test_unstable_run_keeps_the_dump(tmp):
    """A run that becomes unstable keeps the trajectory frames written before (.dump too)."""
    r = run(["run", "p.data", "--steps", "3000", "--dt", "100", "--every", "1", "-q", "--trajectory", "u.dump",
             "-o", "u.data"], tmp)
    check("unstable run: exit 1, one line", r.returncode == 1 and len(r.stderr.splitlines()) == 1 and
          "the run became unstable" in r.stderr, r.stderr)
    check("unstable run: no final state", not os.path.exists(os.path.join(tmp, "u.data")))
    dump = open(os.path.join(tmp, "u.dump")).read() if os.path.exists(os.path.join(tmp, "u.dump")) else ""
    check("unstable run keeps the dump", dump.startswith("ITEM: TIMESTEP\n0\n") and dump.count("ITEM: TIMESTEP") >= 2,
          dump[:40])
    if dump:
        os.remove(os.path.join(tmp, "u.dump"))


def test_stale_temporaries(tmp):
    """Temporaries a killed writer left are removed on the next write of the same target; a live
    writer's and another target's are kept."""
    dead = subprocess.Popen(["true"])
    dead.wait()
    names = {"killed": ".st.data.tmp-{}-1f-0".format(dead.pid),
             "reused": ".st.data.tmp-1-2f-0",  # PID 1 lives, but started after this file's time
             "live": ".st.data.tmp-{}-3f-0".format(os.getpid()),
             "other": ".other.data.tmp-{}-4f-0".format(dead.pid)}
    for n in names.values():
        open(os.path.join(tmp, n), "w").close()
    os.utime(os.path.join(tmp, names["reused"]), (1e8, 1e8))
    r = run(["generate", "-n", "10", "-o", "st.data"], tmp)
    check("generate", r.returncode == 0, r.stderr)
    left = {k: os.path.exists(os.path.join(tmp, n)) for k, n in names.items()}
    check("stale temporaries removed, live ones kept", left == {"killed": False, "reused": False, "live": True,
                                                                 "other": True}, left)
    for n in names.values():
        if os.path.exists(os.path.join(tmp, n)):
            os.remove(os.path.join(tmp, n))
    # a real SIGKILL: the run's .dump temporary stays, and the next run writing it removes it
    d = os.path.join(tmp, "killed")
    os.mkdir(d)
    p = subprocess.Popen([GRANMOD, "run", "../p.data", "--steps", "100000000", "-q", "--every", "1000",
                          "--trajectory", "t.dump", "-o", "out.data"], cwd=d, stdout=subprocess.DEVNULL,
                         stderr=subprocess.DEVNULL)
    mine = ".t.dump.tmp-{}-".format(p.pid)
    deadline = time.time() + 30
    while time.time() < deadline and not any(f.startswith(mine) for f in os.listdir(d)):
        time.sleep(0.01)
    time.sleep(0.2)
    p.kill()
    p.wait()
    left = [f for f in os.listdir(d) if f.startswith(mine)]
    check("SIGKILL leaves the dump's temporary", len(left) == 1, os.listdir(d))
    r = run(["run", "../p.data", "--steps", "10", "-q", "--trajectory", "t.dump", "-o", "out.data"], d)
    check("the next run removes it", r.returncode == 0 and sorted(os.listdir(d)) == ["out.data", "t.dump"],
          (r.stderr, os.listdir(d)))


def main():
    with tempfile.TemporaryDirectory() as tmp:
        setup(tmp)
        test_table(tmp, unwritable_directory(tmp))
        test_resumed_trajectory(tmp)
        test_interrupted_run(tmp)
        test_unstable_run_keeps_the_dump(tmp)
        test_stale_temporaries(tmp)
        if os.path.isdir(os.path.join(tmp, "readonly")):
            os.chmod(os.path.join(tmp, "readonly"), 0o755)
    if failures:
        print("\n".join(failures))
        print("{} failure(s)".format(len(failures)))
        sys.exit(1)
    print("test_output_safety: ok")


if __name__ == "__main__":
    main()

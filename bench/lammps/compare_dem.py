#!/usr/bin/python3
"""Side-by-side DEM throughput: granmod run against LAMMPS pair_style gran/hooke/history.

Both codes integrate the same initial configuration (a packing written by `granmod prepare`, as a
LAMMPS data file), with the same contact law and time step:
  normal    f_n = kn delta - m_eff gamma_n v_n      (LAMMPS hooke: Kn, gamma_n per unit m_eff)
  tangential: incremental spring kt, damping m_eff gamma_t, Coulomb cap xmu |f_n| (dampflag 1)
  disks: m = rho pi r^2 (the data file's density column is rho*3/(4r)), I = m r^2 / 2
         (LAMMPS: fix nve/sphere disc), dimension 2 with fix enforce2d.
Prints particle-steps per second for granmod on 1 and 2 threads and LAMMPS on 1 and 2 MPI
ranks (-np 2 when mpirun exists, else 1 rank), and the ratio against LAMMPS's better figure;
first the granmod version with the force loops this CPU runs, and the CPU's model.

usage: compare_dem.py [--build DIR] [--sizes 10000,50000] [--work DIR] [--shared-machine]

Both codes run with their default waiting (libgomp spins briefly before sleeping; Open MPI
polls). --shared-machine makes both yield instead (OMP_WAIT_POLICY=passive, Open MPI
mpi_yield_when_idle), which is kinder to other jobs and much fairer than spinning when the cores
are busy, but costs granmod's two threads a futex wake-up per parallel region.
"""
import argparse
import math
import random
import os
import re
import shutil
import subprocess
import sys
import time

KN, KT, MU, ZETA, DT, SKIN = 1.0, 0.5, 0.5, 0.1, 0.02, 0.3
MREF = math.pi / 8.0  # effective mass of two disks of diameter 1, rho = 1
GAMMA_N = 2.0 * ZETA * math.sqrt(KN / MREF)
GAMMA_T = 2.0 * ZETA * math.sqrt(KT / MREF)

LAMMPS_INPUT = """units lj
dimension 2
atom_style sphere
boundary p p p
comm_modify vel yes
newton off
read_data {data}
pair_style gran/hooke/history {kn} {kt} {gn} {gt} {mu} 1
pair_coeff * *
neighbor {skin} bin
neigh_modify delay 0 every 1 check yes
fix 1 all nve/sphere disc
fix 2 all enforce2d
timestep {dt}
thermo {steps}
run {steps}
"""


def run(cmd, **kw):
    t0 = time.time()
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, **kw)
    if p.returncode != 0:
        sys.exit("command failed: %s\n%s" % (" ".join(cmd), p.stdout[-3000:]))
    return p.stdout, time.time() - t0


def add_velocities(src, dst, amplitude, seed=1):
    """Copies a LAMMPS data file and gives every atom the same random velocity in both codes
    (uniform in [-a, a] per component, zero spin), so the benchmark moves: contacts open and
    close and the neighbour lists are rebuilt."""
    rng = random.Random(seed)
    with open(src) as f:
        lines = f.read().splitlines()
    ids = []
    in_atoms = False
    for line in lines:
        t = line.strip()
        if t.startswith("Atoms"):
            in_atoms = True
            continue
        if in_atoms:
            if not t:
                if ids:
                    break
                continue
            ids.append(int(t.split()[0]))
    with open(dst, "w") as f:
        f.write("\n".join(lines) + "\n\nVelocities\n\n")
        for i in ids:
            f.write("%d %.17g %.17g 0 0 0 0\n" % (i, amplitude * (2 * rng.random() - 1),
                                                   amplitude * (2 * rng.random() - 1)))


def cpu_model():
    """The CPU's model name (Linux), for the record next to the figures."""
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return "unknown"


def best_of(repeats, fn):
    return max(fn() for _ in range(repeats))


def granmod_rate(granmod, data, steps, threads, work, shared):
    cfg = os.path.join(work, "dem.toml")
    with open(cfg, "w") as f:
        f.write("kn = %r\nkt = %r\nfriction = %r\ngamma_n = %r\ngamma_t = %r\ndt = %r\nskin = %r\n"
                % (KN, KT, MU, GAMMA_N, GAMMA_T, DT, SKIN))
    # Passive waiting on a shared machine: spinning OpenMP threads lose their time slices at
    # every barrier (measured 5-15x slower on 2 busy cores); MPI ranks yield likewise below.
    env = dict(os.environ, OMP_WAIT_POLICY="passive") if shared else dict(os.environ)
    out, _ = run([granmod, "run", data, "--steps", str(steps), "--config", cfg, "--threads",
                  str(threads), "-q", "-o", os.path.join(work, "granmod_final.data")], env=env)
    m = re.search(r"([0-9.eE+]+) particle-steps/s", out)
    return float(m.group(1))


def lammps_rate(lmp, mpirun, data, steps, ranks, work, shared):
    inp = os.path.join(work, "in.dem")
    with open(inp, "w") as f:
        f.write(LAMMPS_INPUT.format(data=data, kn=KN, kt=KT, gn=GAMMA_N, gt=GAMMA_T, mu=MU,
                                    skin=SKIN, dt=DT, steps=steps))
    cmd = [lmp, "-in", inp, "-log", os.path.join(work, "log.lammps"), "-screen", "none"]
    if mpirun:
        yield_opts = ["--mca", "mpi_yield_when_idle", "1"] if shared else []
        cmd = [mpirun, "--allow-run-as-root", "--oversubscribe"] + yield_opts + [
            "-np", str(ranks)] + cmd
    run(cmd, cwd=work)
    with open(os.path.join(work, "log.lammps")) as f:
        log = f.read()
    m = re.search(r"Loop time of ([0-9.eE+]+) on (\d+) procs for (\d+) steps with (\d+) atoms", log)
    secs, nsteps, atoms = float(m.group(1)), int(m.group(3)), int(m.group(4))
    return atoms * nsteps / secs


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--build", default=os.environ.get("GRANMOD_BUILD", "build"))
    ap.add_argument("--sizes", default="10000,50000")
    ap.add_argument("--particle-steps", type=float, default=2e7,
                    help="particle-steps per measurement (steps = this / N)")
    ap.add_argument("--target", type=float, default=5.0,
                    help="Gamma_lb of the prepared dense packing")
    ap.add_argument("--work", default="bench_dem_work")
    ap.add_argument("--velocity", type=float, default=0.01,
                    help="random initial velocity amplitude (0: a static packing)")
    ap.add_argument("--repeats", type=int, default=3, help="best of this many runs each")
    ap.add_argument("--lmp", default=shutil.which("lmp") or "/usr/bin/lmp")
    ap.add_argument("--shared-machine", action="store_true",
                    help="yield instead of spinning while waiting (both codes)")
    args = ap.parse_args()
    granmod = os.path.join(args.build, "apps", "granmod", "granmod")
    if not os.path.exists(granmod):
        sys.exit("granmod not found at %s (use --build)" % granmod)
    if not os.path.exists(args.lmp):
        sys.exit("LAMMPS not found (%s); install the Debian package lammps" % args.lmp)
    mpirun = shutil.which("mpirun")
    os.makedirs(args.work, exist_ok=True)
    work = os.path.abspath(args.work)
    version, _ = run([granmod, "--version"])
    print("%s; CPU: %s" % (version.strip(), cpu_model()))
    print("contact law: kn %g kt %g mu %g gamma_n %.6g gamma_t %.6g dt %g skin %g"
          % (KN, KT, MU, GAMMA_N, GAMMA_T, DT, SKIN))
    print("waiting: %s" % ("yield (--shared-machine)" if args.shared_machine
                            else "each code's default"))
    print("%8s %14s %14s %14s %14s %9s %9s" % ("N", "granmod 1T", "granmod 2T", "LAMMPS 1R",
                                               "LAMMPS 2R" if mpirun else "LAMMPS -", "ratio 1T",
                                               "ratio 2T"))
    for n in [int(s) for s in args.sizes.split(",")]:
        static = os.path.join(work, "dense_%d.data" % n)
        if not os.path.exists(static):
            run([granmod, "prepare", "--particles", str(n), "--target-coordination",
                 str(args.target), "--seed", "7", "--threads", "1", "-q", "-o", static])
        data = os.path.join(work, "moving_%d.data" % n)
        add_velocities(static, data, args.velocity)
        steps = max(50, int(args.particle_steps / n))
        r = args.repeats
        # interleaved, best of r: the machine's load hits both codes alike
        g1 = g2 = l1 = l2 = 0.0
        for _ in range(r):
            sh = args.shared_machine
            g1 = max(g1, granmod_rate(granmod, data, steps, 1, work, sh))
            l1 = max(l1, lammps_rate(args.lmp, mpirun, data, steps, 1, work, sh))
            g2 = max(g2, granmod_rate(granmod, data, steps, 2, work, sh))
            if mpirun:
                l2 = max(l2, lammps_rate(args.lmp, mpirun, data, steps, 2, work, sh))
        if not mpirun:
            l2 = float("nan")
        best = max(l1, l2) if mpirun else l1
        print("%8d %14.4g %14.4g %14.4g %14.4g %9.2f %9.2f"
              % (n, g1, g2, l1, l2, g1 / best, g2 / best), flush=True)
    print("figures: particle-steps per second; ratio = granmod / best LAMMPS (1 or 2 ranks)")


if __name__ == "__main__":
    main()

"""Bad input raises granmod.InputError (a ValueError) and impossible computations
granmod.ComputeError (a RuntimeError), with the CLI's one-line messages."""

import os
import subprocess
import sys
import warnings

import numpy as np
import pytest

import granmod


def test_exception_hierarchy():
    assert issubclass(granmod.InputError, ValueError)
    assert issubclass(granmod.ComputeError, RuntimeError)
    assert issubclass(granmod.FloppyNetworkError, granmod.ComputeError)


def test_missing_file_same_message_as_cli(tmp_path, granmod_exe):
    path = tmp_path / "missing.data"
    with pytest.raises(granmod.InputError) as err:
        granmod.load(path)
    cli = subprocess.run([granmod_exe, "info", str(path)], capture_output=True, text=True)
    assert cli.returncode != 0
    assert str(err.value) in cli.stderr
    assert "\n" not in str(err.value)


def test_malformed_lammps_file_names_file_and_line(tmp_path, granmod_exe):
    path = tmp_path / "bad.data"
    path.write_text("title\n\n2 atoms\n0 10 xlo xhi\n0 10 ylo yhi\n-0.5 0.5 zlo zhi\n\n"
                    "Atoms # sphere\n\n1 1 1.0 1.0 2.0 3.0 0.0\n2 1 oops 1.0 5.0 5.0 0.0\n")
    with pytest.raises(granmod.InputError, match=r"bad\.data:\d+") as err:
        granmod.load(path)
    cli = subprocess.run([granmod_exe, "info", str(path)], capture_output=True, text=True)
    assert str(err.value) in cli.stderr


def test_invalid_particles_name_the_particle():
    pos = np.array([[1.0, 1.0], [3.0, 3.0]])
    with pytest.raises(granmod.InputError, match="particle 2 has invalid radius -0.5"):
        granmod.Packing(pos, [0.5, -0.5], (6.0, 6.0))
    with pytest.raises(granmod.InputError, match="duplicate particle id 7"):
        granmod.Packing(pos, [0.5, 0.5], (6.0, 6.0), ids=[7, 7])
    with pytest.raises(granmod.InputError, match="radii: expected a 1-D array"):
        granmod.Packing(pos, [[0.5, 0.5]], (6.0, 6.0))
    with pytest.raises(granmod.InputError, match="ids: expected 2 values, got 3"):
        granmod.Packing(pos, [0.5, 0.5], (6.0, 6.0), ids=[1, 2, 3])
    with pytest.raises(granmod.InputError, match="cell"):
        granmod.Packing(pos, [0.5, 0.5], [[6.0, 0.0], [0.0, -6.0]])
    with pytest.raises(granmod.InputError, match="cell: expected"):
        granmod.Packing(pos, [0.5, 0.5], "wide")


def test_edits_in_place_are_checked_before_computing():
    p = granmod.generate(100, seed=1)
    p.radii[5] = np.nan
    with pytest.raises(granmod.InputError, match=f"particle {p.ids[5]} has invalid radius"):
        granmod.moduli(p)


def test_bad_parameters():
    p = granmod.generate(100, seed=1)
    with pytest.raises(granmod.InputError, match="method 'exact': expected static or dem"):
        granmod.moduli(p, method="exact")
    with pytest.raises(granmod.InputError, match="kt_over_kn must be a non-negative number"):
        granmod.moduli(p, kt_over_kn=-1)
    with pytest.raises(granmod.InputError, match="unknown method 'qpf'"):
        granmod.theory(p, methods=["uniform", "qpf"])
    with pytest.raises(granmod.InputError, match="1 <= M <= 20"):
        granmod.theory(p, methods=["shell_0"])
    with pytest.raises(granmod.InputError, match="cannot tell the format"):
        p.save("packing.xyz")
    with pytest.raises(granmod.InputError, match="give either particles=N or packing=START"):
        granmod.prepare()
    with pytest.raises(ValueError):
        granmod.prepare(particles=100, target_coordination=9.0)


def test_gas_has_no_load_bearing_network():
    # a dilute gas has no contacts: no correct moduli exist, by either route
    gas = granmod.generate(100, seed=1, area_fraction=0.3)
    for method in ("static", "dem"):
        with pytest.raises(granmod.ComputeError, match="no load-bearing particles"):
            granmod.moduli(gas, method=method)


def test_options_that_would_be_ignored_are_refused(prepared):
    with pytest.raises(granmod.InputError, match="damping applies to relaxation 'damped'"):
        granmod.moduli(prepared, method="dem", damping=0.3)
    with pytest.raises(granmod.InputError, match="force tolerance must be a positive number"):
        granmod.moduli(prepared, method="dem", force_tolerance=-1.0)
    with pytest.raises(granmod.InputError, match="theta is not finite"):
        granmod.orientation_bin(float("nan"))


def test_prestress_of_a_frictional_packing_warns():
    # a frictional preparation's file keeps no tangential forces: its normal forces alone are
    # not in equilibrium, which the prestressed moduli assume
    frictional = granmod.prepare(particles=300, target_coordination=3.6, seed=2)
    with pytest.warns(RuntimeWarning, match="not in equilibrium"):
        granmod.moduli(frictional, 0.5, prestress=True)
    frictionless = granmod.prepare(particles=300, target_coordination=4.5, seed=2)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        granmod.moduli(frictionless, 0.5, prestress=True)


def test_network_with_mechanisms_has_moduli():
    # Frictionless disks (kt = 0) on a square lattice: 4 contacts each, but shearing the
    # lattice costs no energy to first order (zero modes): C33 = 0 is a result, not an error.
    i, j = np.meshgrid(np.arange(6), np.arange(6), indexing="ij")
    pos = np.column_stack([i.ravel() + 0.5, j.ravel() + 0.5])
    p = granmod.Packing(pos, np.full(36, 0.5005), (6.0, 6.0))
    m = granmod.moduli(p, kt_over_kn=0.0)
    assert m.zero_modes == 10  # 6 rows and 6 columns slide, less the two translations
    assert len(m.zero_mode_particles) == 35  # all but the pinned one
    assert m.voigt[2, 2] == pytest.approx(0.0, abs=1e-12)
    assert m.K == pytest.approx(0.5 * m.voigt[0, 0], rel=1e-12)
    assert m.to_dict()["zero_modes"] == 10


def test_ctrl_c_stops_a_dem_measurement(prepared_file):
    # SIGINT while the DEM route relaxes (without the GIL): KeyboardInterrupt at its next check,
    # not after the run (a damped relaxation to 1e-13 would take minutes).
    import os
    import signal
    import sys
    import time

    script = (
        "import sys, time, granmod\n"
        f"p = granmod.load({str(prepared_file)!r})\n"
        "def tell(d):\n"
        "    if d['steps'] == 0: print('relaxing', flush=True)\n"
        "t = time.monotonic()\n"
        "try:\n"
        "    granmod.moduli(p, method='dem', relaxation='damped', damping=0.001,\n"
        "                   force_tolerance=1e-13, progress=tell)\n"
        "    print('finished')\n"
        "except KeyboardInterrupt:\n"
        "    print(f'interrupted after {time.monotonic() - t:.1f} s', flush=True)\n")
    child = subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.PIPE, text=True,
                             env=dict(os.environ))
    try:
        assert child.stdout.readline().strip() == "relaxing"
        time.sleep(0.3)
        child.send_signal(signal.SIGINT)
        out, _ = child.communicate(timeout=60)
    finally:
        child.kill()
    assert child.returncode == 0
    assert out.startswith("interrupted"), out


# Every function that takes a Packing or a ContactNetwork: None raises TypeError (it was a
# null pointer in C++, SIGSEGV). Each call runs in its own interpreter, so a crash fails the
# case instead of ending the suite.
NONE_CALLS = [
    "granmod.moduli(None)",
    "granmod.moduli(None, method='dem')",
    "granmod.theory(None)",
    "granmod.contacts(None)",
    "granmod.remove_rattlers(None)",
    "granmod.write_particles_vtp('x.vtp', None)",
    "granmod.write_contacts_vtp('x.vtp', None, None)",
    "granmod.write_contacts_vtp('x.vtp', granmod.generate(100), None)",
    "granmod.write_cell_vtp('x.vtp', None)",
    "granmod._granmod.prepare_packing(None, 4.5)",
]


@pytest.mark.parametrize("call", NONE_CALLS)
def test_none_instead_of_a_packing_is_a_type_error(call, tmp_path):
    code = f"import granmod\ntry:\n    {call}\nexcept TypeError:\n    print('TypeError')\n"
    env = dict(os.environ, PYTHONPATH=os.path.dirname(os.path.dirname(granmod.__file__)))
    r = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, capture_output=True, text=True,
                       timeout=120, env=env)
    assert (r.returncode, r.stdout.strip()) == (0, "TypeError"), r.stderr


def test_friction_on_the_frictionless_route_is_refused():
    # ignored before (the frictionless route has no friction), as the CLI's --friction
    with pytest.raises(granmod.InputError, match="frictional route only"):
        granmod.prepare(particles=100, target_coordination=4.5, friction=0.3)
    with pytest.raises(granmod.InputError, match="frictional route only"):
        granmod.prepare(particles=100, target_coordination=3.8, route="frictionless",
                        friction=0.3)

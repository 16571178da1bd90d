"""VTK output parses as VTK XML PolyData with the right counts and fields; progress reporting
is silent by default and can be a callback; long calls release the GIL."""

import threading
import time
import xml.etree.ElementTree as ET

import numpy as np
import pytest

import granmod


def polydata(path):
    piece = ET.parse(path).getroot().find("PolyData/Piece")
    arrays = {a.get("Name"): a for a in piece.iter("DataArray") if a.get("Name")}
    return piece, arrays


def test_write_vtk_with_the_exact_field(prepared, tmp_path):
    r = granmod.moduli(prepared, kt_over_kn=0.5)
    paths = granmod.write_vtk(str(tmp_path / "f"), prepared, r, eps0=1e-4)
    piece, arrays = polydata(paths[0])
    assert int(piece.get("NumberOfPoints")) == len(prepared)
    assert {"radius", "id", "load_bearing", "v_iso", "w_shear"} <= set(arrays)
    assert arrays["v_iso"].get("NumberOfComponents") == "3"
    w = np.array(arrays["w_shear"].text.split(), dtype=float)
    np.testing.assert_allclose(w, 1e-4 * r.shear.w, rtol=1e-12, atol=1e-300)
    piece, arrays = polydata(paths[1])
    assert int(piece.get("NumberOfLines")) == len(r.network)
    assert {"force_iso", "force_shear", "fluct_n_shear", "fluct_t_omega_shear"} <= set(arrays)
    piece, _ = polydata(paths[2])
    assert int(piece.get("NumberOfPolys")) == 1


def test_write_vtk_packing_only_and_bad_fields(prepared, tmp_path):
    paths = granmod.write_vtk(str(tmp_path / "p"), prepared)
    _, arrays = polydata(paths[1])
    assert {"fn", "overlap", "theta"} <= set(arrays)
    with pytest.raises(granmod.InputError, match="particle field 'x'"):
        granmod.write_particles_vtp(str(tmp_path / "bad.vtp"), prepared, {"x": np.zeros(3)})


def test_prepare_is_quiet_by_default(capfd):
    granmod.prepare(particles=300, target_coordination=4.6, seed=4)
    out, err = capfd.readouterr()
    assert out == "" and err == ""


def test_prepare_progress_callback_and_line(capfd):
    seen = []
    p = granmod.prepare(particles=300, target_coordination=4.6, seed=4, progress=seen.append)
    assert seen and {"trial", "stage", "coordination_load_bearing", "steps"} <= set(seen[0])
    assert seen[-1]["trial"] >= seen[0]["trial"]
    assert len(p.preparation["trials"]) >= 1
    granmod.prepare(particles=300, target_coordination=4.6, seed=4, quiet=False)
    assert "Gamma_lb" in capfd.readouterr().err


def test_exception_in_progress_callback_stops_the_run():
    def fail(_):
        raise KeyError("stop here")

    with pytest.raises(KeyError, match="stop here"):
        granmod.prepare(particles=300, target_coordination=4.6, seed=4, progress=fail)


def test_unreached_target():
    # 60 disks cannot be brought to Gamma_lb 4.0 +- 1e-6 with a budget of 2000 FIRE steps
    kwargs = dict(particles=60, target_coordination=4.4, seed=1, tolerance=1e-6,
                  max_steps=2000)
    with pytest.raises(granmod.ComputeError):
        granmod.prepare(**kwargs)
    p = granmod.prepare(allow_unreached=True, **kwargs)
    assert p.preparation["reached"] is False and p.preparation["message"]


def ticks_during(call):
    """Runs call() while another thread counts; returns (seconds, ticks strictly inside the
    call, away from its ends). With the GIL held the counting thread could not run at all."""
    stamps = []
    running = True

    def count():
        while running:
            stamps.append(time.perf_counter())
            time.sleep(0)

    t = threading.Thread(target=count)
    t.start()
    try:
        time.sleep(0.02)
        start = time.perf_counter()
        call()
        end = time.perf_counter()
    finally:
        running = False
        t.join()
    margin = 0.01
    inside = sum(1 for s in stamps if start + margin < s < end - margin)
    return end - start, inside


def test_long_calls_release_the_gil(prepared):
    calls = {
        "prepare": lambda: granmod.prepare(particles=500, target_coordination=4.5, seed=6),
        "dem": lambda: granmod.moduli(prepared, kt_over_kn=0.5, method="dem"),
        "theory": lambda: granmod.theory(prepared, methods=["pair_shell_1", "pair_shell_2"]),
    }
    checked = 0
    for name, call in calls.items():
        seconds, inside = ticks_during(call)
        if seconds > 0.05:  # long enough to tell
            assert inside > 10, name
            checked += 1
    assert checked >= 1


def test_prepare_goes_on_from_its_progress_file(tmp_path):
    ref = granmod.prepare(particles=300, target_coordination=4.0, seed=4)
    path = tmp_path / "p.progress"
    cut = granmod.prepare(particles=300, target_coordination=4.0, seed=4, max_steps=6000,
                          progress_file=path, allow_unreached=True)
    assert not cut.preparation["reached"] and path.exists()
    with pytest.raises(granmod.InputError, match="written by another preparation"):
        granmod.prepare(particles=300, target_coordination=4.2, seed=4, progress_file=path)
    again = granmod.prepare(particles=300, target_coordination=4.0, seed=4, progress_file=path)
    assert again.preparation["resumed"] and again.preparation["resumed_trials"] >= 1
    assert not path.exists()
    for name in ("x", "y"):
        np.testing.assert_array_equal(getattr(again, name), getattr(ref, name), err_msg=name)
    assert again.preparation["fire_steps"] == ref.preparation["fire_steps"]


def test_prepare_checks_its_progress_file_before_the_work(tmp_path):
    """A progress file that cannot be written is refused before the preparation starts, and
    nothing is left behind (no PATH.tmp of a checkpoint that could not be renamed)."""
    folder = tmp_path / "d"
    folder.mkdir()
    for bad, message in ((folder, "is a directory"), (folder / "no" / "p.progress", "does not exist")):
        with pytest.raises(granmod.InputError, match="progress_file: cannot write .*" + message):
            granmod.prepare(particles=300, target_coordination=4.0, seed=4, progress_file=bad)
    assert list(tmp_path.iterdir()) == [folder] and list(folder.iterdir()) == []

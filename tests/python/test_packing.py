"""Packings through numpy and files: arrays in and out, views without copies, native files
bit-exact, LAMMPS data files, and the gas of `granmod generate`."""

import numpy as np
import pytest

import granmod


def square_lattice(n=4, spacing=1.0, radius=0.5):
    i, j = np.meshgrid(np.arange(n), np.arange(n), indexing="ij")
    pos = np.column_stack([(i.ravel() + 0.5) * spacing, (j.ravel() + 0.5) * spacing])
    return pos, np.full(n * n, radius), (n * spacing, n * spacing)


def test_arrays_round_trip():
    rng = np.random.default_rng(7)
    pos = rng.uniform(0, 10, size=(30, 2))
    radii = rng.uniform(0.2, 0.4, size=30)
    cell = np.array([[10.0, 1.5], [0.0, 9.0]])
    ids = np.arange(101, 131)
    dens = rng.uniform(0.5, 2.0, size=30)
    p = granmod.Packing(pos, radii, cell, ids=ids, density=dens)
    assert len(p) == 30
    np.testing.assert_array_equal(p.positions, pos)
    np.testing.assert_array_equal(p.radii, radii)
    np.testing.assert_array_equal(p.cell, cell)
    np.testing.assert_array_equal(p.ids, ids)
    np.testing.assert_array_equal(p.density, dens)
    np.testing.assert_array_equal(p.rotation, np.zeros(30))
    assert p.area == pytest.approx(90.0)
    assert p.area_fraction == pytest.approx(np.sum(np.pi * radii**2) / 90.0)
    assert p.mean_diameter == pytest.approx(2 * radii.mean())
    assert p.velocities is None


def test_arrays_are_views_of_the_packing():
    pos, radii, cell = square_lattice()
    p = granmod.Packing(pos, radii, cell)
    x = p.x
    assert x.base is not None and not x.flags.owndata
    assert np.shares_memory(p.x, p.x) and np.shares_memory(p.radii, p.radii)
    x[0] = 0.25  # writes through to the packing
    assert p.positions[0, 0] == 0.25
    p.radii[1] = 0.45
    assert p.radii[1] == 0.45
    del p  # the view keeps the packing alive
    assert x[0] == 0.25


def test_positions_and_cell_setters():
    pos, radii, cell = square_lattice()
    p = granmod.Packing(pos, radii, cell)
    p.positions = pos + 0.1
    np.testing.assert_allclose(p.x, pos[:, 0] + 0.1)
    p.cell = (5.0, 6.0, 0.5)  # LAMMPS triclinic form
    np.testing.assert_array_equal(p.cell, [[5.0, 0.5], [0.0, 6.0]])
    with pytest.raises(granmod.InputError, match="positions: expected an array of shape"):
        p.positions = np.zeros((3, 2))


def test_deform_is_affine():
    pos, radii, cell = square_lattice()
    p = granmod.Packing(pos, radii, cell)
    e = np.array([[0.01, 0.002], [0.0, -0.01]])
    p.deform(e)
    np.testing.assert_allclose(p.positions, pos @ (np.eye(2) + e).T, rtol=0, atol=1e-14)
    np.testing.assert_allclose(p.cell, (np.eye(2) + e) @ np.diag(cell), rtol=0, atol=1e-14)


def test_native_file_is_bit_exact(tmp_path):
    p = granmod.generate(200, radius_cv=0.3, seed=11)
    p.rotation[:] = np.linspace(-3, 3, len(p))
    path = tmp_path / "gas.gmp"
    p.save(path)
    q = granmod.load(path)
    for name in ("ids", "radii", "x", "y", "rotation", "density", "cell"):
        np.testing.assert_array_equal(getattr(q, name), getattr(p, name), err_msg=name)


def test_lammps_data_round_trip(tmp_path):
    p = granmod.generate(150, seed=5, density=2.5)
    path = tmp_path / "gas.data"
    p.save(path, note="test packing")
    assert path.read_text().splitlines()[0].startswith("test packing")
    q = granmod.load(path)
    np.testing.assert_array_equal(q.ids, p.ids)
    np.testing.assert_allclose(q.radii, p.radii, rtol=1e-15)
    np.testing.assert_allclose(q.density, p.density, rtol=1e-14)
    np.testing.assert_allclose(q.positions, p.positions, rtol=0, atol=1e-12)
    np.testing.assert_allclose(q.cell, p.cell, rtol=1e-15)
    # explicit format overrides the extension
    other = tmp_path / "gas.txt"
    p.save(other, format="lammps")
    assert granmod.load(other).radii.size == 150


def test_generate_matches_the_cli(tmp_path, run_cli):
    path = tmp_path / "cli.gmp"
    run_cli("generate", "--particles", 300, "--seed", 9, "--radius-cv", 0.3,
            "--area-fraction", 0.4, "-o", path)
    cli = granmod.load(path)
    py = granmod.generate(300, radius_cv=0.3, seed=9, area_fraction=0.4)
    for name in ("ids", "radii", "x", "y", "cell"):
        np.testing.assert_array_equal(getattr(py, name), getattr(cli, name), err_msg=name)


def test_generate_log_normal_radii():
    p = granmod.generate(4000, radius_cv=0.25, seed=2)
    r = p.radii
    assert p.mean_diameter == pytest.approx(1.0, rel=1e-12)  # rescaled exactly
    assert np.std(r) / np.mean(r) == pytest.approx(0.25, rel=0.05)
    # log-normal: ln R is normal with variance ln(1 + cv^2)
    assert np.var(np.log(r)) == pytest.approx(np.log(1 + 0.25**2), rel=0.08)
    assert p.area_fraction == pytest.approx(0.5, rel=1e-9)


def test_copy_is_deep():
    p = granmod.generate(50, seed=1)
    q = p.copy()
    q.x[0] += 1.0
    assert q.x[0] != p.x[0]

"""Physics through the module: an analytic case (the triangular lattice, where every particle
is a centre of symmetry and the exact response is affine), the bounds and identities of the
paper, independent methods agreeing, and invariances."""

import math

import numpy as np
import pytest

import granmod


def triangular_lattice(nx=8, ny=8, d=1.0, overlap=1e-3):
    pos = [((i + 0.5 * (j % 2)) * d, j * d * math.sqrt(3) / 2) for j in range(ny)
           for i in range(nx)]
    cell = (nx * d, ny * d * math.sqrt(3) / 2)
    return granmod.Packing(np.array(pos), np.full(nx * ny, 0.5 * d + overlap), cell)


@pytest.mark.parametrize("kt", [0.0, 0.5, 1.0])
def test_triangular_lattice_analytic(kt):
    # n_S Gamma l^2 = (2 / (sqrt 3 d^2)) 6 d^2: K/kn = sqrt(3)/2, G = sqrt(3)/4 (kn + kt)
    # (the paper's uniform-strain formulas, exact here; DESIGN.md section 2).
    p = triangular_lattice()
    r = granmod.moduli(p, kt_over_kn=kt)
    assert r.K == pytest.approx(math.sqrt(3) / 2, rel=1e-10)
    assert r.G == pytest.approx(math.sqrt(3) / 4 * (1 + kt), rel=1e-10)
    assert r.G_avg == pytest.approx(r.G, rel=1e-10)
    c = r.voigt
    assert c[0, 0] == pytest.approx(r.K + r.G, rel=1e-10)
    assert c[0, 1] == pytest.approx(r.K - r.G, rel=1e-10)
    assert c[2, 2] == pytest.approx(r.G, rel=1e-10)
    assert abs(r.fluctuations["beta_n"]) < 1e-9 and abs(r.fluctuations["alpha_n"]) < 1e-9
    np.testing.assert_allclose(r.shear.fluct_n, 0.0, atol=1e-10)
    np.testing.assert_allclose(r.isotropic.vx, 0.0, atol=1e-10)
    for t in granmod.theory(p, kt_over_kn=kt, methods=["uniform", "1pf", "pf"]).values():
        assert t.K == pytest.approx(r.K, rel=1e-9) and t.G == pytest.approx(r.G, rel=1e-9)


def test_bounds_and_identities(prepared):
    # Uniform strain and 1PF are upper bounds of the exact moduli (reference/paper-claims.md);
    # K = (1 + beta_n) K^eps holds to round-off with the per-contact beta_n.
    t = granmod.theory(prepared, kt_over_kn=0.5, methods=["uniform", "1pf", "exact"])
    exact = t["exact"]
    for m in ("K", "G"):
        assert getattr(t["uniform"], m) >= getattr(t["1pf"], m) >= getattr(exact, m) > 0
    assert exact.identities["residual_K"] < 1e-9
    beta = exact.fluctuations["beta_n"]
    assert exact.K == pytest.approx((1 + beta) * t["uniform"].K, rel=1e-9)
    assert t["uniform"].fluctuations["beta_n"] == pytest.approx(0.0, abs=1e-12)


def test_uniform_strain_from_the_network(prepared):
    # K^eps = kn sum l^2 / (4 S) over the load-bearing contacts, from the exported arrays.
    net = granmod.contacts(prepared, load_bearing=True, kt_over_kn=0.5)
    k_eps = float(np.sum(net.length**2)) / (4 * prepared.area)
    assert granmod.theory(prepared, methods=["uniform"])["uniform"].K == pytest.approx(
        k_eps, rel=1e-12)
    r = granmod.moduli(prepared, kt_over_kn=0.5)
    np.testing.assert_array_equal(r.network.theta, net.theta)


def test_moduli_scale_with_kn_and_ignore_translations(prepared):
    a = granmod.moduli(prepared, kt_over_kn=0.5)
    b = granmod.moduli(prepared, kt_over_kn=0.5, kn=2.0)
    assert b.K == pytest.approx(2 * a.K, rel=1e-9) and b.G == pytest.approx(2 * a.G, rel=1e-9)
    moved = prepared.copy()
    moved.positions = moved.positions + np.array([0.37, -1.21])
    c = granmod.moduli(moved, kt_over_kn=0.5)
    assert c.K == pytest.approx(a.K, rel=1e-9) and c.G == pytest.approx(a.G, rel=1e-9)


def test_fluctuation_field_balances_forces(prepared):
    r = granmod.moduli(prepared, kt_over_kn=0.5)
    net = r.network
    for load in (r.isotropic, r.shear):
        assert load.residual_force < 1e-8
        # net force on every particle from the exported per-contact forces (on p from q)
        for f in (load.fx, load.fy):
            total = np.zeros(len(prepared))
            np.add.at(total, net.p, f)
            np.add.at(total, net.q, -f)
            assert np.max(np.abs(total)) < 1e-8 * np.max(np.abs(f))
    # Love-Weber: sigma = (1/S) sum f (x) l (f on p from q, tension positive) reproduces the
    # exported stress increment, and sigma11 + sigma22 = 2K tr E = 4K under E = diag(1, 1).
    s = r.isotropic
    sigma = np.array([[np.sum(s.fx * net.lx), np.sum(s.fx * net.ly)],
                      [np.sum(s.fy * net.lx), np.sum(s.fy * net.ly)]]) / prepared.area
    np.testing.assert_allclose(0.5 * (sigma + sigma.T), s.stress, rtol=1e-9, atol=1e-12)
    assert s.stress[0, 0] + s.stress[1, 1] == pytest.approx(4 * r.K, rel=1e-9)


def test_analysis_recovers_known_coefficients():
    # Synthetic fields with known slopes: d~_n = b |l| (isotropic) gives beta_n = b;
    # d~_n = a |l| cos 2theta, d~_t = -c |l| sin 2theta (shear) give alpha_n = a, alpha_t = c.
    rng = np.random.default_rng(3)
    theta = rng.uniform(0, np.pi, 2000)
    length = rng.uniform(0.8, 1.2, 2000)
    iso = (-0.2 * length, np.zeros(2000), np.zeros(2000))
    shear = (-0.3 * length * np.cos(2 * theta), -0.6 * (-length * np.sin(2 * theta)),
             -0.1 * (-length * np.sin(2 * theta)))
    f = granmod.fluctuation_coefficients(theta, length, iso, shear)
    assert f["beta_n"] == pytest.approx(-0.2, rel=1e-12)
    assert f["alpha_n"] == pytest.approx(-0.3, rel=1e-12)
    assert f["alpha_t_u"] == pytest.approx(-0.6, rel=1e-12)
    assert f["alpha_t_omega"] == pytest.approx(-0.1, rel=1e-12)
    assert f["alpha_t"] == pytest.approx(-0.7, rel=1e-12)
    assert f["group_average"]["bins"] == 18
    assert f["group_average"]["alpha_n"] == pytest.approx(-0.3, rel=0.05)


def test_group_average_matches_numpy():
    rng = np.random.default_rng(1)
    theta = rng.uniform(0, np.pi, 500)
    values = rng.normal(size=500)
    g = granmod.group_average(theta, values, bins=12)
    np.testing.assert_allclose(g["centre"], (np.arange(12) + 0.5) * np.pi / 12)
    idx = np.minimum((theta / (np.pi / 12)).astype(int), 11)
    for b in range(12):
        assert g["weight"][b] == np.count_nonzero(idx == b)
        assert g["mean"][b] == pytest.approx(values[idx == b].mean(), rel=1e-12)
    assert granmod.orientation_bin(np.pi + 0.1, 12) == granmod.orientation_bin(0.1, 12)
    dens = granmod.orientation_density(theta, 12)
    assert np.sum(dens) * np.pi / 12 == pytest.approx(1.0)
    slope = granmod.bin_slope(g["centre"], 3 * np.cos(2 * g["centre"]), g["weight"],
                              np.cos(2 * g["centre"]))
    assert slope == pytest.approx(3.0)


@pytest.mark.parametrize("relaxation", ["fire", "damped"])
def test_dem_route_agrees_with_the_exact_route(prepared, relaxation):
    # Two independent methods: the quasi-static DEM measurement (FIRE, or the paper's damped
    # dynamics) and the exact linear response, to O(eps0) and the relaxation residual.
    exact = granmod.moduli(prepared, kt_over_kn=0.5)
    seen = []
    dem = granmod.moduli(prepared, kt_over_kn=0.5, method="dem", relaxation=relaxation,
                         force_tolerance=1e-6, progress=seen.append)
    assert dem.converged and dem.residual <= 1e-6
    assert dem.K == pytest.approx(exact.K, rel=2e-3) and dem.G == pytest.approx(exact.G, rel=2e-3)
    # progress: every relaxation in order (isotropic, shear, xy), each ending at the tolerance
    assert [p["path"] for p in seen if p["steps"] == 0] == ["isotropic", "shear", "xy"]
    last = {p["path"]: p for p in seen}
    assert all(p["residual"] <= 1e-6 and p["paths"] == 3 for p in last.values())
    quiet = granmod.moduli(prepared, kt_over_kn=0.5, method="dem", relaxation=relaxation,
                           force_tolerance=1e-6)
    assert quiet.K == dem.K and quiet.steps == dem.steps  # the callback changes nothing


def test_an_exception_in_the_dem_progress_callback_stops_the_run(prepared):
    calls = []

    def fail(p):
        calls.append(p)
        raise RuntimeError("enough")

    with pytest.raises(RuntimeError, match="enough"):
        granmod.moduli(prepared, kt_over_kn=0.5, method="dem", relaxation="damped",
                       progress=fail)
    assert len(calls) == 1
    with pytest.raises(granmod.InputError, match="relaxation 'slow'"):
        granmod.moduli(prepared, kt_over_kn=0.5, method="dem", relaxation="slow")
    with pytest.raises(granmod.InputError, match="apply to method 'dem'"):
        granmod.moduli(prepared, kt_over_kn=0.5, relaxation="damped")

"""The module and the CLI on the same packing give the same numbers: `info`, `moduli` (static
and DEM), `theory` and `prepare` (the JSON objects, key for key; timings excepted)."""

import numpy as np
import pytest

import granmod

TIMINGS = {"timings_s", "seconds"}


def assert_same_json(py, cli, path="", skip=TIMINGS):
    """Equal structure and key order, numbers equal to round-off (the CLI's JSON is printed
    with shortest round-trip digits, so they are normally bit-identical)."""
    if isinstance(cli, dict):
        assert isinstance(py, dict), path
        assert list(py) == list(cli), f"{path}: keys {list(py)} != {list(cli)}"
        for k in cli:
            if k not in skip:
                assert_same_json(py[k], cli[k], f"{path}/{k}", skip)
    elif isinstance(cli, list):
        assert isinstance(py, list) and len(py) == len(cli), path
        for i, (a, b) in enumerate(zip(py, cli)):
            assert_same_json(a, b, f"{path}/{i}", skip)
    elif isinstance(cli, float) and not isinstance(py, bool):
        assert py == pytest.approx(cli, rel=1e-12, abs=1e-300), path
    else:
        assert py == cli, path


def test_info(prepared, prepared_file, run_cli, tmp_path):
    cli = run_cli("info", prepared_file, "--json", tmp_path / "i.json",
                  json_out=tmp_path / "i.json")
    assert_same_json(granmod.load(prepared_file).info(), cli["info"])
    assert_same_json(prepared.info(), cli["info"])


@pytest.mark.parametrize("kt,prestress", [(0.0, False), (0.5, False), (0.5, True)])
def test_static_moduli(prepared, prepared_file, run_cli, tmp_path, kt, prestress):
    extra = ["--prestress"] if prestress else []
    cli = run_cli("moduli", prepared_file, "--kt-over-kn", kt, *extra, "--json",
                  tmp_path / "m.json", json_out=tmp_path / "m.json")["moduli"]
    r = granmod.moduli(prepared, kt_over_kn=kt, method="static", prestress=prestress)
    assert r.prestress == prestress and len(r.prestress_force) == (len(r.network) if prestress
                                                                   else 0)
    assert_same_json(r.to_dict(), cli)
    assert r.K == cli["K"] and r.G == cli["G"] and r.G_avg == cli["G_avg"]
    np.testing.assert_array_equal(r.voigt, np.array(cli["voigt"]))
    assert r.voigt.shape == (3, 3)
    assert r.fluctuations == cli["fluctuations"]
    assert set(r.fluctuations) >= {"beta_n", "alpha_n", "alpha_t", "alpha_t_u", "alpha_t_omega"}


def test_dem_moduli(prepared, prepared_file, run_cli, tmp_path):
    cli = run_cli("moduli", prepared_file, "--kt-over-kn", 0.5, "--method", "dem", "--json",
                  tmp_path / "d.json", json_out=tmp_path / "d.json")["moduli"]
    r = granmod.moduli(prepared, kt_over_kn=0.5, method="dem")
    inexact = {"K", "G", "G_avg", "voigt", "anisotropy", "fire", "fluctuations", "histograms"}
    assert_same_json(r.to_dict(), cli, skip=TIMINGS | inexact)
    # FIRE sums forces in parallel: the same state to the FIRE tolerance, not bit for bit.
    assert r.K == pytest.approx(cli["K"], rel=1e-6)
    assert r.G == pytest.approx(cli["G"], rel=1e-6)
    np.testing.assert_allclose(r.voigt, np.array(cli["voigt"]), rtol=1e-5, atol=1e-6 * r.K)
    for key in ("beta_n", "alpha_n", "alpha_t", "alpha_t_u", "alpha_t_omega"):
        assert r.fluctuations[key] == pytest.approx(cli["fluctuations"][key], rel=1e-4,
                                                    abs=1e-6)
    # Two independent routes to the same moduli: quasi-static DEM and the exact response.
    exact = granmod.moduli(prepared, kt_over_kn=0.5)
    assert r.K == pytest.approx(exact.K, rel=2e-3)
    assert r.G == pytest.approx(exact.G, rel=2e-3)
    # ... and the same fluctuation field, to O(eps0) and the FIRE residual
    assert len(r.network) == len(exact.network)
    for key in ("beta_n", "alpha_n", "alpha_t"):
        assert r.fluctuations[key] == pytest.approx(exact.fluctuations[key], rel=1e-2, abs=1e-3)


def test_theory(prepared, prepared_file, run_cli, tmp_path):
    cli = run_cli("theory", prepared_file, "--kt-over-kn", 0.5, "--methods",
                  "uniform,1pf,pf,shell:1-2,pair_shell:1,exact", "--json", tmp_path / "t.json",
                  json_out=tmp_path / "t.json")
    r = granmod.theory(prepared, kt_over_kn=0.5,
                       methods=["uniform", "1pf", "pf", "shell_1", "shell_2", "pair_shell_1",
                                "exact"])
    assert list(r) == list(cli["theory"]) == ["uniform", "1pf", "pf", "shell_1", "shell_2",
                                              "pair_shell_1", "exact"]
    assert_same_json(r.to_dict(), cli["theory"])
    assert_same_json(r.info, cli["info"])
    for key, res in r.items():
        assert res.K == cli["theory"][key]["K"]
        np.testing.assert_array_equal(res.voigt, np.array(cli["theory"][key]["voigt"]))
        assert res.fluctuations == cli["theory"][key]["fluctuations"]
    # the CLI's method syntax is accepted too
    assert list(granmod.theory(prepared, methods="uniform,shell:1-2")) == [
        "uniform", "shell_1", "shell_2"]


def test_prepare_matches_the_cli(run_cli, tmp_path):
    path = tmp_path / "cli.gmp"
    run_cli("prepare", "--particles", 300, "--seed", 4, "-g", 4.6, "-q", "-o", path,
            "--json", tmp_path / "p.json")
    cli = granmod.load(path)
    py = granmod.prepare(particles=300, target_coordination=4.6, seed=4)
    # Same gas, same protocol, same threads: the same packing bit for bit.
    for name in ("ids", "radii", "x", "y", "cell"):
        np.testing.assert_array_equal(getattr(py, name), getattr(cli, name), err_msg=name)
    assert py.preparation["reached"]
    assert abs(py.preparation["coordination_load_bearing"] - 4.6) <= 0.02

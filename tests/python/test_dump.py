"""LAMMPS dumps from Python: granmod.load(path, frame=...) and granmod.read_dump_frames, on the
trajectory that `granmod run --trajectory` writes."""

import numpy as np
import pytest

import granmod


@pytest.fixture(scope="module")
def trajectory(prepared_file, tmp_path_factory, run_cli):
    tmp = tmp_path_factory.mktemp("dump")
    traj, final = tmp / "x.dump", tmp / "final.gmp"
    run_cli("run", prepared_file, "--steps", 30, "--every", 10, "--trajectory", traj, "-o", final)
    return traj, final


def test_frames_iterate_one_packing_each(trajectory, prepared):
    traj, final = trajectory
    frames = granmod.read_dump_frames(traj)
    assert frames.timestep is None
    steps, packings = [], []
    for p in frames:
        steps.append(frames.timestep)
        packings.append(p)
    assert steps == [0, 10, 20, 30]
    assert all(isinstance(p, granmod.Packing) for p in packings)
    first, last = packings[0], packings[-1]
    assert first.info()["contacts"] == prepared.info()["contacts"]
    assert last.info()["contacts"] == granmod.load(final).info()["contacts"]
    np.testing.assert_array_equal(first.ids, np.sort(prepared.ids))
    with pytest.raises(StopIteration):
        next(frames)


def test_load_picks_a_frame(trajectory):
    traj, _ = trajectory
    frames = list(granmod.read_dump_frames(traj))
    for k in (0, 2, -1, -4):
        np.testing.assert_array_equal(granmod.load(traj, frame=k).x, frames[k].x)
    np.testing.assert_array_equal(granmod.load(traj).x, frames[-1].x)
    with pytest.raises(granmod.InputError, match="frame 4 is out of range: the dump has 4 frames"):
        granmod.load(traj, frame=4)


def test_a_bad_frame_raises_when_reached(tmp_path):
    path = tmp_path / "bad.dump"
    good = ("ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n1\nITEM: BOX BOUNDS pp pp pp\n0 4\n0 4\n"
            "-0.5 0.5\nITEM: ATOMS id radius x y\n1 0.5 1 1\n")
    path.write_text(good + good.replace("radius", "type"))
    frames = granmod.read_dump_frames(path)
    assert next(frames).radii[0] == 0.5
    with pytest.raises(granmod.InputError, match="bad.dump:19: ATOMS: no 'radius' or 'diameter'"):
        next(frames)

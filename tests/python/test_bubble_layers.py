"""studies.bubble_layers: the layers are the initial disc's particles, followed by id."""

import json

import meshio
import numpy as np

from studies.bubble_layers import layer_velocities, main


def write_run(folder, frames, dx):
    """A run folder with frames.pvd and one VTU a frame: frames = [(t, x, y, vy, phase, id)]."""
    (folder / "frames").mkdir(parents=True)
    (folder / "summary.json").write_text(json.dumps({"dx": dx}))
    sets = []
    for k, (t, x, y, vy, phase, ids) in enumerate(frames):
        points = np.column_stack([x, y, np.zeros_like(x)])
        velocity = np.column_stack([np.zeros_like(x), vy, np.zeros_like(x)])
        name = f"frame_{k:06d}.vtu"
        meshio.write(folder / "frames" / name, meshio.Mesh(points, [("vertex", np.arange(len(x))[:, None])],
                                                           point_data={"velocity": velocity, "phase": phase,
                                                                       "id": ids.astype(float)}))
        sets.append(f'<DataSet timestep="{t}" file="{name}"/>')
    (folder / "frames" / "frames.pvd").write_text(
        '<VTKFile type="Collection"><Collection>' + "".join(sets) + "</Collection></VTKFile>")


def test_layers_follow_the_initial_particles_by_id(tmp_path):
    dx, radius = 0.1, 1.0
    # A column of light particles above the centre at depths 0.5, 1.5, 2.5 dx, one heavy
    # particle outside, one light particle below the centre (not in the top half).
    y = np.array([radius - 0.05, radius - 0.15, radius - 0.25, radius + 0.05, -0.5])
    x = np.zeros_like(y)
    phase = np.array([1.0, 1.0, 1.0, 0.0, 1.0])
    ids = np.arange(5)
    vy_later = np.array([1.0, 2.0, 3.0, 7.0, 9.0])  # by id
    order = np.array([3, 0, 4, 2, 1])  # the later frame stores them in another order, moved
    write_run(tmp_path, [(0.0, x, y, np.zeros_like(y), phase, ids),
                         (0.1, x[order] + 0.3, y[order] + 0.4, vy_later[order], phase[order], ids[order])], dx)
    rows = layer_velocities(tmp_path, centre=(0.0, 0.0), radius=radius, edges=(0, 1, 2, 3, 4))
    assert len(rows) == 1 and rows[0][0] == 0.1
    means = rows[0][1]
    assert means[:3] == [1.0, 2.0, 3.0]  # each layer its own particle, wherever it went
    assert np.isnan(means[3])  # no particle started 3-4 dx deep


def test_a_run_without_frames_is_refused(tmp_path, capsys):
    assert main([str(tmp_path)]) == 2
    assert "no frames" in capsys.readouterr().err
    assert main([str(tmp_path), "--layers", "2,1"]) == 2

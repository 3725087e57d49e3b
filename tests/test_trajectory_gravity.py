"""GSD frames of a run under gravity in the ``periodic_x`` box (periodic in x, walls in y):
the boundary code 3 and g in the log, every frame the state the run samples at its time."""

from __future__ import annotations

import numpy as np
import pytest

gsd_hoomd = pytest.importorskip("gsd.hoomd")

import engine as eng  # noqa: E402
from engine.trajectory import BOUNDARY_CODES, GSDWriter, frame  # noqa: E402

G = 2.0


def _gas(n=40, seed=5):
    rng = np.random.default_rng(seed)
    k = int(np.ceil(np.sqrt(n)))
    g = (np.arange(k) + 0.5) / k
    x, y = np.meshgrid(g, g)
    x, y = x.ravel()[:n], y.ravel()[:n]
    vx, vy = rng.normal(size=(2, n))
    return eng.make_state(x, y, vx, vy, 0.01, 1.0, boundary="periodic_x", gravity=G)


def test_boundary_codes_know_every_boundary():
    assert set(BOUNDARY_CODES) == set(eng.state.BOUNDARIES)
    assert len(set(BOUNDARY_CODES.values())) == len(BOUNDARY_CODES)


def test_periodic_x_frames_under_gravity_are_the_sampled_states(tmp_path):
    st = _gas()
    path = tmp_path / "g.gsd"
    sampled = []
    with GSDWriter(path) as w:
        times = w.times(st.time, 0.05, 0.5)

        def on_sample(t, s, c):
            sampled.append(s)
            w.on_sample(t, s, c)

        res = eng.run(st, until_time=0.5, sample_times=times, on_sample=on_sample)
        w.append(res.state, events=res.events)
    with gsd_hoomd.open(str(path), "r") as traj:
        frames = [traj[i] for i in range(len(traj))]
    assert len(frames) == len(sampled) >= 10
    for f, s in zip(frames, sampled, strict=True):
        assert f.log["hardisks/boundary"][0] == 3
        assert f.log["hardisks/gravity"][0] == G
        assert f.log["hardisks/time"][0] == s.time
        W, H = s.box_width, s.box_height
        assert np.allclose(f.particles.position[:, 0] + W / 2, s.x, rtol=0, atol=2e-16 * W)
        assert np.allclose(f.particles.position[:, 1] + H / 2, s.y, rtol=0, atol=2e-16 * H)
        assert np.array_equal(f.particles.velocity[:, 1], s.vy)
        # periodic in x: wrapped into the box; walls in y: inside it
        assert np.all((s.x >= 0) & (s.x < W))
        assert np.all((s.y >= s.radius - 1e-12) & (s.y <= H - s.radius + 1e-12))


def test_no_gravity_log_without_gravity():
    st = eng.make_state([0.5], [0.5], [0.1], [0.0], 0.01, 1.0)
    f = frame(st)
    assert "hardisks/gravity" not in f.log
    assert f.log["hardisks/boundary"][0] == 0

"""The fast engine against the slow reference simulator ``tests/naive.py``, state by state.

The first group of tests checks the reference itself against answers known in closed form,
so that an agreement between engine and reference means something.  The second group runs
small random systems through both and compares positions, velocities and collision counts at
several sample times.

Hard disks are chaotic: a round-off difference of 1e-16 grows by roughly the ratio of mean
free path to disk size at every collision.  The comparisons therefore use short runs (at most
a couple of hundred events, the horizon chosen from the reference's own event list, see
:func:`_horizon`), and a tight tolerance.  Each comparison first checks that its horizon is
short enough: the reference run from a start perturbed at the round-off level must stay within
``CHAOS_TOL`` of the unperturbed one (:func:`chaos_divergence`).  If a comparison diverges,
shorten the run; do not loosen the tolerance.

"""

from __future__ import annotations

import math

import numpy as np
import pytest

import engine as eng
from naive import (
    WALL_BOTTOM,
    WALL_LEFT,
    WALL_RIGHT,
    WALL_TOP,
    _all_pair_times,
    naive_run,
    pair_time,
)

TOL = 1e-9


# ============================================================================ helpers


def random_disks(rng, radii, box=(1.0, 1.0), boundary="walls", gap=1e-6, max_tries=100_000):
    """Place disks of the given radii at random without overlap (largest first).

    Positions are uniform in the box ([r, W-r] for walls, [0, W) otherwise); every pair is
    at least ``gap`` (relative to its contact distance) apart, minimum image in a periodic box.
    Returns x, y in the order of ``radii``.
    """
    radii = np.asarray(radii, dtype=np.float64)
    W, H = box
    n = radii.size
    x = np.empty(n)
    y = np.empty(n)
    placed = []
    for i in np.argsort(-radii, kind="stable"):
        r = radii[i]
        for _ in range(max_tries):
            if boundary == "walls":
                px, py = rng.uniform(r, W - r), rng.uniform(r, H - r)
            else:
                px, py = rng.uniform(0.0, W), rng.uniform(0.0, H)
            if placed:
                k = np.array(placed)
                dx, dy = x[k] - px, y[k] - py
                if boundary == "periodic":
                    dx -= W * np.round(dx / W)
                    dy -= H * np.round(dy / H)
                sig = (radii[k] + r) * (1.0 + gap)
                if np.any(dx * dx + dy * dy < sig * sig):
                    continue
            x[i], y[i] = px, py
            placed.append(i)
            break
        else:
            raise RuntimeError(f"could not place disk {i} (radius {r}) in {max_tries} tries")
    return x, y


def make_case(
    seed, n, *, radius=0.03, radii=None, masses=None, box=(1.0, 1.0), boundary="walls", speed=1.0
):
    """A random system: dict of x, y, vx, vy, radius, mass, box, boundary."""
    rng = np.random.default_rng(seed)
    r = np.full(n, radius) if radii is None else np.asarray(radii, dtype=np.float64)
    m = np.ones(n) if masses is None else np.asarray(masses, dtype=np.float64)
    x, y = random_disks(rng, r, box, boundary)
    vx, vy = rng.normal(0.0, speed, n), rng.normal(0.0, speed, n)
    return dict(x=x, y=y, vx=vx, vy=vy, radius=r, mass=m, box=box, boundary=boundary)


def _naive(case, **kw):
    c = dict(case)
    return naive_run(
        c.pop("x"),
        c.pop("y"),
        c.pop("vx"),
        c.pop("vy"),
        c.pop("radius"),
        c.pop("mass"),
        box=c.pop("box"),
        boundary=c.pop("boundary"),
        **kw,
    )


def _horizon(case, n_events, n_samples=4, **physics):
    """End time T and sample times from the reference's own event list.

    T lies halfway between the reference's events ``n_events`` and ``n_events + 1`` and every
    sample time halfway between two consecutive events, so that no comparison sits on an
    event, where a round-off difference in the event time would decide whether a velocity
    has jumped.
    """
    ev = _naive(case, max_events=n_events + 1, **physics)["events"]
    tt = np.array([0.0] + [e[0] for e in ev])
    assert len(ev) == n_events + 1, "system ran out of events"
    T = 0.5 * (tt[n_events] + tt[n_events + 1])
    picks = np.linspace(0, n_events, n_samples + 1)[1:-1].astype(int)
    samples = [0.5 * (tt[k] + tt[k + 1]) for k in picks]
    return T, samples + [T]


#: Any reference run in the comparisons is cut off after this many events: a guard against
#: inelastic collapse (infinitely many events before t_end), which would hang the test.
GUARD_EVENTS = 5000

#: A horizon is accepted only if a reference run from a start perturbed at the round-off
#: level (2e-16) stays this close to the unperturbed one, so that a mismatch with the engine
#: beyond TOL (10 times wider; the horizons below keep the divergence under ~3e-11, and the
#: engine agrees with the reference to ~1e-11) is a bug, not chaos.
CHAOS_TOL = 1e-10


def chaos_divergence(case, T, seeds=(0, 1), **physics):
    """Largest state difference at T between the reference and round-off-perturbed copies."""
    a = _naive(case, t_end=T, max_events=GUARD_EVENTS, **physics)
    W, H = case["box"]
    L = (W, H) if case["boundary"] == "periodic" else (None, None)
    worst = 0.0
    for s in seeds:
        rng = np.random.default_rng(s)
        c2 = dict(case)
        c2["x"] = case["x"] + 2e-16 * rng.normal(size=case["x"].size)
        c2["vy"] = case["vy"] + 2e-16 * rng.normal(size=case["x"].size)
        if case["boundary"] == "periodic":
            c2["x"] = np.mod(c2["x"], W)
        b = _naive(c2, t_end=T, max_events=GUARD_EVENTS, **physics)
        worst = max(
            worst,
            _diff(a["x"], b["x"], L[0]),
            _diff(a["y"], b["y"], L[1]),
            _diff(a["vx"], b["vx"]),
            _diff(a["vy"], b["vy"]),
        )
    return worst


def _diff(a, b, L=None):
    d = np.asarray(a) - np.asarray(b)
    if L is not None:
        d = d - L * np.round(d / L)
    return float(np.max(np.abs(d))) if d.size else 0.0


def elastic_flags(events, n, tc):
    """For each event of a reference run, whether the TC model made it elastic."""
    t_last = np.full(n, -np.inf)
    flags = []
    for t, kind, i, j in events:
        who = [i, j] if kind == "pair" else [i]
        flags.append(any(t - t_last[k] < tc for k in who))
        for k in who:
            t_last[k] = t
    return flags


# ============================================================================ the reference itself


def test_pair_time_formula():
    # head-on: gap 0.4 - 0.1 closed at relative speed 2
    assert pair_time(0.4, 0.0, -2.0, 0.0, 0.1) == pytest.approx(0.15, rel=1e-15)
    assert pair_time(0.4, 0.0, 2.0, 0.0, 0.1) == math.inf  # receding
    assert pair_time(0.4, 0.5, -1.0, 0.0, 0.1) == math.inf  # passes by
    assert pair_time(0.099, 0.0, -1.0, 0.0, 0.1) == 0.0  # overlap while approaching
    # grazing: impact parameter b, contact when the x-distance is sqrt(sigma^2 - b^2)
    sig, bb, d0 = 0.1, 0.06, 1.0
    assert pair_time(d0, bb, -1.0, 0.0, sig) == pytest.approx(
        d0 - math.sqrt(sig**2 - bb**2), rel=1e-14
    )
    rng = np.random.default_rng(5)
    dx, dy, dvx, dvy = rng.normal(size=(4, 500))
    sig = np.full(500, 0.3)
    vec = _all_pair_times(dx, dy, dvx, dvy, sig)
    sca = np.array([pair_time(*a) for a in zip(dx, dy, dvx, dvy, sig)])
    np.testing.assert_array_equal(vec, sca)


def test_naive_head_on_equal_masses_exchange_velocities():
    r = 0.05
    out = naive_run([0.3, 0.7], [0.5, 0.5], [0.8, -0.3], [0.0, 0.0], r, 1.0, t_end=0.5)
    t_hit = (0.4 - 2 * r) / 1.1
    assert [ev[1:] for ev in out["events"]] == [("pair", 0, 1)]
    assert out["events"][0][0] == pytest.approx(t_hit, rel=1e-14)
    np.testing.assert_allclose(out["vx"], [-0.3, 0.8], rtol=0, atol=1e-15)
    np.testing.assert_allclose(out["vy"], [0.0, 0.0], atol=0)
    x0 = 0.3 + 0.8 * t_hit - 0.3 * (0.5 - t_hit)
    x1 = 0.7 - 0.3 * t_hit + 0.8 * (0.5 - t_hit)
    np.testing.assert_allclose(out["x"], [x0, x1], rtol=0, atol=1e-14)
    assert out["time"] == 0.5
    assert list(out["collisions"]) == [1, 1]
    assert out["pp_collisions"] == 1 and out["wall_collisions"] == 0


@pytest.mark.parametrize("e", [1.0, 0.5, 0.0])
def test_naive_head_on_unequal_masses(e):
    m1, m2, u1, u2 = 1.0, 7.0, 1.0, -0.25
    out = naive_run(
        [0.2, 0.6],
        [0.5, 0.5],
        [u1, u2],
        [0.0, 0.0],
        [0.05, 0.1],
        [m1, m2],
        boundary="open",
        xi=e,
        t_end=0.4,
    )
    v1 = ((m1 - e * m2) * u1 + (1 + e) * m2 * u2) / (m1 + m2)
    v2 = ((m2 - e * m1) * u2 + (1 + e) * m1 * u1) / (m1 + m2)
    np.testing.assert_allclose(out["vx"], [v1, v2], rtol=0, atol=1e-15)
    assert out["pp_collisions"] == 1


def test_naive_oblique_collision_conserves_momentum_and_loses_the_right_energy():
    e = 0.6
    m = np.array([1.0, 3.0])
    vx0, vy0 = np.array([1.0, -0.2]), np.array([0.1, 0.0])
    out = naive_run(
        [0.2, 0.5], [0.5, 0.46], vx0, vy0, [0.05, 0.08], m, boundary="open", xi=e, max_events=1
    )
    ((t, kind, i, j),) = out["events"]
    assert kind == "pair"
    # momentum
    np.testing.assert_allclose(np.sum(m * out["vx"]), np.sum(m * vx0), atol=1e-15)
    np.testing.assert_allclose(np.sum(m * out["vy"]), np.sum(m * vy0), atol=1e-15)
    # energy loss (1 - e^2)/2 mu (dv.n)^2 with n the unit line of centres at contact
    nx, ny = out["x"][1] - out["x"][0], out["y"][1] - out["y"][0]
    dist = math.hypot(nx, ny)
    assert dist == pytest.approx(0.13, rel=1e-14)
    nx, ny = nx / dist, ny / dist
    dvn = (vx0[1] - vx0[0]) * nx + (vy0[1] - vy0[0]) * ny
    mu = m[0] * m[1] / m.sum()
    e0 = 0.5 * np.sum(m * (vx0**2 + vy0**2))
    e1 = 0.5 * np.sum(m * (out["vx"] ** 2 + out["vy"] ** 2))
    assert e0 - e1 == pytest.approx(0.5 * (1 - e * e) * mu * dvn**2, rel=1e-12)
    # the tangential relative velocity is untouched, the normal one is reversed and scaled
    dvn1 = (out["vx"][1] - out["vx"][0]) * nx + (out["vy"][1] - out["vy"][0]) * ny
    assert dvn1 == pytest.approx(-e * dvn, rel=1e-12)


def test_naive_bounce_between_walls_has_period():
    W, r, v = 1.0, 0.1, 0.7
    period = 2 * (W - 2 * r) / v
    out = naive_run([0.35], [0.5], [v], [0.0], r, 1.0, t_end=3 * period)
    np.testing.assert_allclose(out["x"], [0.35], atol=1e-14)
    np.testing.assert_allclose(out["vx"], [v], atol=0)
    assert out["wall_collisions"] == 6
    assert [e[3] for e in out["events"]] == [WALL_RIGHT, WALL_LEFT] * 3
    # the same in y in a taller box
    H = 2.0
    period_y = 2 * (H - 2 * r) / v
    out = naive_run([0.5], [0.35], [0.0], [-v], r, 1.0, box=(1.0, H), t_end=2 * period_y)
    assert [e[3] for e in out["events"]] == [WALL_BOTTOM, WALL_TOP] * 2
    np.testing.assert_allclose(out["y"], [0.35], atol=1e-14)
    np.testing.assert_allclose(out["vy"], [-v], atol=0)


def test_naive_inelastic_wall_scales_both_components():
    ew = 0.8
    out = naive_run([0.5], [0.5], [1.0], [0.3], 0.1, 1.0, xi=0.1, xi_wall=ew, max_events=1)
    assert out["events"][0][1:] == ("wall", 0, WALL_RIGHT)
    assert out["events"][0][0] == pytest.approx(0.4, rel=1e-15)
    np.testing.assert_allclose([out["vx"][0], out["vy"][0]], [-ew * 1.0, ew * 0.3], atol=1e-16)
    # xi_wall defaults to xi
    out = naive_run([0.5], [0.5], [1.0], [0.3], 0.1, 1.0, xi=0.5, max_events=1)
    np.testing.assert_allclose([out["vx"][0], out["vy"][0]], [-0.5, 0.15], atol=1e-16)


def test_naive_tc_model_single_disk():
    # a disk bouncing left-right: hits at t = 0.4, then every 0.8 / |v|
    ew = 0.8
    # tc longer than the time between hits once slowed: only the first hit is inelastic
    out = naive_run([0.5], [0.5], [1.0], [0.0], 0.1, 1.0, xi_wall=ew, tc=1.5, max_events=6)
    assert abs(out["vx"][0]) == pytest.approx(ew, rel=1e-15)
    # tc shorter than any interval: every hit inelastic
    out = naive_run([0.5], [0.5], [1.0], [0.0], 0.1, 1.0, xi_wall=ew, tc=0.5, max_events=6)
    assert abs(out["vx"][0]) == pytest.approx(ew**6, rel=1e-14)
    # tc = 0: TC off
    out = naive_run([0.5], [0.5], [1.0], [0.0], 0.1, 1.0, xi_wall=ew, tc=0.0, max_events=3)
    assert abs(out["vx"][0]) == pytest.approx(ew**3, rel=1e-14)


def test_naive_tc_model_pair_after_wall():
    # disk 0 hits the left wall at t = 0.1 and then disk 1 (at rest) at t = 0.1 + 0.2 = 0.3;
    # with tc = 0.25 the pair collision is elastic, with tc = 0.15 it is not.
    e = 0.5
    for tc, e_pair in ((0.25, 1.0), (0.15, e)):
        out = naive_run(
            [0.2, 0.5],
            [0.5, 0.5],
            [-1.0, 0.0],
            [0.0, 0.0],
            0.1,
            1.0,
            xi=e,
            xi_wall=1.0,
            tc=tc,
            max_events=2,
        )
        kinds = [ev[1] for ev in out["events"]]
        assert kinds == ["wall", "pair"]
        assert out["events"][1][0] == pytest.approx(0.3, rel=1e-14)
        np.testing.assert_allclose(out["vx"], [(1 - e_pair) / 2, (1 + e_pair) / 2], atol=1e-15)
    # the same with the roles of i and j swapped: the recent collider is the second disk
    out = naive_run(
        [0.5, 0.2],
        [0.5, 0.5],
        [0.0, -1.0],
        [0.0, 0.0],
        0.1,
        1.0,
        xi=e,
        xi_wall=1.0,
        tc=0.25,
        max_events=2,
    )
    assert [ev[1:] for ev in out["events"]] == [("wall", 1, WALL_LEFT), ("pair", 0, 1)]
    np.testing.assert_allclose(out["vx"], [1.0, 0.0], atol=1e-15)


def test_naive_periodic_collision_across_the_boundary():
    # disks at x = 0.1 and 0.9 moving apart meet across x = 0 at t = 0.05 and swap velocities;
    # at t = 0.1 they are back where they started, with the velocities reversed.
    out = naive_run(
        [0.1, 0.9], [0.5, 0.5], [-1.0, 1.0], [0.0, 0.0], 0.05, 1.0, boundary="periodic", t_end=0.1
    )
    assert [ev[1:] for ev in out["events"]] == [("pair", 0, 1)]
    assert out["events"][0][0] == pytest.approx(0.05, rel=1e-14)
    np.testing.assert_allclose(out["x"], [0.1, 0.9], atol=1e-14)
    np.testing.assert_allclose(out["vx"], [1.0, -1.0], atol=0)
    # a lone disk crossing the boundary in both directions is wrapped back into the box
    out = naive_run([0.9], [0.05], [0.5], [-0.25], 0.05, 1.0, boundary="periodic", t_end=1.0)
    np.testing.assert_allclose([out["x"][0], out["y"][0]], [0.4, 0.8], atol=1e-14)
    assert out["events"] == []


def test_naive_periodic_collision_after_many_wraps():
    # disk 1 flies (1, 0.1) from (0.5, 0.15) past images of disk 0 (at rest at (0.5, 0.5));
    # in the unwrapped plane it misses the images 1 and 2 boxes to the right and meets the one
    # 3 boxes away, just before t = 3, when (t - 3)^2 + (0.1 t - 0.35)^2 = 0.1^2.  Nine
    # images alone would not see it from the start.
    out = naive_run(
        [0.5, 0.5],
        [0.5, 0.15],
        [0.0, 1.0],
        [0.0, 0.1],
        0.05,
        1.0,
        boundary="periodic",
        max_events=1,
    )
    assert [ev[1:] for ev in out["events"]] == [("pair", 0, 1)]
    a, b, c = 1.01, -6.07, 9.1125  # (t - 3)^2 + (0.1 t - 0.35)^2 - 0.1^2 = a t^2 + b t + c
    assert out["events"][0][0] == pytest.approx(
        (-b - math.sqrt(b * b - 4 * a * c)) / (2 * a), rel=1e-13
    )


def test_naive_open_runs_out_of_events():
    out = naive_run([0.0, 1.0], [0.0, 0.0], [1.0, -1.0], [0.0, 0.0], 0.1, 1.0, boundary="open")
    assert out["pp_collisions"] == 1
    assert out["time"] == pytest.approx(0.4, rel=1e-14)
    out = naive_run(
        [0.0, 1.0], [0.0, 0.0], [1.0, -1.0], [0.0, 0.0], 0.1, 1.0, boundary="open", t_end=3.0
    )
    np.testing.assert_allclose(out["x"], [-2.2, 3.2], atol=1e-14)  # turned at +-0.1, t = 0.4


@pytest.mark.parametrize("boundary", ["walls", "periodic"])
def test_naive_many_disks_conserve_energy_and_never_overlap(boundary):
    case = make_case(11, 30, radius=0.04, boundary=boundary)
    m = case["mass"]
    e0 = 0.5 * np.sum(m * (case["vx"] ** 2 + case["vy"] ** 2))
    p0 = np.array([np.sum(m * case["vx"]), np.sum(m * case["vy"])])
    W, H = case["box"]
    for t_end in (0.05, 0.2, 0.5):
        out = _naive(case, t_end=t_end)
        e1 = 0.5 * np.sum(m * (out["vx"] ** 2 + out["vy"] ** 2))
        assert e1 == pytest.approx(e0, rel=1e-12)
        if boundary == "periodic":
            p1 = np.array([np.sum(m * out["vx"]), np.sum(m * out["vy"])])
            np.testing.assert_allclose(p1, p0, atol=1e-12)
            assert np.all((out["x"] >= 0) & (out["x"] < W) & (out["y"] >= 0) & (out["y"] < H))
        else:
            r = case["radius"]
            assert np.all(out["x"] - r > -1e-12) and np.all(out["x"] + r < W + 1e-12)
            assert np.all(out["y"] - r > -1e-12) and np.all(out["y"] + r < H + 1e-12)
        dx = out["x"][:, None] - out["x"][None, :]
        dy = out["y"][:, None] - out["y"][None, :]
        if boundary == "periodic":
            dx -= W * np.round(dx / W)
            dy -= H * np.round(dy / H)
        sig = case["radius"][:, None] + case["radius"][None, :]
        d = np.hypot(dx, dy) / sig
        np.fill_diagonal(d, np.inf)
        assert d.min() > 1 - 1e-10
        assert out["pp_collisions"] > 0


# ============================================================================ engine vs reference


@pytest.fixture(scope="module")
def engine():
    return eng


def _engine_samples(engine, case, times, engine_opts=None, **physics):
    """Run the engine to times[-1], recording the state (copied) at every sample time."""
    st = engine.make_state(
        case["x"],
        case["y"],
        case["vx"],
        case["vy"],
        case["radius"],
        case["mass"],
        box_width=case["box"][0],
        box_height=case["box"][1],
        boundary=case["boundary"],
    )
    got = []

    def on_sample(t, state, counters):
        got.append((float(t), state.copy(), counters))

    res = engine.run(
        st,
        until_time=times[-1],
        sample_times=list(times),
        on_sample=on_sample,
        **(engine_opts or {}),
        **physics,
    )
    return res, got


def _counter(counters, name):
    """A named counter from an on_sample ``counters`` record (a mapping); it must be there."""
    assert name in counters, f"on_sample counters lack {name!r}: {sorted(counters)}"
    return counters[name]


def _masses_case(seed, n, boundary):
    rng = np.random.default_rng(1000 + seed)
    masses = 10.0 ** rng.uniform(0.0, 3.0, n)  # ratios up to 1e3
    radii = rng.uniform(0.04, 0.08, n)
    return dict(seed=seed, n=n, radii=radii, masses=masses, boundary=boundary)


def _big_disk_case(seed, n, boundary, r_small=0.035, ratio=5.0, mass_big=25.0, n_big=1):
    big = [n // 2] if n_big == 1 else [0, n // 2, n - 1][:n_big]  # not only at the list's ends
    radii = np.full(n, r_small)
    radii[big] = ratio * r_small
    masses = np.ones(n)
    masses[big] = mass_big
    return dict(seed=seed, n=n, radii=radii, masses=masses, boundary=boundary)


# (name, case kwargs, number of reference events to T, physics).  The systems are fairly dense
# (area fractions 0.15 to 0.35): a shorter mean free path means less amplification of
# round-off per collision, hence more events before chaos wins.
CASES = [
    ("walls-2", dict(seed=1, n=2, radius=0.2), 30, {}),
    ("walls-5", dict(seed=2, n=5, radius=0.15), 50, {}),
    ("walls-20", dict(seed=3, n=20, radius=0.07), 100, {}),
    ("walls-40", dict(seed=4, n=40, radius=0.05), 160, {}),
    ("walls-rect", dict(seed=5, n=20, radius=0.07, box=(2.0, 0.7)), 80, {}),
    ("periodic-3", dict(seed=16, n=3, radius=0.15, boundary="periodic"), 10, {}),
    ("periodic-5", dict(seed=6, n=5, radius=0.14, boundary="periodic"), 20, {}),
    ("periodic-10", dict(seed=7, n=10, radius=0.09, boundary="periodic"), 30, {}),
    ("periodic-30", dict(seed=8, n=30, radius=0.055, boundary="periodic"), 80, {}),
    ("periodic-rect", dict(seed=9, n=25, radius=0.06, box=(1.5, 0.8), boundary="periodic"), 60, {}),
    ("open-8", dict(seed=10, n=8, radius=0.08, boundary="open"), None, {}),
    ("xi0.7-walls", dict(seed=11, n=25, radius=0.06), 140, dict(xi=0.7, xi_wall=0.9)),
    ("xi0.7-periodic", dict(seed=12, n=25, radius=0.06, boundary="periodic"), 80, dict(xi=0.7)),
    ("tc-walls", dict(seed=13, n=25, radius=0.06), 120, dict(xi=0.5, tc=0.05)),
    (
        "tc-periodic",
        dict(seed=14, n=25, radius=0.06, boundary="periodic"),
        80,
        dict(xi=0.5, tc=0.03),
    ),
    ("tc-wall-only", dict(seed=15, n=12, radius=0.08), 60, dict(xi=1.0, xi_wall=0.6, tc=0.2)),
    ("masses-walls", _masses_case(21, 20, "walls"), 30, {}),
    ("masses-periodic", _masses_case(22, 20, "periodic"), 30, {}),
    ("masses-inelastic", _masses_case(23, 20, "walls"), 70, dict(xi=0.8, xi_wall=0.7)),
    ("radii-1to5", dict(seed=24, n=30, radii=np.linspace(0.015, 0.075, 30)), 100, {}),
    ("bigdisk-walls", _big_disk_case(25, 40, "walls"), 100, {}),
    ("bigdisk-periodic", _big_disk_case(26, 40, "periodic"), 50, {}),
    ("bigdisk-heavy", _big_disk_case(27, 40, "walls", mass_big=1e3), 100, {}),
    ("bigdisk-tc", _big_disk_case(28, 40, "walls"), 100, dict(xi=0.5, tc=0.02)),
    ("bigdisk-two", _big_disk_case(29, 36, "walls", r_small=0.03, n_big=2), 70, {}),
    ("walls-40-finegrid", dict(seed=4, n=40, radius=0.05), 160, {}),
    ("walls-20-nogrid", dict(seed=3, n=20, radius=0.07), 100, {}),
]


#: Engine-only options per case.  With the default cell factor the engine refuses periodic
#: boxes holding fewer than ~10 disks (see test_engine_small_periodic_system_runs).
#: The last two run the same systems as walls-40 and walls-20 with a finer grid (more cell
#: crossings) and with no grid at all.
ENGINE_OPTS = {
    "periodic-3": dict(cell_factor=0.3),
    "periodic-5": dict(cell_factor=0.3),
    "walls-40-finegrid": dict(cell_factor=0.4),
    "walls-20-nogrid": dict(use_grid=False),
}


@pytest.mark.parametrize("name,kw,n_events,physics", CASES, ids=[c[0] for c in CASES])
def test_engine_matches_naive(engine, name, kw, n_events, physics):
    case = make_case(**kw)
    if n_events is None:  # open: run past the last event
        ev = _naive(case, **physics)["events"]
        assert len(ev) > 2
        T = ev[-1][0] + 1.0
        times = [0.5 * (ev[0][0] + ev[1][0]), 0.5 * (ev[-2][0] + ev[-1][0]), T]
    else:
        T, times = _horizon(case, n_events, **physics)
    assert chaos_divergence(case, T, **physics) < CHAOS_TOL, "horizon too long: shorten it"
    res, got = _engine_samples(engine, case, times, ENGINE_OPTS.get(name), **physics)
    assert [g[0] for g in got] == pytest.approx(times, rel=0, abs=0)

    W, H = case["box"]
    L = (W, H) if case["boundary"] == "periodic" else (None, None)
    for t, st, counters in got:
        ref = _naive(case, t_end=t, max_events=GUARD_EVENTS, **physics)
        where = f"{name} at t={t:.6g} ({len(ref['events'])} reference events)"
        assert st.time == t, where
        assert _diff(st.x, ref["x"], L[0]) < TOL, where
        assert _diff(st.y, ref["y"], L[1]) < TOL, where
        assert _diff(st.vx, ref["vx"]) < TOL, where
        assert _diff(st.vy, ref["vy"]) < TOL, where
        if case["boundary"] == "periodic":
            assert np.all((st.x >= 0) & (st.x < W) & (st.y >= 0) & (st.y < H)), where
        for cname in ("pp_collisions", "wall_collisions"):
            assert int(_counter(counters, cname)) == ref[cname], f"{where}: {cname}"

    ref = _naive(case, t_end=T, max_events=GUARD_EVENTS, **physics)
    assert res.state.time == T
    assert _diff(res.state.x, ref["x"], L[0]) < TOL
    assert _diff(res.state.y, ref["y"], L[1]) < TOL
    assert _diff(res.state.vx, ref["vx"]) < TOL
    assert _diff(res.state.vy, ref["vy"]) < TOL
    assert int(res.pp_collisions) == ref["pp_collisions"]
    assert int(res.wall_collisions) == ref["wall_collisions"]
    np.testing.assert_array_equal(np.asarray(res.collisions), ref["collisions"])
    # the inputs are untouched
    fresh = make_case(**kw)
    for k in ("x", "y", "vx", "vy"):
        np.testing.assert_array_equal(case[k], fresh[k])


def test_tc_cases_exercise_both_branches():
    """The TC cases above must contain both elastic (recent) and inelastic collisions."""
    for name, kw, n_events, physics in CASES:
        if physics.get("tc", 0.0) > 0:
            case = make_case(**kw)
            ev = _naive(case, max_events=n_events, **physics)["events"]
            flags = elastic_flags(ev, kw["n"], physics["tc"])
            assert 0.1 < np.mean(flags) < 0.9, (name, np.mean(flags))
            if name != "tc-wall-only":
                pair_flags = [f for f, e in zip(flags, ev) if e[1] == "pair"]
                assert any(pair_flags) and not all(pair_flags), name


def test_engine_max_events_matches_naive(engine):
    # the engine's max_events counts every event it pops (cell crossings and stale entries
    # too), so the reference is compared at the time the engine stopped
    case = make_case(seed=31, n=15, radius=0.05)
    st = engine.make_state(
        case["x"], case["y"], case["vx"], case["vy"], case["radius"], case["mass"], boundary="walls"
    )
    res = engine.run(st, xi=0.8, max_events=57)
    assert res.stop_reason == "max_events" and int(res.events) == 57
    # a hair past the stop, in case the engine's last event is a collision: the reference's
    # clock (a sum of steps) may be an ulp behind the engine's
    ref = _naive(case, t_end=res.state.time * (1 + 1e-12), xi=0.8)
    assert int(res.pp_collisions) == ref["pp_collisions"]
    assert int(res.wall_collisions) == ref["wall_collisions"]
    assert _diff(res.state.vx, ref["vx"]) < TOL
    assert _diff(res.state.vy, ref["vy"]) < TOL
    assert _diff(res.state.x, ref["x"]) < TOL
    assert _diff(res.state.y, ref["y"]) < TOL


def test_engine_open_samples_after_the_last_event(engine):
    """Two disks scatter once at t = 0.4; samples after that are free flight."""
    st = engine.make_state(
        [0.0, 1.0], [0.0, 0.0], [1.0, -1.0], [0.0, 0.0], 0.1, 1.0, boundary="open"
    )
    got = []
    res = engine.run(
        st,
        until_time=3.0,
        sample_times=[0.2, 0.5, 2.0, 3.0],
        on_sample=lambda t, s, c: got.append((t, s.x.copy(), c["pp_collisions"])),
    )
    assert res.state.time == 3.0
    np.testing.assert_allclose(res.state.x, [-2.2, 3.2], atol=1e-14)
    assert [g[0] for g in got] == [0.2, 0.5, 2.0, 3.0]
    for t, x, pp in got:
        ref = naive_run(
            [0.0, 1.0], [0.0, 0.0], [1.0, -1.0], [0.0, 0.0], 0.1, 1.0, boundary="open", t_end=t
        )
        np.testing.assert_allclose(x, ref["x"], atol=1e-14)
        assert pp == ref["pp_collisions"]


@pytest.mark.parametrize("n", [3, 9])
def test_engine_small_periodic_system_runs(engine, n):
    """A periodic box with a few small disks is a valid input and must run as is."""
    case = make_case(seed=40 + n, n=n, radius=0.01, boundary="periodic")
    st = engine.make_state(
        case["x"],
        case["y"],
        case["vx"],
        case["vy"],
        case["radius"],
        case["mass"],
        boundary="periodic",
    )
    res = engine.run(st, until_time=0.5)
    ref = _naive(case, t_end=0.5)
    assert _diff(res.state.x, ref["x"], 1.0) < TOL and _diff(res.state.y, ref["y"], 1.0) < TOL
    assert _diff(res.state.vx, ref["vx"]) < TOL and _diff(res.state.vy, ref["vy"]) < TOL

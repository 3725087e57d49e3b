"""A plain, slow, obviously-right reference simulator for hard disks (numpy only, no numba).

It exists to check the fast engine state by state (``tests/test_vs_naive.py``), in the spirit of
stumpy's ``tests/naive.py``: no cells, no event queue, no local clocks.  At every event it

1. predicts, from scratch, the time of every pair collision and every wall collision,
2. takes the earliest one,
3. advances *every* disk along its straight line to that time (one global clock),
4. applies the collision rule to the disk(s) taking part.

That is O(N^2) work per event, which is fine for the few dozen disks the tests use.

Physics
-------
* Pair collision of ``i`` and ``j`` at contact, ``dx = x_j - x_i``, ``dv = v_j - v_i``::

      v_i' = v_i + (1+e) m_j/(m_i+m_j) (dv.dx)/(dx.dx) dx
      v_j' = v_j - (1+e) m_i/(m_i+m_j) (dv.dx)/(dx.dx) dx

* Walls (``boundary="walls"``, box [0, W] x [0, H]): a disk touching a wall while moving into it
  has its normal velocity reversed and both components scaled by ``e_w``:
  ``v -> e_w (-v_n, v_t)``.
* TC model (Luding & McNamara 1998): a collision uses ``e = 1`` instead of ``xi`` (``xi_wall``)
  when any disk taking part had its previous collision (pair or wall) less than ``tc`` ago.
* ``"periodic"``: both directions; minimum image; positions kept in [0, W) x [0, H).
  Pair times are taken over the 9 image shifts (-1, 0, 1)^2 of each pair.  That sees every
  collision closer than one box length, so when the earliest one found is farther away
  than a safe step, everybody is moved on by that step (no event) and the search repeats.
* ``"periodic_x"``: periodic in x (3 image shifts), walls at the bottom and the top.
* ``"open"``: no boundary at all.
* Gravity ``g`` along −y: every disk moves on its parabola x + v_x t, y + v_y t − g t²/2,
  v_y − g t (one global clock, as for the straight lines).  Pair times are unchanged (the
  relative motion is a straight line); the floor and the ceiling are reached at the roots of
  the quadratic, taken here with the textbook formula (the engine uses the stable forms).
"""

from __future__ import annotations

import math

import numpy as np

#: Wall numbering used in the event list: ("wall", i, WALL_*).
WALL_LEFT, WALL_RIGHT, WALL_BOTTOM, WALL_TOP = 0, 1, 2, 3


def pair_time(dx, dy, dvx, dvy, sigma):
    """Time until two disks at separation (dx, dy) with relative velocity (dvx, dvy) touch.

    Returns ``inf`` when they do not approach or miss each other.  Scalar version, kept for
    reading and for the tests; :func:`_all_pair_times` is the same formula on arrays.
    """
    b = dx * dvx + dy * dvy
    if b >= 0.0:
        return math.inf
    c = dx * dx + dy * dy - sigma * sigma
    if c < 0.0:  # overlapping by round-off while approaching: collide now
        return 0.0
    a = dvx * dvx + dvy * dvy
    disc = b * b - a * c
    if disc <= 0.0:
        return math.inf
    return c / (-b + math.sqrt(disc))


def _all_pair_times(dx, dy, dvx, dvy, sigma):
    """:func:`pair_time` on arrays."""
    b = dx * dvx + dy * dvy
    c = dx * dx + dy * dy - sigma * sigma
    a = dvx * dvx + dvy * dvy
    disc = b * b - a * c
    t = np.full(b.shape, np.inf)
    hit = (b < 0.0) & (disc > 0.0)
    with np.errstate(divide="ignore", invalid="ignore"):
        t[hit] = c[hit] / (-b[hit] + np.sqrt(disc[hit]))
    t[(b < 0.0) & (c < 0.0)] = 0.0
    return t


def _wrap(x, L):
    """Map x into [0, L)."""
    x = np.mod(x, L)
    x[x >= L] -= L  # np.mod(-1e-18, 1.0) == 1.0
    return x


def _min_image(d, L):
    return d - L * np.round(d / L)


def _gravity_wall_times(y, vy, r, H, g):
    """(bottom, top) times under gravity g: the smallest positive roots of
    y + vy t − g t²/2 = r (resp. H − r), textbook formula."""
    n = y.shape[0]
    bottom = np.full(n, np.inf)
    top = np.full(n, np.inf)
    for k in range(n):
        h = y[k] - r[k]
        # g/2 t² − vy t − h = 0: positive root (vy + sqrt(vy² + 2 g h)) / g
        if h <= 0.0 and vy[k] <= 0.0:
            bottom[k] = 0.0
        else:
            bottom[k] = (vy[k] + math.sqrt(max(vy[k] ** 2 + 2.0 * g * max(h, 0.0), 0.0))) / g
        hc = H - r[k] - y[k]
        if vy[k] > 0.0:
            d = vy[k] ** 2 - 2.0 * g * hc
            if hc <= 0.0:
                top[k] = 0.0
            elif d >= 0.0:
                top[k] = (vy[k] - math.sqrt(d)) / g
    return bottom, top


def wall_times(x, y, vx, vy, r, W, H, g=0.0, side_walls=True):
    """(N, 4) array: time until each disk hits the left, right, bottom, top wall (inf if never)."""
    n = x.shape[0]
    t = np.full((n, 4), np.inf)
    if g > 0.0:
        if side_walls:
            t[:, :2] = wall_times(x, y, vx, vy, r, W, H)[:, :2]
        t[:, WALL_BOTTOM], t[:, WALL_TOP] = _gravity_wall_times(y, vy, r, H, g)
        return t
    if not side_walls:
        t[:, 2:] = wall_times(x, y, vx, vy, r, W, H)[:, 2:]
        return t
    with np.errstate(divide="ignore", invalid="ignore"):
        m = vx < 0
        t[m, WALL_LEFT] = np.maximum((x[m] - r[m]) / -vx[m], 0.0)
        m = vx > 0
        t[m, WALL_RIGHT] = np.maximum((W - r[m] - x[m]) / vx[m], 0.0)
        m = vy < 0
        t[m, WALL_BOTTOM] = np.maximum((y[m] - r[m]) / -vy[m], 0.0)
        m = vy > 0
        t[m, WALL_TOP] = np.maximum((H - r[m] - y[m]) / vy[m], 0.0)
    return t


def naive_run(
    x,
    y,
    vx,
    vy,
    radius,
    mass,
    *,
    box=(1.0, 1.0),
    boundary="walls",
    xi=1.0,
    xi_wall=None,
    tc=0.0,
    t_end=None,
    max_events=None,
    time=0.0,
    gravity=0.0,
):
    """Run the reference simulation.

    Stops at ``t_end`` (all disks advanced exactly to it), after ``max_events`` events, or when
    no event is left (possible only for ``boundary="open"``), whichever comes first.

    Returns a dict with the final ``x, y, vx, vy`` (copies), ``time``, ``events`` (a list of
    ``(t, kind, i, j)`` with ``kind`` ``"pair"`` (``i < j``) or ``"wall"`` (``j`` one of
    ``WALL_LEFT, WALL_RIGHT, WALL_BOTTOM, WALL_TOP``)), per-disk pair-collision counts
    ``collisions``, and the totals ``pp_collisions`` and ``wall_collisions``.
    """
    if boundary not in ("walls", "periodic", "open", "periodic_x"):
        raise ValueError(f"unknown boundary {boundary!r}")
    x = np.array(x, dtype=np.float64).reshape(-1)
    n = x.shape[0]

    def arr(a):
        a = np.array(a, dtype=np.float64)
        return np.full(n, float(a)) if a.ndim == 0 else a.reshape(-1).copy()

    y, vx, vy, r, m = arr(y), arr(vx), arr(vy), arr(radius), arr(mass)
    W, H = float(box[0]), float(box[1])
    xi = float(xi)
    xi_wall = xi if xi_wall is None else float(xi_wall)
    tc = float(tc)
    t = float(time)
    g = float(gravity)
    if boundary == "periodic":
        x, y = _wrap(x, W), _wrap(y, H)
    if boundary == "periodic_x":
        x = _wrap(x, W)

    def advance(x, y, vy, dt):
        """Every disk moved on by dt; (x, y, vy)."""
        x = x + vx * dt
        if g > 0.0:
            y, vy = y + (vy - 0.5 * g * dt) * dt, vy - g * dt
        else:
            y = y + vy * dt
        if boundary == "periodic":
            x, y = _wrap(x, W), _wrap(y, H)
        elif boundary == "periodic_x":
            x = _wrap(x, W)
        return x, y, vy

    t_last = np.full(n, -np.inf)  # time of each disk's previous collision (TC model)
    collisions = np.zeros(n, dtype=np.int64)
    events = []
    pp = wall = 0

    I, J = np.triu_indices(n, k=1)
    sigma = r[I] + r[J]
    if boundary == "periodic":
        shifts = [(sx * W, sy * H) for sx in (-1, 0, 1) for sy in (-1, 0, 1)]
    elif boundary == "periodic_x":
        shifts = [(sx * W, 0.0) for sx in (-1, 0, 1)]
    else:
        shifts = [(0.0, 0.0)]

    while max_events is None or len(events) < max_events:
        # ---- 1. predict everything from scratch
        dx0, dy0 = x[J] - x[I], y[J] - y[I]
        dvx, dvy = vx[J] - vx[I], vy[J] - vy[I]
        tp = np.full(I.shape, np.inf)
        for sx, sy in shifts:
            tp = np.minimum(tp, _all_pair_times(dx0 + sx, dy0 + sy, dvx, dvy, sigma))
        if boundary in ("walls", "periodic_x"):
            tw = wall_times(x, y, vx, vy, r, W, H, g, side_walls=boundary == "walls")
        else:
            tw = np.full((n, 4), np.inf)

        # ---- 2. the earliest event
        k_pair = int(np.argmin(tp)) if tp.size else -1
        dt_pair = tp[k_pair] if tp.size else np.inf
        k_wall = int(np.argmin(tw))
        dt_wall = tw.flat[k_wall]
        dt = min(dt_pair, dt_wall)

        # Periodic: the 9 images only see collisions closer than one box length.  Positions
        # are in [0, W), so every image not checked is at least W (resp. H) away along x (y);
        # relative speeds are at most 2 vmax, so nothing is missed before t_safe.  If the
        # earliest collision found is later, just move everybody on by t_safe and look again.
        no_event = False
        if boundary in ("periodic", "periodic_x"):
            vmax = math.sqrt(float(np.max(vx * vx + vy * vy)))
            side = min(W, H) if boundary == "periodic" else W
            if vmax > 0.0:
                t_safe = (side - 2.0 * float(r.max())) / (2.0 * vmax)
                if dt > t_safe:
                    dt, no_event = t_safe, True

        if t_end is not None and t + dt > t_end:
            dt = t_end - t
            x, y, vy = advance(x, y, vy, dt)
            t = float(t_end)
            break
        if not math.isfinite(dt):
            break  # nothing will ever happen again
        if no_event:
            x, y, vy = advance(x, y, vy, dt)
            t = t + dt
            continue

        # ---- 3. advance every disk to the event
        x, y, vy = advance(x, y, vy, dt)
        t = t + dt

        # ---- 4. collide
        if dt_pair <= dt_wall:
            i, j = int(I[k_pair]), int(J[k_pair])
            ddx, ddy = x[j] - x[i], y[j] - y[i]
            if boundary == "periodic":
                ddx, ddy = _min_image(ddx, W), _min_image(ddy, H)
            elif boundary == "periodic_x":
                ddx = _min_image(ddx, W)
            elastic = (t - t_last[i] < tc) or (t - t_last[j] < tc)
            e = 1.0 if elastic else xi
            dvx_ij, dvy_ij = vx[j] - vx[i], vy[j] - vy[i]
            f = (1.0 + e) * (dvx_ij * ddx + dvy_ij * ddy) / (ddx * ddx + ddy * ddy)
            mi, mj = m[i], m[j]
            vx[i] += f * mj / (mi + mj) * ddx
            vy[i] += f * mj / (mi + mj) * ddy
            vx[j] -= f * mi / (mi + mj) * ddx
            vy[j] -= f * mi / (mi + mj) * ddy
            t_last[i] = t_last[j] = t
            collisions[i] += 1
            collisions[j] += 1
            pp += 1
            events.append((float(t), "pair", i, j))
        else:
            i, w = divmod(k_wall, 4)
            elastic = t - t_last[i] < tc
            e = 1.0 if elastic else xi_wall
            if w in (WALL_LEFT, WALL_RIGHT):
                vx[i], vy[i] = -e * vx[i], e * vy[i]
            else:
                vx[i], vy[i] = e * vx[i], -e * vy[i]
            t_last[i] = t
            wall += 1
            events.append((float(t), "wall", i, w))

    return dict(
        x=x.copy(),
        y=y.copy(),
        vx=vx.copy(),
        vy=vy.copy(),
        time=float(t),
        events=events,
        collisions=collisions,
        pp_collisions=pp,
        wall_collisions=wall,
    )

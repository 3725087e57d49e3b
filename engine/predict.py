"""Prediction of event times: pair contact, wall contact, cell crossing.

All functions take positions at a common time and return the delay until the event (``inf``
when there is none); they never return a negative delay, so no event is scheduled in the past.

Pair contact (Bannerman, Strobl, Formella & Pöschel 2014, Comput. Part. Mech. 1, 191,
arXiv:1211.6718).  With Δx = x_j − x_i, Δv = v_j − v_i, σ = r_i + r_j, the contact condition
|Δx + Δv t|² = σ² is a·t² + 2b·t + c = 0 with a = Δv·Δv, b = Δx·Δv, c = Δx·Δx − σ².  A collision
needs b < 0 (approaching) and d = b² − a·c > 0; the earlier root is then written

    t = c / (−b + √d)

which, since −b > 0, has no cancellation (the textbook −(b + √d)/a loses every digit for
grazing and for slow pairs).  A pair that round-off leaves touching or overlapping (c ≤ 0) and
that approaches (b < 0) collides now (t = 0); one that recedes never does.
"""

from __future__ import annotations

import math

from numba import njit

INF = math.inf


@njit(cache=True, inline="always")
def pair_time(dx, dy, dvx, dvy, sigma, horizon):
    """Delay until |Δx + Δv t| = σ when it is below ``horizon`` (pass inf for any), else inf.

    Stable form, see the module docstring. The root satisfies t = c/(−b + √d) ≥ c/(−2b)
    because √d ≤ −b when c > 0, so a pair with c ≥ −2b·horizon cannot beat the best event
    found so far and the square root and the division are skipped. Most candidates in a
    neighbourhood scan end here.
    """
    b = dx * dvx + dy * dvy
    if b >= 0.0:
        return INF
    c = dx * dx + dy * dy - sigma * sigma
    if c <= 0.0:
        return 0.0
    if c >= -2.0 * b * horizon:
        return INF
    a = dvx * dvx + dvy * dvy
    d = b * b - a * c
    if d <= 0.0:
        return INF
    return c / (-b + math.sqrt(d))


@njit(cache=True, inline="always")
def wall_time_1d(x, v, r, lo, hi):
    """Delay until a disk of radius r at x moving at v touches the wall at lo or hi.

    Returns (delay, side) with side 0 for lo, 1 for hi.  A disk already touching (or, by
    round-off, past) the wall it moves into hits it now.
    """
    if v < 0.0:
        gap = x - r - lo
        if gap <= 0.0:
            return 0.0, 0
        return gap / (-v), 0
    if v > 0.0:
        gap = hi - r - x
        if gap <= 0.0:
            return 0.0, 1
        return gap / v, 1
    return INF, 0


@njit(cache=True, inline="always")
def cross_time_1d(x, v, cell, width):
    """Delay until the centre at x leaves cell ``cell`` of the given width, and the direction.

    Returns (delay, dir) with dir −1 or +1.  Clamped at 0: a centre that round-off placed
    just outside its nominal cell crosses now.
    """
    if v > 0.0:
        t = ((cell + 1) * width - x) / v
        return (t if t > 0.0 else 0.0), 1
    if v < 0.0:
        t = (cell * width - x) / v
        return (t if t > 0.0 else 0.0), -1
    return INF, 0


# ============================================================================= gravity
#
# Uniform gravity g > 0 along −y: y(τ) = y + v τ − g τ²/2.  Reaching a level a distance h
# above (below) the centre is a quadratic; each root is written in the form without
# cancellation (the sign of v decides which):
#
#   below, h ≥ 0:   τ = 2h/(√(v² + 2gh) − v)  for v < 0,   (v + √(v² + 2gh))/g  for v ≥ 0
#   above, h ≥ 0:   reached only if v > 0 and v² ≥ 2gh:   τ = 2h/(v + √(v² − 2gh))
#
# (engine.md, Gravity).  A disk turns back at v²/2g above its centre, possibly before the
# top of its cell or the ceiling.


@njit(cache=True, inline="always")
def _fall_time(h, v, g):
    """Delay until a centre moving at v under gravity g first drops by h (h > 0)."""
    s = math.sqrt(v * v + 2.0 * g * h)
    if v < 0.0:
        return 2.0 * h / (s - v)
    return (v + s) / g


@njit(cache=True, inline="always")
def _rise_time(h, v, g):
    """Delay until a centre moving at v under gravity g rises by h (h > 0), inf if it turns
    back first."""
    if v <= 0.0:
        return INF
    d = v * v - 2.0 * g * h
    if d < 0.0:
        return INF
    return 2.0 * h / (v + math.sqrt(d))


@njit(cache=True, inline="always")
def _leave_band(y, v, g, bottom, top):
    """Delay until a centre at y moving at v under gravity g reaches ``top`` (if it gets there
    before turning back) or else ``bottom``: (delay, 1 top or 0 bottom).  A centre at or past
    a level it moves towards reaches it now."""
    ht = top - y
    if v > 0.0:
        if ht <= 0.0:
            return 0.0, 1
        t = _rise_time(ht, v, g)
        if t < INF:
            return t, 1
    hb = y - bottom
    if hb <= 0.0:
        if v <= 0.0:
            return 0.0, 0
        return 2.0 * v / g, 0  # leaves the level and falls back to it
    return _fall_time(hb, v, g), 0


@njit(cache=True, inline="always")
def floor_ceiling_time(y, v, r, g, lo, hi):
    """Delay until a disk of radius r at height y moving at v under gravity g touches the floor
    at lo or the ceiling at hi: (delay, side), side 0 floor, 1 ceiling."""
    return _leave_band(y, v, g, lo + r, hi - r)


@njit(cache=True, inline="always")
def cross_time_gravity(y, v, g, cell, width):
    """:func:`cross_time_1d` along y under gravity g: (delay, dir), dir +1 through the top of
    the cell (if the disk gets there before turning back), else −1 through its bottom."""
    t, up = _leave_band(y, v, g, cell * width, (cell + 1) * width)
    return t, 2 * up - 1

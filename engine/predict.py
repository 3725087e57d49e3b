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


@njit(cache=True, error_model="numpy")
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


@njit(cache=True, error_model="numpy")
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


@njit(cache=True, error_model="numpy")
def cross_time_1d(x, v, cell, width):
    """Delay until the centre at x leaves cell ``cell`` of the given width, and the direction.

    Returns (delay, dir) with dir −1 or +1.  Clamped at 0: a centre that round-off placed
    just outside its nominal cell crosses now.  One formula for either direction, the edge
    chosen by a select: the sign of v is a coin toss for the branch predictor.
    """
    if v == 0.0:
        return INF, 0
    up = v > 0.0
    t = ((cell + 1 if up else cell) * width - x) / v
    return (t if t > 0.0 else 0.0), (1 if up else -1)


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


@njit(cache=True, error_model="numpy")
def _fall_time(h, v, g):
    """Delay until a centre moving at v under gravity g first drops by h (h > 0)."""
    s = math.sqrt(v * v + 2.0 * g * h)
    if v < 0.0:
        return 2.0 * h / (s - v)
    return (v + s) / g


@njit(cache=True, error_model="numpy")
def _rise_time(h, v, g):
    """Delay until a centre moving at v under gravity g rises by h (h > 0), inf if it turns
    back first."""
    if v <= 0.0:
        return INF
    d = v * v - 2.0 * g * h
    if d < 0.0:
        return INF
    return 2.0 * h / (v + math.sqrt(d))


@njit(cache=True, error_model="numpy")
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


@njit(cache=True, error_model="numpy")
def floor_ceiling_time(y, v, r, g, lo, hi):
    """Delay until a disk of radius r at height y moving at v under gravity g touches the floor
    at lo or the ceiling at hi: (delay, side), side 0 floor, 1 ceiling."""
    return _leave_band(y, v, g, lo + r, hi - r)


@njit(cache=True, error_model="numpy")
def cross_time_gravity(y, v, g, cell, width):
    """:func:`cross_time_1d` along y under gravity g: (delay, dir), dir +1 through the top of
    the cell (if the disk gets there before turning back), else −1 through its bottom."""
    t, up = _leave_band(y, v, g, cell * width, (cell + 1) * width)
    return t, 2 * up - 1


# ============================================================================= resting
#
# A disk at rest (engine.loop, the resting mechanism) feels no gravity, so against a falling
# one the relative motion is a parabola, d(τ) = d + w τ + ½ a τ² ŷ, and contact
# |d(τ)|² = σ² is the quartic
#
#   f(τ) = A τ⁴ + B τ³ + C τ² + D τ + E,
#   A = a²/4, B = a w_y, C = w·w + a d_y, D = 2 d·w, E = d·d − σ².
#
# Its first root from above is found inside one interval of monotonicity: the real roots
# of the cubic f'(τ) cut [0, ∞) into pieces on which f is monotone; the first piece whose
# right end has f < 0 brackets the root, which Newton's method with bisection as a guard
# finds to the last bits.  After the last critical point f only grows, so a pair that has
# not met by then never does.


@njit(cache=True, inline="always")
def _quartic(t, a4, a3, a2, a1, a0):
    return (((a4 * t + a3) * t + a2) * t + a1) * t + a0


@njit(cache=True)
def _cubic_roots(c3, c2, c1, c0):
    """Real roots of c3 x³ + c2 x² + c1 x + c0 (c3 > 0), sorted, as (n, r0, r1, r2), each
    polished by two Newton steps (the trigonometric and Cardano forms lose digits near double
    roots; a root is only used to split [0, ∞) into monotone pieces)."""
    p = c2 / c3
    q = c1 / c3
    r = c0 / c3
    Q = (p * p - 3.0 * q) / 9.0
    R = (2.0 * p * p * p - 9.0 * p * q + 27.0 * r) / 54.0
    r0 = r1 = r2 = INF
    if R * R < Q * Q * Q:
        th = math.acos(max(-1.0, min(1.0, R / math.sqrt(Q * Q * Q))))
        s = -2.0 * math.sqrt(Q)
        r0 = s * math.cos(th / 3.0) - p / 3.0
        r1 = s * math.cos((th + 2.0 * math.pi) / 3.0) - p / 3.0
        r2 = s * math.cos((th - 2.0 * math.pi) / 3.0) - p / 3.0
        n = 3
    else:
        Aa = -math.copysign(1.0, R) * (abs(R) + math.sqrt(R * R - Q * Q * Q)) ** (1.0 / 3.0)
        Bb = Q / Aa if Aa != 0.0 else 0.0
        r0 = Aa + Bb - p / 3.0
        n = 1
    for k in range(n):
        x = r0 if k == 0 else (r1 if k == 1 else r2)
        for _ in range(2):
            fx = ((x + p) * x + q) * x + r
            dfx = (3.0 * x + 2.0 * p) * x + q
            if dfx != 0.0:
                x -= fx / dfx
        if k == 0:
            r0 = x
        elif k == 1:
            r1 = x
        else:
            r2 = x
    if n == 3:  # sort three
        if r0 > r1:
            r0, r1 = r1, r0
        if r1 > r2:
            r1, r2 = r2, r1
        if r0 > r1:
            r0, r1 = r1, r0
    return n, r0, r1, r2


@njit(cache=True)
def _bracketed_root(lo, hi, a4, a3, a2, a1, a0):
    """The root of the quartic in [lo, hi], where f(lo) >= 0 > f(hi) and f is monotone."""
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        fm = _quartic(mid, a4, a3, a2, a1, a0)
        dfm = ((4.0 * a4 * mid + 3.0 * a3) * mid + 2.0 * a2) * mid + a1
        # a Newton step from the midpoint, kept only if it stays inside the bracket
        if fm >= 0.0:
            lo = mid
        else:
            hi = mid
        if dfm != 0.0:
            tn = mid - fm / dfm
            if lo < tn < hi:
                fn = _quartic(tn, a4, a3, a2, a1, a0)
                if fn >= 0.0:
                    lo = tn
                else:
                    hi = tn
        if not (hi - lo > 4.0e-16 * hi):
            break
    return lo


@njit(cache=True)
def pair_time_accel(dx, dy, dvx, dvy, ay, sigma, horizon):
    """Delay until |Δx + Δv τ + ½ a_y τ² ŷ| = σ when below ``horizon``, else inf (a pair of
    one resting and one falling disk; see above).  A pair touching or overlapping (E ≤ 0)
    collides now if it approaches (D < 0, or D = 0 with C < 0: pulled together)."""
    a4 = 0.25 * ay * ay
    a3 = ay * dvy
    a2 = dvx * dvx + dvy * dvy + ay * dy
    a1 = 2.0 * (dx * dvx + dy * dvy)
    a0 = dx * dx + dy * dy - sigma * sigma
    if a0 <= 0.0:
        if a1 < 0.0 or (a1 == 0.0 and a2 < 0.0):
            return 0.0
        a0 = 0.0  # touching and parting (round-off may say overlapping): the next meeting
    # a lower bound on |d(τ)| − σ: no contact while σ-gap > |w| τ + |a| τ²/2
    gap = math.sqrt(dx * dx + dy * dy) - sigma
    if gap > 0.0 and horizon < INF:
        w = math.sqrt(dvx * dvx + dvy * dvy)
        if gap > (w + 0.5 * abs(ay) * horizon) * horizon:
            return INF
    n, c0, c1, c2 = _cubic_roots(4.0 * a4, 3.0 * a3, 2.0 * a2, a1)
    lo = 0.0
    for k in range(n):
        c = c0 if k == 0 else (c1 if k == 1 else c2)
        if c <= lo:
            continue
        if c >= horizon:
            c = horizon
        if _quartic(c, a4, a3, a2, a1, a0) < 0.0:
            return _bracketed_root(lo, c, a4, a3, a2, a1, a0)
        if c >= horizon:
            return INF
        lo = c
    return INF

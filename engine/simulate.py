"""The Python face of the engine: validate, build the arrays, run the loop in chunks.

:func:`run` is what the command line, the scenes and the tests call.  The jitted loop
(:mod:`engine.loop`) runs until the next stop or sample time, or a chunk of events, and
returns here; this module records samples, prints progress, moves the time origin and
decides whether to go on.  No Python object is touched inside the loop.
"""

from __future__ import annotations

import dataclasses
import math
import sys
import time as _time

import numpy as np

from . import loop as L
from .errors import InputError
from .eventqueue import heap_arrays
from .cells import plan_grid
from .state import State, validate

CHUNK = 2_000_000
#: consecutive inelastic collisions of one disk, each within COLLAPSE_GAP · t_scale of the
#: previous, that count as inelastic collapse
COLLAPSE_COUNT = 200
COLLAPSE_GAP = 1e-9


@dataclasses.dataclass
class RunResult:
    state: State
    collisions: np.ndarray
    events: int
    pp_collisions: int
    wall_collisions: int
    cell_crossings: int
    stale_events: int
    energy_initial: float
    energy_final: float
    wall_seconds: float
    compile_seconds: float
    stop_reason: str
    cells: tuple

    def attrs(self) -> dict:
        """The run attributes of the state file (issue 2, section 4)."""
        return dict(events=self.events, pp_collisions=self.pp_collisions,
                    wall_collisions=self.wall_collisions, energy_initial=self.energy_initial,
                    energy_final=self.energy_final, wall_seconds=self.wall_seconds,
                    stop_reason=self.stop_reason, cell_crossings=self.cell_crossings,
                    stale_events=self.stale_events)


def _check_params(xi, xi_wall, tc):
    for name, v in (("xi", xi), ("xi_wall", xi_wall)):
        if not (isinstance(v, (int, float)) and math.isfinite(v) and 0.0 <= v <= 1.0):
            raise InputError(f"{name} must be in [0, 1], got {v}")
    if not (math.isfinite(tc) and tc >= 0.0):
        raise InputError(f"tc must be a finite number >= 0, got {tc}")


def _compiled() -> bool:
    return bool(L.advance.signatures)


def run(state: State, *, xi: float = 1.0, xi_wall: float | None = None, tc: float = 0.0,
        until_time: float | None = None, until_mean_collisions: float | None = None,
        until_pp_collisions: int | None = None, until_energy_fraction: float | None = None,
        max_events: int | None = None, sample_times=None, on_sample=None,
        cell_factor: float | None = None, use_grid: bool | None = None,
        progress: bool | None = None, check: bool = True) -> RunResult:
    """Run the event-driven simulation of ``state`` until a stop condition holds.

    Stop conditions (any that is given ends the run; at least one must be able to):
    ``until_time`` (absolute simulated time, reached exactly), ``until_mean_collisions`` K
    (2 × pair collisions / N ≥ K), ``until_pp_collisions``, ``until_energy_fraction`` F
    (kinetic energy ≤ F × initial), ``max_events`` (a guard).  A run also ends when no event
    is left (``no_events``: an open two-body system after scattering) or on inelastic
    collapse.  ``on_sample(t, state, counters)`` is called at each of ``sample_times`` with
    a copy of the state advanced exactly to t (counters: events, pp_collisions,
    wall_collisions, mean_collisions, energy).
    """
    xi = float(xi)
    xi_wall = xi if xi_wall is None else float(xi_wall)
    tc = float(tc)
    _check_params(xi, xi_wall, tc)
    if check:
        validate(state)
    n = state.n
    t0 = state.time
    stops = [until_time, until_mean_collisions, until_pp_collisions, until_energy_fraction,
             max_events]
    for name, v in zip(("until_time", "until_mean_collisions", "until_pp_collisions",
                        "until_energy_fraction", "max_events"), stops):
        if v is not None and not (math.isfinite(float(v)) and float(v) >= 0):
            raise InputError(f"{name} must be a finite number >= 0, got {v}")
    for name, v in (("until_pp_collisions", until_pp_collisions), ("max_events", max_events)):
        if v is not None and float(v) != int(v):
            raise InputError(f"{name} must be a whole number, got {v}")
    if until_time is not None and until_time < t0:
        raise InputError(f"until_time {until_time} is before the state's time {t0}")
    can_end = (until_time is not None or max_events is not None
               or (until_mean_collisions is not None or until_pp_collisions is not None)
               or (until_energy_fraction is not None and until_energy_fraction > 0
                   and min(xi, xi_wall) < 1.0)
               or state.boundary == "open")
    if not can_end:
        raise InputError("no stop condition that can end the run: give until_time, "
                         "until_mean_collisions, max_events, or until_energy_fraction > 0 "
                         "with xi < 1 (an inelastic gas never loses all its energy)")
    if sample_times is None:
        sample_times = np.empty(0)
    sample_times = np.sort(np.asarray(sample_times, dtype=np.float64))
    if sample_times.size and (sample_times[0] < t0 or not np.isfinite(sample_times).all()):
        raise InputError("sample times must be finite and not before the state's time")

    grid, nx, ny, large_mask = plan_grid(state.radius, state.box_width, state.box_height,
                                         state.boundary, cell_factor, use_grid)
    W, H = state.box_width, state.box_height
    D, EV, K, LNK, head = L.allocate(n, nx * ny)
    D[:, L.X] = state.x
    D[:, L.Y] = state.y
    D[:, L.VX] = state.vx
    D[:, L.VY] = state.vy
    D[:, L.R] = state.radius
    D[:, L.M] = state.mass
    D[:, L.TLAST] = -np.inf
    K[:, L.LARGE] = large_mask
    energy0 = state.kinetic_energy()
    vmax = float(np.sqrt((state.vx**2 + state.vy**2).max()))
    t_scale = min(W, H) / vmax if vmax > 0 else 1.0
    bnd = {"walls": L.WALLS, "periodic": L.PERIODIC, "open": L.OPEN}[state.boundary]
    par = np.array([W, H, W / nx, H / ny, xi, xi_wall, tc, COLLAPSE_GAP * t_scale,
                    float(state.radius[~large_mask].max())], np.float64)
    ipar = np.array([bnd, int(grid), nx, ny, COLLAPSE_COUNT], np.int64)
    large = np.flatnonzero(large_mask).astype(np.int32)
    hk, hd, hpos = heap_arrays(n)
    ctr = np.zeros(5, np.int64)
    fst = np.array([0.0, energy0])

    tc0 = _time.perf_counter()
    compiled_before = _compiled()
    if not compiled_before:
        _warm()
    compile_seconds = _time.perf_counter() - tc0 if not compiled_before else 0.0

    tw = _time.perf_counter()
    L.setup(par, ipar, head, large, D, EV, K, LNK, hk, hd, hpos, np.empty(D.shape[0]))
    arrays = (par, ipar, head, large, D, EV, K, LNK, hk, hd, hpos, ctr, fst)

    # Every time the loop sees is relative: its clock starts at 0 and each rebase moves the
    # origin to the time reached, by the loop's own (small) time.  The state's absolute time t0
    # is added only to what is reported; no arithmetic happens at the scale of t0 (a float64 at
    # 1e15 holds ±0.125).
    elapsed = 0.0  # time from t0 to the loop's current origin
    t_end = math.inf if until_time is None else float(until_time) - t0
    rel_samples = sample_times - t0
    target_pairs = np.iinfo(np.int64).max
    if until_mean_collisions is not None:
        target_pairs = int(math.ceil(float(until_mean_collisions) * n / 2.0 - 1e-9))
    if until_pp_collisions is not None:
        target_pairs = min(target_pairs, int(until_pp_collisions))
    e_target = -math.inf
    if until_energy_fraction is not None:
        e_target = float(until_energy_fraction) * energy0
    ev_budget = math.inf if max_events is None else int(max_events)
    show = sys.stderr.isatty() if progress is None else bool(progress)
    k_sample = 0
    last_report = _time.perf_counter()
    reason = None

    def counters():
        return dict(events=int(ctr[L.C_EVENTS]), pp_collisions=int(ctr[L.C_PAIRS]),
                    wall_collisions=int(ctr[L.C_WALLS]),
                    mean_collisions=2.0 * ctr[L.C_PAIRS] / n, energy=float(fst[1]))

    def rebase(tl):
        """Bring every disk to the loop's time tl and make tl the new origin."""
        nonlocal elapsed
        L.sync(tl, D)
        L.shift(tl, D, EV, hk)
        elapsed += tl

    if target_pairs <= 0:
        reason = "mean_collisions"
    if e_target >= energy0 and until_energy_fraction is not None:
        reason = "energy_fraction"
    while reason is None:
        next_sample = rel_samples[k_sample] if k_sample < rel_samples.size else math.inf
        t_stop = min(t_end, next_sample)
        remaining = ev_budget - ctr[L.C_EVENTS]
        if remaining <= 0:
            reason = "max_events"
            break
        chunk = int(min(CHUNK, remaining))
        code = L.advance(*arrays, t_stop - elapsed, chunk, target_pairs, e_target)
        if code == L.R_TIME:
            rebase(t_stop - elapsed)
            if t_stop == next_sample:
                while k_sample < rel_samples.size and rel_samples[k_sample] <= t_stop:
                    if on_sample is not None:
                        ts = float(sample_times[k_sample])
                        on_sample(ts, _snapshot(state, D, ts), counters())
                    k_sample += 1
            if t_stop >= t_end:
                reason = "time"
            continue
        # the loop stopped at an event: move the origin there to keep clocks small
        rebase(fst[0])
        fst[0] = 0.0
        if code == L.R_CHUNK:
            if ctr[L.C_EVENTS] >= ev_budget:
                reason = "max_events"
            elif show and _time.perf_counter() - last_report > 1.0:
                last_report = _time.perf_counter()
                sys.stderr.write(f"\r  t = {t0 + elapsed:.6g}  events = {ctr[L.C_EVENTS]:.3e}  "
                                 f"collisions/disk = {2.0 * ctr[L.C_PAIRS] / n:.4g}  "
                                 f"E/E0 = {fst[1] / energy0 if energy0 else 0:.4g}   ")
                sys.stderr.flush()
            continue
        if code == L.R_NOEVENTS and (t_end < math.inf or k_sample < rel_samples.size):
            # nothing more will happen: later states are this one moved on, and the loop
            # reaches the remaining sample times and until_time through R_TIME
            continue
        reason = L.REASONS[code]
    wall_seconds = _time.perf_counter() - tw
    if show:
        sys.stderr.write("\n")
    # a run that stopped at until_time is exactly there; otherwise t0 plus the time elapsed
    final = _snapshot(state, D, float(until_time) if reason == "time" else t0 + elapsed)
    return RunResult(final, K[:, L.COLL].astype(np.int64), int(ctr[L.C_EVENTS]), int(ctr[L.C_PAIRS]),
                     int(ctr[L.C_WALLS]), int(ctr[L.C_CROSS]), int(ctr[L.C_STALE]), energy0,
                     final.kinetic_energy(), wall_seconds, compile_seconds, reason,
                     (nx, ny, int(large.size)) if grid else (0, 0, 0))


def _snapshot(state, D, t_abs) -> State:
    """A State at absolute time t_abs (clocks synchronised), positions wrapped if periodic."""
    xs, ys = D[:, L.X].copy(), D[:, L.Y].copy()
    if state.periodic:
        W, H = state.box_width, state.box_height
        xs = np.mod(xs, W)
        ys = np.mod(ys, H)
        xs[xs >= W] -= W
        ys[ys >= H] -= H
    return dataclasses.replace(state, x=xs, y=ys, vx=D[:, L.VX].copy(), vy=D[:, L.VY].copy(),
                               radius=state.radius.copy(), mass=state.mass.copy(),
                               time=float(t_abs))


def _warm():
    """Compile (or load from numba's cache) the loop's functions on a tiny system."""
    n = 3
    D, EV, K, LNK, head = L.allocate(n, 1)
    D[:, L.X] = [0.25, 0.75, 0.5]
    D[:, L.Y] = [0.5, 0.5, 0.2]
    D[:, L.VX] = [1.0, -1.0, 0.0]
    D[:, L.VY] = [0.0, 0.0, 1.0]
    D[:, L.R] = 0.05
    D[:, L.M] = 1.0
    D[:, L.TLAST] = -np.inf
    par = np.array([1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 0.0, 1e-12, 0.05])
    ipar = np.array([L.WALLS, 0, 1, 1, 100], np.int64)
    hk, hd, hpos = heap_arrays(n)
    large = np.zeros(0, np.int32)
    L.setup(par, ipar, head, large, D, EV, K, LNK, hk, hd, hpos, np.empty(D.shape[0]))
    L.advance(par, ipar, head, large, D, EV, K, LNK, hk, hd, hpos, np.zeros(5, np.int64),
              np.zeros(2), 1.0, 10, 1 << 60, -1.0)
    L.sync(0.0, D)
    L.shift(0.0, D, EV, hk)

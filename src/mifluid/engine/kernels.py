"""Numba kernels of the engine: forces, the MAT update and the elastic energy.

All arrays are plain and contiguous: positions ``X`` and displacements
``S = X(n) − X(n−1)`` are ``(N, D)`` float64. Each proximity pair is evaluated
once, by the mass that owns it in the half lists (:mod:`.neighbours`), and its
force added to both masses with opposite signs (Newton's third law). A pair's
masses lie in one slab of cells or in two consecutive ones, so the even slabs
are summed in parallel, then the odd ones: no races, and every force is summed
in an order fixed by the lists alone, the same for any number of threads. The pair
kernels work on a copy of the state in the lists' slab order, where a cell's masses are
consecutive in memory.
Links are gathered by each of their two masses.

Kernels are specialised by :func:`engine_kernels` on the dimension and whether every pair is
alike; the integration scheme is an argument (its code in :data:`SCHEMES`), and an interaction
kind a scene does not use costs nothing (its list is empty, its loop is skipped at run time);
numba caches each specialisation on disk
(:func:`mifluid.jit.cached`): the arithmetic is strict IEEE (no fastmath), so a kernel
loaded from the cache gives the bits of a fresh compile.
"""

import functools
import math
from collections import namedtuple

from .. import geometry
from ..constants import DRIVEN, FREE
import numpy as np

from ..jit import cached, numba
from . import serial
from .neighbours import minimum_image, watch_kernel

# Status codes of ``run_steps``.
OK, LIST_STALE, BLOW_UP = 0, 1, 2

# The kernels' arguments in named bundles of plain arrays (numba reads named tuples; a field
# is named where it is used, so two arrays cannot be swapped by position).
Pairs = namedtuple("Pairs", "group ngroups bulk k de0 z dv0 sigma seed")
Pairs.__doc__ = ("Proximity parameters: each mass's ``group``, and per ordered pair of groups "
                 "(``g1 * ngroups + g2``) k (N/m), de0 (m), z (N s/m), dv0 (m), the random "
                 "force's σ (N s^½); 0 where absent; ``bulk`` the entry of the lists' bulk "
                 "pairs (the most numerous group with itself); the ``seed`` of the random "
                 "forces.")
Periodic = namedtuple("Periodic", "wrap inv_wrap lower upper")
Periodic.__doc__ = "The box per axis: period L (m, 0 if open), 1/L, lower and upper corners (m)."
LinkRows = namedtuple("LinkRows", "start other k z d0")
LinkRows.__doc__ = ("Links per mass (CSR): those of mass i at ``start[i]:start[i + 1]``, to "
                    "``other`` with k (N/m), z (N s/m), d0 (m).")
Masses = namedtuple("Masses", "motion t2_over_m")
Masses.__doc__ = "Per mass: its motion code and T² / m (s² / kg)."
Limits = namedtuple("Limits", "max_move X_built half_skin reach")
Limits.__doc__ = ("The run's watch: the largest move in one step (m), the positions where the "
                  "neighbour list was built (N, D) m, half its skin (m) and the farthest a "
                  "mass may move with it (m; :func:`~mifluid.engine.neighbours.watch_kernel`).")
Driving = namedtuple("Driving", "driven path falling fall held exchange forcing")
Driving.__doc__ = ("What moves the masses besides their forces: the ``driven`` masses and their "
                   "``path`` (steps, n_driven, D) m; the ``falling`` ones and their T² g (m); the "
                   "``held`` (fixed and driven) ones; ``exchange`` (rows, D) N s, the momentum "
                   "given to the free masses (row 0 by held masses, row 1 by gravity, row "
                   "FORCING_ROW by the forcing); the ``forcing`` (:class:`Forcing`).")
Forcing = namedtuple("Forcing", "forced axis shift lower upper keep kT")
Forcing.__doc__ = ("Held mean velocities: forcing f holds those of its members (the masses i "
                   "with bit f of ``forced[i]`` set, uint64) inside the box ``lower[f]``.."
                   "``upper[f]`` (m; ±inf: everywhere) at a mean displacement per step "
                   "``shift[f]`` = U T (m) along ``axis[f]``; if ``keep[f]`` = e^(−T/τ) < 1 "
                   "each of them relaxes to it instead, at temperature ``kT[f]`` (J).")
# Masses per block of the forcing's partial sums (a block's sums are added in order: the same
# bits for any thread count).
BLOCK = 512
# The exchange row of the momentum the forcing gives (constants.EXCHANGES).
FORCING_ROW = 4

into_box = cached(inline="always")(geometry.into_box)


# The odd constant of SplitMix64's counter (2^64 / golden ratio).
GOLDEN = np.uint64(0x9E3779B97F4A7C15)
# The top bit of a draw's 64-bit word marks a refreshing band's kick (band, axis and mass),
# which no pair of masses (a < b < 2^31, the word a 2^32 + b) has.
BAND_DRAW = np.uint64(1 << 63)


@cached(inline="always")
def mix(x):
    """SplitMix64's finaliser: a bijective scramble of a 64-bit word (uint64)."""
    x = (x ^ (x >> np.uint64(30))) * np.uint64(0xBF58476D1CE4E5B9)
    x = (x ^ (x >> np.uint64(27))) * np.uint64(0x94D049BB133111EB)
    return x ^ (x >> np.uint64(31))


@cached(inline="always")
def step_key(seed, step):
    """The key of step ``step``'s random numbers under ``seed`` (uint64): SplitMix64's
    sequence from the scrambled seed, at position ``step``; made once per step."""
    return mix(mix(np.uint64(seed)) + np.uint64(step) * GOLDEN)


@cached(inline="always")
def draw(key, word):
    """A 64-bit random word for the draw ``word`` of the step whose key is ``key``: one
    SplitMix64 finaliser over key + word × 0x9E3779B97F4A7C15 (a counter-based generator: the
    same number in any order, on any thread, and again when a run is continued)."""
    return mix(key + word * GOLDEN)


@cached(inline="always")
def pair_word(a, b):
    """The draw word of the pair of masses a ≠ b: min 2^32 + max (masses below 2^31)."""
    lo = np.uint64(min(a, b))
    hi = np.uint64(max(a, b))
    return (lo << np.uint64(32)) | hi


# The eight bytes of a word summed (Irwin-Hall): mean 8 × 127.5, variance 8 (256² − 1) / 12.
BYTES_MEAN = 1020.0
BYTES_SCALE = 1.0 / math.sqrt(8 * (256 ** 2 - 1) / 12)
LOW_BYTES = np.uint64(0x00FF00FF00FF00FF)
LOW_HALVES = np.uint64(0x0000FFFF0000FFFF)
LOW_WORD = np.uint64(0xFFFFFFFF)


@cached(inline="always")
def near_normal(bits):
    """A number of mean 0, variance 1 and kurtosis 2.85 (a normal one: 3) from a random 64-bit
    word: the sum of its eight bytes (Irwin-Hall of eight uniform numbers, |ξ| ≤ 4.9),
    centred and scaled. Integer additions only (no logarithm, no cosine), so the random
    force's loop vectorises: the street's random forces 0.43 → 0.19 ms a step against
    Box-Muller's; DPD's temperature needs the variance, and its time-step error the kurtosis
    too (uniform numbers, kurtosis 1.8, held E3_street's fluid 1.5 % cooler at T = 1/50 s than
    Gaussian ones)."""
    pairs = (bits & LOW_BYTES) + ((bits >> np.uint64(8)) & LOW_BYTES)
    quads = (pairs & LOW_HALVES) + ((pairs >> np.uint64(16)) & LOW_HALVES)
    total = (quads & LOW_WORD) + (quads >> np.uint64(32))
    return (float(total) - BYTES_MEAN) * BYTES_SCALE


@cached(inline="always")
def pair_random(key, a, b):
    """The pair (a, b)'s random number of the step whose key is ``key`` (:func:`step_key`):
    :func:`near_normal`, the same for (b, a)."""
    return near_normal(draw(key, pair_word(a, b)))


@cached(inline="always")
def band_random(key, f, i, axis):
    """The random number of mass i's kick along ``axis`` in refreshing band f, at the step
    whose key is ``key``: :func:`near_normal` of the draw of the word BAND_DRAW + f 2^34 +
    axis 2^32 + i (no pair's word; f < 64)."""
    word = (BAND_DRAW | (np.uint64(f) << np.uint64(34)) | (np.uint64(axis) << np.uint64(32))
            | np.uint64(i))
    return near_normal(draw(key, word))


# Integration schemes (see engine_kernels): a scheme's code is its index here.
SCHEMES = ("cordis", "verlet", "exponential_viscous")
VERLET, EXPONENTIAL = SCHEMES.index("verlet"), SCHEMES.index("exponential_viscous")


@functools.lru_cache(maxsize=None)
def _pair_kernels(dim):
    """The proximity-pair kernels for dimension ``dim``, shared by every integration scheme:
    (components, separation, approach, push, pair_forces)."""
    key = ("pairs", dim)

    @cached(key, inline="always")
    def components(A, i):
        """Row i of an (N, D) array, flattened (``A.reshape(-1)``: its stride ``dim`` is then
        a constant of the compiled code), as three numbers (0 beyond ``dim``)."""
        return (A[i * dim], A[i * dim + 1] if dim > 1 else 0.0,
                A[i * dim + 2] if dim > 2 else 0.0)

    @cached(key, inline="always")
    def separation(xi, yi, zi, X, j, wrap, inv_wrap):
        """X_i − X_j (nearest image), as three components (0 beyond ``dim``), and its square
        length r² (m²)."""
        xj, yj, zj = components(X, j)
        dx = minimum_image(xi - xj, wrap[0], inv_wrap[0])
        dy = minimum_image(yi - yj, wrap[1], inv_wrap[1]) if dim > 1 else 0.0
        dz = minimum_image(zi - zj, wrap[2], inv_wrap[2]) if dim > 2 else 0.0
        return dx, dy, dz, dx * dx + dy * dy + dz * dz

    @cached(key, inline="always")
    def approach(dx, dy, dz, sx, sy, sz, S, j):
        """X12 · (S_i − S_j): T r dr/dt in the projected backward difference (m²)."""
        sjx, sjy, sjz = components(S, j)
        proj = dx * (sx - sjx)
        if dim > 1:
            proj += dy * (sy - sjy)
        if dim > 2:
            proj += dz * (sz - sjz)
        return proj

    @cached(key, inline="always")
    def gather(i, listed, count, X, S, wrap, inv_wrap, scratch, with_approach):
        """Fill ``scratch`` for the ``count`` pairs (i, listed[:count]): rows 0-2 X12
        (m), row 3 r² (m²), row 4 X12 · (S_i − S_j) (m², if ``with_approach``)."""
        xi, yi, zi = components(X, i)
        sx, sy, sz = components(S, i)
        for m in range(count):
            j = listed[m]
            dx, dy, dz, r2 = separation(xi, yi, zi, X, j, wrap, inv_wrap)
            scratch[0, m] = dx
            if dim > 1:
                scratch[1, m] = dy
            if dim > 2:
                scratch[2, m] = dz
            scratch[3, m] = r2
            if with_approach:
                scratch[4, m] = approach(dx, dy, dz, sx, sy, sz, S, j)

    @cached(key, inline="always")
    def scatter(listed, count, F, scratch, fx, fy, fz):
        """F_j −= scale_m X12_m for the listed masses j (N), the scales in ``scratch[5]``;
        returns (fx, fy, fz) + Σ_m scale_m X12_m, summed in list order (the force on i)."""
        for m in range(count):
            scale = scratch[5, m]
            dx = scratch[0, m]
            dy = scratch[1, m] if dim > 1 else 0.0
            dz = scratch[2, m] if dim > 2 else 0.0
            fx += scale * dx
            fy += scale * dy
            fz += scale * dz
            push(F, listed[m], -scale * dx, -scale * dy, -scale * dz)
        return fx, fy, fz

    @cached(key, inline="always")
    def elastic_scale(k, de, r2):
        """The elastic pair's force on i over X12 at r² (N/m): k (de0 / r − 1) if r < de0."""
        return k * (de / math.sqrt(r2) - 1.0) if 0.0 < r2 < de * de else 0.0

    @cached(key, inline="always")
    def viscous_scale(z, dv, r2, proj, inv_T):
        """The viscous pair's force on i over X12 (N/m): −z X12 · (S_i − S_j) / (T r²) if
        r < dv0 (``proj`` = X12 · (S_i − S_j), m²)."""
        return -z * inv_T * proj / r2 if 0.0 < r2 < dv * dv else 0.0

    @cached(key, inline="always")
    def random_scale(s, dv, r2, key, a, b, amplitude):
        """The random pair force over X12 (N/m): σ ξ / (√T r) if r < dv0, ξ the pair (a, b)'s
        number (``amplitude`` = 1 / √T); branch-free, so that the loop vectorises."""
        kick = s * amplitude * pair_random(key, a, b) / math.sqrt(r2)
        return kick if 0.0 < r2 < dv * dv else 0.0

    @cached(key, inline="always")
    def owned_pairs(i, X, S, F, damping, group, ngroups, p_bulk, k_e, d_e, z_v, d_v, sigma,
                    key, order, wrap, inv_wrap, nbr, nnbr, nbulk, vnbr, nvnbr, nvbulk, inv_T,
                    scratch, elastic, viscous, thermal, with_damping):
        """Add the forces of the pairs mass i owns to both masses (N), and, if
        ``with_damping`` (the exponential scheme), their z to both dampings (N s/m).

        Pair (mass i, neighbour j), X12 = X_i − X_j, r = |X12|, force on i (j: the opposite):
            elastic  k (de0 − r) X12 / r                    if r < de0    (list ``nbr``)
            viscous  −z (X12 · (S_i − S_j)) / (T r²) X12    if r < dv0    (list ``vnbr``)
            random   σ ξ / √T X12 / r                        if r < dv0 (``thermal``)
        with ξ the pair's random number of the step (mean 0, variance 1: :func:`pair_random`
        under the step's ``key``).
        ``elastic``, ``viscous``, ``thermal``: whether any pair has that part.
        Branch-free: a listed pair out of range gets a zero factor. Each list in three
        loops: the separations gathered into ``scratch`` (6, width), the scales (contiguous
        arithmetic, which vectorises; the random forces and the dampings in loops of their
        own), the forces scattered in list order. A row's bulk pairs (its first ``nbulk``)
        have the parameters of the table's entry ``p_bulk``, read once; the rest look theirs
        up by the groups of their masses.
        """
        fx = 0.0
        fy = 0.0
        fz = 0.0
        if elastic:
            count = nnbr[i]
            bulk = nbulk[i]
            listed = nbr[i]
            gather(i, listed, count, X, S, wrap, inv_wrap, scratch, False)
            k = k_e[p_bulk]
            de = d_e[p_bulk]
            for m in range(bulk):
                scratch[5, m] = elastic_scale(k, de, scratch[3, m])
            if count > bulk:
                for m in range(bulk, count):
                    p = group[i] * ngroups + group[listed[m]]
                    scratch[5, m] = elastic_scale(k_e[p], d_e[p], scratch[3, m])
            fx, fy, fz = scatter(listed, count, F, scratch, fx, fy, fz)
        if viscous:
            count = nvnbr[i]
            bulk = nvbulk[i]
            listed = vnbr[i]
            gather(i, listed, count, X, S, wrap, inv_wrap, scratch, True)
            z = z_v[p_bulk]
            dv = d_v[p_bulk]
            for m in range(bulk):
                scratch[5, m] = viscous_scale(z, dv, scratch[3, m], scratch[4, m], inv_T)
            if count > bulk:
                for m in range(bulk, count):
                    p = group[i] * ngroups + group[listed[m]]
                    scratch[5, m] = viscous_scale(z_v[p], d_v[p], scratch[3, m], scratch[4, m],
                                                  inv_T)
            if with_damping:
                for m in range(count):
                    p = p_bulk if m < bulk else group[i] * ngroups + group[listed[m]]
                    if 0.0 < scratch[3, m] < d_v[p] * d_v[p]:
                        damping[i] += z_v[p]
                        damping[listed[m]] += z_v[p]
            if thermal:
                a = order[i]
                amplitude = math.sqrt(inv_T)
                s = sigma[p_bulk]
                for m in range(bulk):
                    scratch[5, m] += random_scale(s, dv, scratch[3, m], key, a,
                                                  order[listed[m]], amplitude)
                if count > bulk:
                    for m in range(bulk, count):
                        p = group[i] * ngroups + group[listed[m]]
                        scratch[5, m] += random_scale(sigma[p], d_v[p], scratch[3, m], key, a,
                                                      order[listed[m]], amplitude)
            fx, fy, fz = scatter(listed, count, F, scratch, fx, fy, fz)
        push(F, i, fx, fy, fz)

    @cached(key, inline="always")
    def push(F, i, fx, fy, fz):
        """F[i] += (fx, fy, fz), in the scene's dimensions (F flattened, as for
        :func:`components`)."""
        F[i * dim] += fx
        if dim > 1:
            F[i * dim + 1] += fy
        if dim > 2:
            F[i * dim + 2] += fz

    # Strict IEEE arithmetic in every kernel (no fastmath): any compilation then gives the
    # same bits, so the kernels are cached on disk. With reassociation, numba optimised a
    # parallel loop loaded from its cache differently from a fresh compile (numba issue
    # 10617) and trajectories differed in their last bits; the stepping kernels were then
    # compiled in every process (13 s on a 2 GHz Xeon). The half lists' scattered writes do
    # not vectorise, and reassociation and contraction gained 5-10 % here (mifluid bench).
    @cached(key, parallel=True)
    def pair_forces(X, S, F, damping, group, ngroups, p_bulk, k_e, d_e, z_v, d_v, sigma, seed,
                    step_number, wrap, inv_wrap, nbr, nnbr, nbulk, vnbr, nvnbr, nvbulk, order,
                    slab_start, inv_T):
        """F (N, D) := the proximity forces at (X, S), N; ``damping`` := Σ z of each mass's
        viscous contacts (N s/m; for the exponential scheme: other schemes pass it empty).

        The state is copied into the lists' slab order first (neighbours then sit close in
        memory, however the masses were numbered or have mixed), the even slabs are summed,
        then the odd ones, each slab's places in order: the same sums for any thread count
        and any numbering; the forces are copied back to the masses."""
        placed = slab_start[slab_start.size - 1]
        with_damping = damping.size > 0
        elastic = serial.largest(d_e) > 0.0       # (serial: see mifluid.engine.serial)
        viscous = serial.largest(d_v) > 0.0
        thermal = serial.largest(sigma) > 0.0
        key = step_key(seed, step_number)
        X_at = np.empty(placed * dim)                       # (place, axis), flattened
        S_at = np.empty(placed * dim if viscous else 0)
        F_at = np.empty(placed * dim)                       # zeroed in parallel below
        damping_at = np.empty(placed if with_damping else 0)
        classes = ngroups > 1                              # rows may have non-bulk pairs
        group_at = np.empty(placed if classes else 0, group.dtype)
        for q in numba.prange(placed):
            i = order[q]
            for a in range(dim):
                X_at[q * dim + a] = X[i, a]
                F_at[q * dim + a] = 0.0
                if viscous:
                    S_at[q * dim + a] = S[i, a]
            if with_damping:
                damping_at[q] = 0.0
            if classes:
                group_at[q] = group[i]
        slabs = slab_start.size - 1
        for parity in range(2):
            for half in numba.prange((slabs - parity + 1) // 2):
                slab = parity + 2 * half
                scratch = np.empty((6, max(nbr.shape[1], vnbr.shape[1])))
                for q in range(slab_start[slab], slab_start[slab + 1]):
                    owned_pairs(q, X_at, S_at, F_at, damping_at, group_at, ngroups, p_bulk,
                                k_e, d_e, z_v, d_v, sigma, key, order, wrap, inv_wrap, nbr,
                                nnbr, nbulk, vnbr, nvnbr, nvbulk, inv_T, scratch, elastic,
                                viscous, thermal, with_damping)
        if placed < X.shape[0]:                     # masses in no list: no proximity force
            for i in numba.prange(X.shape[0]):
                for a in range(dim):
                    F[i, a] = 0.0
                if with_damping:
                    damping[i] = 0.0
        for q in numba.prange(placed):
            i = order[q]
            for a in range(dim):
                F[i, a] = F_at[q * dim + a]
            if with_damping:
                damping[i] = damping_at[q]

    return components, separation, approach, push, pair_forces


def engine_kernels(dim):
    """The (forces, run_steps) kernels of dimension ``dim`` (:func:`_engine_kernels`), made
    once per process however the argument is passed."""
    return _engine_kernels(int(dim))


@functools.lru_cache(maxsize=None)
def _engine_kernels(dim):
    """The force and stepping kernels for dimension ``dim``; both take the integration scheme's
    code (``scheme``, an index of :data:`SCHEMES`) as their last argument.

    The kernels are specialised on the dimension only. The lists put each row's bulk pairs
    (the most numerous group with itself) first, whose parameters are read once per row, so
    that a fluid past a few obstacle masses runs at the speed of a fluid alone (reading the
    groups of every pair made the street's forces 1.96 ms against 1.27 ms without its 27
    ring masses). Everything else is tested at run time, where it costs nothing measurable:
    a part no pair has (elastic, viscous) has empty lists, the random force of DPD has a
    loop of its own that runs only where a viscous pair has a temperature, links are tested
    once per mass, the scheme once per mass and step. Each of these compiled in multiplied
    the kernels a workflow and the tests compile (20 of them, 20-26 s of CPU each; each
    scheme compiled apart added about 11 s).

    Schemes, with S = T v and A = T² F / m:

    - ``cordis`` (the paper's): S(n+1) = S(n) + A(n), X(n+1) = X(n) + S(n+1),
      F(n) at (X(n), S(n)): v is the backward difference.
    - ``exponential_viscous``: the same with each mass's damping integrated
      exponentially on its own (exponential Euler): v(n+1) = v(n) + T φ(x) F(n) / m,
      φ(x) = (1 − e^−x) / x, x = T D / m, D the sum of the z of its viscous
      contacts and links; a mass on a damper decays exactly as e^−x per step,
      there is no viscous step limit, but pair forces no longer change
      momentum by exactly opposite amounts.
    - ``verlet`` (velocity Verlet with a predicted velocity, DPD-VV λ = ½):
      X(n+1) = X(n) + S(n) + ½ A(n), F(n+1) at (X(n+1), S(n) + ½ A(n)),
      S(n+1) = S(n) + ½ (A(n) + A(n+1)).
    """
    specialisation = (dim,)

    components, separation, approach, push, pair_forces = _pair_kernels(dim)
    watch = watch_kernel(dim)

    @cached(specialisation, inline="always")
    def add_links(i, X, S, F, damping, wrap, inv_wrap, link_start, link_other, link_k, link_z,
                  link_d0, inv_T):
        """Add the forces of mass i's links to F[i] and, for the exponential scheme, their z to
        damping[i]. Link (i, j): F += (−k (r − d0) − z (X12 · (S_i − S_j)) / (T r)) X12 / r."""
        X = X.reshape(X.size)                  # flat views (the pair kernels' helpers)
        S = S.reshape(S.size)
        F = F.reshape(F.size)
        xi, yi, zi = components(X, i)
        sx, sy, sz = components(S, i)
        for m in range(link_start[i], link_start[i + 1]):
            j = link_other[m]
            dx, dy, dz, r2 = separation(xi, yi, zi, X, j, wrap, inv_wrap)
            if r2 == 0.0:
                continue
            r = math.sqrt(r2)
            proj = approach(dx, dy, dz, sx, sy, sz, S, j)
            scale = (-link_k[m] * (r - link_d0[m]) - link_z[m] * inv_T * proj / r) / r
            push(F, i, scale * dx, scale * dy, scale * dz)
            if damping.size > 0:
                damping[i] += link_z[m]

    @cached(specialisation)
    def forces(X, S, F, pairs, box, neighbours, links_of, inv_T, step_number, scheme):
        """F (N, D) of every mass at the state (X, S), N: the forces step ``step_number``
        of ``scheme`` uses."""
        group, ngroups, p_bulk, k_e, d_e, z_v, d_v, sigma, seed = pairs
        wrap, inv_wrap = box.wrap, box.inv_wrap
        nbr, nnbr, nbulk, vnbr, nvnbr, nvbulk, order, slab_start, _, _ = neighbours
        link_start, link_other, link_k, link_z, link_d0 = links_of
        damping = np.empty(X.shape[0] if scheme == EXPONENTIAL else 0)   # Σ z per mass (N s/m)
        pair_forces(X, S, F, damping, group, ngroups, p_bulk, k_e, d_e, z_v, d_v, sigma, seed,
                    step_number, wrap, inv_wrap, nbr, nnbr, nbulk, vnbr, nvnbr, nvbulk, order,
                    slab_start, inv_T)
        if link_other.size > 0:
            for i in range(X.shape[0]):
                add_links(i, X, S, F, damping, wrap, inv_wrap, link_start, link_other, link_k,
                          link_z, link_d0, inv_T)

    @cached(specialisation, inline="always")
    def drifted(Xn, i, wrap, inv_wrap, X_built, half_skin):
        """Whether mass i, now at Xn[i], is more than ``half_skin`` from where the neighbour
        list was built (``X_built``; the list must then be rebuilt)."""
        drift2 = 0.0
        for a in range(dim):
            d = minimum_image(Xn[i, a] - X_built[i, a], wrap[a], inv_wrap[a])
            drift2 += d * d
        return drift2 > half_skin * half_skin

    @cached(specialisation, inline="always")
    def inside(X, i, lower, upper, f):
        """Whether mass i lies in the box lower[f] ≤ X[i] < upper[f]."""
        ok = True
        for a in range(dim):
            ok &= (lower[f, a] <= X[i, a]) & (X[i, a] < upper[f, a])
        return ok

    @cached(specialisation, inline="always")
    def change_velocity(X, S, i, a, delta, t2_over_m, box):
        """S[i, a] += Δ, with X[i, a] moved by Δ too (the step's drift redone at the new
        velocity); returns the work done, m Δ (S + Δ / 2) / T² (J)."""
        work = delta * (S[i, a] + 0.5 * delta) / t2_over_m[i]
        S[i, a] += delta
        X[i, a] = into_box(X[i, a] + delta, box.wrap[a], box.lower[a], box.upper[a])
        return work

    @cached(specialisation, inline="always")
    def relax(X, S, i, f, forcing, key, t2_over_m, box, inv_T, given):
        """Forcing f's refreshing band on its free member i, inside its region: the exact
        Ornstein-Uhlenbeck step in mean and variance, S' = V + a (S − V) + √((1 − a²) kT T² / m)
        ξ, V = U T along the axis and 0 across, a = ``keep[f]``, ξ the number of (band f, axis,
        mass i) at the step of ``key`` (:func:`band_random`). Δ = S' − S moves X too; adds
        m Δ / T to ``given`` (D,) and returns the work done, m Δ (S + Δ / 2) / T² (J)."""
        spread2 = (1.0 - forcing.keep[f] * forcing.keep[f]) * forcing.kT[f]
        work = 0.0
        for a in range(dim):
            target = forcing.shift[f] if a == forcing.axis[f] else 0.0
            kick = math.sqrt(spread2 * t2_over_m[i]) * band_random(key, f, i, a)
            delta = target + forcing.keep[f] * (S[i, a] - target) + kick - S[i, a]
            given[a] += delta / (t2_over_m[i] * inv_T)
            work += change_velocity(X, S, i, a, delta, t2_over_m, box)
        return work

    @cached(specialisation, parallel=True)
    def hold(X, S, motion, t2_over_m, forcing, exchange, box, limits, inv_T, key, watched):
        """The forcings on the state (X, S) at the end of a step, in two parallel passes over
        blocks of masses (partial sums per block, added in block order: the same bits for any
        thread count).

        A held mean velocity f (``keep[f]`` = 1): every free member inside its region gets the
        same Δ_f = U T − Σ m S / Σ m (a uniform body force m Δ / T² for the step, like a
        pressure gradient adjusted every step), the means measured on the state before any
        forcing moves a mass; then each refreshing band (``keep[f]`` < 1) relaxes its free
        members inside its region (:func:`relax`), each mass's forcings in their order. The
        momentum given, Σ m Δ / T, goes to ``exchange[FORCING_ROW]``. Returns the work done
        (J), Σ m Δ (S + Δ / 2) / T² (for a held flow Δ (P + Δ W / 2) from its sums P = Σ m S /
        T², W = Σ m / T²), and how many moved masses :func:`drifted` (not counted if some mass
        already has, ``watched``: the list's watch then looks at every one)."""
        forced, axis, shift, lower, upper, keep, kT = forcing
        n = X.shape[0]
        count = axis.size
        if count == 0:
            return 0.0, 0
        blocks = (n + BLOCK - 1) // BLOCK
        weight = serial.zeros2(blocks, count)     # Σ m / T² of the held members (kg/s²)
        momentum = serial.zeros2(blocks, count)   # Σ m S / T²
        held_in = np.empty(n, np.uint64)          # the held forcings whose region has mass i
        for b in numba.prange(blocks):
            for i in range(b * BLOCK, min(n, (b + 1) * BLOCK)):
                held_in[i] = 0
                if forced[i] == 0 or motion[i] != FREE:
                    continue
                mass = 1.0 / t2_over_m[i]                 # m / T²
                for f in range(count):
                    bit = np.uint64(1) << np.uint64(f)
                    if keep[f] < 1.0 or forced[i] & bit == 0 or not inside(X, i, lower, upper, f):
                        continue
                    held_in[i] |= bit
                    weight[b, f] += mass
                    momentum[b, f] += S[i, axis[f]] * mass
        delta = serial.zeros(count)
        done = 0.0
        for f in range(count):
            total = 0.0
            moment = 0.0
            for b in range(blocks):
                total += weight[b, f]
                moment += momentum[b, f]
            if total > 0.0:
                delta[f] = shift[f] - moment / total
                exchange[FORCING_ROW, axis[f]] += delta[f] * total / inv_T
                done += delta[f] * (moment + 0.5 * delta[f] * total)
        work = serial.zeros(blocks)
        far = serial.int_zeros(blocks)
        given = serial.zeros2(blocks, dim)        # by the bands (N s)
        for b in numba.prange(blocks):
            for i in range(b * BLOCK, min(n, (b + 1) * BLOCK)):
                if forced[i] == 0 or motion[i] != FREE:
                    continue
                moved = False
                for f in range(count):
                    bit = np.uint64(1) << np.uint64(f)
                    if held_in[i] & bit != 0:
                        a = axis[f]
                        S[i, a] += delta[f]
                        X[i, a] = into_box(X[i, a] + delta[f], box.wrap[a], box.lower[a],
                                           box.upper[a])
                        moved = True
                    elif keep[f] < 1.0 and forced[i] & bit != 0 and inside(X, i, lower, upper, f):
                        work[b] += relax(X, S, i, f, forcing, key, t2_over_m, box, inv_T,
                                         given[b])
                        moved = True
                if moved and not watched:
                    far[b] += drifted(X, i, box.wrap, box.inv_wrap, limits.X_built,
                                      limits.half_skin)
        drifts = 0
        for b in range(blocks):
            done += work[b]
            drifts += far[b]
            for a in range(dim):
                exchange[FORCING_ROW, a] += given[b, a]
        return done, drifts

    # the arrays one by one, unpacked from the bundles once in run_steps (only it calls step)
    @cached(specialisation, parallel=True)
    def step(X, S, Xn, Sn, F, A, damping, motion, t2_over_m, group, ngroups, p_bulk, k_e, d_e,
             z_v, d_v, sigma, seed, step_number, wrap, inv_wrap, lower, upper, nbr, nnbr, nbulk,
             vnbr, nvnbr, nvbulk, order, slab_start, link_start, link_other, link_k, link_z,
             link_d0, inv_T, max_move, X_built, half_skin, verlet):
        """One step of the scheme (``verlet``, else cordis or, with a ``damping`` per mass,
        exponential_viscous); F receives the forces it used (at (X, S)).

        cordis, exponential_viscous: from (X(n), S(n)) into (Xn, Sn). verlet: (X, S)
        are the predicted X(n+1) and T ṽ(n+1) (:func:`predict`), (Xn, Sn) hold
        X(n) and S(n) and receive X(n+1) and S(n) + ½ (A(n) + A(n+1)), and ``A``
        (T² a(n)) receives A(n+1); driven masses are at their n+1 positions in X.
        Fixed and dormant masses keep X; cordis moves driven ones in the caller.
        Returns the number of masses with a non-finite or too-large move, and
        the number that :func:`drifted` (the neighbour list must then be rebuilt).
        """
        n = X.shape[0]
        pair_forces(X, S, F, damping, group, ngroups, p_bulk, k_e, d_e, z_v, d_v, sigma, seed,
                    step_number, wrap, inv_wrap, nbr, nnbr, nbulk, vnbr, nvnbr, nvbulk, order,
                    slab_start, inv_T)
        bad = 0
        far = 0
        links = link_other.size > 0
        exponential = damping.size > 0
        for i in numba.prange(n):
            if links:
                add_links(i, X, S, F, damping, wrap, inv_wrap, link_start, link_other, link_k,
                          link_z, link_d0, inv_T)
            gain = t2_over_m[i]
            if exponential:
                x = t2_over_m[i] * damping[i] * inv_T                    # T D / m
                gain *= (1.0 - math.exp(-x)) / x if x > 1e-8 else 1.0 - 0.5 * x
            move2 = 0.0
            for a in range(dim):
                if verlet:
                    x = X[i, a]
                    s = minimum_image(x - Xn[i, a], wrap[a], inv_wrap[a])   # X(n) → X(n+1)
                    accel = gain * F[i, a]
                    if motion[i] == FREE:
                        Sn[i, a] = Sn[i, a] + 0.5 * (A[i, a] + accel)
                    else:
                        Sn[i, a] = s if motion[i] == DRIVEN else 0.0
                    A[i, a] = accel
                    Xn[i, a] = x
                else:
                    if motion[i] == FREE:
                        s = S[i, a] + gain * F[i, a]
                    elif motion[i] == DRIVEN:
                        s = S[i, a]
                    else:
                        s = 0.0
                    Sn[i, a] = s
                    Xn[i, a] = into_box(X[i, a] + s, wrap[a], lower[a], upper[a])
                move2 += s * s
            if not move2 < max_move * max_move:
                bad += 1
            if drifted(Xn, i, wrap, inv_wrap, X_built, half_skin):
                far += 1
        return bad, far

    @cached(specialisation, parallel=True)
    def predict(X, S, A, Xp, Sp, motion, box, limits):
        """Velocity Verlet's first half: Xp = X + S + ½ A, Sp = S + ½ A for free masses (held
        ones stay, with Sp = 0). Returns how many would move a non-finite amount or more than
        ``max_move``, and how many :func:`drifted`."""
        wrap, inv_wrap, lower, upper = box
        max_move, X_built, half_skin, _ = limits
        bad = 0
        far = 0
        for i in numba.prange(X.shape[0]):
            move2 = 0.0
            for a in range(dim):
                s = S[i, a] + 0.5 * A[i, a] if motion[i] == FREE else 0.0
                Xp[i, a] = into_box(X[i, a] + s, wrap[a], lower[a], upper[a])
                Sp[i, a] = s
                move2 += s * s
            if not move2 < max_move * max_move:
                bad += 1
            if drifted(Xp, i, wrap, inv_wrap, X_built, half_skin):
                far += 1
        return bad, far

    @cached(specialisation, inline="always")
    def listed(X, X_built, box, neighbours, half_skin, reach):
        """Whether the neighbour list built at ``X_built`` still holds every pair at ``X``."""
        return watch(X, X_built, box.wrap, box.inv_wrap, neighbours.order,
                     neighbours.slab_start, neighbours.cell_at, neighbours.cells,
                     2.0 * half_skin, reach)

    @cached(specialisation)
    def run_steps(nsteps, first_step, X, S, Xn, Sn, F, A, masses, pairs, box, neighbours,
                  links_of, inv_T, limits, driving, scheme, work):
        """Up to ``nsteps`` steps of ``scheme``, numbered from ``first_step`` (the key of the
        random forces), of the state (X, S), with (Xn, Sn) as the other buffer, F the
        forces and A = T² F / m (verlet); driven masses follow ``driving.path[s]`` (positions at
        n+1); the free masses among ``driving.falling`` get the body force m g as S += T² g
        (cordis and exponential_viscous only).

        Momentum given to the free masses is added to ``driving.exchange`` (N s): row 0
        by the held (fixed and driven) masses, −T Σ F_held (pair forces are
        opposite; verlet: the mean of F(n) and F(n+1)), row 1 by gravity, T m g.

        Stops early when the neighbour list no longer holds every pair (``LIST_STALE``: some
        mass has :func:`drifted`, and the local rule of
        :func:`~mifluid.engine.neighbours.watch_kernel` does not keep the list either;
        ``half_skin = inf`` never stops; verlet: at its predicted positions, where the list
        must be built) or on a blow-up. After each step the ``driving.forcing`` groups are held at their mean
        velocities (:func:`hold`). Returns (steps done, status, work done by the driven masses
        and the forcing on the rest in J, added step by step to ``work``, that done so far: a sum
        in one order however the steps are cut into calls). The state after an odd number of
        steps is in ``Xn, Sn`` (verlet: always in ``X, S``).
        """
        motion, t2_over_m = masses
        group, ngroups, p_bulk, k_e, d_e, z_v, d_v, sigma, seed = pairs
        wrap, inv_wrap, lower, upper = box
        nbr, nnbr, nbulk, vnbr, nvnbr, nvbulk, order, slab_start, _, _ = neighbours
        link_start, link_other, link_k, link_z, link_d0 = links_of
        max_move, X_built, half_skin, reach = limits
        driven, driven_path, falling, fall, held, exchange, forcing = driving
        verlet = scheme == VERLET
        damping = np.empty(X.shape[0] if scheme == EXPONENTIAL else 0)   # Σ z per mass (N s/m)
        far = 0
        for s in range(nsteps):
            if far > 0 and not listed(X, X_built, box, neighbours, half_skin, reach):
                return s, LIST_STALE, work
            if verlet:
                # predicted X(n+1), T ṽ(n+1) into (Xn, Sn); the driven masses at their n+1 place
                bad, far = predict(X, S, A, Xn, Sn, motion, box, limits)
                for q in range(driven.size):
                    i = driven[q]
                    for a in range(dim):
                        Xn[i, a] = driven_path[s, q, a]
                        Sn[i, a] = minimum_image(driven_path[s, q, a] - X[i, a], wrap[a],
                                                 inv_wrap[a])
                    far += drifted(Xn, i, wrap, inv_wrap, limits.X_built, limits.half_skin)
                if bad > 0:                  # the predicted moves are in Sn
                    return s, BLOW_UP, work
                if far > 0 and not listed(Xn, X_built, box, neighbours, half_skin, reach):
                    return s, LIST_STALE, work   # rebuilt at the predicted positions first
                                                 # (the state is untouched)
                for q in held:               # the first half of the held masses' impulse
                    for a in range(dim):
                        f = A[q, a] / t2_over_m[q]
                        exchange[0, a] -= 0.5 * f / inv_T
                        if motion[q] == DRIVEN:
                            work -= 0.5 * f * Sn[q, a]
                bad, far = step(Xn, Sn, X, S, F, A, damping, motion, t2_over_m, group, ngroups,
                                p_bulk, k_e, d_e, z_v, d_v, sigma, seed, first_step + s + 1,
                                wrap, inv_wrap, lower, upper, nbr, nnbr, nbulk, vnbr, nvnbr,
                                nvbulk, order, slab_start, link_start, link_other, link_k,
                                link_z, link_d0, inv_T, max_move, X_built, half_skin, True)
                for q in held:               # and the second, with F(n+1)
                    for a in range(dim):
                        exchange[0, a] -= 0.5 * F[q, a] / inv_T
                        if motion[q] == DRIVEN:
                            work -= 0.5 * F[q, a] * S[q, a]
                if bad > 0:
                    return s, BLOW_UP, work
                held_work, held_far = hold(X, S, motion, t2_over_m, forcing, exchange, box,
                                           limits, inv_T, step_key(seed, first_step + s + 1),
                                           far > 0)
                work += held_work
                far += held_far
                continue                     # the new state is in (X, S): no swap
            bad, far = step(X, S, Xn, Sn, F, A, damping, motion, t2_over_m, group, ngroups,
                            p_bulk, k_e, d_e, z_v, d_v, sigma, seed, first_step + s, wrap,
                            inv_wrap, lower, upper, nbr, nnbr, nbulk, vnbr, nvnbr, nvbulk, order,
                            slab_start, link_start, link_other, link_k, link_z, link_d0, inv_T,
                            max_move, X_built, half_skin, False)
            for q in held:
                for a in range(dim):
                    exchange[0, a] -= F[q, a] / inv_T
            for q in range(falling.size):
                i = falling[q]
                if motion[i] != FREE:
                    continue
                for a in range(dim):
                    exchange[1, a] += fall[q, a] / (inv_T * t2_over_m[i])   # m g T
                    Sn[i, a] += fall[q, a]
                    Xn[i, a] = into_box(Xn[i, a] + fall[q, a], wrap[a], box.lower[a],
                                        box.upper[a])
                far += drifted(Xn, i, wrap, inv_wrap, limits.X_built, limits.half_skin)
            for q in range(driven.size):
                i = driven[q]
                for a in range(dim):
                    x = driven_path[s, q, a]
                    d = minimum_image(x - X[i, a], wrap[a], inv_wrap[a])
                    Sn[i, a] = d
                    Xn[i, a] = x
                    work -= F[i, a] * d
                far += drifted(Xn, i, wrap, inv_wrap, limits.X_built, limits.half_skin)
            if bad > 0:
                return s, BLOW_UP, work
            held_work, held_far = hold(Xn, Sn, motion, t2_over_m, forcing, exchange, box, limits,
                                       inv_T, step_key(seed, first_step + s), far > 0)
            work += held_work
            far += held_far
            X, Xn = Xn, X
            S, Sn = Sn, S
        stale = far > 0 and not listed(X, X_built, box, neighbours, half_skin, reach)
        return nsteps, LIST_STALE if stale else OK, work

    return forces, run_steps


@cached(parallel=True)
def potential_energy(X, pairs, box, neighbours, link_i, link_j, link_k, link_d0):
    """Elastic energy (J): Σ_pairs ½ k (de0 − r)² for r < de0, plus Σ_links ½ k (r − d0)².

    Each mass's owned pairs in parallel, then summed in mass order: the same bits for any
    thread count (a parallel reduction would add per-thread partial sums)."""
    group, ngroups, k_e, d_e = pairs.group, pairs.ngroups, pairs.k, pairs.de0
    wrap, inv_wrap = box.wrap, box.inv_wrap
    nbr, nnbr, order = neighbours.nbr, neighbours.nnbr, neighbours.order
    n, dim = X.shape
    owned = np.zeros(n)
    for q in numba.prange(neighbours.slab_start[neighbours.slab_start.size - 1]):
        i = order[q]
        row = group[i] * ngroups
        for m in range(nnbr[q]):
            j = order[nbr[q, m]]
            p = row + group[j]
            if k_e[p] == 0.0:
                continue
            r2 = 0.0
            for a in range(dim):
                d = minimum_image(X[i, a] - X[j, a], wrap[a], inv_wrap[a])
                r2 += d * d
            if r2 < d_e[p] * d_e[p]:
                gap = d_e[p] - math.sqrt(r2)
                owned[i] += 0.5 * k_e[p] * gap * gap    # each pair is listed once
    energy = 0.0
    for i in range(n):
        energy += owned[i]
    for m in range(link_i.size):
        r2 = 0.0
        for a in range(dim):
            d = minimum_image(X[link_i[m], a] - X[link_j[m], a], wrap[a], inv_wrap[a])
            r2 += d * d
        stretch = math.sqrt(r2) - link_d0[m]
        energy += 0.5 * link_k[m] * stretch * stretch
    return energy

"""Stability of the explicit CORDIS-ANIMA scheme for a scene (docs/model.md).

One oscillator X(n+1) = 2X(n) − X(n−1) − K' X(n) − Z' (X(n) − X(n−1)) with
K' = k T²/m and Z' = z T/m is stable iff 0 < Z' < 2 and K' + 2 Z' < 4. A
system of contacts is the same with K', Z' replaced by the largest eigenvalues
of M^(−1/2) K M^(−1/2) T² and M^(−1/2) Z M^(−1/2) T, where K and Z are the
stiffness and damping matrices Σ c_ij (e_i − e_j)(e_i − e_j)ᵀ ⊗ u_ij u_ijᵀ of
the contacts (a pair of equal masses: K', Z' doubled).
"""

import math
from dataclasses import dataclass

import numpy as np
import scipy.sparse.linalg as spla

from ..constants import FREE
from ..geometry import minimum_image
from ..jit import cached
from ..memory import check_fits

# peak memory of the contacts' list and the largest eigenvalues, per contact (measured with
# tracemalloc: 220 B at 40,401 masses with 614,667 contacts; no matrix is stored)
BYTES_PER_CONTACT = 250


@dataclass
class StabilityReport:
    """The stability margins of a scene at its time step T (s)."""
    time_step: float
    pair_rows: list          # (group a, group b, K', Z', stable, largest stable T) per proximity pair
    contacts_to_instability: float   # simultaneous viscous contacts of one mass that can go unstable
    initial_K: float         # largest K' eigenvalue of the initial configuration
    initial_Z: float         # largest Z' eigenvalue of the initial configuration
    initial_contacts: int    # most contacts of one free mass at t = 0
    largest_stable_step: float   # for the initial configuration (s)

    def __str__(self):
        """The report as ``mifluid check`` prints it (:meth:`text`)."""
        return self.text()

    @property
    def stable_limit(self):
        """The largest stable step (s): the smallest of the initial configuration's and every
        pair's (inf where nothing limits it)."""
        return min([self.largest_stable_step] + [row[5] for row in self.pair_rows])

    def problems(self):
        """Reasons to refuse the scene, in words (empty if it can run)."""
        out = []
        for a, b, K, Z, ok, t_max in self.pair_rows:
            if not ok:
                out.append(f"a single {a}–{b} contact is unstable at T = {self.time_step:.6g} s "
                           f"(K' = {K:.3g}, Z' = {Z:.3g}; need Z' < 2 and K' + 2Z' < 4): "
                           f"largest stable time step {t_max:.6g} s")
        if not scheme_stable(self.initial_K, self.initial_Z):
            out.append(f"the initial configuration is unstable at T = {self.time_step:.6g} s "
                       f"(largest K' = {self.initial_K:.3g}, Z' = {self.initial_Z:.3g} over its "
                       f"{self.initial_contacts} contacts per mass at most): largest stable time "
                       f"step {self.largest_stable_step:.6g} s")
        return out

    def text(self):
        lines = [f"time step T = {self.time_step:.6g} s"]
        for a, b, K, Z, ok, t_max in self.pair_rows:
            lines.append(f"  pair {a}–{b}: K' = {K:.3g}, Z' = {Z:.3g} -> {'stable' if ok else 'UNSTABLE'}"
                         f" (largest stable T {t_max:.6g} s)")
        lines.append(f"  a mass with more than {self.contacts_to_instability:.3g} simultaneous viscous "
                     "contacts can go unstable (dense clusters, shocks, fast collisions)")
        lines.append(f"  initial configuration: up to {self.initial_contacts} active interactions "
                     "per mass, "
                     f"largest K' = {self.initial_K:.3g}, Z' = {self.initial_Z:.3g} -> "
                     f"{'stable' if scheme_stable(self.initial_K, self.initial_Z) else 'UNSTABLE'}"
                     f" (largest stable T {self.largest_stable_step:.6g} s)")
        return "\n".join(lines)


def scheme_stable(K, Z):
    """Stability of the explicit scheme for normalised stiffness K' and damping Z'."""
    return Z < 2.0 and K + 2.0 * Z < 4.0 and K >= 0.0 and Z >= 0.0


def largest_stable_step(k_per_mass, z_per_mass):
    """Largest T with Z' = (z/m) T < 2 and K' + 2Z' < 4, K' = (k/m) T² (s); inf if both are 0."""
    a, b = k_per_mass, z_per_mass
    limits = [np.inf]
    if b > 0:
        limits.append(2.0 / b)
    if a > 0:       # the root (−2b + √(4b² + 16a)) / 2a, written without cancellation or inf/inf
        limits.append(8.0 / (2 * b + np.sqrt(4 * b * b + 16 * a)))
    return float(min(limits)) * (1 - 1e-12)


@cached()
def contact_product(z, i, j, c, u, w, out):
    """out := M^(−1/2) C M^(−1/2) z, C = Σ c (e_i − e_j)(e_i − e_j)ᵀ ⊗ u uᵀ over the contacts
    (i, j) of stiffness or damping c along the unit vectors u (rows), w = 1/√m for the free
    masses and 0 for the others; z and out (N, D). Per contact, s = c u · (w_i z_i − w_j z_j)
    adds w_i s u to out_i and −w_j s u to out_j, in contact order (the same sums every time)."""
    dim = u.shape[1]
    out[:] = 0.0
    for m in range(i.size):
        a, b = i[m], j[m]
        s = 0.0
        for d in range(dim):
            s += u[m, d] * (w[a] * z[a, d] - w[b] * z[b, d])
        s *= c[m]
        for d in range(dim):
            out[a, d] += w[a] * s * u[m, d]
            out[b, d] -= w[b] * s * u[m, d]


def _largest_eigenvalue(i, j, c, u, w):
    """Largest eigenvalue of M^(−1/2) C M^(−1/2) (:func:`contact_product`, 1/s² for stiffness,
    1/s for damping): dense below 400 unknowns, else Lanczos (ARPACK) on the product itself,
    no matrix stored."""
    keep = c != 0
    i, j, c, u = i[keep], j[keep], c[keep], u[keep]
    n, dim = w.size, u.shape[1]
    if i.size == 0 or not np.any((w[i] > 0) | (w[j] > 0)):
        return 0.0
    largest = float(np.max(np.abs(c) * np.maximum(w[i], w[j]) ** 2))
    if not np.isfinite(largest):
        return math.inf
    if largest > 1e100:       # LAPACK and ARPACK overflow near the largest float: scale first
        return largest * _largest_eigenvalue(i, j, c / largest, u, w)
    out = np.empty((n, dim))

    def product(z):
        contact_product(np.ascontiguousarray(z, float).reshape(n, dim), i, j, c, u, w, out)
        return out.ravel().copy()
    size = n * dim
    if size < 400:
        matrix = np.column_stack([product(column) for column in np.eye(size)])
        return float(np.linalg.eigvalsh(0.5 * (matrix + matrix.T))[-1])
    operator = spla.LinearOperator((size, size), matvec=product, dtype=float)
    start = np.random.default_rng(0).random(size)
    return float(spla.eigsh(operator, k=1, which="LA", v0=start, return_eigenvectors=False,
                            tol=1e-6)[0])


def analyse(system, positions, contacts):
    """Stability report of ``system`` at ``positions`` whose proximity pairs are ``contacts``.

    ``contacts`` is ``(i, j, r)`` of all pairs closer than the largest
    threshold (see ``model.pairs_within``).
    """
    T = system.time_step
    pairs, names = system.pairs, system.group_names
    rows = []
    for ga in range(pairs.ngroups):
        for gb in range(ga, pairs.ngroups):
            p = ga * pairs.ngroups + gb
            if pairs.de0[p] == 0 and pairs.dv0[p] == 0:
                continue
            masses = [system.mass[(system.group == g) & (system.motion == FREE)] for g in (ga, gb)]
            inverse = sum(1.0 / m.min() for m in masses if m.size)
            K, Z = pairs.k[p] * T * T * inverse, pairs.z[p] * T * inverse
            rows.append((names[ga], names[gb], K, Z, scheme_stable(K, Z),
                         largest_stable_step(pairs.k[p] * inverse, pairs.z[p] * inverse)))
    pair_Z = max((row[3] for row in rows), default=0.0)
    crowd = 2.0 / pair_Z if pair_Z > 0 else np.inf

    i, j, r = contacts
    p = system.group[i] * pairs.ngroups + system.group[j]
    k = np.where(r < pairs.de0[p], pairs.k[p], 0.0)
    z = np.where(r < pairs.dv0[p], pairs.z[p], 0.0)
    links = system.links
    i = np.concatenate([i, links.i])
    j = np.concatenate([j, links.j])
    k = np.concatenate([k, links.k])
    z = np.concatenate([z, links.z])
    active = (k > 0) | (z > 0)
    contacts = int(active.sum())
    check_fits(BYTES_PER_CONTACT * contacts,
               f"the stability analysis of {system.n} masses with {contacts} contacts",
               "run with --force (Simulation(check_stability=False)) to skip it; the run still "
               "stops at a blow-up")
    degree = np.bincount(np.concatenate([i[active], j[active]]), minlength=system.n)
    degree = degree[system.motion == FREE]
    i, j, k, z = i[active], j[active], k[active], z[active]
    d = minimum_image(positions[i] - positions[j], system.box.wrap, system.box.inv_wrap)
    r = np.linalg.norm(d, axis=1)
    u = np.ascontiguousarray(np.divide(d, r[:, None], out=np.zeros_like(d), where=r[:, None] > 0))
    w = np.where(system.motion == FREE, 1.0 / np.sqrt(system.mass), 0.0)
    lam_k, lam_z = (_largest_eigenvalue(i, j, c, u, w) for c in (k, z))
    return StabilityReport(T, rows, crowd, lam_k * T * T, lam_z * T,
                           int(degree.max(initial=0)), largest_stable_step(lam_k, lam_z))

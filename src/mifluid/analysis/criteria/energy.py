"""Energy and momentum: dissipation, and the momentum balance of the free masses."""

import numpy as np

from ...constants import FREE
from ..signals import line_fit
from ..thresholds import DISSIPATION_FRACTION, MOMENTUM_TOLERANCE
from .verdict import Verdict


def free_kinetic_energy(ds):
    """Σ ½ m v² over the free masses in each frame (J)."""
    free = ds["motion"].values == FREE
    speed2 = sum(ds[f"v{axis}"].values[free] ** 2 for axis in "xyz" if f"v{axis}" in ds)
    return 0.5 * np.nansum(ds["mass"].values[free, None] * speed2, axis=0)


def dissipation(ds):
    """Dissipation: the share of the energy the run had and was given that it lost.

    Lost energy E(0) + W(t) − E(t) − E_out(t), E the kinetic energy of the
    free masses plus the elastic energy, W the energy put in (work of driven
    masses on the rest, energy brought by sources), E_out the kinetic energy
    carried out of the box by removed masses. Value: lost / (E(0) + max W).
    Also the mean dissipated power (W) and the e-folding rate of the free
    kinetic energy (1/s, a log-linear fit).
    """
    times = ds["time"].values
    kinetic = free_kinetic_energy(ds)
    energy = kinetic + ds["potential_energy"].values
    work = ds["work_in"].values
    carried_out = ds["energy_out"].values if "energy_out" in ds else 0.0
    lost = energy[0] + work - energy - carried_out
    put_in = max(float(work.max()), 0.0)
    supplied = energy[0] + put_in
    fraction = float(lost[-1] / supplied) if supplied > 0 else np.nan
    positive = kinetic > 0
    rate = (-line_fit(times[positive], np.log(kinetic[positive])).slope
            if positive.sum() >= 3 else np.nan)
    duration = float(times[-1] - times[0])
    details = {"energy_lost_J": float(lost[-1]), "energy_supplied_J": supplied,
               "energy_initial_J": float(energy[0]), "energy_put_in_J": put_in,
               "mean_power_W": float(lost[-1]) / duration if duration > 0 else np.nan,
               "kinetic_decay_rate_s-1": rate}
    passed = bool(fraction >= DISSIPATION_FRACTION)
    reason = (f"{100 * fraction:.1f} % of the energy it had and was given is dissipated "
              f"(initial {energy[0]:.3g} J + put in {put_in:.3g} J; "
              f"{'at least' if passed else 'less than'} {100 * DISSIPATION_FRACTION:g} %)"
              if np.isfinite(fraction) else "no energy in the system")
    return Verdict("dissipation", passed, fraction, "1", reason, details)


def momentum_balance(ds):
    """Momentum balance of the free masses: P(t) − P(0) = Σ_e J_e(t).

    J_e the cumulative momentum each exchange gave them (the held masses'
    forces, gravity, the sources' emitted masses less their recoil on free
    objects, the masses removed at open sides). Value: the largest residual
    over the run relative to the largest momentum exchanged (|ΔP| + Σ |J_e|);
    details give each source's recoil impulse and the jet's momentum.
    """
    axes = [a for a in "xyz" if f"free_momentum_{a}" in ds]
    P = np.stack([ds[f"free_momentum_{a}"].values for a in axes], axis=-1)
    J = np.stack([ds[f"momentum_exchange_{a}"].values.T for a in axes], axis=-1)  # (t, e, D)
    residual = np.linalg.norm(P - P[0] - J.sum(axis=1), axis=-1)
    scale = np.linalg.norm(P - P[0], axis=-1) + np.linalg.norm(J, axis=-1).sum(axis=-1)
    value = float(residual.max() / scale.max()) if scale.max() > 0 else 0.0
    details = {f"exchange_{name}_N_s": np.linalg.norm(J[-1, e]).item()
               for e, name in enumerate(ds["exchange_name"].values)}
    if "sources" in ds.dims:
        for k, name in enumerate(ds["source_name"].values):
            details[f"recoil_{name}_N_s"] = [float(ds[f"source_impulse_{a}"][k, -1]) for a in axes]
            details[f"emitted_{name}"] = int(ds["source_emitted"][k, -1])
    passed = bool(value <= MOMENTUM_TOLERANCE)
    reason = (f"momentum of the free masses {'balances' if passed else 'does not balance'} what "
              f"was given to them: residual {value:.2g} of the {scale.max():.3g} N s exchanged")
    return Verdict("momentum_balance", passed, value, "1", reason, details)

"""The lift check's false alarms, measured on the records it judges: how often the lift's
periodogram stands out of its own background at frequencies where nothing sheds.

For each judged wake (a criteria file beside its run) the lift after formation is read, and
the statistic of the lift check (a peak's power over the mean of the other bins, ±2 bins of
it and the mean excluded; :func:`mifluid.analysis.signals.dominant_frequency`) is taken in a
window of three bins around the probe's frequency and around every other bin that is no
harmonic of it (more than 3 bins from each of its first seven multiples). The share of those
off-target windows at or above a threshold is that threshold's false-alarm rate in this
lift's own noise, to set beside white noise's (three bins: about 3 e^-threshold).

    python analysis/lift_controls.py results/criteria/E3_street/*/seed*.json

Prints a row per record: the bins, the probe's frequency, the statistic at it, and the
off-target share at 4.6 (one bin at 1 % in white noise), 5.7 (three bins at 1 %) and 10 (the
threshold the check uses).
"""

import argparse
import json
import pathlib

import netCDF4
import numpy as np

from mifluid.analysis.signals import peak_significance, periodogram

THRESHOLDS = (4.6, 5.7, 10.0)
HARMONICS = 7


def window_significance(power, centre):
    """The lift check's statistic (:func:`peak_significance`) of the largest power in bins
    ``centre`` ± 1."""
    low, high = max(centre - 1, 1), min(centre + 2, len(power))
    return float(peak_significance(power, low + int(np.argmax(power[low:high]))))


def off_target_rates(times, signal, target_hz, thresholds=THRESHOLDS):
    """(the statistic at ``target_hz``, the off-target windows' count, the share of them at
    or above each of ``thresholds``) of ``signal`` at ``times`` (s)."""
    freqs, power = periodogram(times, signal)
    target = int(round(target_hz / freqs[1]))
    off = np.array([window_significance(power, k) for k in range(3, len(power) - 2)
                    if all(abs(k - j * target) > 3 for j in range(1, HARMONICS + 1))])
    return (window_significance(power, target), len(off),
            [float(np.mean(off >= threshold)) for threshold in thresholds])


def record(criteria_path):
    """(case, seed, bins, probe frequency, the statistic there, windows, shares) of one judged
    wake, or None where it has no probe frequency, no lift or a run newer than its criteria."""
    criteria_path = pathlib.Path(criteria_path)
    run = (criteria_path.parents[2].parent / "runs" / criteria_path.parent.parent.name /
           criteria_path.parent.name / f"{criteria_path.stem}.nc")
    if not run.exists() or run.stat().st_mtime > criteria_path.stat().st_mtime:
        return None
    verdicts = json.loads(criteria_path.read_text())
    verdicts = verdicts if isinstance(verdicts, list) else verdicts["verdicts"]
    details = next(v["details"] for v in verdicts if v["phenomenon"] == "von_karman")
    if not details.get("probe_frequency_hz"):
        return None
    with netCDF4.Dataset(run) as ds:
        names = ds["group"].getncattr("flag_meanings").split()
        if "obstacle" not in names:
            return None
        times = np.asarray(ds["time"][:])
        lift = np.asarray(ds["group_force_y"][names.index("obstacle")])
    formed = times >= (details.get("spectrum_from_s") or times[0])
    at, windows, shares = off_target_rates(times[formed], lift[formed],
                                           details["probe_frequency_hz"])
    return (criteria_path.parent.name, criteria_path.stem, int(formed.sum()) // 2 + 1,
            details["probe_frequency_hz"], at, windows, shares)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("criteria", nargs="+", type=pathlib.Path,
                        help="criteria JSON files of judged wakes (their runs beside, in runs/)")
    args = parser.parse_args()
    print(f"{'case':18s} {'seed':5s} {'bins':>4s} {'f_probe Hz':>10s} {'at probe':>8s} "
          f"{'windows':>7s} " + " ".join(f"{'P(>=' + format(t, 'g') + ')':>8s}"
                                          for t in THRESHOLDS))
    for path in args.criteria:
        row = record(path)
        if row is not None:
            case, seed, bins, frequency, at, windows, shares = row
            print(f"{case:18s} {seed:5s} {bins:4d} {frequency:10.5f} {at:8.2f} {windows:7d} "
                  + " ".join(f"{share:8.3f}" for share in shares))


if __name__ == "__main__":
    main()

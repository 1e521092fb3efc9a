"""analysis/lift_controls.py: the lift check's statistic off the probe's frequency is a
false-alarm rate; on white noise it is white noise's, and a sinusoid at the probe is found
there and counted nowhere else."""

import importlib.util
import pathlib

import numpy as np

SCRIPT = pathlib.Path(__file__).resolve().parents[1] / "analysis" / "lift_controls.py"
spec = importlib.util.spec_from_file_location("lift_controls", SCRIPT)
lift_controls = importlib.util.module_from_spec(spec)
spec.loader.exec_module(lift_controls)


def test_off_target_windows_of_white_noise_give_white_noise_false_alarms():
    """Each bin's power over the mean is exponential: a window of three bins reaches t with a
    probability between e^-t (three bins as one) and 3 e^-t (three independent ones)."""
    rng = np.random.default_rng(0)
    times = np.arange(1000) * 4.0
    shares = np.mean([lift_controls.off_target_rates(times, rng.normal(size=1000), 0.0129)[2]
                      for _ in range(30)], axis=0)
    for threshold, share in zip(lift_controls.THRESHOLDS, shares):
        assert 0.7 * np.exp(-threshold) <= share + 1e-3 and share <= 1.3 * 3 * np.exp(-threshold)


def test_a_sinusoid_at_the_probe_is_found_there_and_its_harmonics_are_not_counted():
    rng = np.random.default_rng(1)
    times = np.arange(1000) * 4.0
    frequency = 0.0129
    lift = rng.normal(size=1000) + 0.5 * np.sin(2 * np.pi * frequency * times) + \
        0.5 * np.sin(2 * np.pi * 2 * frequency * times)
    at, windows, shares = lift_controls.off_target_rates(times, lift, frequency)
    assert at > 10 and shares[-1] == 0.0                   # its second harmonic is left out
    assert windows < 500 - 7 * 7

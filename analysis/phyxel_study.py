"""The phyxel surface's own measurements (paper §4.3): OUT_PREFIX.{csv files, png}.

  modes.csv   per preset, modes measured from an impulse response beside the computed ones
  zone.csv    per preset, the zone of influence (area, peak) of a particle at rest and of a
              particle that touches the surface for 0.1 s and leaves, over 2 s
  tail.csv    per preset, the comet's tail length of a moving particle against its speed
  zone.png    the three as figures
"""

import argparse
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import pandas as pd  # noqa: E402

from mifluid.apps import workflow  # noqa: E402
from mifluid.io.atomic import write_atomically, write_text  # noqa: E402
from mifluid.refine.phyxels import PRESETS, comet_tail, impulse_modes, resting_zone  # noqa: E402

SPEEDS = [0.1, 0.2, 0.4, 0.7, 1.0, 1.5]


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("prefix", type=pathlib.Path, help="output folder")
    args = parser.parse_args(argv)
    modes = pd.DataFrame([row for preset in PRESETS for row in impulse_modes(preset)])
    zones, tails = [], []
    for preset in PRESETS:
        for case, stay in (("at rest", None), ("touch 0.1 s", 10)):
            (times, areas, peaks), _ = resting_zone(preset, stay=stay)
            zones += [{"preset": preset, "case": case, "time_s": t, "area_m2": a, "peak_m": p}
                      for t, a, p in zip(times, areas, peaks)]
        tails += [{"preset": preset, "speed_m_s": v, "tail_m": comet_tail(preset, v)}
                  for v in SPEEDS]
    zones, tails = pd.DataFrame(zones), pd.DataFrame(tails)
    for name, frame in (("modes", modes), ("zone", zones), ("tail", tails)):
        write_text(frame.to_csv(index=False), args.prefix / f"{name}.csv")
    fig, axes = plt.subplots(1, 3, figsize=(13, 3.6), constrained_layout=True)
    for k, preset in enumerate(PRESETS):
        for case, style in (("at rest", "-"), ("touch 0.1 s", ":")):
            rows = zones[(zones.preset == preset) & (zones.case == case)]
            axes[0].plot(rows.time_s, rows.area_m2 * 1e4, style, color=f"C{k}",
                         label=f"{preset}, {case}")
            axes[1].plot(rows.time_s, rows.peak_m * 1e3, style, color=f"C{k}")
        rows = tails[tails.preset == preset]
        axes[2].plot(rows.speed_m_s, rows.tail_m, "o-", color=f"C{k}", label=preset)
    axes[0].set(xlabel="time (s)", ylabel="area of ZI (cm²)", title="zone of influence: area")
    axes[1].set(xlabel="time (s)", ylabel="peak deformation (mm)", title="zone of influence: peak")
    axes[2].set(xlabel="particle speed (m/s)", ylabel="tail length (m)", title="comet's tail")
    axes[0].legend(fontsize=6)
    axes[2].legend(fontsize=7)
    write_atomically(args.prefix / "zone.png",
                     lambda temporary: fig.savefig(temporary, dpi=150, format="png"))
    print(modes.to_string(index=False))
    print(tails.pivot(index="speed_m_s", columns="preset", values="tail_m").to_string())
    return 0


def rule_arguments(snakemake):
    """The command line of the ``phyxel_study`` job."""
    return [snakemake.params.folder]


if __name__ == "__main__":      # by hand, or by Snakemake's script: directive
    sys.exit(workflow.run(main, rule_arguments))

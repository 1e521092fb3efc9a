"""The Navier-Stokes reference (lattice Boltzmann, lbmpy) on the Schäfer & Turek (1996) 2D
benchmarks: a coarse run in the default suite, the published ranges at 40 cells across D."""

import numpy as np
import pytest

pytest.importorskip("lbmpy")

from mifluid.study.lattice_boltzmann import BENCHMARKS, cylinder_wall, schafer_turek  # noqa: E402


def middle(bounds):
    return 0.5 * (bounds[0] + bounds[1])


def test_the_interpolated_wall_puts_each_link_s_end_on_the_circle():
    """q of a link from a fluid cell's centre to the disc: its end on the circle (to 1e-12)."""
    wall, inside = cylinder_wall((10.0, 8.0), 4.3)

    class Links:                                    # what lbmpy hands the callback
        offset = (-1, -1)
        index_array = np.zeros(8, dtype=[("x", "i4"), ("y", "i4"), ("dir", "i4"), ("q", "f8")])

        @staticmethod
        def link_offsets():
            return np.array([[1, 0], [-1, 0], [0, 1], [0, -1], [1, 1], [-1, -1], [1, -1],
                             [-1, 1]])
    centres = [(5.5, 8.5), (14.5, 8.5), (10.5, 3.5), (10.5, 12.5), (6.5, 4.5), (13.5, 11.5),
               (6.5, 11.5), (13.5, 4.5)]
    for link, (x, y) in zip(Links.index_array, centres):
        link["x"], link["y"] = x + 0.5, y + 0.5      # ghost layer: index = cell + 1
    wall.init_wall_distance(Links)
    ends = np.array(centres) + Links.index_array["q"][:, None] * Links.link_offsets()
    assert not any(inside(x, y) for x, y in centres)
    assert np.allclose(np.hypot(ends[:, 0] - 10.0, ends[:, 1] - 8.0), 4.3, atol=1e-12)
    assert np.all((0 < Links.index_array["q"]) & (Links.index_array["q"] <= 1))


def test_a_coarse_steady_channel_is_near_the_benchmark():
    """2D-1 (Re 20) at 20 cells across D and lattice speed 0.05 (Ma 0.09), 8 s: C_d within
    0.6 % and L_a within 1.5 % of the published ranges' middles, C_l of the right sign and
    size (0.0094 against 0.0107: the lift is a small difference of the two sides)."""
    flow = schafer_turek("2D-1", cells_per_diameter=20, lattice_speed=0.05)
    ranges = BENCHMARKS["2D-1"]["ranges"]
    assert flow.results["drag_coefficient"] == pytest.approx(
        middle(ranges["drag_coefficient"]), rel=0.006)
    assert flow.results["recirculation_length_m"] == pytest.approx(
        middle(ranges["recirculation_length_m"]), rel=0.015)
    assert flow.results["lift_coefficient"] == pytest.approx(
        middle(ranges["lift_coefficient"]), rel=0.2)
    assert flow.cells == (440, 82)


@pytest.mark.slow
def test_the_steady_benchmark_at_40_cells_across_d():
    """2D-1 at 40 cells across D, lattice speed 0.025 (Ma 0.04): C_d 5.587 and L_a 0.0851 m
    within the published ranges; C_l 0.0102, 2 % below its range (0.0104-0.0110)."""
    flow = schafer_turek("2D-1", cells_per_diameter=40, lattice_speed=0.025)
    within = flow.within()
    assert within["drag_coefficient"][2] and within["recirculation_length_m"][2], within
    low = BENCHMARKS["2D-1"]["ranges"]["lift_coefficient"][0]
    assert flow.results["lift_coefficient"] == pytest.approx(low, rel=0.03)


@pytest.mark.slow
def test_the_periodic_benchmark_at_40_cells_across_d():
    """2D-2 (Re 100) at 40 cells across D, lattice speed 0.025: St 0.302 within 0.295-0.305; the
    largest C_d 3.255 and C_l 0.989 within 1 % of their ranges (3.22-3.24, 0.99-1.01)."""
    flow = schafer_turek("2D-2", cells_per_diameter=40, lattice_speed=0.025)
    ranges = BENCHMARKS["2D-2"]["ranges"]
    assert flow.within()["strouhal"][2], flow.results
    for name in ("drag_coefficient_max", "lift_coefficient_max"):
        low, high = ranges[name]
        assert low * 0.99 <= flow.results[name] <= high * 1.01, (name, flow.results[name])

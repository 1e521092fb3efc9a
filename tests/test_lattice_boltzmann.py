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


def test_a_scene_s_same_box_has_its_body_held_flow_and_band():
    """re95_quick's scene: the 9.6 m x 4.8 m periodic box, the ring's centre, U = 0.09 m/s
    held, one band 8.0-9.6 m relaxing to 0.09 m/s in 2 s; walls or an open side refused."""
    from mifluid.scene import load_scene
    from mifluid.study.lattice_boltzmann import wake_box
    band = ("forcing.inflow={groups: [fluid], axis: x, velocity: 0.09 m/s, region: {lower: "
            "[8.0 m, 0 m], upper: [9.6 m, 4.8 m]}, refresh: {time: 2 s, temperature: 1e-5 J}}")
    scene = load_scene("config/scenes/e3_street.yaml", ["forcing.flow.velocity=0.09", band])
    box = wake_box(scene, "obstacle", 0.8)
    assert (box.length, box.height, box.centre, box.diameter) == (9.6, 4.8, (2.4, 2.4), 0.8)
    assert box.speed == pytest.approx(0.09) and box.bands == (((8.0, 9.6), 2.0, 0.09),)
    with pytest.raises(ValueError, match="not periodic both ways"):
        wake_box(load_scene("config/scenes/e3_pressure.yaml", []), "obstacle", 0.4)
    with pytest.raises(ValueError, match="no obstacle group"):
        wake_box(scene, "cylinder", 0.8)
    solid = load_scene("config/scenes/e3_street.yaml", [
        "groups.obstacle.place={type: lattice, lower: [0 m, 0 m], upper: [9.6 m, 4.8 m], "
        "spacing: 4 cm, within: {center: [2.0 m, 2.2 m], radius: 39 cm}}"])
    assert wake_box(solid, "obstacle", 0.79).centre == (2.0, 2.2)
    cut = load_scene("config/scenes/e3_street.yaml", [
        "groups.obstacle.place={type: cut, group: fluid, regions: [{type: disc, "
        "center: [2.1 m, 2.3 m], radius: 39 cm}]}"])
    assert wake_box(cut, "obstacle", 0.79).centre == (2.1, 2.3)


def test_the_band_s_filter_removes_the_grid_scale_mode_and_keeps_smooth_flow():
    """[1, 2, 1] / 4 on each axis: the mode alternating from cell to cell along x or y is
    removed exactly, a uniform flow kept, a long wave (20 cells) kept to 2.5 %."""
    from mifluid.study.lattice_boltzmann import _smoothed
    i, j = np.meshgrid(np.arange(40), np.arange(20), indexing="ij")
    for alternating in ((-1.0) ** i, (-1.0) ** j, (-1.0) ** (i + j)):
        field = np.stack([1.0 + alternating, alternating], axis=-1)
        assert np.allclose(_smoothed(field), [1.0, 0.0], atol=1e-15)
    wave = np.stack([np.sin(2 * np.pi * j / 20)] * 2, axis=-1)
    assert np.allclose(_smoothed(wave), wave * np.cos(np.pi / 20) ** 2, atol=1e-12)
    assert np.abs(_smoothed(wave) - wave).max() < 0.025


def test_a_periodic_wake_below_onset_is_steady_and_holds_its_bulk_speed():
    """Re 20 past a disc in a periodic 8 D x 4 D box whose band 6-8 D behind relaxes the wake
    to U in 0.5 D / U, 10 cells across D, 40 D / U: the mean velocity held at U to 1e-4 (the
    wall's lost mass given back at rest does not push it), no lift, no frequency, a closed wake
    behind the body and a drag above the unconfined 2.0 (blockage 1/4). Without the band the
    same box sheds (St 0.124, C_l 1.4 at 10 and at 20 cells across D): the body sits in its
    image's wake."""
    from mifluid.study.lattice_boltzmann import Box, periodic_wake
    box = Box(8.0, 4.0, (2.0, 2.0), 1.0, 1.0, bands=(((6.0, 8.0), 0.5, 1.0),))
    wake = periodic_wake(box, 20, cells_per_diameter=10, flow_times=40)
    assert wake["held_speed_over_u"] == pytest.approx(1.0, abs=1e-4)
    assert np.isnan(wake["strouhal"]) and wake["lift_amplitude"] < 1e-3
    assert 0.3 < wake["wake_length_d"] < 2.0 and wake["drag_coefficient"] > 2.0
    assert wake["cells"] == [80, 40]


def _sampled_wake(reynolds, particles=20_000, seed=0):
    """The Navier-Stokes wake of re95_quick's box (10 cells across D, 120 D / U, the second
    half sampled twice per D / U) sampled onto particles drawn anew in each frame (velocities
    bilinear in the periodic lattice), a fixed ring of 27 masses for the body, the solver's
    drag and lift as its force: what the judge reads of a particle run. Returns (the
    solver's answer, the dataset)."""
    import synthetic
    from scipy.interpolate import RegularGridInterpolator

    from mifluid.study.lattice_boltzmann import Box, periodic_wake
    box = Box(9.6, 4.8, (2.4, 2.4), 0.8, 0.09, bands=(((8.0, 9.6), 2.0, 0.09),))
    frames = []
    answer = periodic_wake(box, reynolds, cells_per_diameter=10, flow_times=120,
                           samples_per_flow_time=2, on_sample=lambda *f: frames.append(f))
    spacing = box.diameter / 10
    nodes = [np.arange(-1, n + 1) * spacing + 0.5 * spacing for n in answer["cells"]]
    rng = np.random.default_rng(seed)
    x, y = rng.random((particles, len(frames))) * 9.6, rng.random((particles, len(frames))) * 4.8
    inside = np.hypot(x - 2.4, y - 2.4) < 0.4
    x[inside], y[inside] = np.nan, np.nan
    vx, vy = np.empty_like(x), np.empty_like(x)
    for k, (_, velocity, _) in enumerate(frames):
        wrapped = np.pad(velocity, ((1, 1), (1, 1), (0, 0)), mode="wrap")
        points = np.nan_to_num(np.stack([x[:, k], y[:, k]], axis=1))
        vx[:, k] = RegularGridInterpolator(nodes, wrapped[..., 0])(points)
        vy[:, k] = RegularGridInterpolator(nodes, wrapped[..., 1])(points)
    angle = np.linspace(0, 2 * np.pi, 27, endpoint=False)
    ring = np.ones((27, len(frames)))
    ox, oy = (2.4 + 0.35 * np.cos(angle))[:, None] * ring, (2.4 + 0.35 * np.sin(angle))[:, None] * ring
    force = np.zeros((len(frames), 2, 2))
    force[:, 1] = [coefficients for _, _, coefficients in frames]
    group = np.r_[np.zeros(particles), np.ones(27)]
    times = np.array([t for t, _, _ in frames])
    ds = synthetic.trajectory_dataset(
        np.r_[x, ox], np.r_[y, oy], np.r_[vx, 0 * ox], np.r_[vy, 0 * oy], times - times[0],
        upper=(9.6, 4.8), periodic=(True, True), group=group, motion=group,
        names=("fluid", "cylinder"), group_force=force)
    return answer, ds


def test_the_judge_finds_the_street_of_the_navier_stokes_solver():
    """The same-box street at Re 82 (St 0.18) sampled onto 20,000 particles: every check of
    the street passes, its rows in most frames after formation, the probe's St the solver's
    to 2 %; below onset (Re 30) the same box is no street."""
    from mifluid.analysis import criteria
    answer, ds = _sampled_wake(82)
    verdict = criteria.von_karman(ds, "cylinder", diameter=0.8, flow_speed=0.09)
    assert verdict.passed, verdict.reason
    assert verdict.details["street_frame_fraction"] > 0.75
    assert verdict.value == pytest.approx(answer["strouhal"], rel=0.02)
    steady, ds = _sampled_wake(30)
    verdict = criteria.von_karman(ds, "cylinder", diameter=0.8, flow_speed=0.09)
    assert np.isnan(steady["strouhal"]) and not verdict.passed
    assert not verdict.details["check_frequency"] and verdict.details["street_frames"] == 0


@pytest.mark.parametrize("onset", [21.0, 49.5, 73.2, 99.0])
def test_the_onset_is_bracketed_to_two_percent(onset):
    from mifluid.study.lattice_boltzmann import onset_reynolds
    tried = []

    def sheds(re):
        tried.append(re)
        return re > onset
    steady, shedding = onset_reynolds(sheds, 20.0, 100.0)
    assert steady <= onset < shedding and (shedding - steady) / shedding <= 0.02
    assert tried[:2] == [100.0, 20.0] and len(tried) <= 10
    assert steady in tried and shedding in tried


def test_an_onset_outside_its_bracket_is_named():
    from mifluid.study.lattice_boltzmann import onset_reynolds
    with pytest.raises(ValueError, match="does not shed at Re 40: no onset below it"):
        onset_reynolds(lambda re: re > 49.5, 20.0, 40.0)
    with pytest.raises(ValueError, match="sheds at Re 60 already"):
        onset_reynolds(lambda re: re > 49.5, 60.0, 100.0)

"""Cell lists against all pairs; thread-count independence; periodic wrapping."""

import numpy as np
import pytest
from conftest import points_scene, proximity, random_fluid

from mifluid import Simulation
from mifluid.engine.neighbours import CellGrid, all_pairs_within
from mifluid.geometry import Box
from mifluid.jit import numba


def half_list_pairs(lists):
    """The (i, j) mass pairs of a half list pair by pair, as listed (i the owner)."""
    order = lists.order
    return [(int(order[q]), int(order[p])) for q in range(len(lists.nnbr))
            for p in lists.nbr[q, :lists.nnbr[q]]]


def grid_cell(grid, x):
    """The cell (a tuple of indices) of position x in ``grid``."""
    c = np.floor((x - grid.lower) / grid.width).astype(int)
    return tuple(np.where(grid.box.periodic, c % grid.counts, np.clip(c, 0, grid.counts - 1)))


@pytest.mark.parametrize("dim", [2, 3])
@pytest.mark.parametrize("periodic", [(True, True, True), (False, False, False), (True, False, True)])
@pytest.mark.parametrize("side", [0.25, 0.6, 1.3])       # 1 or 2 cells per axis, and many
def test_half_lists_hold_every_pair_once(dim, periodic, side):
    rng = np.random.default_rng(int(side * 10) + dim)
    X = rng.random((500, dim)) * side
    flags = np.array(periodic[:dim])
    box = Box(np.zeros(dim), np.full(dim, side), flags)
    if not flags.all():
        X[:20] += rng.normal(0, 0.3, (20, dim)) * ~flags   # some masses outside open axes
    radius, viscous_radius = 0.12, 0.05
    grid = CellGrid(box, X, radius)
    lists = grid.half_lists(X, np.ones(len(X), bool), (radius, viscous_radius))
    for within, listed in ((radius, half_list_pairs(lists)),
                           (viscous_radius, half_list_pairs(lists._replace(
                               nbr=lists.vnbr, nnbr=lists.nvnbr)))):
        reference = {tuple(p) for p in all_pairs_within(X, box.wrap, box.inv_wrap, within)}
        assert len(listed) == len(set(listed))                       # none twice ...
        assert {(min(p), max(p)) for p in listed} == reference       # ... or both ways
    # the rule that makes the parallel sums race-free: a pair's masses are in one slab or in
    # two consecutive ones, the owner's first, and the even slabs never share a mass's slab
    slab = np.empty(len(X), int)
    for s in range(len(lists.slab_start) - 1):
        slab[lists.order[lists.slab_start[s]:lists.slab_start[s + 1]]] = s
    count = len(lists.slab_start) - 1
    assert sorted(lists.order) == list(range(len(X)))
    # a cell's masses are consecutive places, in index order
    cells = [grid_cell(grid, X[i]) for i in lists.order]
    for cell in set(cells):
        places = np.flatnonzero([c == cell for c in cells])
        assert np.all(np.diff(places) == 1) and np.all(np.diff(lists.order[places]) > 0)
    assert count == 1 or not box.periodic[grid.slab_axis] or count % 2 == 0
    for i, j in half_list_pairs(lists):
        assert slab[j] == slab[i] or slab[j] == (slab[i] + 1) % count


def test_the_slab_axis_is_the_longest_and_periodic_slabs_are_even():
    box = Box(np.zeros(2), np.array([3.3, 0.5]), np.array([True, True]))
    grid = CellGrid(box, np.zeros((10, 2)), 0.1)
    assert grid.slab_axis == 0 and grid.counts[0] % 2 == 0 and np.all(grid.width >= 0.1)


@pytest.mark.parametrize("dim", [2, 3])
def test_results_do_not_depend_on_the_thread_count(dim):
    x, v, side = random_fluid(600, dim, seed=11, speed=0.3)
    scene = points_scene(x, box=([0] * dim, [side] * dim), periodic=[True] * dim,
                         interactions={"p": proximity()})
    results = []
    for threads in (1, 2):
        sim = Simulation.from_dict(scene, threads=threads)
        sim.set_velocities(v)
        sim.step(300)
        results.append((sim.positions, sim.forces, sim.potential_energy()))
    numba.set_num_threads(numba.config.NUMBA_NUM_THREADS)
    for one, two in zip(*results):
        assert np.array_equal(one, two)


def test_the_skin_changes_the_lists_but_not_the_physics():
    x, v, side = random_fluid(400, 2, seed=5, speed=0.5)
    scene = points_scene(x, box=([0, 0], [side, side]), periodic=[True, True],
                         interactions={"p": proximity()})
    thin, thick = Simulation.from_dict(scene, skin=0.004), Simulation.from_dict(scene, skin=0.03)
    for sim in (thin, thick):
        sim.set_velocities(v)
        sim.step(300)
    assert thin.rebuilds > 3 * thick.rebuilds
    assert np.allclose(thin.positions, thick.positions, rtol=0, atol=1e-12)


def test_periodic_wrap_and_interaction_across_the_boundary():
    sim = Simulation.from_dict(points_scene(
        [[0.01, 0.5], [0.99, 0.5]], box=([0, 0], [1, 1]), periodic=[True, True],
        interactions={"p": proximity("buffer")}))
    # 2 cm apart through the boundary: they repel along x, away from the boundary
    force = sim.forces
    assert force[0, 0] > 0 and force[1, 0] < 0
    assert force[0, 0] == pytest.approx(0.15 * (0.09 - 0.02), rel=1e-9)
    sim.set_velocities([[-0.5, 0.0], [0.5, 0.0]])
    sim.step(200)
    x = sim.positions
    assert np.all((x >= 0) & (x < 1))


def test_masses_leave_through_open_boundaries():
    sim = Simulation.from_dict(points_scene([[0.9, 0.5]], box=([0, 0], [1, 1])))
    sim.set_velocities([[1.0, 0.0]])
    sim.step(1050)
    assert sim.positions[0, 0] == pytest.approx(1.9)


def test_stepping_one_at_a_time_equals_stepping_in_one_call():
    # the neighbour list must be renewed at the same steps whatever the call pattern
    x, v, side = random_fluid(300, 2, seed=3, speed=0.5)
    scene = points_scene(x, box=([0, 0], [side, side]), periodic=[True, True],
                         interactions={"p": proximity()})
    one, many = Simulation.from_dict(scene), Simulation.from_dict(scene)
    for sim in (one, many):
        sim.set_velocities(v)
    for _ in range(200):
        one.step()
    many.step(200)
    assert one.rebuilds > 2 and np.array_equal(one.positions, many.positions)


@pytest.mark.parametrize("radius", [1e-9, 1e-300])
def test_a_tiny_radius_finds_nothing_without_overflowing_the_cell_grid(radius):
    from mifluid.engine.neighbours import pairs_within
    box = Box(np.zeros(2), np.full(2, 10.0), np.array([False, False]))
    X = np.random.default_rng(0).random((50, 2)) * 10
    i, j, r = pairs_within(X, box, radius)
    assert len(i) == 0


def listed_pairs(lists):
    """Every (min, max) mass pair the elastic half lists hold."""
    return {(min(p), max(p)) for p in half_list_pairs(lists)}


@pytest.mark.parametrize("dim", [2, 3])
@pytest.mark.parametrize("periodic", [True, False])
def test_a_list_the_watch_keeps_holds_every_pair_within_the_threshold(dim, periodic):
    """Displacements of every kind and size since the build (a uniform drift, a shear, a
    local jet, random kicks, all together): whenever the watch keeps the list, every pair now
    within the threshold r is in it; a drift of three skins is kept, one beyond the reach
    r / 2 + skin is not, and the classic rule (every move below skin / 2) always is."""
    from mifluid.engine.neighbours import still_listed
    rng = np.random.default_rng(dim + 2 * periodic)
    side, r, skin = 1.2, 0.09, 0.0135
    X0 = rng.random((600 if dim == 2 else 1500, dim)) * side
    box = Box(np.zeros(dim), np.full(dim, side), np.full(dim, periodic))
    grid = CellGrid(box, X0, r + skin)
    lists = grid.half_lists(X0, np.ones(len(X0), bool), (r + skin, 0.0))
    listed = listed_pairs(lists)
    reach = r / 2 + skin

    def kept(X):
        return still_listed(X, X0, box.wrap, box.inv_wrap, lists, skin, reach)

    kept_some, refused_some = 0, 0
    for trial in range(60):
        scale = skin * 10 ** rng.uniform(-1.5, 1)
        drift = rng.normal(0, 3 * scale, dim) * (trial % 2)
        shear = np.zeros_like(X0)
        shear[:, 0] = rng.normal(0, scale) * (X0[:, -1] - side / 2)
        jet = np.where(np.abs(X0[:, -1] - side / 2) < 0.1, 1.0, 0.0)[:, None] * rng.normal(
            0, scale, dim)
        kicks = rng.normal(0, scale / 4, X0.shape) * (rng.random((len(X0), 1)) < 0.1)
        X = X0 + drift + shear * (trial % 3 == 0) + jet * (trial % 5 == 0) + kicks
        if periodic:
            X %= side
        if kept(X):
            kept_some += 1
            near = {tuple(p) for p in all_pairs_within(X, box.wrap, box.inv_wrap, r)}
            assert near <= listed, (trial, scale, len(near - listed))
        else:
            refused_some += 1
    assert kept_some > 10 and refused_some > 10
    far = 3 * skin * np.eye(dim)[0]                      # a drift of 3 skins: kept
    assert kept(X0 + far if not periodic else (X0 + far) % side)
    assert not kept(X0 + 1.5 * reach * np.eye(dim)[0])   # beyond the reach: rebuilt
    small = rng.uniform(-0.25, 0.25, X0.shape) * skin    # every move below skin / 2: kept
    assert kept(X0 + small if not periodic else (X0 + small) % side)


def test_the_bulk_pairs_come_first_within_their_own_thresholds():
    """Rows list the pairs of two bulk masses first, within the bulk's radii, then those with
    a minor mass (an obstacle's) within the largest: every pair once, each where it belongs."""
    rng = np.random.default_rng(7)
    X = rng.random((800, 2)) * 1.5
    minor = np.zeros(len(X), bool)
    minor[rng.choice(len(X), 40, replace=False)] = True
    box = Box(np.zeros(2), np.full(2, 1.5), np.array([True, True]))
    radii = (0.12, 0.07, 0.10, 0.05)          # elastic, viscous; the bulk's elastic, viscous
    grid = CellGrid(box, X, radii[0])
    lists = grid.half_lists(X, np.ones(len(X), bool), radii, minor=minor)
    order = lists.order
    for nbr, count, bulk, (radius, bulk_radius) in (
            (lists.nbr, lists.nnbr, lists.nbulk, radii[0::2]),
            (lists.vnbr, lists.nvnbr, lists.nvbulk, radii[1::2])):
        pairs = {"bulk": [], "minor": []}
        for q in range(len(X)):
            for m in range(count[q]):
                i, j = int(order[q]), int(order[nbr[q, m]])
                pairs["bulk" if m < bulk[q] else "minor"].append((min(i, j), max(i, j)))
        assert all(not minor[i] and not minor[j] for i, j in pairs["bulk"])
        assert all(minor[i] or minor[j] for i, j in pairs["minor"])
        every = pairs["bulk"] + pairs["minor"]
        assert len(every) == len(set(every))
        near = {p for p in all_pairs_within(X, box.wrap, box.inv_wrap, radius)}
        expected = {(i, j) for i, j in near if minor[i] or minor[j] or
                    np.sum(box_distance(X[i] - X[j], box) ** 2) < bulk_radius ** 2}
        assert set(every) == expected


def box_distance(d, box):
    return d - box.wrap * np.rint(d * box.inv_wrap)

"""Interactive mode on a virtual screen (SDL's dummy video driver) with scripted mouse events:
the recorded gesture replays to the same final state, bit for bit."""

import numpy as np
import pytest

pygame = pytest.importorskip("pygame")

from mifluid.apps import cli  # noqa: E402
from mifluid.apps.play import Player  # noqa: E402
from mifluid.io import trajectory  # noqa: E402
from mifluid.scene import load_scene  # noqa: E402

SHORT = ["duration=2 s", "groups.fluid.place.upper=[3.0 m, 0.6 m]"]


@pytest.fixture
def screen(monkeypatch):
    monkeypatch.setenv("SDL_VIDEODRIVER", "dummy")


def drag(player, frames, pixels):
    """Press the left button, move through ``pixels`` one per frame, hold still, release before
    the last frame."""
    post = pygame.event.post
    post(pygame.event.Event(pygame.MOUSEBUTTONDOWN, pos=pixels[0], button=1))
    for frame in range(frames):
        if frame < len(pixels):
            post(pygame.event.Event(pygame.MOUSEMOTION, pos=pixels[frame], rel=(0, 0),
                                    buttons=(1, 0, 0)))
        if frame == frames - 1:
            post(pygame.event.Event(pygame.MOUSEBUTTONUP, pos=pixels[-1], button=1))
        player.frame()


def test_a_dragged_obstacle_replays_exactly(screen, scenes, tmp_path):
    player = Player(load_scene(scenes / "e5_moved_obstacle.yaml", SHORT), group="obstacle",
                    fps=25, size=400, max_speed=0.5)
    members = player.sim.system.group == player.sim.system.group_names.index("obstacle")
    start = player.sim.positions[members].mean(axis=0)
    # from the obstacle's centre to the right and up, faster than it may follow (0.84 m/s),
    # then hold still while it catches up, and let go
    begin = player.to_pixels(start[None])
    pixels = [(int(begin[0][0]) + 4 * k, int(begin[1][0]) - 2 * k) for k in range(12)]
    drag(player, 24, pixels)
    for _ in range(3):
        player.frame()
    moved = player.sim.positions[members].mean(axis=0)
    wanted = player.to_world(pixels[-1])
    assert moved[0] > start[0] + 0.1 and moved[1] > start[1] + 0.02
    assert np.allclose(moved, wanted, atol=0.5 * 3.0 / 400 + 1e-9)   # within a pixel
    # followed at most max_speed
    speed = np.hypot(np.diff(player.samples["x"]), np.diff(player.samples["y"])) / \
        np.diff(player.samples["t"])
    assert speed.max() <= 0.5 + 1e-9 and speed.max() > 0.45
    replay_scene = player.save(tmp_path / "gesture.csv", result=tmp_path / "play.nc")
    player.close()
    assert cli.main(["run", str(replay_scene), "-o", str(tmp_path / "replay.nc")]) == 0
    played, replayed = trajectory.read(tmp_path / "play.nc"), trajectory.read(tmp_path / "replay.nc")
    assert played.sizes == replayed.sizes
    for name in ("x", "y", "vx", "vy"):
        assert np.array_equal(played[name].values, replayed[name].values, equal_nan=True)
    assert float(replayed.time[-1]) == pytest.approx(27 * player.steps_per_frame * player.sim.T)


def test_play_command_without_a_driven_group_says_so(screen, scenes, tmp_path, capsys):
    code = cli.main(["play", str(scenes / "e5_leaf.yaml"), "--record", str(tmp_path / "g.csv"),
                     "--duration", "0.1 s"])
    assert code == 2
    assert "no driven group" in capsys.readouterr().err
    assert not (tmp_path / "g.csv").exists()


def test_play_command_records_until_the_duration(screen, scenes, tmp_path, capsys):
    code = cli.main(["play", str(scenes / "e5_thurible.yaml"), "--record",
                     str(tmp_path / "g.csv"), "--duration", "0.2 s", "--size", "200"])
    assert code == 0
    out = capsys.readouterr().out
    assert "5 frames" in out and "frames/s" in out
    scene = load_scene(tmp_path / "g.yaml")
    assert scene["groups"]["pivot"]["path"]["type"] == "gesture"
    assert scene["duration"] == pytest.approx(0.2, abs=1e-3)


def test_a_stopped_session_keeps_what_was_played(screen, scenes, tmp_path, capsys, monkeypatch):
    """SIGTERM (a closing terminal) in the middle of a session: the gesture so far, its replay
    scene and exit 143, not "nothing was written"."""
    from mifluid.io.atomic import Terminated

    def stopped_after_three(self, duration=None, realtime=True):
        for _ in range(3):
            self.frame()
        raise Terminated()
    monkeypatch.setattr(Player, "play", stopped_after_three)
    code = cli.main(["play", str(scenes / "e5_thurible.yaml"), "--record",
                     str(tmp_path / "g.csv"), "--size", "200"])
    assert code == 143
    assert "3 frames" in capsys.readouterr().out
    scene = load_scene(tmp_path / "g.yaml")
    assert scene["groups"]["pivot"]["path"]["type"] == "gesture" and scene["duration"] > 0
    assert sorted(p.name for p in tmp_path.iterdir()) == ["g.csv", "g.yaml"]

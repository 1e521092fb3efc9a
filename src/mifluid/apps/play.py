"""Interactive mode: move a driven object with the mouse while the simulation runs.

Each frame advances the simulation by 1/fps s of simulated time (real time
when the machine keeps up). While the left button is held, the object's
centroid follows the pointer, at most ``max_speed`` fast (a faster hand
would move masses more than a contact per step); the motion becomes a
gesture sample (t, x, y) at the end of every frame, joined by straight lines.
At the end the samples go to a gesture CSV and a replay scene (the scene
with that group driven by the gesture), which ``mifluid run`` reproduces bit
for bit.

The window is pygame's (SDL): with ``SDL_VIDEODRIVER=dummy`` it runs without
a screen, which is how the tests drive it with posted mouse events.
"""

import json
import os
import pathlib
import time

import numpy as np
import yaml

from ..engine import Simulation
from ..errors import UsageError
from ..io import trajectory
from ..io.atomic import write_netcdf, write_text
from ..scene.format import frame_steps
from ..scene.gestures import write_gesture

BACKGROUND = (255, 255, 255)
COLOURS = [(31, 119, 180), (255, 127, 14), (44, 160, 44), (214, 39, 40), (148, 103, 189),
           (140, 86, 75), (227, 119, 194), (127, 127, 127)]       # matplotlib's tab10


class Player:
    """A scene played in a window; ``frame()`` handles the queued events and advances one frame.

    ``group``: the driven group the mouse moves (default: the first driven
    group); ``fps``: frames per second of simulated time; ``size``: the
    window's longest side (px); ``max_speed``: fastest the object follows the
    pointer (m/s).
    """

    def __init__(self, scene, group=None, fps=25.0, size=800, max_speed=1.0, threads=None):
        os.environ.setdefault("PYGAME_HIDE_SUPPORT_PROMPT", "1")
        import pygame
        self.pygame = pygame
        self.sim = sim = Simulation(scene, threads=threads)
        driven = [sim.system.group_names[g] for g in sim.system.paths]
        if group is None:
            if not driven:
                raise UsageError(f"scene {sim.scene['name']!r} has no driven group for the mouse "
                                 "to move: give one group motion: driven and a path")
            group = driven[0]
        if group not in driven:
            raise UsageError(f"group {group!r} is not driven; the driven groups are "
                             f"{', '.join(driven) or 'none'}")
        self.group = group
        members = np.flatnonzero(sim.system.group == sim.system.group_names.index(group))
        start = sim.positions[members, :2].mean(axis=0)
        self.samples = {"t": np.array([0.0]), "x": start[:1].copy(), "y": start[1:2].copy(),
                        "angle": np.zeros(1)}
        self.path = {"type": "gesture", "interpolation": "linear", "samples": self.samples}
        sim.set_path(group, self.path)
        self.steps_per_frame = max(1, int(round(1.0 / (fps * sim.T))))
        self.every = frame_steps(sim.scene["output_interval"], sim.T)
        self.max_step = max_speed * self.steps_per_frame * sim.T       # m per frame
        self.target = start.copy()
        self.dragging = False
        self.quit = False
        self.frames = 0
        self.busy = 0.0                     # seconds spent simulating and drawing
        lower, upper = sim.system.box.lower[:2], sim.system.box.upper[:2]
        self.lower, self.length = lower, upper - lower
        scale = size / self.length.max()
        self.pixels = np.maximum((self.length * scale).astype(int), 1)
        pygame.display.init()
        self.screen = pygame.display.set_mode(tuple(self.pixels))
        self.image = np.empty((*self.pixels, 3), np.uint8)
        self.colour = np.array([COLOURS[g % len(COLOURS)] for g in sim.system.group], np.uint8)
        sim.record()

    # ---- coordinates --------------------------------------------------------------------
    def to_world(self, pixel):
        """Window pixel (column, row) → box coordinates (m)."""
        x = self.lower[0] + (pixel[0] + 0.5) / self.pixels[0] * self.length[0]
        y = self.lower[1] + (self.pixels[1] - pixel[1] - 0.5) / self.pixels[1] * self.length[1]
        return np.array([x, y])

    def to_pixels(self, points):
        """Box coordinates (n, 2) → integer pixels (columns, rows); −1 where not drawable."""
        columns = np.floor((points[:, 0] - self.lower[0]) / self.length[0] * self.pixels[0])
        rows = self.pixels[1] - 1 - np.floor((points[:, 1] - self.lower[1]) / self.length[1]
                                             * self.pixels[1])
        bad = ~(np.isfinite(columns) & np.isfinite(rows))
        return (np.where(bad, -1, columns).astype(int), np.where(bad, -1, rows).astype(int))

    # ---- the loop -----------------------------------------------------------------------
    def handle(self, event):
        pg = self.pygame
        if event.type == pg.QUIT or (event.type == pg.KEYDOWN and event.key == pg.K_ESCAPE):
            self.quit = True
        elif event.type == pg.MOUSEBUTTONDOWN and event.button == 1:
            self.dragging = True
            self.pointer = self.to_world(event.pos)
        elif event.type == pg.MOUSEBUTTONUP and event.button == 1:
            self.dragging = False
        elif event.type == pg.MOUSEMOTION and self.dragging:
            self.pointer = self.to_world(event.pos)

    def frame(self):
        """Handle the queued events, then advance one frame and draw it."""
        began = time.perf_counter()
        for event in self.pygame.event.get():
            self.handle(event)
        if self.dragging:
            move = self.pointer - self.target
            distance = float(np.hypot(*move))
            if distance > self.max_step:
                move *= self.max_step / distance
            self.target = self.target + move
        sim = self.sim
        end = sim.step_index + self.steps_per_frame
        for key, value in zip("txy", (end * sim.T, *self.target)):
            self.samples[key] = np.append(self.samples[key], value)
        self.samples["angle"] = np.append(self.samples["angle"], 0.0)
        while sim.step_index < end:
            sim.step(min(end, (sim.step_index // self.every + 1) * self.every) - sim.step_index)
            if sim.step_index % self.every == 0:
                sim.record()
        self.draw()
        self.frames += 1
        self.busy += time.perf_counter() - began

    def draw(self):
        pg = self.pygame
        self.image[:] = BACKGROUND
        columns, rows = self.to_pixels(self.sim.positions[:, :2])
        width, height = self.pixels
        for dx in (0, 1):                               # 2 x 2 pixel dots
            for dy in (0, 1):
                c, r = columns + dx, rows + dy
                shown = (columns >= 0) & (c < width) & (r >= 0) & (r < height)
                self.image[c[shown], r[shown]] = self.colour[shown]
        pg.surfarray.blit_array(self.screen, self.image)
        if self.dragging:
            centre = self.to_pixels(self.target[None])
            pg.draw.circle(self.screen, (0, 0, 0), (int(centre[0][0]), int(centre[1][0])), 6, 1)
        pg.display.set_caption(f"mifluid play {self.sim.scene['name']}: t = {self.sim.time:.2f} s"
                               f", {self.rate():.0f} frames/s")
        pg.display.flip()

    def rate(self):
        """Frames per second the machine managed (simulation and drawing, without waiting)."""
        return self.frames / self.busy if self.busy > 0 else 0.0

    def play(self, duration=None, realtime=True):
        """Frames until the window is closed (or Escape), or ``duration`` s of simulated time."""
        clock = self.pygame.time.Clock()
        fps = 1.0 / (self.steps_per_frame * self.sim.T)
        while not self.quit and (duration is None or self.sim.time < duration - 0.5 * self.sim.T):
            self.frame()
            if realtime:
                clock.tick(fps)

    def close(self):
        self.pygame.display.quit()

    # ---- what it leaves -----------------------------------------------------------------
    def save(self, gesture, scene_out=None, result=None):
        """Write the gesture CSV, the replay scene (default: GESTURE with .yaml) and, if asked,
        the recorded frames as a NetCDF result. Returns the replay scene's path."""
        gesture = pathlib.Path(gesture)
        scene_out = pathlib.Path(scene_out) if scene_out else replay_scene_path(gesture)
        gesture.parent.mkdir(parents=True, exist_ok=True)
        temporary = gesture.with_name(f".{gesture.stem}.tmp-{os.getpid()}{gesture.suffix}")
        write_gesture(temporary, self.samples["t"], self.samples["x"], self.samples["y"])
        os.replace(temporary, gesture)
        replay = json.loads(json.dumps(dict(self.sim.scene)))       # plain data, SI units
        replay["groups"][self.group]["path"] = {
            "type": "gesture", "interpolation": "linear",
            "file": os.path.relpath(gesture.resolve(), scene_out.resolve().parent)}
        replay["duration"] = self.sim.step_index * self.sim.T
        replay["description"] = (f"replay of a mifluid play session of {self.sim.scene['name']}: "
                                 f"{self.group} follows {gesture.name}")
        write_text(yaml.safe_dump(replay, sort_keys=False), scene_out)
        if result is not None:
            write_netcdf(trajectory.mark(self.sim.to_dataset(), "complete"), result)
        return scene_out


def replay_scene_path(gesture):
    """Where :meth:`Player.save` writes the replay scene of a recorded ``gesture``: beside
    it, with .yaml."""
    return pathlib.Path(gesture).with_suffix(".yaml")

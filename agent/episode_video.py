"""`youbot-agent run --video FILE.gif|FILE.mp4`: the episode from a fixed overhead camera.

Every `every_s` sim seconds the world renders its straight-down `top` view (PyBullet's
tiny renderer, so it works headless); at the end the frames are written with imageio,
played back at `fps` (default: 10 frames a second, one per sim second, so ten times
faster than the episode). A GIF needs only Pillow; an MP4 needs imageio-ffmpeg (the
`video` extra). Rendering costs about 0.1-0.4 s a frame, so it is opt-in.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from domains.errors import ConfigError

SUFFIXES = (".gif", ".mp4")


class VideoRecorder:
    """Collects overhead frames during an episode and writes them at `close`."""

    def __init__(self, world: Any, path: Path, every_s: float = 1.0, width: int = 400,
                 fps: float = 10.0) -> None:
        self.path = Path(path)
        if self.path.suffix.lower() not in SUFFIXES:
            raise ConfigError(f"--video {self.path}: the file must end in .gif or .mp4")
        if self.path.suffix.lower() == ".mp4":
            try:
                import imageio_ffmpeg  # noqa: F401
            except ImportError:
                raise ConfigError(f"--video {self.path}: an MP4 needs imageio-ffmpeg "
                                  f"(pip install 'youbot-agent[video]'), or write a .gif")\
                    from None
        self.world = world
        self.every_s = every_s
        self.fps = fps
        x0, y0, x1, y1 = world.arena.bounds
        self.size = (width, round(width * (y1 - y0) / (x1 - x0) / 2) * 2)
        self.frames: list[Any] = []
        self._due = 0.0

    def capture(self) -> None:
        """Render a frame when one is due (call after every sim step)."""
        if self.world.time + 1e-9 < self._due:
            return
        self._due = self.world.time + self.every_s
        self.frames.append(self.world.frame("top", *self.size).rgb.copy())

    def close(self) -> Path | None:
        """Write the video (None when no frame was taken)."""
        import imageio.v2 as imageio

        if not self.frames:
            return None
        self.path.parent.mkdir(parents=True, exist_ok=True)
        if self.path.suffix.lower() == ".gif":
            imageio.mimsave(self.path, self.frames, duration=1000 / self.fps, loop=0)
        else:
            imageio.mimsave(self.path, self.frames, fps=self.fps, macro_block_size=2)
        return self.path

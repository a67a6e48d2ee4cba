"""The robot animated along a joint trajectory, with the tool's trail, written to a GIF (or an MP4
where ffmpeg exists).

    t = np.arange(101) * 0.05
    q, qd, qdd = quintic([0, 0, 0, 0], [np.pi / 2, -np.pi / 4, 0.1, np.pi / 2], t)
    animate(robot, q, "quintic.gif", t=t)                  # 101 frames, under a second
    animate(robot, q_line, "line.gif", desired=p_line)     # with the desired path dashed

Headless like `scara_sym.plots`: a `matplotlib.figure.Figure` on the Agg canvas, no pyplot. All
frames' link positions come from one batch call of `robot.link_frames(Q)`; each frame then only
moves the lines. The file appears complete or not at all (written under a temporary name, then
renamed).
"""
from __future__ import annotations

import os
from pathlib import Path

import numpy as np

from ..errors import InputError, ScaraSymError
from ..checks import positive_number
from .geometry import base_disk, equal_limits, reach, robot_geometry
from .primitives import AXIS_COLORS, JOINT_COLOR, LINK_COLOR, RAIL_COLOR, TRAVEL_COLOR, joint_vectors, points3

__all__ = ["animate", "MissingDependencyError"]


class MissingDependencyError(ScaraSymError, RuntimeError):
    """An optional outside program or package that the requested output needs is not installed."""


def _writer(fname: str, path: Path, fps: float):
    """The movie writer for `path`'s suffix; it takes each frame from the canvas as drawn (blitted)
    instead of re-rendering the whole figure per frame, which costs 60 ms a frame in 3-D."""
    from matplotlib.animation import FFMpegWriter, PillowWriter
    from PIL import Image

    class GifWriter(PillowWriter):
        """PillowWriter with one palette for all frames (computed from the first, middle and last
        frame): 8x faster to encode than a palette per frame, and a third of the size."""

        def grab_frame(self, **savefig_kwargs):
            canvas = self.fig.canvas
            self._frames.append(Image.frombuffer("RGBA", canvas.get_width_height(), bytes(canvas.buffer_rgba()),
                                                 "raw", "RGBA", 0, 1).convert("RGB"))

        def finish(self):
            frames = self._frames
            picks = [frames[0], frames[len(frames) // 2], frames[-1]]
            w, h = frames[0].size
            sample = Image.new("RGB", (w, h * len(picks)))
            for k, im in enumerate(picks):
                sample.paste(im, (0, k * h))
            palette = sample.quantize(colors=255)
            out = [im.quantize(palette=palette, dither=Image.Dither.NONE) for im in frames]
            out[0].save(self.outfile, save_all=True, append_images=out[1:], duration=int(round(1000 / self.fps)),
                        loop=0)

    class Mp4Writer(FFMpegWriter):
        def grab_frame(self, **savefig_kwargs):
            self._proc.stdin.write(bytes(self.fig.canvas.buffer_rgba()))  # raw RGBA, as frame_format says

    suffix = path.suffix.lower()
    if suffix == ".gif":
        return GifWriter(fps=fps)
    if suffix == ".mp4":
        if not FFMpegWriter.isAvailable():
            raise MissingDependencyError(
                f"{fname}: writing {str(path)!r} as MP4 needs the ffmpeg program, which is not on PATH (nor set in "
                f"matplotlib.rcParams['animation.ffmpeg_path']): install ffmpeg, or give a path ending in .gif")
        return Mp4Writer(fps=fps, codec="h264", extra_args=["-pix_fmt", "yuv420p"])
    raise InputError(f"{fname}: argument 'path' must end in .gif or .mp4, got {str(path)!r}")


def _frame_indices(N: int, stride: int) -> np.ndarray:
    idx = np.arange(0, N, stride)
    return idx if idx[-1] == N - 1 else np.append(idx, N - 1)


def animate(robot, Q, path, fps: float = 20, trail: bool = True, desired=None, title: str | None = None,
            stride: int = 1, t=None, dpi: int = 80, size: tuple[float, float] = (4.8, 4.4)) -> Path:
    """Animate the robot along the joint trajectory Q and save it as a GIF (PillowWriter) or MP4.

    One frame per `stride`-th sample, plus the last sample when the stride skips it: the frame
    count is ceil(N / stride), or one more when (N - 1) is not a multiple of stride. Each frame
    draws the robot as `plot_robot` does (links, joints, the prismatic stroke, the tool triad),
    the tool's trail so far (every sample, not only the drawn ones) when `trail`, the `desired`
    path dashed, and the time (from `t`) or the sample number; a sample outside the joint limits
    is flagged in red. The view is fixed, fitted to the whole motion, one scale on all axes.

    robot: a Robot; Q: (N, n) joint positions [rad or m]; path: a .gif, or a .mp4 (needs
    ffmpeg; MissingDependencyError otherwise, before any work); fps: frames per second of the
    file; desired: (M, 3) positions [m] or None; t: (N,) sample times [s] or None; dpi, size:
    the frame size in pixels is size * dpi (the defaults give 384 x 352, a 101-frame GIF of
    about 200 kB, rendered in well under a second).
    Returns the path written.
    """
    fname = "animate"
    Q = joint_vectors(fname, "Q", Q, robot.n)
    N = Q.shape[0]
    path = Path(path)
    fps = positive_number(fps, "fps", fname, "frames per second")
    if isinstance(stride, bool) or not isinstance(stride, (int, np.integer)) or stride < 1:
        raise InputError(f"{fname}: argument 'stride' must be a positive integer, got {stride!r}")
    if desired is not None:
        desired = points3(fname, "desired", desired, min_rows=2)
    if t is not None:
        t = np.asarray(t, dtype=float)
        if t.shape != (N,) or not np.isfinite(t).all():
            raise InputError(f"{fname}: argument 't' must be ({N},) finite sample times [s] (one per row of Q), "
                             f"got shape {t.shape}")
    writer = _writer(fname, path, fps)  # an unavailable format fails here, before any rendering

    frames = robot.link_frames(Q)  # (N, n+1, 4, 4): every frame's geometry in one batch call
    g = robot_geometry(robot, frames)
    L = reach(robot)
    triad_len = 0.15 * L
    tool = g["tool"]
    tool_p = tool[:, :3, 3]
    tips = tool_p[:, None, :] + triad_len * np.swapaxes(tool[:, :3, :3], 1, 2)  # (N, 3 axes, 3)
    below, above = Q < robot.qlim[:, 0], Q > robot.qlim[:, 1]
    out_of_limits = below | above

    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=size, dpi=dpi)
    FigureCanvasAgg(fig)
    ax = fig.add_axes((0.0, 0.0, 1.0, 0.9), projection="3d")
    ax.view_init(elev=25, azim=-60)
    drawn = [g["chain"].reshape(-1, 3), tips.reshape(-1, 3)]
    drawn += [r.reshape(-1, 3) for r in g["rail"].values()]
    desired_line = None
    if desired is not None:
        drawn.append(desired)
        (desired_line,) = ax.plot(*desired.T, ls="--", color="#8e44ad", lw=1.2)
    equal_limits(ax, np.vstack(drawn), None, fname)
    base_disk(ax, frames[0, 0], 0.12 * L)

    rev = [i for i, jt in enumerate(robot.joint_types) if jt == "R"]
    pri = [i for i, jt in enumerate(robot.joint_types) if jt == "P"]
    # the moving artists, in drawing order; the rest (axes, base, desired path) is the background
    rails = {i: ax.plot([], [], [], color=RAIL_COLOR, lw=7, alpha=0.45, solid_capstyle="butt")[0] for i in pri}
    travels = {i: ax.plot([], [], [], color=TRAVEL_COLOR, lw=3.5)[0] for i in pri}
    (chain,) = ax.plot([], [], [], color=LINK_COLOR, lw=3.5, solid_capstyle="round")
    (rev_marks,) = ax.plot([], [], [], "o", color=JOINT_COLOR, ms=6, ls="none")
    (pri_marks,) = ax.plot([], [], [], "s", color=TRAVEL_COLOR, mec=JOINT_COLOR, ms=6, ls="none")
    axes_lines = [ax.plot([], [], [], color=c, lw=2)[0] for c in AXIS_COLORS]
    trail_line = ax.plot([], [], [], color="#e8a09a", lw=3.0)[0] if trail else None
    fig.text(0.5, 0.975, title if title is not None else f"{robot.name}", ha="center", va="top", fontsize=10)
    stamp = fig.text(0.02, 0.915, "", fontsize=8, va="bottom")
    warn = fig.text(0.98, 0.915, "", fontsize=8, va="bottom", ha="right", color="#b00000")
    moving = [trail_line] if trail_line is not None else []
    moving += [desired_line] if desired_line is not None else []  # dashed over the trail: both stay visible
    moving += [*rails.values(), *travels.values(), chain, rev_marks, pri_marks, *axes_lines]
    for artist in (*moving, stamp, warn):
        artist.set_animated(True)
    if desired is not None or trail:
        from matplotlib.lines import Line2D

        handles = [Line2D([], [], ls="--", color="#8e44ad", lw=1.2)] if desired is not None else []
        handles += [Line2D([], [], color="#e8a09a", lw=3.0)] if trail else []
        labels = (["desired path"] if desired is not None else []) + (["tool trail"] if trail else [])
        ax.legend(handles, labels, loc="upper right", fontsize=7, framealpha=0.7)

    def draw(k: int) -> None:
        chain.set_data_3d(*g["chain"][k].T)
        for i in pri:
            rails[i].set_data_3d(*g["rail"][i][k].T)
            travels[i].set_data_3d(*g["travel"][i][k].T)
        if rev:
            rev_marks.set_data_3d(*g["joint_pos"][k, rev].T)
        if pri:
            pri_marks.set_data_3d(*g["joint_pos"][k, pri].T)
        for c, line in enumerate(axes_lines):
            line.set_data_3d(*np.stack([tool_p[k], tips[k, c]]).T)
        if trail_line is not None:
            trail_line.set_data_3d(*tool_p[: k + 1].T)
        stamp.set_text(f"t = {t[k]:.3f} s" if t is not None else f"sample {k} of {N - 1}")
        bad = np.flatnonzero(out_of_limits[k])
        warn.set_text(("outside the limits: joint " + ", ".join(str(j + 1) for j in bad)) if bad.size else "")
        canvas.restore_region(background)
        for artist in moving:
            ax.draw_artist(artist)  # the view is fixed: the projection of the background draw holds
        fig.draw_artist(stamp)
        fig.draw_artist(warn)

    path.parent.mkdir(parents=True, exist_ok=True)
    partial = path.with_name(f".{path.stem}.partial{path.suffix}")
    try:
        with writer.saving(fig, str(partial), dpi):
            canvas = fig.canvas
            canvas.draw()  # after the writer's setup, which may round the figure to whole pixels
            background = canvas.copy_from_bbox(fig.bbox)
            for k in _frame_indices(N, stride):
                draw(int(k))
                writer.grab_frame()
        os.replace(partial, path)
    finally:
        if partial.exists():
            partial.unlink()
    return path

"""Pictures rendered headless into tmp_path: the robot in 3-D, the animation (GIF, MP4 where ffmpeg
exists), the workspace; file formats, sizes, frame counts, the drawn geometry, and the errors."""
from __future__ import annotations

import os
import subprocess
import sys
import time
from dataclasses import dataclass

import numpy as np
import pytest
from PIL import Image

import scara_sym
from scara_sym import InputError, ScaraSymError
from scara_sym.animation import MissingDependencyError, animate
from scara_sym.plots import plot_robot, plot_workspace
from scara_sym.plots.geometry import robot_geometry
from scara_sym.trajectory import quintic

PNG = b"\x89PNG\r\n\x1a\n"
T_TUTORIAL = np.arange(101) * 0.05
Q_TUTORIAL = quintic([0, 0, 0, 0], [np.pi / 2, -np.pi / 4, 0.1, np.pi / 2], T_TUTORIAL)[0]
TUTORIAL_BOUNDS = dict(r_min=0.05, r_max=0.45, z_min=0.4, z_max=0.6)  # |a1 - a2|, a1 + a2, d1 + d4 + stroke


@pytest.fixture(scope="module")
def tutorial():
    return scara_sym.load()


def _is_png(path, min_bytes=5000):
    data = path.read_bytes()
    assert data[:8] == PNG, data[:8]
    assert len(data) > min_bytes, len(data)
    with Image.open(path) as im:
        return im.size


# -- plot_robot -----------------------------------------------------------------------------------

def test_plot_robot_writes_a_png(tutorial, tmp_path):
    out = tmp_path / "sub" / "robot.png"
    fig = plot_robot(tutorial, [np.pi / 4, -np.pi / 6, 0.1, np.pi / 3], out, frames=True)
    assert fig.__class__.__name__ == "Figure"
    w, h = _is_png(out, 20000)
    assert w >= 400 and h >= 400
    ax = fig.axes[0]
    assert ax.name == "3d"
    assert "scara_tutorial at q = [0.785, -0.524, 0.1, 1.05]" in ax.get_title()
    # one length scale on every axis: the box aspect follows the axis spans
    spans = np.array([np.ptp(ax.get_xlim()), np.ptp(ax.get_ylim()), np.ptp(ax.get_zlim())])
    box = np.array(ax.get_box_aspect())
    np.testing.assert_allclose(box / box.max(), spans / spans.max(), rtol=1e-6)


def test_plot_robot_without_path_writes_nothing_and_frames_add_triads(tutorial, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    plain = plot_robot(tutorial, np.zeros(4))
    framed = plot_robot(tutorial, np.zeros(4), frames=True, title="custom")
    assert list(tmp_path.iterdir()) == []
    # frames 0..3 get a triad each (frame 4 is the tool frame itself: drawn once, labelled so)
    assert len(framed.axes[0].lines) - len(plain.axes[0].lines) == 3 * 4
    assert framed.axes[0].get_title() == "custom"
    assert any(t.get_text() == "tool = {4}" for t in framed.axes[0].texts)


def test_plot_robot_into_a_given_axes_and_workspace(tutorial, tmp_path):
    fig = plot_robot(tutorial, np.zeros(4))
    ax = fig.add_subplot(1, 2, 2, projection="3d")
    back = plot_robot(tutorial, [0.3, 0.2, 0.05, 0], ax=ax, workspace=[-0.5, 0.5, -0.5, 0.5, 0, 0.8])
    assert back is fig
    np.testing.assert_allclose(ax.get_xlim(), [-0.5, 0.5])
    np.testing.assert_allclose(ax.get_zlim(), [0, 0.8])
    fig.savefig(tmp_path / "two.png")
    _is_png(tmp_path / "two.png")


def test_plot_robot_flags_a_configuration_outside_the_limits(tutorial):
    title = plot_robot(tutorial, [0, 0, 0.25, 0]).axes[0].get_title()
    assert "OUTSIDE THE LIMITS: joint 3 above its limit by 50 mm" in title
    title = plot_robot(tutorial, [4.0, 0, -0.01, 0]).axes[0].get_title()
    assert f"joint 1 above its limit by {np.degrees(4 - np.pi):.3g} deg" in title
    assert "joint 3 below its limit by 10 mm" in title


def test_drawn_chain_is_the_dh_construction(robot, tmp_path):
    """Every segment of the drawn chain has its D-H length (|a|, then |d| along the joint axis), the
    chain ends at fk's tool position, and a prismatic joint's stroke spans its limits."""
    rng = np.random.default_rng(7)
    Q = rng.uniform(robot.qlim[:, 0], robot.qlim[:, 1], (50, robot.n))
    g = robot_geometry(robot, robot.link_frames(Q))
    chain = g["chain"]
    assert chain.shape == (50, 2 * robot.n + 2, 3)
    np.testing.assert_allclose(chain[:, -1], robot.fk(Q)[:, :3, 3], atol=1e-12)
    seg = np.linalg.norm(np.diff(chain, axis=1), axis=-1)  # (50, 2n+1)
    modified = robot.spec.convention == "modified"
    for i, j in enumerate(robot.spec.joints):
        d = (Q[:, i] + j.offset) if j.letter == "P" else np.full(50, j.d)
        a_seg, d_seg = (seg[:, 2 * i], seg[:, 2 * i + 1]) if modified else (seg[:, 2 * i + 1], seg[:, 2 * i])
        np.testing.assert_allclose(a_seg, abs(j.a), atol=1e-12)
        np.testing.assert_allclose(d_seg, np.abs(d), atol=1e-12)
        if j.letter == "P":
            travel, rail = g["travel"][i], g["rail"][i]
            step = travel[:, 1] - travel[:, 0]
            np.testing.assert_allclose(step, d[:, None] * g["joint_axis"][:, i], atol=1e-12)
            np.testing.assert_allclose(np.linalg.norm(rail[:, 1] - rail[:, 0], axis=-1), np.ptp(j.qlim), atol=1e-12)
            np.testing.assert_allclose(g["joint_pos"][:, i], travel[:, 1], atol=1e-15)
    plot_robot(robot, Q[0], tmp_path / f"{robot.name}.png", frames=True)
    _is_png(tmp_path / f"{robot.name}.png")


@pytest.mark.parametrize("kwargs, words", [
    (dict(q=[0, 0, 0]), ["plot_robot", "'q'", "shape (4,)", "(3,)"]),
    (dict(q=np.zeros((2, 4))), ["one configuration", "(2, 4)", "animate"]),
    (dict(q=[0, np.nan, 0, 0]), ["'q'", "not finite", "joint 2"]),
    (dict(q=np.zeros(4), workspace=[0, 1, 0, 1, 0]), ["'workspace'", "[xmin, xmax"]),
    (dict(q=np.zeros(4), workspace=[0, 1, 1, 0, 0, 1]), ["'workspace'", "min < max"]),
])
def test_plot_robot_errors(tutorial, kwargs, words):
    with pytest.raises(InputError) as info:
        plot_robot(tutorial, **kwargs)
    for w in words:
        assert w in str(info.value), (w, str(info.value))


def test_plot_robot_needs_a_3d_axes(tutorial):
    fig = plot_robot(tutorial, np.zeros(4))
    flat = fig.add_subplot(1, 2, 1)
    with pytest.raises(InputError, match="3-D Axes"):
        plot_robot(tutorial, np.zeros(4), ax=flat)


# -- animate --------------------------------------------------------------------------------------

def _gif_frames(path):
    data = path.read_bytes()
    assert data[:6] == b"GIF89a", data[:6]
    with Image.open(path) as im:
        return im.n_frames, im.size, len(data)


def test_animation_of_the_tutorial_quintic(tutorial, tmp_path, monkeypatch):
    calls = []
    real = tutorial.link_frames
    monkeypatch.setattr(tutorial, "link_frames", lambda q: calls.append(np.shape(q)) or real(q))
    line = np.linspace([0.45, 0.0, 0.4], [0.0, 0.25, 0.5], 40)
    start = time.perf_counter()
    out = animate(tutorial, Q_TUTORIAL, tmp_path / "quintic.gif", desired=line, t=T_TUTORIAL, title="example 4")
    elapsed = time.perf_counter() - start
    assert out == tmp_path / "quintic.gif"
    assert calls == [(101, 4)]  # every frame's geometry from one batch call
    frames, size, nbytes = _gif_frames(out)
    assert frames == 101
    assert size == (384, 352)
    assert 20_000 < nbytes < 2_000_000
    assert elapsed < 10, f"101 frames took {elapsed:.1f} s"  # about 0.6 s here: blitted frames, one palette
    assert [p.name for p in tmp_path.iterdir()] == ["quintic.gif"]  # no partial file left behind


@pytest.mark.parametrize("N, stride, expected", [(101, 1, 101), (101, 3, 35), (101, 10, 11), (101, 7, 16),
                                                 (5, 10, 2), (1, 1, 1)])
def test_frame_count_follows_the_stride(tutorial, tmp_path, N, stride, expected):
    Q = Q_TUTORIAL[np.linspace(0, 100, N).astype(int)]
    frames, _, _ = _gif_frames(animate(tutorial, Q, tmp_path / "a.gif", stride=stride, trail=False))
    assert frames == expected


def test_a_robot_at_rest_still_gets_every_frame(tutorial, tmp_path):
    # GIF writers merge identical frames; the sample stamp keeps them apart
    frames, _, _ = _gif_frames(animate(tutorial, np.zeros((12, 4)), tmp_path / "rest.gif"))
    assert frames == 12


def test_animation_frames_change_and_flag_limit_violations(tutorial, tmp_path):
    Q = np.zeros((6, 4))
    Q[:, 2] = np.linspace(0.0, 0.3, 6)  # the last two samples beyond q3's 0.2 m
    path = animate(tutorial, Q, tmp_path / "limits.gif", fps=5)
    with Image.open(path) as im:
        im.seek(0)
        first = np.asarray(im.convert("RGB")).astype(int)
        im.seek(5)
        last = np.asarray(im.convert("RGB")).astype(int)
        assert im.info["duration"] == 200
    assert (np.abs(first - last).sum(axis=-1) > 0).mean() > 0.002
    red = lambda a: ((a[..., 0] > 150) & (a[..., 1] < 60) & (a[..., 2] < 60))[:40].sum()  # noqa: E731
    assert red(last) > red(first) + 20  # the warning in the top strip


def test_animation_of_other_robots(robot, tmp_path):
    rng = np.random.default_rng(3)
    lo, hi = robot.qlim[:, 0], robot.qlim[:, 1]
    Q = quintic(lo + 0.2 * (hi - lo), lo + 0.8 * (hi - lo), np.linspace(0, 1, 20))[0]
    Q += 0.01 * rng.standard_normal(Q.shape)
    frames, _, _ = _gif_frames(animate(robot, Q, tmp_path / f"{robot.name}.gif"))
    assert frames == 20


def test_mp4_without_ffmpeg_is_a_clear_error(tutorial, tmp_path, monkeypatch):
    from matplotlib.animation import FFMpegWriter

    monkeypatch.setattr(FFMpegWriter, "isAvailable", classmethod(lambda cls: False))
    calls = []
    monkeypatch.setattr(tutorial, "link_frames", lambda q: calls.append(1))
    with pytest.raises(MissingDependencyError) as info:
        animate(tutorial, Q_TUTORIAL, tmp_path / "movie.mp4")
    msg = str(info.value)
    assert isinstance(info.value, ScaraSymError)
    for w in ("animate:", "movie.mp4", "ffmpeg", "not on PATH", ".gif"):
        assert w in msg, (w, msg)
    assert calls == [] and list(tmp_path.iterdir()) == []  # refused before any work


@pytest.mark.skipif(not __import__("shutil").which("ffmpeg"), reason="ffmpeg is not installed")
def test_mp4_with_ffmpeg(tutorial, tmp_path):
    out = animate(tutorial, Q_TUTORIAL, tmp_path / "movie.mp4", stride=2)
    data = out.read_bytes()
    assert data[4:8] == b"ftyp" and len(data) > 5000


def test_a_failed_render_leaves_no_file(tutorial, tmp_path, monkeypatch):
    import scara_sym.plots.animation as animation  # where animate renames its file

    def boom(src, dst):
        raise OSError("disk full")

    monkeypatch.setattr(animation.os, "replace", boom)
    with pytest.raises(OSError, match="disk full"):
        animate(tutorial, Q_TUTORIAL[:5], tmp_path / "x.gif")
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("kwargs, words", [
    (dict(Q=np.zeros((5, 3))), ["animate", "'Q'", "(N, 4)", "(5, 3)"]),
    (dict(Q=np.full((5, 4), np.nan)), ["'Q'", "not finite", "sample 0, joint 1"]),
    (dict(path="a.png"), ["'path'", ".gif or .mp4", "a.png"]),
    (dict(fps=0), ["'fps'", "positive"]),
    (dict(fps="fast"), ["'fps'", "positive"]),
    (dict(stride=0), ["'stride'", "positive integer"]),
    (dict(stride=1.5), ["'stride'", "positive integer"]),
    (dict(desired=np.zeros((4, 2))), ["'desired'", "(N, 3)", "(4, 2)"]),
    (dict(desired=[[0, 0, np.inf], [1, 1, 1]]), ["'desired'", "not finite", "row 0, z"]),
    (dict(t=np.arange(4)), ["'t'", "(5,)", "(4,)"]),
])
def test_animate_errors(tutorial, tmp_path, kwargs, words):
    args = dict(Q=np.zeros((5, 4)), path="a.gif")
    args.update(kwargs)
    path = tmp_path / args.pop("path")
    with pytest.raises(InputError) as info:
        animate(tutorial, path=path, **args)
    for w in words:
        assert w in str(info.value), (w, str(info.value))
    assert list(tmp_path.iterdir()) == []


def test_pictures_never_touch_pyplot(tmp_path):
    code = (
        "import sys, numpy as np, scara_sym\n"
        "from scara_sym.plots import plot_robot, plot_workspace\n"
        "from scara_sym.animation import animate\n"
        "r = scara_sym.load()\n"
        f"plot_robot(r, np.zeros(4), r'{tmp_path / 'r.png'}')\n"
        f"plot_workspace(np.random.default_rng(0).random((50, 3)), r'{tmp_path / 'w.png'}')\n"
        f"animate(r, np.zeros((3, 4)), r'{tmp_path / 'a.gif'}')\n"
        "assert 'matplotlib.pyplot' not in sys.modules\n"
    )
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY", "MPLBACKEND")}
    subprocess.run([sys.executable, "-c", code], check=True, env=env)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.gif", "r.png", "w.png"]


# -- plot_workspace -------------------------------------------------------------------------------

def _cloud(robot, count=5000, seed=0):
    rng = np.random.default_rng(seed)
    Q = rng.uniform(robot.qlim[:, 0], robot.qlim[:, 1], (count, robot.n))
    return robot.fk(Q)[:, :3, 3]


def test_workspace_cloud_with_the_exact_bounds(tutorial, tmp_path):
    fig = plot_workspace(_cloud(tutorial), tmp_path / "ws.png", bounds=TUTORIAL_BOUNDS, title="example 8")
    _is_png(tmp_path / "ws.png", 50000)
    assert fig._suptitle.get_text() == "example 8 (5000 points; all inside the bounds)"
    ax3, top, side = fig.axes[:3]
    assert ax3.name == "3d"
    assert "r in [0.05, 0.45] m" in top.get_title() and "z in [0.4, 0.6] m" in side.get_title()
    assert len(top.patches) == 1 and len(side.patches) == 1


def test_workspace_points_outside_are_counted(tutorial):
    pts = np.vstack([_cloud(tutorial, 200), [[0.0, 0.0, 0.5], [0.5, 0.0, 0.5], [0.2, 0.0, 0.65]]])
    fig = plot_workspace(pts, bounds=TUTORIAL_BOUNDS)
    assert "; 3 OUTSIDE the bounds" in fig._suptitle.get_text()
    # on the boundary (up to round-off) is inside
    edge = np.array([[0.45, 0.0, 0.4], [0.0, 0.05 * (1 + 1e-12), 0.6]])
    assert "all inside" in plot_workspace(edge, bounds=TUTORIAL_BOUNDS)._suptitle.get_text()


def test_workspace_sector_and_centre(tmp_path):
    phi = np.linspace(-1.0, 1.0, 300)
    r = np.linspace(0.2, 0.4, 300)
    pts = np.stack([1.0 + r * np.cos(phi), -2.0 + r * np.sin(phi), np.linspace(0, 0.1, 300)], axis=1)
    bounds = dict(r_min=0.2, r_max=0.4, z_min=0.0, z_max=0.1, phi_min=-1.0, phi_max=1.0, center=(1.0, -2.0))
    fig = plot_workspace(pts, tmp_path / "sector.png", bounds=bounds)
    _is_png(tmp_path / "sector.png")
    assert "all inside" in fig._suptitle.get_text()
    assert "phi in [-57.3, 57.3] deg" in fig.axes[1].get_title()
    # the mirrored points lie outside the sector
    mirrored = pts.copy()
    mirrored[:, 0] = 2.0 - mirrored[:, 0]
    assert "; 300 OUTSIDE" in plot_workspace(mirrored, bounds=bounds)._suptitle.get_text()
    # a sector across +-pi
    wrap = dict(bounds, phi_min=2.5, phi_max=2 * np.pi - 2.5, center=(0, 0))
    back = np.array([[-0.3, 0.0, 0.05], [-0.3, 0.01, 0.05], [0.3, 0.0, 0.05]])
    assert "; 1 OUTSIDE" in plot_workspace(back, bounds=wrap)._suptitle.get_text()


def test_workspace_bounds_as_an_object_and_many_points(tmp_path):
    @dataclass
    class Bounds:
        r_min: float = 0.05
        r_max: float = 0.45
        z_min: float = 0.4
        z_max: float = 0.6
        note: str = "ignored"

    rng = np.random.default_rng(1)
    r = np.sqrt(rng.uniform(0.05**2, 0.45**2, 200_000))
    phi = rng.uniform(-np.pi, np.pi, 200_000)
    pts = np.stack([r * np.cos(phi), r * np.sin(phi), rng.uniform(0.4, 0.6, 200_000)], axis=1)
    start = time.perf_counter()
    fig = plot_workspace(pts, tmp_path / "big.png", bounds=Bounds())
    assert time.perf_counter() - start < 20
    assert "20000 of 200000 points shown; all inside the bounds" in fig._suptitle.get_text()
    _is_png(tmp_path / "big.png")


def test_workspace_without_bounds(tmp_path):
    fig = plot_workspace(np.random.default_rng(2).random((100, 3)), tmp_path / "plain.png")
    assert fig._suptitle.get_text() == "Workspace: tool positions (100 points)"
    _is_png(tmp_path / "plain.png")


@pytest.mark.parametrize("points, bounds, kw, words", [
    (np.zeros((5, 2)), None, {}, ["'points'", "(N, 3)", "(5, 2)"]),
    ([[0, 0, np.nan]], None, {}, ["'points'", "not finite", "row 0, z"]),
    (np.zeros((5, 3)), dict(r_min=0, r_max=1, z_min=0), {}, ["lacks 'z_max'"]),
    (np.zeros((5, 3)), dict(TUTORIAL_BOUNDS, rmax=1), {}, ["unknown key", "'rmax'", "phi_min"]),
    (np.zeros((5, 3)), dict(TUTORIAL_BOUNDS, r_min=0.5), {}, ["0 <= r_min <= r_max", "0.5"]),
    (np.zeros((5, 3)), dict(TUTORIAL_BOUNDS, r_min=-0.1), {}, ["0 <= r_min"]),
    (np.zeros((5, 3)), dict(TUTORIAL_BOUNDS, z_min=0.7), {}, ["z_min <= z_max", "0.7"]),
    (np.zeros((5, 3)), dict(TUTORIAL_BOUNDS, z_max=np.inf), {}, ["'z_max'", "finite"]),
    (np.zeros((5, 3)), dict(TUTORIAL_BOUNDS, r_max="far"), {}, ["'r_max'", "number", "'far'"]),
    (np.zeros((5, 3)), dict(TUTORIAL_BOUNDS, phi_min=0.0), {}, ["only one of 'phi_min' and 'phi_max'"]),
    (np.zeros((5, 3)), dict(TUTORIAL_BOUNDS, phi_min=1.0, phi_max=0.5), {}, ["phi_min < phi_max"]),
    (np.zeros((5, 3)), dict(TUTORIAL_BOUNDS, center=(0, 0, 0)), {}, ["'center'", "(x, y)"]),
    (np.zeros((5, 3)), None, dict(max_points=0), ["'max_points'", "positive integer"]),
])
def test_workspace_errors(points, bounds, kw, words):
    with pytest.raises(InputError) as info:
        plot_workspace(points, bounds=bounds, **kw)
    msg = str(info.value)
    assert msg.startswith("plot_workspace:")
    for w in words:
        assert w in msg, (w, msg)

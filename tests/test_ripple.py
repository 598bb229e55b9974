"""Ripples: each tile at its own phase of the loop (tiler.animate.ripple, tiler.render.loop_layer).

The per-tile t is read back from the GPU buffers (the instance ranges of the indirect draw
commands and the vertices their index ranges select) and compared with the phase function
computed here from the tiles' read-back maps; the loop is periodic; a zero phase draws the plain
picture; scenes, flags, stills, videos and the window take ripples.
"""

from __future__ import annotations

import math
import shutil
import textwrap

import numpy as np
import pytest

from tiler.animate.animation import Animation
from tiler.animate.scene import Scene
from tiler.render.loop_layer import MotifLoop
from tiler.render.lod import Motif

SIZE = (160, 160)
TIMELINE = {"duration": 1.0, "fps": 12.0, "hold": 0.1}


def scene(**kw) -> Scene:
    from tiler.animate.clock import Timeline

    base = dict(version=2, n=64, size=SIZE, timeline=Timeline(**TIMELINE), ripple="distance", ripple_wavelength=3.0)
    base.update(kw)
    return Scene(**base)


def read_instances(layer) -> list[np.ndarray]:
    """Per level: the (n, 6) float32 instance rows as the GPU holds them (the filled tiles and the
    outlined sprites, whose outlines are drawn from there)."""
    return [np.frombuffer(lv["inst"].read(), np.float32)[: lv["inst"].size // 24 * 6].reshape(-1, 6)
            for lv in layer.levels[: layer.n_levels]]


def shown_frames(layer, rows: list[np.ndarray]) -> list[np.ndarray]:
    """Per level: the frame each instance is drawn with, from the fill and outline commands in the
    indirect buffer (where several draw an instance, they must agree)."""
    cmds = np.frombuffer(layer.indirect.read(), np.uint32).reshape(-1, 5).astype(np.int64)
    out = [np.full(len(r), -1) for r in rows]
    # (the rimmed outlined tiles are filled with the others and outlined with their rims)
    kinds = (("fill", layer._fill_cmd), ("line", layer._line_cmd), ("line_rimmed", layer._line_cmd))
    for kind, table in kinds:
        for level, first, count, _ in layer._draws[kind]:
            src = layer.levels[level]["coarse_of"] if (layer._coarser and kind == "fill") else level
            starts = table[src][:, 1]  # first index of each frame's triangles (or strip)
            for c in cmds[first:first + count]:
                frame = int(np.flatnonzero(starts == c[2])[0])
                seen = out[level][c[4]:c[4] + c[1]]
                assert np.all((seen == -1) | (seen == frame))
                seen[:] = frame
    return out


def sprite_frames(layer) -> tuple[np.ndarray, np.ndarray]:
    """The sprites' instance rows (n, 7: map, flags, lag) read back, and the frame each shows,
    ``(step − lag) mod K`` as the LOOP sprite shader computes it from them."""
    n = layer.sprite_counts[0][0]
    rows = np.frombuffer(layer._sprite_vbo.read(), np.float32)[: 7 * n].reshape(-1, 7)
    return rows, np.mod(layer.step - np.rint(rows[:, 6]).astype(np.int64), layer.n_frames)


def test_per_tile_t_read_back_equals_the_phase_function(ctx):
    from tiler.render.renderer import Renderer

    anim = Animation(scene(), SIZE)
    tl, steps = anim.timeline, anim.steps
    view = anim.view(0.0)
    tiles = anim.tiles(view)
    seconds = 5 * tl.duration / steps
    with Renderer(SIZE, ctx=ctx, style=anim.style) as r:
        r.frame(anim.picture(seconds, tiles, view.matrix), tiles, view=view.matrix, style=anim.style)
        layer = r._loop
        rows = read_instances(layer)
        frames = shown_frames(layer, rows)
        loop = anim.loop()
        checked = set()
        for level, (row, frame) in enumerate(zip(rows, frames)):
            if not len(row):
                continue
            assert (frame >= 0).all(), "every drawn instance is covered by a command"
            a = row[:, 0] + 1j * row[:, 1]
            b = row[:, 2] + 1j * row[:, 3]
            z = b / np.conj(a)  # the tile's centre (the view is the identity here)
            dist = 2 * np.arctanh(np.abs(z))
            phase = dist / 3.0  # the phase function, from the read-back maps
            want_step = np.mod(5 - np.rint(phase * steps), steps)
            assert np.array_equal(frame, want_step)
            # t of the drawn frame is the timeline's at the lagged time, to within the quantisation
            t_drawn = tl.t_at(frame * tl.duration / steps)
            t_exact = tl.t_at(seconds - phase * tl.duration)
            slope = np.max(np.abs(np.diff(tl.t_at(np.linspace(0, tl.duration, 2001))))) / (tl.duration / 2000)
            assert np.all(np.abs(t_drawn - t_exact) <= slope * 0.5 * tl.duration / steps + 1e-12)
            # the vertices those index ranges select are that frame's curves at this level
            cmds = np.frombuffer(layer.indirect.read(), np.uint32).reshape(-1, 5).astype(np.int64)
            vbo = np.frombuffer(layer.levels[level]["line_vbo"].read(), np.float32).reshape(-1, 15)
            ibo = np.frombuffer(layer.levels[level]["line_ibo"].read(), np.uint32)
            for lv, first, count, _ in layer._draws["line"]:
                if lv != level:
                    continue
                for c in cmds[first:first + count]:
                    f = int(frame[c[4]])
                    pts = vbo[ibo[c[2]:c[2] + c[0]], 6:14].reshape(-1, 2)  # each quad's points
                    levels = Motif.from_curves(loop.frames[f]).levels
                    want = np.concatenate(levels[min(level, len(levels) - 1)])
                    got = np.unique(pts[:, 0] + 1j * pts[:, 1])
                    assert len(got) == len(want)
                    assert np.allclose(np.sort_complex(got), np.sort_complex(want.astype(np.complex64)), atol=1e-6)
                    checked.add(f)
        assert len(checked) >= 3, "the picture shows several phases"
        # the small copies are sprites, each sampling the coverage of its own frame
        rows, frame = sprite_frames(layer)
        assert len(rows) > 20 and r.stats.sprites == len(rows)
        z = (rows[:, 2] + 1j * rows[:, 3]) / np.conj(rows[:, 0] + 1j * rows[:, 1])
        want_step = np.mod(5 - np.rint(2 * np.arctanh(np.abs(z)) / 3.0 * steps), steps)
        assert np.array_equal(frame, want_step) and len(np.unique(frame)) >= 3


@pytest.mark.parametrize("kind", ["ring", "angle", "spiral"])
def test_lags_follow_each_phase_function(kind):
    from tiler.animate.ripple import Ripple, phases, tile_lags

    anim = Animation(scene(ripple=kind, ripple_arms=2), SIZE)
    view = anim.view(0.0)
    tiles = anim.tiles(view)
    lag = anim.lags(tiles, view.matrix)
    z, ring = np.asarray(tiles.centers), np.asarray(tiles.depth)
    turn = np.where(np.abs(z) > 0, np.angle(z), 0.0) / (2 * math.pi)
    expected = {"ring": ring / 3.0, "angle": 2 * turn, "spiral": 2 * turn + 2 * np.arctanh(np.abs(z)) / 3.0}[kind]
    assert np.array_equal(lag, np.mod(np.rint(expected * anim.steps), anim.steps).astype(np.int64))
    assert len(np.unique(lag)) >= 3
    # a function per tile (Python API) gets the tiles' centres and rings
    fn = Animation(scene(ripple=lambda z, ring: ring * 0.25), SIZE)
    assert np.array_equal(fn.lags(tiles, view.matrix), tile_lags(ring * 0.25, fn.steps))
    assert np.array_equal(tile_lags(phases(Ripple(kind, 3.0, 2), tiles), anim.steps), lag)


def test_the_loop_is_seamless(ctx):
    from tiler.render.renderer import Renderer

    anim = Animation(scene(ripple="spiral"), SIZE)
    tl = anim.timeline
    view = anim.view(0.0)
    tiles = anim.tiles(view)
    with Renderer(SIZE, ctx=ctx, style=anim.style) as r:
        draw = lambda s: r.frame(anim.picture(s, tiles, view.matrix), tiles, view=view.matrix, style=anim.style)  # noqa: E731
        for s in (0.0, 0.25, tl.duration - 1 / tl.fps):
            assert np.array_equal(draw(s), draw(s + tl.duration))
        # and the frames tell steps apart (the comparison can fail)
        assert not np.array_equal(draw(0.0), draw(1 / tl.fps))
        # the last frame of the loop leads into the first as any frame into the next: each tile's
        # t moves by at most the timeline's largest step per frame
        ts = tl.t_at(np.arange(anim.steps) * tl.duration / anim.steps)
        lag = anim.lags(tiles, view.matrix)
        per_step = np.max(np.abs(np.diff(np.append(ts, ts[0]))))
        last, first = ts[np.mod(anim.steps - 1 - lag, anim.steps)], ts[np.mod(anim.steps - lag, anim.steps)]
        assert np.max(np.abs(first - last)) <= per_step + 1e-12


@pytest.mark.parametrize("style", [{}, {"fill": False}, {"outlines": False}, {"line_width": 0.8, "edges": True}],
                         ids=["default", "outlines", "fills-with-rims", "thin-outlines-and-edges"])
def test_zero_phase_draws_the_plain_picture_in_every_style(ctx, style):
    """Fills (coarse under outlines, fine without), rims and outlines each pick the right frame."""
    from tiler.animate.motifs import motif_pair
    from tiler.group.tiles import tiles as make_tiles
    from tiler.render.renderer import Renderer
    from tiler.render.style import Style

    import core

    src, tgt = motif_pair("bat", "butterfly", n=64, p=7, q=3, symmetry="tile")
    motif = [core.blend(s, t, 0.7).vertices for s, t in zip(src, tgt)]
    frames = [[c * np.exp(2j * np.pi * f / 21) for c in motif] for f in range(3)]
    tiles = make_tiles(7, 3, min_size=1 / 80)
    loop = MotifLoop(frames)
    lag = np.zeros(len(tiles), np.int64)
    with Renderer(SIZE, ctx=ctx, style=Style(**style)) as r:
        for step in range(3):
            # (a sprite's coverage, read from a texture array, may differ by a rounding: 1 pixel by 1/255)
            d = np.abs(r.frame(loop.at(step, lag), tiles).astype(int) - r.frame(frames[step], tiles)).max(axis=-1)
            assert d.max() <= 2 and np.mean(d > 0) < 1e-3


def test_zero_phase_draws_the_plain_picture(ctx):
    """Exact where the loop's frames share their extent (rotations of one motif: the loop plans its
    level of detail with the largest frame, so this equals each frame's own plan); for a blend's
    frames the level of detail differs at a few small tiles."""
    from tiler.animate.motifs import motif_pair
    from tiler.group.tiles import tiles as make_tiles
    from tiler.render.renderer import Renderer

    import core

    src, tgt = motif_pair("bat", "butterfly", n=64, p=7, q=3, symmetry="tile")
    motif = [core.blend(s, t, 0.4).vertices for s, t in zip(src, tgt)]
    k = 5
    frames = [[c * np.exp(2j * np.pi * f / (7 * k)) for c in motif] for f in range(k)]
    tiles = make_tiles(7, 3, min_size=1 / 80)
    zero = np.zeros(len(tiles), np.int64)
    loop = MotifLoop(frames)
    with Renderer(SIZE, ctx=ctx) as r:
        for step in range(k):
            assert np.array_equal(r.frame(loop.at(step, zero), tiles), r.frame(frames[step], tiles))
        # the same lag everywhere is zero phase too, shifted by that lag
        assert np.array_equal(r.frame(loop.at(3, zero + 1), tiles), r.frame(frames[2], tiles))
    # through the animation: a ripple whose phase is zero everywhere, against no ripple at all
    rip, plain = Animation(scene(ripple=lambda z, ring: np.zeros(len(z))), SIZE), Animation(scene(ripple="none"), SIZE)
    view = plain.view(0.0)
    tiles = plain.tiles(view)
    with Renderer(SIZE, ctx=ctx, style=plain.style) as r:
        for s in (3 / 12, 7 / 12):  # loop steps (a ripple shows the nearest step)
            a = r.frame(rip.picture(s, tiles, view.matrix), tiles, view=view.matrix)
            b = r.frame(plain.picture(s, tiles, view.matrix), tiles, view=view.matrix)
            # the loop plans for its longest frame, so some tiles get a finer polygon: their
            # outlines move by a fraction of a pixel; over 8x8 blocks the pictures agree
            d = np.abs(a.astype(int) - b.astype(int)).max(axis=2)
            mean8 = lambda im: im[..., :3].astype(float).reshape(20, 8, 20, 8, 3).mean(axis=(1, 3))  # noqa: E731
            blocks = np.abs(mean8(a) - mean8(b))
            assert (d > 32).mean() < 0.06 and blocks.mean() < 2.0 and blocks.max() < 32, ((d > 32).mean(), blocks.mean())


def test_ripple_scene_keys_round_trip_and_need_version_2(tmp_path):
    from tiler.animate.scene import load_scene, save_scene

    s = scene(ripple="spiral", ripple_wavelength=-2.5, ripple_arms=3, ripple_steps=24)
    path = save_scene(s, tmp_path / "r.toml")
    back = load_scene(path)
    assert (back.ripple, back.ripple_wavelength, back.ripple_arms, back.ripple_steps) == ("spiral", -2.5, 3, 24)
    assert Animation(back, SIZE).steps == 24
    (tmp_path / "v1.toml").write_text('ripple = "ring"\n')
    with pytest.raises(ValueError, match="needs version = 2"):
        load_scene(tmp_path / "v1.toml")
    for bad, match in [({"ripple": "wave"}, "ripple must be one of"), ({"ripple_wavelength": 0}, "nonzero"),
                       ({"ripple_arms": 1.5}, "whole number"), ({"ripple_steps": -1}, "ripple_steps")]:
        with pytest.raises(ValueError, match=match):
            Scene.from_dict({"version": 2, "ripple": "ring", **bad})
    with pytest.raises(ValueError, match="looping timeline"):
        Scene.from_dict({"version": 2, "ripple": "ring", "timeline": {"mode": "once"}})
    with pytest.raises(ValueError, match="cannot be written"):
        scene(ripple=lambda z, ring: z.real).to_dict()
    flags = Scene().with_overrides(ripple="angle", ripple_arms=2)
    assert (flags.version, flags.ripple, flags.ripple_arms) == (2, "angle", 2)


def test_still_and_video_with_a_ripple(tmp_path):
    import imageio.v3 as iio

    import tiler

    s = scene(ripple="ring", ripple_wavelength=2.0, t=0.5)
    still = tiler.render_still(s, tmp_path / "r.png")
    image = iio.imread(still)
    anim = Animation(s, SIZE)
    view = anim.view(0.0)
    tiles = anim.tiles(view)
    from tiler.render.renderer import Renderer

    with Renderer(SIZE, style=anim.style) as r:
        want = r.frame(anim.still(0.5, tiles, view.matrix), tiles, view=view.matrix, style=anim.style)
        plain = r.frame(anim.motif(0.5), tiles, view=view.matrix, style=anim.style)
    assert np.array_equal(image, want)
    assert not np.array_equal(image, plain)  # the ripple shows
    frames_dir = tmp_path / "frames"
    rep = tiler.render_video(s, str(frames_dir) + "/", progress=False)
    assert rep.frames == anim.timeline.n_frames
    got = iio.imread(frames_dir / "frame-00003.png")
    with Renderer(SIZE, style=anim.style) as r:
        seconds = float(anim.timeline.frame_seconds(3))
        want = r.frame(anim.picture(seconds, tiles, view.matrix), tiles, view=view.matrix, style=anim.style)
    assert np.array_equal(got[..., :3], want[..., :3])


def test_svg_still_with_a_ripple_is_refused(tmp_path, capsys):
    from tiler.cli import main

    rc = main(["still", "--ripple", "distance", "--n", "64", "--out", str(tmp_path / "r.svg")])
    assert rc == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "ripple" in err[0] and ".png" in err[0]


@pytest.mark.skipif(shutil.which("Xvfb") is None, reason="Xvfb is not installed")
def test_window_draws_the_ripple(tmp_path):
    import imageio.v3 as iio

    (tmp_path / "s.toml").write_text(textwrap.dedent(f"""
        version = 2
        n = 64
        ripple = "distance"
        ripple_wavelength = 3.0
        [timeline]
        duration = {TIMELINE['duration']}
        fps = {TIMELINE['fps']}
        hold = {TIMELINE['hold']}
        """))
    shot = tmp_path / "x.png"
    from test_window import xvfb

    proc = xvfb(["tiler", "window", "--scene", "s.toml", "--size", f"{SIZE[0]}x{SIZE[1]}", "--frames", "8",
                 "--screenshot", str(shot)], cwd=tmp_path, screen="640x480x24")
    assert proc.returncode == 0, proc.stderr
    from tiler.animate.scene import load_scene
    from tiler.render.renderer import Renderer

    s = load_scene(tmp_path / "s.toml").with_overrides(size=SIZE)
    anim = Animation(s, SIZE)
    seconds = float(s.timeline.frame_seconds(7))
    view = anim.view(seconds)
    tiles = anim.tiles(view)
    with Renderer(SIZE, style=anim.style) as r:
        want = r.frame(anim.picture(seconds, tiles, view.matrix), tiles, view=view.matrix, style=anim.style)
    got = iio.imread(shot)
    # the window's GLX frame against the offscreen EGL one: one anti-aliased pixel in 10^4 may
    # differ by one level (seen since the multi-layer renderer of uniform tilings; not traced)
    diff = np.abs(got[..., :3].astype(int) - want[..., :3].astype(int)).max(axis=2)
    assert diff.max() <= 1 and np.count_nonzero(diff) <= 1e-4 * diff.size


def test_bench_ripple_puts_every_phase_on_screen():
    import json

    from tiler.bench.render import measure_ripple, report

    res = measure_ripple(frames=1, size=(192, 192), steps=12, n=64)
    assert res["phases_on_screen"] == 12
    assert res["ripple_fps"] > 0 and res["vs_plain"] > 0
    assert all(0 < res[f"{name}_cpu_ms"] < 1e5 for name in ("ripple", "plain", "new_motif"))
    assert "ms CPU" in report(res)
    json.dumps(res)
    assert "ripple / plain" in report(res)


def test_notebook_still_and_live_widget_show_the_ripple():
    from tiler.animate.notebook import still
    from tiler.animate.widget import LiveView
    from tiler.render.renderer import Renderer

    s = scene(ripple="angle", t=0.5)
    anim = Animation(s, SIZE)
    view = anim.view(0.0)
    tiles = anim.tiles(view)
    with Renderer(SIZE, style=anim.style) as r:
        want = r.frame(anim.still(0.5, tiles, view.matrix), tiles, view=view.matrix, style=anim.style)
        plain = r.frame(anim.motif(0.5), tiles, view=view.matrix, style=anim.style)
    assert not np.array_equal(want, plain)
    assert np.array_equal(still(s), want)
    assert np.array_equal(LiveView(s).frame(), want)


def test_frames_with_different_numbers_of_curves(ctx):
    """A loop's frames may differ in curves (networks that grow a curve): each is drawn as its
    own plain picture (here with every tile at the finest level, so the plans agree exactly)."""
    from tiler.group.tiles import tiles as make_tiles
    from tiler.render.renderer import Renderer
    from tiler.render.style import Style
    from core.shapes import get

    c = np.asarray(get("star", n=64), complex)
    c = 0.25 * c / np.max(np.abs(c))
    frames = [[c], [c, 0.4 * c[::-1]], [c, 0.4 * c, 0.2 * c + 0.1]]
    tiles = make_tiles(7, 3, min_size=1 / 80)
    style = Style(lod_px=1e-3)
    lag = np.arange(len(tiles)) % 3
    loop = MotifLoop(frames)
    with Renderer(SIZE, ctx=ctx, style=style) as r:
        for step in range(3):
            # (a sprite's coverage, read from a texture array, may differ by a rounding: 1 pixel by 2/255)
            d = np.abs(r.frame(loop.at(step, 0 * lag), tiles).astype(int) - r.frame(frames[step], tiles)).max(axis=-1)
            assert d.max() <= 2 and np.mean(d > 0) < 1e-3
        mixed = r.frame(loop.at(1, lag), tiles)
        assert not any(np.array_equal(mixed, r.frame(f, tiles)) for f in frames)


def test_without_indirect_draws_the_picture_is_the_same(ctx):
    """Contexts older than OpenGL 4.3 (macOS: 4.1) issue the commands one by one."""
    from tiler.render.loop_layer import LoopLayer
    from tiler.render.renderer import Renderer

    anim = Animation(scene(ripple="spiral"), SIZE)
    view = anim.view(0.0)
    tiles = anim.tiles(view)
    pictures = []
    for indirect in (True, False):
        with Renderer(SIZE, ctx=ctx, style=anim.style) as r:
            default = r._loop_layer()
            r._loop = LoopLayer(ctx, r._progs["line"], r._progs["fill"], indirect=indirect,
                                sprite_program=default.sprite_program)
            default.release()
            pictures.append([r.frame(anim.picture(s, tiles, view.matrix), tiles, view=view.matrix, style=anim.style)
                             for s in (0.0, 0.5)])
    for a, b in zip(*pictures):
        assert np.array_equal(a, b)
    assert not np.array_equal(*pictures[0])


def test_steps_drawn_again_reuse_their_commands_and_draw_the_same(ctx):
    """A loop repeats its steps: the second time round each step's indirect commands come from
    LoopLayer's cache (no numpy work per frame) and must draw the picture the first pass drew,
    with outlines and without; new instances (another style's plan, other lags) drop the cache."""
    from tiler.render.renderer import Renderer
    from tiler.render.style import Style

    anim = Animation(scene(ripple="spiral"), SIZE)
    view = anim.view(0.0)
    tiles = anim.tiles(view)
    loop = anim.loop()
    lag = anim.lags(tiles, view.matrix)
    steps = [0, 3, 7, 3]
    with Renderer(SIZE, ctx=ctx) as r:
        for style in (Style(), Style(outlines=False)):
            first = [r.frame(loop.at(s, lag), tiles, style=style) for s in steps]
            layer = r._loop
            cached = dict(layer._step_cache)
            assert len(cached) == len(set(steps))
            again = [r.frame(loop.at(s, lag), tiles, style=style) for s in steps]
            assert all(layer._step_cache[k][0] is cached[k][0] for k in cached)  # reused, not rebuilt
            for a, b in zip(first, again):
                assert np.array_equal(a, b)
            assert not np.array_equal(first[0], first[1])
        r.frame(loop.at(0, np.roll(lag, 1)), tiles)  # other lags: other instances
        assert len(layer._step_cache) == 1


def test_a_loop_too_large_for_the_gpu_is_one_clear_error(capsys, tmp_path, monkeypatch):
    import tiler.limits
    from tiler.cli import main

    monkeypatch.setattr(tiler.limits, "MAX_LOOP_VERTICES", 64 * 50)  # (4,000,000: n = 2048 at 1953 steps)
    rc = main(["still", "--ripple", "ring", "--n", "64", "--ripple-steps", "100", "--size", "64x64",
               "--out", str(tmp_path / "r.png")])
    assert rc == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "MAX_LOOP_VERTICES" in err[0] and "--ripple-steps 50 " in err[0]
    assert not (tmp_path / "r.png").exists()

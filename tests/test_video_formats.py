"""Every video format decodes back (PyAV; Pillow for animated WebP, which FFmpeg cannot read)
to the frames written: count, size, content, and alpha where the format keeps it."""

from __future__ import annotations

import os

import numpy as np
import pytest

from tiler.animate.video import FORMATS, check_output, write_video

W, H = 96, 64
N = 7


def frame(k: int) -> np.ndarray:
    """Grey level 30 + 20 k, a white square moving right, and the left half half-transparent."""
    out = np.zeros((H, W, 4), np.uint8)
    out[..., :3] = 30 + 20 * k
    out[16:32, 6 * k : 6 * k + 16, :3] = 255
    out[..., 3] = 255
    out[:, : W // 2, 3] = 128
    return out


def decode(path) -> list[np.ndarray]:
    """RGBA frames of a video file."""
    if str(path).endswith(".webp"):
        from PIL import Image, ImageSequence

        with Image.open(path) as image:
            return [np.asarray(f.convert("RGBA")) for f in ImageSequence.Iterator(image)]
    import av

    with av.open(str(path)) as container:
        return [f.to_ndarray(format="rgba") for f in container.decode(video=0)]


@pytest.mark.parametrize("suffix", sorted(FORMATS))
def test_format_decodes_back(tmp_path, suffix):
    path = tmp_path / f"clip{suffix}"
    write_video((frame(k) for k in range(N)), path, (W, H), fps=12)
    frames = decode(path)
    assert len(frames) == N
    assert all(f.shape == (H, W, 4) for f in frames)
    fmt = FORMATS[suffix]
    lossless = suffix == ".apng"
    for k, got in enumerate(frames):
        want = frame(k).astype(int)
        if not fmt.alpha:
            want[..., 3] = 255
        got = got.astype(int)
        if lossless:
            np.testing.assert_array_equal(got, want)
            continue
        # Away from the square's edges, flat grey within a few levels (GIF: its mean, dithered).
        far = (slice(40, None), slice(None))
        if suffix == ".gif":
            assert abs(got[far][..., :3].mean() - want[far][..., :3].mean()) < 6, (suffix, k)
        else:
            assert np.abs(got[far][..., :3] - want[far][..., :3]).mean() < 6, (suffix, k)
        assert got[18:30, 6 * k + 3 : 6 * k + 13, :3].min() > 190, (suffix, k)
        # Alpha: kept (within codec rounding) where the format has it, opaque elsewhere.
        assert np.abs(got[..., 3] - want[..., 3]).max() <= (3 if fmt.alpha else 0), (suffix, k)
    assert [p for p in os.listdir(tmp_path) if p.startswith(".")] == []


def test_prores_keeps_alpha_exactly_enough(tmp_path):
    import av

    path = tmp_path / "clip.mov"
    write_video((frame(k) for k in range(3)), path, (W, H), fps=24)
    with av.open(str(path)) as container:
        stream = container.streams.video[0]
        assert stream.codec_context.name == "prores"
        assert "a" in stream.codec_context.pix_fmt  # yuva444p…: an alpha plane
        alpha = next(container.decode(video=0)).to_ndarray(format="rgba")[..., 3]
    assert set(np.unique(alpha[:, : W // 2])) <= {127, 128, 129}
    assert (alpha[:, W // 2 :] == 255).all()


def test_quality_and_crf_change_the_size(tmp_path):
    rng = np.random.default_rng(1)
    base = rng.integers(0, 256, (H, W, 3), dtype=np.uint8)
    frames = [np.roll(base, k, axis=1) for k in range(8)]
    sizes = {}
    for level in ("low", "medium", "high"):
        path = tmp_path / f"{level}.mp4"
        write_video(frames, path, (W, H), fps=24, quality=level)
        sizes[level] = path.stat().st_size
    assert sizes["low"] < sizes["medium"] < sizes["high"]
    write_video(frames, tmp_path / "crf.webm", (W, H), fps=24, crf=60)
    write_video(frames, tmp_path / "crf10.webm", (W, H), fps=24, crf=10)
    assert (tmp_path / "crf.webm").stat().st_size < (tmp_path / "crf10.webm").stat().st_size


def test_gif_palette_size(tmp_path):
    path = tmp_path / "clip.gif"
    ramp = np.zeros((H, W, 3), np.uint8)
    ramp[...] = np.linspace(0, 255, W, dtype=np.uint8)[None, :, None]
    ramp[..., 1] = np.linspace(0, 255, H, dtype=np.uint8)[:, None]
    write_video([ramp] * 3, path, (W, H), fps=10, colors=8)
    frames = decode(path)
    assert len(frames) == 3
    assert len(np.unique(frames[0][..., :3].reshape(-1, 3), axis=0)) <= 8
    # Dithering keeps the ramp's mean colour.
    assert np.abs(frames[0][..., :3].astype(float).mean(axis=(0, 1)) - ramp.mean(axis=(0, 1))).max() < 8


@pytest.mark.parametrize(
    "path, options, match",
    [
        ("a.gif", {"crf": 20}, "--crf applies to .mp4 and .webm"),
        ("a.mp4", {"colors": 16}, "applies to .gif only"),
        ("a.gif", {"colors": 300}, "2..256"),
        ("a.mp4", {"crf": 70}, "0..51"),
        ("a.mp4", {"quality": "best"}, "low, medium, high"),
        ("a.webm", {"size": (97, 64)}, "even width and height"),
    ],
)
def test_bad_settings_refused_up_front(tmp_path, path, options, match):
    size = options.pop("size", (W, H))
    with pytest.raises(ValueError, match=match):
        check_output(tmp_path / path, size, **options)
    assert list(tmp_path.iterdir()) == []

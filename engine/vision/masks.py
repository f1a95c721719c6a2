"""Masks for colour calibration: class-index masks (a pixel's value names its class, 0 none),
or cut-outs (one PNG per class and frame holding the object's own pixels on white or
transparent), matched to their frames by name or, where no name matches, by equal pixels."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .images import FrameError, refuse_oversized, rgb_to_yuv

WHITE = 245  # a cut-out pixel with every channel at or above this is background
MATCH_LEVELS = 6  # YUV levels within which a cut-out's pixel equals its frame's (8-bit rounding)
MATCH_SHARE = 0.9  # the share of a cut-out's pixels that must equal a frame's for it to match


def read_mask(path: Path, max_pixels: int, channels: bool) -> np.ndarray:
    """A mask image: (H, W) values, or (H, W, 4) RGBA for a cut-out (`channels`); refused
    before decoding when its header claims more than `max_pixels`."""
    from PIL import Image

    refuse_oversized(path, max_pixels)
    with Image.open(path) as m:
        if channels:
            return np.asarray(m.convert("RGBA"))
        return np.asarray(m.convert("L") if m.mode not in ("L", "P") else m)


def check_size(path: Path, mask: np.ndarray, shape: tuple[int, ...], image: str) -> None:
    if mask.shape[:2] != shape[:2]:
        raise ValueError(
            f"{path}: mask is {mask.shape[1]} x {mask.shape[0]}, its image "
            f"{image} {shape[1]} x {shape[0]}"
        )


def index_mask(image: Path, masks: Path, shape: tuple[int, ...], max_pixels: int):
    """The index mask of the same name as `image` (or its stem .png), or None."""
    path = next((p for p in (masks / image.name, masks / f"{image.stem}.png") if p.exists()), None)
    if path is None:
        return None
    mask = read_mask(path, max_pixels, channels=False)
    check_size(path, mask, shape, image.name)
    return mask


def unknown_values(mask: np.ndarray, classes: int) -> list[int]:
    """The values of an index mask above the last class's (1..classes; 0 is unlabelled)."""
    counts = np.bincount(mask.ravel(), minlength=classes + 1)
    return [int(v) for v in np.flatnonzero(counts[classes + 1 :]) + classes + 1]


def kept(cut: np.ndarray) -> np.ndarray:
    """(H, W) bool: a cut-out's object pixels, neither white nor transparent."""
    keep = np.logical_not(np.all(cut[..., :3] >= WHITE, axis=-1))
    if cut.shape[-1] == 4:
        keep &= cut[..., 3] > 0
    return keep


def cutout_mask(cutouts: dict[int, np.ndarray], shape: tuple[int, int]) -> np.ndarray:
    """An index mask from cut-outs: per class value k, an (H, W, 3 or 4) image whose kept pixels
    are class k. Where cut-outs overlap, the later class wins."""
    mask = np.zeros(shape, np.uint8)
    for k, img in cutouts.items():
        if img.shape[:2] != shape:
            raise ValueError(
                f"cut-out size {img.shape[1::-1]} differs from the image's {shape[::-1]}"
            )
        mask[kept(img)] = k
    return mask


def cutout_files(masks: Path, names: list[str]) -> list[tuple[int, str, Path]]:
    """(class value, stem, path) of every cut-out: MASKS/CLASS/STEM.png or MASKS/STEM_CLASS.png."""
    out = []
    for k, name in enumerate(names, start=1):
        if (masks / name).is_dir():
            out += [(k, p.stem, p) for p in sorted((masks / name).glob("*.png"))]
        suffix = f"_{name}"
        out += [
            (k, p.stem[: -len(suffix)], p)
            for p in sorted(masks.glob(f"*{suffix}.png"))
            if p.is_file() and len(p.stem) > len(suffix)
        ]
    return out


def difference(keep: np.ndarray, shown: np.ndarray, yuv: np.ndarray) -> tuple[float, float]:
    """(share of a cut-out's kept pixels (`keep`, their YUV `shown` (K, 3)) within MATCH_LEVELS
    of the frame's in Y, U and V, their mean absolute difference in levels); (0, inf) for a
    frame of another size."""
    if keep.shape != yuv.shape[:2]:
        return 0.0, float("inf")
    d = np.abs(shown - yuv[keep].astype(int))
    return float((d.max(-1) <= MATCH_LEVELS).mean()), float(d.mean())


@dataclass
class Cutouts:
    """Per frame, its cut-outs by class value; what was matched by pixels, what matched nothing."""

    by_frame: list[dict[int, np.ndarray]]
    by_pixels: int = 0
    unmatched: list[Path] = field(default_factory=list)
    errors: list[str] = field(default_factory=list)


def match_cutouts(
    frames: list[tuple[Path, np.ndarray]], masks: Path, names: list[str], max_pixels: int
) -> Cutouts:
    """Each cut-out to the frame of its stem, else to the frame whose pixels it shows (at
    least MATCH_SHARE of them equal, the smallest mean difference of those)."""
    stems = {p.stem: i for i, (p, _) in enumerate(frames)}
    res = Cutouts([{} for _ in frames])
    for k, stem, path in cutout_files(masks, names):
        try:
            cut = read_mask(path, max_pixels, channels=True)
            if stem in stems:
                i = stems[stem]
                check_size(path, cut, frames[i][1].shape, frames[i][0].name)
            else:
                keep = kept(cut)
                if not keep.any():
                    raise ValueError(f"{path}: every pixel is white or transparent, no object")
                shown = rgb_to_yuv(cut[..., :3][keep][None]).astype(int)[0]
                diffs = [difference(keep, shown, yuv) for _, yuv in frames]
                good = [(d, i) for i, (s, d) in enumerate(diffs) if s >= MATCH_SHARE]
                if not good:
                    res.unmatched.append(path)
                    continue
                i = min(good)[1]
                res.by_pixels += 1
        except (FrameError, OSError, ValueError) as exc:
            res.errors.append(str(exc))
            continue
        res.by_frame[i][k] = cut
    return res

"""Camera frames: PNG/JPEG (Pillow) and raw YUV422 (YUYV), sidecars, and image sequences.

Processing is in YUV as on the robot: Y, U (Cb), V (Cr), BT.601 full range, uint8.
"""

from __future__ import annotations

import contextlib
import json
import math
import os
import re
import sys
import tempfile
import warnings
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Annotated, Any, Literal

import numpy as np
from pydantic import (
    BaseModel,
    ConfigDict,
    Discriminator,
    Field,
    Tag,
    ValidationError,
    model_validator,
)

from ..config.scene import MAX_FRAME_PIXELS
from ..kinematics import CameraModel, Intrinsics, nao_camera
from ..kinematics.camera import NAO_FOV

IMAGE_SUFFIXES = (".png", ".jpg", ".jpeg")
RAW_SUFFIXES = (".yuv", ".yuyv")


class FrameError(Exception):
    """An unreadable image or a malformed sidecar; the message names the file."""


class ImageWarning(UserWarning):
    """A readable image its decoder complained about (the message names the file)."""


_CAPTURE: list = []  # one scratch file per process for `c_stderr` (not one per decoded image)


@contextlib.contextmanager
def c_stderr() -> Iterator[list[str]]:
    """What C libraries (libpng through OpenCV) write to file descriptor 2 meanwhile, as lines,
    instead of on the terminal."""
    said: list[str] = []
    if not _CAPTURE or _CAPTURE[0][0] != os.getpid():  # a forked worker gets its own file
        _CAPTURE[:] = [(os.getpid(), tempfile.TemporaryFile())]
    f = _CAPTURE[0][1]
    f.seek(0)
    f.truncate()
    sys.stderr.flush()
    saved = os.dup(2)
    os.dup2(f.fileno(), 2)
    try:
        yield said
    finally:
        os.dup2(saved, 2)
        os.close(saved)
        f.seek(0)
        said += [s for s in f.read().decode("utf-8", "replace").splitlines() if s.strip()]


class FovIntrinsics(BaseModel):
    model_config = ConfigDict(extra="forbid", allow_inf_nan=False)
    fov_deg: tuple[Annotated[float, Field(gt=0, lt=180)], Annotated[float, Field(gt=0, lt=180)]] = (
        Field(description="Horizontal and vertical field of view [degrees]")
    )


class PinholeIntrinsics(BaseModel):
    model_config = ConfigDict(extra="forbid", allow_inf_nan=False)
    fx: float = Field(gt=0, description="Focal length x [pixels]")
    fy: float = Field(gt=0, description="Focal length y [pixels]")
    cx: float = Field(description="Principal point x [pixels]")
    cy: float = Field(description="Principal point y [pixels]")


def _intrinsics_kind(v) -> str:
    """Which intrinsics a sidecar gives, by its keys (so an error names the right fields)."""
    keys = v.keys() if isinstance(v, dict) else vars(v).keys()
    return "pinhole" if {"fx", "fy", "cx", "cy"} & set(keys) else "fov"


class Sidecar(BaseModel):
    """`NAME.json` beside an image. Unknown keys are ignored (robot logs carry more)."""

    model_config = ConfigDict(extra="ignore", allow_inf_nan=False)
    camera: Literal["top", "bottom"] | None = Field(default=None, description="Which camera")
    camera_pose: list[list[float]] | None = Field(
        default=None, description="4x4 camera frame in the robot frame [m]; camera x forward"
    )
    joints: dict[str, float] | None = Field(default=None, description="Joint angles [rad]")
    fsr: dict[str, float] | None = Field(default=None, description="FSR readings [N]")
    intrinsics: (
        Annotated[
            Annotated[FovIntrinsics, Tag("fov")] | Annotated[PinholeIntrinsics, Tag("pinhole")],
            Discriminator(_intrinsics_kind),
        ]
        | None
    ) = Field(
        default=None,
        description="Camera intrinsics: {fov_deg: [h, v]} or {fx, fy, cx, cy} [pixels]",
    )
    robot_pose: tuple[float, float, float] | None = Field(
        default=None, description="Robot pose (x, y, theta) in the field frame [m, rad]"
    )
    frame: int | None = Field(default=None, description="Frame number")
    time: float | None = Field(default=None, description="Time stamp [s]")
    size: tuple[Annotated[int, Field(gt=0)], Annotated[int, Field(gt=0)]] | None = Field(
        default=None, description="Raw image size (W, H) [px]"
    )

    @model_validator(mode="after")
    def _pose(self) -> Sidecar:
        if self.camera_pose is not None:
            m = np.asarray(self.camera_pose, dtype=float)
            if m.shape != (4, 4):
                raise ValueError("camera_pose must be a 4x4 matrix")
        return self


@dataclass
class Frame:
    """One image: YUV pixels, its camera model (None when no pose is known) and metadata."""

    name: str
    yuv: np.ndarray  # (H, W, 3) uint8
    intrinsics: Intrinsics
    camera: CameraModel | None
    pose_source: str  # 'sidecar', 'joints', 'default' or 'none'
    robot_pose: tuple[float, float, float] | None = None
    frame: int | None = None
    time: float | None = None

    @property
    def size(self) -> tuple[int, int]:
        return self.yuv.shape[1], self.yuv.shape[0]

    def rgb(self) -> np.ndarray:
        return yuv_to_rgb(self.yuv)


def rgb_to_yuv(rgb: np.ndarray) -> np.ndarray:
    """(H, W, 3) uint8 RGB -> YUV (BT.601 full range, as JPEG)."""
    import cv2

    ycc = cv2.cvtColor(np.ascontiguousarray(rgb, dtype=np.uint8), cv2.COLOR_RGB2YCrCb)
    return ycc[..., [0, 2, 1]]


def yuv_to_rgb(yuv: np.ndarray) -> np.ndarray:
    import cv2

    return cv2.cvtColor(np.ascontiguousarray(yuv[..., [0, 2, 1]]), cv2.COLOR_YCrCb2RGB)


def decode_yuyv(raw: bytes, width: int, height: int) -> np.ndarray:
    """Packed YUYV (Y0 U Y1 V per two pixels) -> (H, W, 3) YUV, chroma shared by pixel pairs."""
    if width % 2:
        raise ValueError("YUYV images need an even width")
    expected = width * height * 2
    if len(raw) != expected:
        raise ValueError(f"expected {expected} bytes for {width}x{height} YUYV, got {len(raw)}")
    a = np.frombuffer(raw, dtype=np.uint8).reshape(height, width // 2, 4)
    out = np.empty((height, width, 3), np.uint8)
    out[:, 0::2, 0], out[:, 1::2, 0] = a[..., 0], a[..., 2]
    out[:, 0::2, 1] = out[:, 1::2, 1] = a[..., 1]
    out[:, 0::2, 2] = out[:, 1::2, 2] = a[..., 3]
    return out


def encode_yuyv(yuv: np.ndarray) -> bytes:
    """(H, W, 3) YUV -> packed YUYV, averaging the chroma of each pixel pair."""
    y = yuv[..., 0]
    u = ((yuv[:, 0::2, 1].astype(np.uint16) + yuv[:, 1::2, 1]) // 2).astype(np.uint8)
    v = ((yuv[:, 0::2, 2].astype(np.uint16) + yuv[:, 1::2, 2]) // 2).astype(np.uint8)
    return np.stack([y[:, 0::2], u, y[:, 1::2], v], axis=-1).tobytes()


def read_sidecar(path: Path) -> Sidecar | None:
    side = path.with_suffix(".json")
    if not side.exists():
        return None
    try:
        data = json.loads(side.read_text(encoding="utf-8-sig"))
    except (OSError, UnicodeDecodeError) as exc:
        raise FrameError(f"{side}: cannot read the sidecar ({exc.__class__.__name__})") from None
    except json.JSONDecodeError as exc:
        raise FrameError(
            f"{side}:{exc.lineno}:{exc.colno}: sidecar is not valid JSON: {exc.msg}"
        ) from None
    try:
        return Sidecar.model_validate(data)
    except ValidationError as exc:
        e = exc.errors(include_url=False)[0]
        where = ".".join(str(p) for p in e["loc"]) or "(top level)"
        raise FrameError(f"{side}: {where}: {e['msg']}") from None


MAX_PIXELS = MAX_FRAME_PIXELS  # default limit on an image's pixels, checked before decoding


def check_pixels(path: Path, width: int, height: int, max_pixels: int) -> None:
    if width * height > max_pixels:
        raise FrameError(
            f"{path}: {width} x {height} pixels is over the limit of {max_pixels:,} "
            "(--max-pixels); not decoded"
        )


def refuse_oversized(path: Path, max_pixels: int) -> None:
    """FrameError when a PNG or JPEG header claims more than `max_pixels`; nothing is decoded."""
    check_pixels(path, *header_size(path), max_pixels)


def header_size(path: Path) -> tuple[int, int]:
    """(W, H) from a PNG or JPEG header, without decoding the pixels."""
    from PIL import Image, UnidentifiedImageError

    try:
        with Image.open(path) as im:
            return im.size
    except Image.DecompressionBombError:
        raise FrameError(
            f"{path}: the header claims an image far over any pixel limit (--max-pixels); "
            "not decoded"
        ) from None
    except (UnidentifiedImageError, OSError, ValueError, SyntaxError):
        raise FrameError(f"{path}: not a readable image (PNG or JPEG expected)") from None


def load_pixels(
    path: Path,
    size: tuple[int, int] | None,
    sidecar: Sidecar | None,
    max_pixels: int = MAX_PIXELS,
) -> np.ndarray:
    """YUV pixels of one image file (PNG, JPEG or raw YUYV); an image whose header claims more
    than `max_pixels` is refused before decoding."""
    if path.suffix.lower() in RAW_SUFFIXES:
        wh = size or (sidecar.size if sidecar else None)
        if wh is None:
            raise FrameError(
                f"{path}: raw YUYV needs its size: pass --size WxH or put "
                f'"size": [W, H] in the sidecar'
            )
        check_pixels(path, *wh, max_pixels)
        try:
            return decode_yuyv(path.read_bytes(), *wh)
        except (OSError, ValueError) as exc:
            raise FrameError(f"{path}: {exc}") from None
    import cv2

    refuse_oversized(path, max_pixels)
    try:
        raw = np.fromfile(path, dtype=np.uint8)
    except OSError as exc:
        raise FrameError(f"{path}: cannot read ({exc.strerror})") from None
    # OpenCV decodes PNG about 1.5x faster than Pillow here (same pixels); greyscale is
    # replicated and alpha dropped, as IMREAD_COLOR does
    with c_stderr() as said:
        bgr = cv2.imdecode(raw, cv2.IMREAD_COLOR) if raw.size else None
    if said:  # libpng's own warnings (a bad ancillary chunk), named with the file
        warnings.warn(f"{path}: {'; '.join(said)}", ImageWarning, stacklevel=2)
    if bgr is None:
        raise FrameError(f"{path}: not a readable image (PNG or JPEG expected)")
    return cv2.cvtColor(bgr, cv2.COLOR_BGR2YCrCb)[..., [0, 2, 1]]


def camera_for(
    sidecar: Sidecar | None, size: tuple[int, int], default: Any, pose: str = "sidecar"
) -> tuple[Intrinsics, CameraModel | None, str]:
    """The camera model and where it came from: `pose` 'sidecar' - the sidecar's camera pose
    or joints, else the detector config's default standing camera ('default'); 'default' - the
    default camera always; 'none' - no camera pose (pose features unavailable)."""
    w, h = size
    k = None
    name = (sidecar.camera if sidecar else None) or default.name
    if sidecar is not None and sidecar.intrinsics is not None:
        i = sidecar.intrinsics
        k = (
            Intrinsics.from_fov(math.radians(i.fov_deg[0]), math.radians(i.fov_deg[1]), w, h)
            if isinstance(i, FovIntrinsics)
            else Intrinsics(i.fx, i.fy, i.cx, i.cy, w, h)
        )
    if k is None:
        hfov, vfov = default.fov or NAO_FOV
        k = Intrinsics.from_fov(hfov, vfov, w, h)
    if pose == "none":
        return k, None, "none"
    if pose == "sidecar" and sidecar is not None and sidecar.camera_pose is not None:
        try:
            return k, CameraModel(k, np.asarray(sidecar.camera_pose, dtype=float)), "sidecar"
        except ValueError as exc:
            raise FrameError(f"camera_pose: {exc}") from None
    if pose == "sidecar" and sidecar is not None and sidecar.joints is not None:
        try:
            return k, nao_camera(name, sidecar.joints, sidecar.fsr, intrinsics=k), "joints"
        except ValueError as exc:
            raise FrameError(f"joints: {exc}") from None
    if pose == "sidecar" and not default.known:
        return k, None, "none"
    c, s = math.cos(default.pitch), math.sin(default.pitch)
    standing = np.eye(4)
    standing[:3, :3] = np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])
    standing[2, 3] = default.height
    return k, CameraModel(k, standing), "default"


def load_frame(
    path: Path,
    default_camera: Any,
    size: tuple[int, int] | None = None,
    pose: str = "sidecar",
    max_pixels: int = MAX_PIXELS,
) -> Frame:
    """An image with its sidecar (`pose`: see `camera_for`); raises FrameError with a one-line
    message naming the file."""
    sidecar = read_sidecar(path)
    yuv = load_pixels(path, size, sidecar, max_pixels)
    try:
        k, camera, source = camera_for(sidecar, (yuv.shape[1], yuv.shape[0]), default_camera, pose)
    except FrameError as exc:
        raise FrameError(f"{path.with_suffix('.json')}: {exc}") from None
    return Frame(
        path.name,
        yuv,
        k,
        camera,
        source,
        sidecar.robot_pose if sidecar else None,
        sidecar.frame if sidecar else None,
        sidecar.time if sidecar else None,
    )


def _natural(name: str) -> list:
    return [int(t) if t.isdigit() else t.lower() for t in re.split(r"(\d+)", name)]


def image_files(folder: Path) -> list[Path]:
    """Images of a folder (PNG, JPEG, raw YUYV), unordered."""
    return [
        p
        for p in folder.iterdir()
        if p.is_file() and p.suffix.lower() in IMAGE_SUFFIXES + RAW_SUFFIXES
    ]


def no_images_hint(folder: Path) -> str:
    """Why a folder has no images to score, naming subfolders that hold some (villa reads one
    folder, not a tree of them)."""
    subs = sorted(p.name for p in folder.iterdir() if p.is_dir() and image_files(p))
    if not subs:
        return f"{folder}: no .png, .jpg, .yuv or .yuyv images"
    shown = ", ".join(subs[:3]) + (f" and {len(subs) - 3} more" if len(subs) > 3 else "")
    return (
        f"{folder}: no images here, but {len(subs)} subfolder(s) hold some ({shown}); villa "
        "reads one folder, one sequence: pass each subfolder"
    )


def sequence_order(paths: list[Path]) -> list[Path]:
    """Order a folder's images by frame number, then time, then natural file name."""

    def key(p: Path):
        try:
            s = read_sidecar(p)
        except FrameError:
            s = None
        frame = s.frame if s and s.frame is not None else math.inf
        t = s.time if s and s.time is not None else math.inf
        return (frame, t, _natural(p.name))

    return sorted(paths, key=key)

"""Pictures written under the name the user gave: a PNG converted to JPEG for .jpg/.jpeg, and a
clear refusal for a name whose format villa does not write."""

from __future__ import annotations

from pathlib import Path

PNG = b"\x89PNG\r\n\x1a\n"
GIF = (b"GIF87a", b"GIF89a")


class UnsupportedPicture(ValueError):
    pass


def encoded_for(path: Path, data: bytes | str) -> bytes | str:
    """`data` as the file `path` names it: PNG bytes stay PNG for .png (or no extension), become
    JPEG (quality 92) for .jpg/.jpeg; GIF bytes need .gif. Anything else passes through."""
    if not isinstance(data, bytes):
        return data
    suffix = Path(path).suffix.lower()
    if data.startswith(PNG):
        if suffix in (".png", ""):  # no extension: a device or pipe gets the PNG as it is
            return data
        if suffix in (".jpg", ".jpeg"):
            import io

            from PIL import Image

            buf = io.BytesIO()
            Image.open(io.BytesIO(data)).convert("RGB").save(buf, format="JPEG", quality=92)
            return buf.getvalue()
        raise UnsupportedPicture(
            f"{path}: a picture is written as PNG or JPEG; name it .png or .jpg"
        )
    if data.startswith(GIF) and suffix not in (".gif", ""):
        raise UnsupportedPicture(f"{path}: an animation is written as GIF; name it .gif")
    return data

"""Issue 3 targets: full-body FK + virtual base + both camera poses for 100,000 random poses.
Batch >= 1,000,000 poses/s; one pose < 30 us. With `pin` (pinocchio) importable, the same body as
a URDF is timed through pinocchio's Python API, one call per pose, for comparison."""

from __future__ import annotations

import statistics
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from _util import machine  # noqa: E402

from engine.kinematics import JOINTS, LIMITS, base_poses, solve  # noqa: E402
from engine.kinematics.nao import LINKS  # noqa: E402

N = 100_000


def poses(n: int, seed: int = 0) -> tuple[np.ndarray, np.ndarray]:
    rng = np.random.default_rng(seed)
    lo = np.array([LIMITS[j][0] for j in JOINTS])
    hi = np.array([LIMITS[j][1] for j in JOINTS])
    q = rng.uniform(lo, hi, (n, len(JOINTS)))
    q[:, JOINTS.index("RHipYawPitch")] = q[:, JOINTS.index("LHipYawPitch")]  # one motor
    return q, rng.uniform(0, 25, (n, 8))


def best_rate(fn, n: int, repeat: int = 5) -> tuple[float, float]:
    fn()
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return n / statistics.median(times), n / min(times)


def urdf() -> str:
    """The villa body as a URDF (same links, offsets and axes) for pinocchio."""
    out = ['<robot name="nao">', '<link name="Torso"/>']
    for link in LINKS:
        out.append(f'<link name="{link.name}_link"/>')
        xyz = " ".join(f"{v:.6f}" for v in link.offset)
        rpy = f"0 {link.fixed_pitch:.9f} 0"
        parent = "Torso" if link.parent == "Torso" else f"{link.parent}_link"
        if link.joint is None:
            out.append(
                f'<joint name="{link.name}" type="fixed"><parent link="{parent}"/>'
                f'<child link="{link.name}_link"/><origin xyz="{xyz}" rpy="{rpy}"/></joint>'
            )
        else:
            axis = (
                {"x": "1 0 0", "y": "0 1 0", "z": "0 0 1"}.get(link.axis)
                if isinstance(link.axis, str)
                else " ".join(f"{v:.6f}" for v in link.axis)
            )
            out.append(
                f'<joint name="{link.name}" type="revolute"><parent link="{parent}"/>'
                f'<child link="{link.name}_link"/><origin xyz="{xyz}" rpy="{rpy}"/>'
                f'<axis xyz="{axis}"/><limit lower="-3.2" upper="3.2" effort="1" '
                f'velocity="1"/></joint>'
            )
    out.append("</robot>")
    return "\n".join(out)


def pinocchio_rate(q: np.ndarray) -> float | None:
    try:
        import pinocchio as pin
    except ImportError:
        return None
    model = pin.buildModelFromXML(urdf())
    data = model.createData()
    order = [JOINTS.index(model.names[i]) for i in range(1, model.njoints)]
    qs = np.ascontiguousarray(q[:, order])
    top = model.getFrameId("CameraTop_link")
    bottom = model.getFrameId("CameraBottom_link")
    lsole, rsole = model.getFrameId("LSole_link"), model.getFrameId("RSole_link")
    n = min(len(qs), 20_000)
    worst = 0.0  # cross-check: pinocchio is an independent implementation of the same body
    for i in range(200):
        pin.forwardKinematics(model, data, qs[i])
        pin.updateFramePlacements(model, data)
        body = solve(q[i])
        for part in ("CameraTop", "CameraBottom", "LSole", "RSole", "LHand", "RHand"):
            ours = body.in_torso(part)
            theirs = data.oMf[model.getFrameId(f"{part}_link")]
            worst = max(
                worst,
                float(np.abs(ours[:3, 3] - theirs.translation).max()),
                float(np.abs(ours[:3, :3] - theirs.rotation).max()),
            )
    print(f"pinocchio agrees with villa's kinematics to {worst:.1e} (200 random poses)")

    def run() -> None:
        for i in range(n):
            pin.forwardKinematics(model, data, qs[i])
            pin.updateFramePlacements(model, data)
            data.oMf[top], data.oMf[bottom], data.oMf[lsole], data.oMf[rsole]

    return best_rate(run, n, repeat=3)[0]


def main() -> None:
    print(f"machine: {machine()}")
    q, fsr = poses(N)
    rates = {}
    for dtype in (np.float64, np.float32):
        for full in (True, False):
            med, best = best_rate(
                lambda dtype=dtype, full=full: base_poses(q, fsr, dtype=dtype, full_body=full), N
            )
            rates[dtype, full] = med
            print(
                f"batch {np.dtype(dtype).name}, {'every frame' if full else 'cameras and soles'}:"
                f" {med:,.0f} poses/s median, {best:,.0f} best (target >= 1,000,000)"
            )
    cams = ("CameraTop", "CameraBottom")
    for parts in (None, cams):

        def one(parts=parts) -> None:
            for i in range(2000):
                body = solve(q[i], fsr[i], parts=parts)
                body.base_frame("CameraTop"), body.base_frame("CameraBottom")

        rate = best_rate(one, 2000)[0]
        what = "every frame" if parts is None else "cameras and the stance leg"
        print(f"one pose, {what}: {1e6 / rate:.1f} us (target < 30 us)")
    rate = best_rate(lambda: [solve(q[i], fsr[i]).in_base("CameraTop") for i in range(2000)], 2000)[
        0
    ]
    print(f"one pose incl. a 4x4 numpy matrix of the top camera: {1e6 / rate:.1f} us")

    def everything() -> None:
        body = solve(q[:4096], fsr[:4096])
        for part in body.frames:
            body.base_frame(part)

    med, _ = best_rate(everything, 4096)
    print(f"batch float64 with every part re-expressed in the base frame: {med:,.0f} poses/s")
    pin_rate = pinocchio_rate(q)
    if pin_rate is None:
        print("pinocchio: not installed (pip install pin) - skipped")
    else:
        print(f"pinocchio (pin) Python API, one call per pose: {pin_rate:,.0f} poses/s")
        print(
            f"villa batch float64 every frame / pinocchio, same run: "
            f"{rates[np.float64, True] / pin_rate:.1f}x (target >= 2.5x)"
        )


if __name__ == "__main__":
    main()

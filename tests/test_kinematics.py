"""Forward kinematics, the virtual base and the camera model, checked against geometry."""

import json
import math

import numpy as np
import pytest
from click.testing import CliRunner

from engine.kinematics import (
    JOINTS,
    LIMITS,
    PARTS,
    CameraModel,
    Intrinsics,
    UnknownName,
    base_poses,
    joint_vector,
    nao_camera,
    solve,
    stance_is_left,
)
from villa_cli.main import cli

TORSO_TO_SOLE = 0.085 + 0.100 + 0.1029 + 0.04519  # hip offset + thigh + tibia + foot height
MIRROR = np.diag([1.0, -1.0, 1.0, 1.0])
NEGATED_ON_MIRROR = ("Roll", "Yaw")  # roll and yaw axes flip sign in a left-right mirror


def random_poses(n, seed=0):
    rng = np.random.default_rng(seed)
    lo = np.array([LIMITS[j][0] for j in JOINTS])
    hi = np.array([LIMITS[j][1] for j in JOINTS])
    q = rng.uniform(lo, hi, size=(n, len(JOINTS)))
    q[:, JOINTS.index("RHipYawPitch")] = q[:, JOINTS.index("LHipYawPitch")]
    return q


def mirror_joints(q):
    out = np.empty_like(q)
    for i, name in enumerate(JOINTS):
        other = {"L": "R", "R": "L"}.get(name[0], "") + name[1:] if name[0] in "LR" else name
        sign = -1.0 if name.endswith(NEGATED_ON_MIRROR) and "HipYawPitch" not in name else 1.0
        out[..., JOINTS.index(other)] = sign * q[..., i]
    return out


def mirror_part(name):
    return {"L": "R", "R": "L"}[name[0]] + name[1:] if name[0] in "LR" else name


def test_zero_pose_soles_and_cameras():
    body = solve({})
    for side, y in (("L", 0.05), ("R", -0.05)):
        np.testing.assert_allclose(
            body.in_torso(f"{side}Sole")[:3, 3], [0, y, -TORSO_TO_SOLE], atol=1e-12
        )
    assert body.in_base("Torso")[2, 3] == pytest.approx(TORSO_TO_SOLE)
    assert body.in_base("CameraTop")[2, 3] == pytest.approx(0.523, abs=0.001)
    assert body.in_base("CameraBottom")[2, 3] == pytest.approx(0.477, abs=0.001)
    # bottom camera looks 39.7 deg down: its optical axis (x) has z = -sin(39.7 deg)
    assert body.in_base("CameraBottom")[2, 0] == pytest.approx(-math.sin(math.radians(39.7)))


def test_knee_bend_moves_the_sole_on_a_circle():
    theta = 0.7
    shank = 0.1029 + 0.04519
    sole = solve({"LKneePitch": theta}).in_torso("LSole")[:3, 3]
    np.testing.assert_allclose(
        sole, [-shank * math.sin(theta), 0.05, -0.085 - 0.100 - shank * math.cos(theta)], atol=1e-12
    )


def test_shoulder_pitch_points_the_arm_down():
    hand = solve({"LShoulderPitch": math.pi / 2}).in_torso("LHand")[:3, 3]
    arm_x, arm_z = 0.105 + 0.05595 + 0.05775, -0.01231
    # Ry(pi/2) maps (x, z) to (z, -x) about the shoulder at (0, 0.098, 0.100)
    np.testing.assert_allclose(hand, [arm_z, 0.098 + 0.015, 0.100 - arm_x], atol=1e-12)


def test_head_yaw_swings_the_top_camera():
    psi = 0.9
    cam = solve({"HeadYaw": psi}).in_torso("CameraTop")[:3, 3]
    np.testing.assert_allclose(
        cam, [0.05871 * math.cos(psi), 0.05871 * math.sin(psi), 0.1265 + 0.06364], atol=1e-12
    )


def test_hip_yaw_pitch_axis_is_the_45_degree_axis():
    body = solve({"LHipYawPitch": 0.4})
    r = body.in_torso("LHipYawPitch")[:3, :3]
    axis = np.array([0.0, 1.0, -1.0]) / math.sqrt(2)
    np.testing.assert_allclose(r @ axis, axis, atol=1e-12)  # the axis is fixed
    assert np.trace(r) == pytest.approx(1 + 2 * math.cos(0.4))  # by the angle 0.4
    # the right joint follows the shared motor
    rr = body.in_torso("RHipYawPitch")[:3, :3]
    np.testing.assert_allclose(MIRROR[:3, :3] @ r @ MIRROR[:3, :3], rr, atol=1e-12)


def test_mirrored_joint_angles_give_mirrored_poses():
    q = random_poses(50, seed=1)
    a, b = solve(q), solve(mirror_joints(q))
    for part in PARTS:
        np.testing.assert_allclose(
            MIRROR @ a.in_torso(part) @ MIRROR,
            b.in_torso(mirror_part(part)),
            atol=1e-12,
            err_msg=part,
        )


def test_virtual_base_lies_on_the_stance_sole_without_roll_or_pitch():
    q = random_poses(200, seed=2)
    fsr = np.random.default_rng(3).uniform(0, 25, (200, 8))
    body = solve(q, fsr)
    left = stance_is_left(fsr)
    for side, mask in (("LSole", left), ("RSole", ~left)):
        sole = body.in_base(side)[mask]
        np.testing.assert_allclose(sole[:, 2, 3], 0.0, atol=1e-12)  # on z = 0
        np.testing.assert_allclose(
            sole[:, 2, :3], np.tile([0, 0, 1.0], (mask.sum(), 1)), atol=1e-12
        )  # no roll/pitch
    # directly below the torso along the sole normal
    torso = body.in_base("Torso")
    np.testing.assert_allclose(torso[:, :2, 3], 0.0, atol=1e-12)
    # no z rotation relative to the torso: the torso's x axis projects onto the base's x axis
    np.testing.assert_allclose(torso[:, 1, 0], 0.0, atol=1e-12)
    assert np.all(torso[:, 0, 0] > 0)


def test_both_feet_flat_either_stance_gives_the_same_base():
    rng = np.random.default_rng(4)
    q = random_poses(100, seed=5)
    for name in JOINTS:  # legs symmetric, no roll or yaw: both soles on one plane
        if "Hip" in name or "Knee" in name or "Ankle" in name:
            q[:, JOINTS.index(name)] = 0.0
    for j in ("HipPitch", "KneePitch", "AnklePitch"):
        v = rng.uniform(*LIMITS["L" + j], size=100) * 0.5
        q[:, JOINTS.index("L" + j)] = v
        q[:, JOINTS.index("R" + j)] = v
    a, b = solve(q, tie="left"), solve(q, tie="right")
    assert a.stance_left.all() and not b.stance_left.any()
    np.testing.assert_allclose(a.base_in_torso(), b.base_in_torso(), atol=1e-12)
    np.testing.assert_allclose(a.in_base("CameraTop"), b.in_base("CameraTop"), atol=1e-12)


def test_stance_foot_rules():
    assert stance_is_left({"LFsrFL": 5.0}) is True
    assert stance_is_left(np.array([5.0, 0, 0, 0, 0, 0, 0, 0])) is True
    assert stance_is_left(np.array([1, 1, 1, 1, 1, 1, 1, 2.0])) is False
    assert stance_is_left(np.zeros(8)) is False  # tie: right by default
    assert stance_is_left(np.zeros(8), tie="left") is True
    assert solve({}, {"LFsrRL": 3.0}).stance_left is True


def test_footprint_is_between_the_feet_on_the_lower_sole():
    body = solve({"LKneePitch": 0.6, "LHipPitch": -0.3, "LAnklePitch": -0.3}, {"RFsrFL": 10.0})
    fp = body.footprint()
    ls, rs = body.in_base("LSole")[:3, 3], body.in_base("RSole")[:3, 3]
    np.testing.assert_allclose(fp[:2, 3], (ls[:2] + rs[:2]) / 2)
    assert fp[2, 3] == pytest.approx(min(ls[2], rs[2]))
    assert fp[2, 3] == pytest.approx(0.0, abs=1e-12)  # right stance, left foot lifted
    np.testing.assert_allclose(fp[:3, :3], np.eye(3))


def test_batch_equals_single_pose():
    q = random_poses(20, seed=6)
    fsr = np.random.default_rng(7).uniform(0, 25, (20, 8))
    batch = solve(q, fsr)
    cams, left = base_poses(q, fsr, parts=("CameraTop", "CameraBottom", "LHand"), chunk=7)
    for i in range(20):
        single = solve(q[i], fsr[i])
        assert single.stance_left == batch.stance_left[i] == left[i]
        for part in PARTS:
            np.testing.assert_allclose(single.in_base(part), batch.in_base(part)[i], atol=1e-12)
        np.testing.assert_allclose(single.in_base("LHand"), cams["LHand"][i], atol=1e-12)


def test_parts_computes_only_what_a_camera_pose_needs():
    """`parts` (cameras for a camera pose) gives exactly the full solve's frames and virtual base:
    a batch computes both legs, one pose only its stance leg; a frame left out says how to get
    it."""
    q = random_poses(30, seed=11)
    fsr = np.random.default_rng(12).uniform(0, 25, (30, 8))
    head = {"Torso", "HeadYaw", "HeadPitch", "CameraTop"}

    def leg(s):
        joints = ("HipYawPitch", "HipRoll", "HipPitch", "KneePitch", "AnklePitch", "AnkleRoll")
        return {f"{s}{j}" for j in joints} | {f"{s}Sole"}

    fsr[3, :4], fsr[4, 4:] = 30.0, 30.0  # pose 3 stands on its left foot, pose 4 on its right
    for joints, f, legs in ((q, fsr, "LR"), (q[3], fsr[3], "L"), (q[4], fsr[4], "R")):
        full, cams = solve(joints, f), solve(joints, f, parts=("CameraTop",))
        assert set(cams.frames) == head.union(*(leg(s) for s in legs))
        np.testing.assert_array_equal(full.in_base("CameraTop"), cams.in_base("CameraTop"))
        np.testing.assert_array_equal(full.stance_left, cams.stance_left)
        with pytest.raises(KeyError, match="LHand.*not computed.*parts="):
            cams.in_base("LHand")
    with pytest.raises(KeyError, match="unknown body part 'Nose'"):
        solve(q[0], parts=("Nose",))
    every, _ = base_poses(q, fsr, full_body=True)
    only, _ = base_poses(q, fsr)
    np.testing.assert_array_equal(every["CameraBottom"], only["CameraBottom"])


def test_float32_batch_is_close():
    q = random_poses(100, seed=8)
    a, _ = base_poses(q)
    b, _ = base_poses(q, dtype=np.float32)
    assert b["CameraTop"].dtype == np.float32
    np.testing.assert_allclose(a["CameraTop"], b["CameraTop"], atol=1e-5)


def test_joint_vector_rules():
    with pytest.raises(UnknownName, match="HeadYw.*known: HeadYaw"):
        joint_vector({"HeadYw": 0.1})
    q, warnings = joint_vector({"HeadPitch": 1.0})
    assert q[JOINTS.index("HeadPitch")] == 1.0  # never clamped
    assert len(warnings) == 1 and "HeadPitch" in warnings[0]
    q, _ = joint_vector({"RHipYawPitch": -0.2})
    assert q[JOINTS.index("LHipYawPitch")] == q[JOINTS.index("RHipYawPitch")] == -0.2
    with pytest.raises(ValueError, match="share one motor"):
        joint_vector({"LHipYawPitch": 0.1, "RHipYawPitch": 0.2})


# -- camera model ---------------------------------------------------------------------------


def pitched_camera(height, pitch, k):
    """A camera `height` m above the ground looking forward, pitched down by `pitch` rad."""
    c, s = math.cos(pitch), math.sin(pitch)
    pose = np.eye(4)
    pose[:3, :3] = [[c, 0, s], [0, 1, 0], [-s, 0, c]]
    pose[2, 3] = height
    return CameraModel(k, pose)


K = Intrinsics.from_fov(math.radians(60.97), math.radians(47.64), 640, 480)


def test_intrinsics_from_field_of_view():
    assert K.fx == pytest.approx(320 / math.tan(math.radians(60.97) / 2))
    assert (K.cx, K.cy) == (320, 240)
    half = K.scaled(320, 240)
    assert half.fx == pytest.approx(K.fx / 2) and half.cx == 160


def test_ball_on_the_ground_lands_on_the_predicted_pixel_and_radius():
    h, pitch, r = 0.5, math.radians(20), 0.0325
    cam = pitched_camera(h, pitch, K)
    for d, y in ((1.0, 0.0), (2.5, 0.0), (1.5, 0.3)):
        center = np.array([d, y, r])
        # expected from the geometry of the pitched pinhole, computed by hand
        xc = d * math.cos(pitch) - (r - h) * math.sin(pitch)
        zc = d * math.sin(pitch) + (r - h) * math.cos(pitch)
        u_exp, v_exp = K.cx - K.fx * y / xc, K.cy - K.fy * zc / xc
        np.testing.assert_allclose(cam.project(center), [u_exp, v_exp], atol=1e-9)
        dist = math.sqrt(d * d + y * y + (h - r) ** 2)
        assert cam.sphere_radius_px(center, r) == pytest.approx(
            K.fx * math.tan(math.asin(r / dist))
        )
        np.testing.assert_allclose(cam.ground_point([u_exp, v_exp], height=r), center, atol=1e-9)


def test_pixel_ground_pixel_round_trip_on_random_poses():
    q = random_poses(30, seed=9) * 0.25  # standing-like poses: the cameras see the ground
    q[:, JOINTS.index("HeadPitch")] = np.random.default_rng(10).uniform(0.1, 0.5, 30)
    rng = np.random.default_rng(11)
    for i in range(30):
        for name in ("top", "bottom"):
            cam = nao_camera(name, dict(zip(JOINTS, q[i])))
            uv = np.stack([rng.uniform(0, 640, 200), rng.uniform(0, 480, 200)], axis=-1)
            g = cam.ground_point(uv, height=0.0325)
            ok = np.isfinite(g[:, 0])
            assert ok.any()
            back = cam.project(g[ok])
            np.testing.assert_allclose(back, uv[ok], atol=1e-6)


def test_horizon_row_of_a_pitched_camera():
    pitch = math.radians(10)
    cam = pitched_camera(0.5, pitch, K)
    assert float(cam.horizon_v(100.0)) == pytest.approx(K.cy - K.fy * math.tan(pitch))
    # pixels below the horizon hit the ground, above do not
    v_h = float(cam.horizon_v(320.0))
    assert np.isfinite(cam.ground_point([320, v_h + 5])[0])
    assert np.isnan(cam.ground_point([320, v_h - 5])[0])


def test_width_distance_and_bearing():
    cam = pitched_camera(0.5, 0.0, K)
    assert float(cam.width_distance(K.fx * 0.065 / 2.0, 0.065)) == pytest.approx(2.0)
    be = cam.bearing_elevation([K.cx - K.fx * math.tan(0.3), K.cy])
    np.testing.assert_allclose(be, [0.3, 0.0], atol=1e-12)
    be = cam.bearing_elevation([K.cx, K.cy + K.fy * math.tan(0.2)])
    np.testing.assert_allclose(be, [0.0, -0.2], atol=1e-12)


def test_camera_rejects_a_bad_pose():
    with pytest.raises(ValueError, match="orthonormal"):
        CameraModel(K, np.diag([2.0, 1, 1, 1]))


# -- CLI --------------------------------------------------------------------------------------


def test_villa_kinematics_json(tmp_path):
    j = tmp_path / "j.json"
    j.write_text(json.dumps({"HeadYaw": 0.1}))
    f = tmp_path / "f.json"
    f.write_text(json.dumps({"LFsrFL": 10.0, "RFsrFL": 1.0}))
    r = CliRunner().invoke(
        cli, ["kinematics", "--joints", str(j), "--fsr", str(f), "--format", "json"]
    )
    assert r.exit_code == 0, r.output
    out = json.loads(r.stdout)
    assert out["stance_foot"] == "left"
    assert set(PARTS) <= set(out["parts"])
    assert out["parts"]["LSole"]["position"][2] == pytest.approx(0.0, abs=1e-9)
    assert out["parts"]["Torso"]["position"][2] == pytest.approx(TORSO_TO_SOLE)
    r = CliRunner().invoke(
        cli, ["kinematics", "--joints", str(j), "--format", "json", "--frame", "torso"]
    )
    assert json.loads(r.stdout)["parts"]["LSole"]["position"][2] == pytest.approx(-TORSO_TO_SOLE)


def test_villa_kinematics_errors_and_warnings(tmp_path):
    j = tmp_path / "j.json"
    j.write_text(json.dumps({"HeadYw": 0.1}))
    r = CliRunner().invoke(cli, ["kinematics", "--joints", str(j)])
    assert (
        r.exit_code == 1 and "unknown joint name(s) 'HeadYw' (did you mean 'HeadYaw'?)" in r.stderr
    )
    j.write_text("{not json")
    r = CliRunner().invoke(cli, ["kinematics", "--joints", str(j)])
    assert r.exit_code == 1 and "not valid JSON" in r.stderr
    j.write_text(json.dumps({"HeadPitch": 1.0}))
    r = CliRunner().invoke(cli, ["kinematics", "--joints", str(j)])
    assert r.exit_code == 0 and "outside its limits" in r.stderr
    f = tmp_path / "f.json"
    f.write_text(json.dumps({"LFsr": 1}))
    r = CliRunner().invoke(cli, ["kinematics", "--joints", str(j), "--fsr", str(f)])
    assert r.exit_code == 1 and "unknown FSR name(s) 'LFsr'" in r.stderr


def test_villa_kinematics_says_what_it_assumed(tmp_path):
    """Joints the file leaves out are 0 rad and, without FSR readings, the stance foot is the tie
    foot: both are said, so a truncated joint file or a forgotten --fsr cannot pass unnoticed."""
    j, f = tmp_path / "j.json", tmp_path / "f.json"
    j.write_text(json.dumps({"HeadYaw": 0.1, "RHipYawPitch": -0.2}))
    r = CliRunner().invoke(cli, ["kinematics", "--joints", str(j), "--tie", "left"])
    assert r.exit_code == 0
    assert "21 of 24 joints not given (HeadPitch, LShoulderPitch," in r.stderr  # hips: one motor
    assert "stance foot is assumed to be the left foot" in r.stderr
    assert r.stdout.startswith("stance foot: left (assumed)")
    j.write_text(json.dumps({n: (LIMITS[n][0] + LIMITS[n][1]) / 2 for n in JOINTS}))
    f.write_text(json.dumps({"LFsrFL": 20.0}))
    r = CliRunner().invoke(cli, ["kinematics", "--joints", str(j), "--fsr", str(f)])
    assert r.exit_code == 0 and r.stderr == "" and r.stdout.startswith("stance foot: left  ")
    out = CliRunner().invoke(cli, ["kinematics", "--joints", str(j), "--format", "json"])
    assert json.loads(out.stdout)["stance_from"] == "assumed (no FSR readings)"
    f.write_text(json.dumps({"LFsrFL": 20.0, "RFsrRR": -3.0}))  # a bad calibration
    r = CliRunner().invoke(cli, ["kinematics", "--joints", str(j), "--fsr", str(f)])
    assert r.exit_code == 0 and f"{f}: RFsrRR = -3 N is negative" in r.stderr

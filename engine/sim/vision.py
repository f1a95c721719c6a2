"""`--perception vision`: each robot's observations come from its rendered camera image scored by
its team's detector config, instead of the abstract perception model.

A look: the camera pose from the robot's simulated pose and its head joints (a head scan from the
sim config) through `engine.kinematics`; `engine.scene` renders that camera's view of the
simulated world (the ball, the robots in their jersey colours, lines, goals, the venue's clutter);
the detector measures and scores the candidates (Algorithm 1, with velocity against the robot's
previous selection); the selected ball and the accepted opponent robots become observations."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..config.detectors import DetectorConfig
from ..config.field import FieldConfig
from ..config.scene import SceneCamera, SceneConfig, VenueFile
from ..config.sim import VisionSettings
from ..geometry import MATCH_DISTANCE, box_matches, from_robot_frame
from ..kinematics import nao_camera
from ..scene.render import Renderer
from ..scene.shapes import Shape, field_pose, robot_shapes, visible_box
from ..vision.detect import measure_frame, select
from ..vision.images import Frame, rgb_to_yuv

BALL_ID = 1000  # object ids of the simulated ball and robots in the id buffer
ROBOT_ID0 = 1001


@dataclass
class Look:
    """What one look saw (world frame, metres) and how it compares with the truth."""

    ball: tuple[float, float] | None  # the selected ball on the field, or None
    opponents: list[tuple[float, float]]
    in_view: bool  # the true ball was visible in the image
    correct: bool  # the selection is the true ball
    false: bool  # a ball was selected that is not the ball
    candidates: list[list]  # [x0, y0, x1, y1, fitness, selected] for replays
    camera: str
    head: tuple[float, float]
    position: tuple[float, float] | None = None  # robot frame, for the next look's velocity


@dataclass
class VisionStats:
    looks: int = 0
    in_view: int = 0
    found: int = 0
    false: int = 0
    chasing_not_ball: float = 0.0


def team_detector(det: DetectorConfig, opponent_class: str) -> DetectorConfig:
    """The detector as a team uses it in a game: its robot section looks for the opponent's
    jersey colour (when it has that colour class)."""
    if det.robot is None or opponent_class not in det.colors:
        return det.model_copy(update={"robot": None})
    return det.model_copy(update={"robot": det.robot.model_copy(update={"color": opponent_class})})


class VisionPerception:
    def __init__(
        self,
        field_cfg: FieldConfig,
        settings: VisionSettings,
        venue: VenueFile,
        detectors: dict[str, DetectorConfig],
    ):
        import cv2

        cv2.setNumThreads(1)  # one core per game: --jobs spreads games over processes
        self.field, self.settings = field_cfg, settings
        cls = settings.jersey_classes
        self.detectors = {
            "home": team_detector(detectors["home"], cls["away"]),
            "away": team_detector(detectors["away"], cls["home"]),
        }
        scene = SceneConfig(
            camera=SceneCamera(size=settings.size), venue=venue.venue, objects=venue.objects
        )
        self.renderer = Renderer(scene, field_cfg, settings.size)
        self.static_shapes, _ = self.renderer.shapes(0.0)  # clutter and goal posts
        self.k = self.renderer.k
        self.radius = field_cfg.ball_diameter / 2
        self.cameras: dict[tuple, object] = {}
        self.stats = {"home": VisionStats(), "away": VisionStats()}
        self.count = 0

    def _camera(self, name: str, yaw: float, pitch: float):
        """The nominal camera in the robot frame (cached on a 0.01 rad grid of head angles)."""
        key = (name, round(yaw, 2), round(pitch, 2))
        cam = self.cameras.get(key)
        if cam is None:
            cam = nao_camera(name, {"HeadYaw": key[1], "HeadPitch": key[2]}, intrinsics=self.k)
            if len(self.cameras) > 4096:
                self.cameras.clear()
            self.cameras[key] = cam
        return cam

    def _shapes(self, key, ball: tuple[float, float], robots: dict) -> list[Shape]:
        """What the camera of robot `key` can see: the venue, the ball, every other robot."""
        shapes: list[Shape] = list(self.static_shapes)
        shapes.append(
            Shape(
                BALL_ID,
                "sphere",
                np.array([ball[0], ball[1], self.radius]),
                (255, 110, 0),
                radius=self.radius,
                material="ball",
            )
        )
        for i, (other, (x, y, th)) in enumerate(sorted(robots.items())):
            if other != key:
                shapes += robot_shapes(ROBOT_ID0 + i, x, y, th, self.settings.jerseys[other[0]])
        return shapes

    def look(
        self,
        team: str,
        key,
        pose: tuple[float, float, float],
        t: float,
        ball: tuple[float, float],
        robots: dict,
        rng: np.random.Generator,
        previous: tuple[float, float] | None,
        dt: float | None,
    ) -> Look:
        """One look of robot `key` (team, number) at world `pose` at game time t."""
        s = self.settings
        phase = 0.37 * key[1]  # robots scan out of step
        yaw = s.head_yaw_amplitude * math.sin(2 * math.pi * t / s.head_scan_period + phase)
        self.count += 1
        name = s.camera if s.camera != "alternate" else ("top", "bottom")[self.count % 2]
        cam = self._camera(name, yaw, s.head_pitch)
        true_pose = field_pose(*pose) @ cam.pose @ self.renderer.jitter(rng)
        rgb, ids, _ = self.renderer.draw(true_pose, self._shapes(key, ball, robots), rng)
        det = self.detectors[team]
        frame = Frame(
            f"{team}{key[1]}@{t:.2f}", rgb_to_yuv(rgb), self.k, cam, "sim", robot_pose=pose, time=t
        )
        objects = ("ball", "robot") if det.robot is not None else ("ball",)
        m = measure_frame(frame, det, self.field, objects)
        cands = m.candidates.get("ball", [])
        assert det.ball is not None  # every team's detector has a ball section (checked)
        best = select(cands, det.ball, "gaussian", previous, dt)
        world_ball = None
        if best is not None and best.measured.position is not None:
            world_ball = from_robot_frame(pose, best.measured.position)
        in_view, correct = _judged(ids == BALL_ID, best, world_ball, ball)
        opponents = []
        if det.robot is not None:
            rc = m.candidates.get("robot", [])
            select(rc, det.robot, "gaussian")
            opponents = [
                from_robot_frame(pose, r.measured.position)
                for r in rc
                if r.accepted and r.measured.position is not None
            ]
        st = self.stats[team]
        st.looks += 1
        st.in_view += in_view
        st.found += bool(in_view and correct)
        st.false += bool(best is not None and not correct)
        return Look(
            world_ball,
            opponents,
            in_view,
            bool(correct),
            bool(best is not None and not correct),
            [[*c_.bbox, round(c_.fitness, 3), int(c_.selected)] for c_ in cands[:12]],
            name,
            (round(yaw, 3), s.head_pitch),
            best.measured.position if best is not None else None,
        )


def _judged(mask: np.ndarray, best, world_ball, ball: tuple[float, float]) -> tuple[bool, bool]:
    """Whether the ball was in the image (4 or more of its pixels) and the selection is right:
    its box matches the ball's visible box, or its field position is within MATCH_DISTANCE."""
    in_view = int(mask.sum()) >= 4
    truth = visible_box(mask) if in_view else None
    correct = best is not None and (
        (truth is not None and box_matches(best.bbox, truth))
        or (
            world_ball is not None
            and math.hypot(world_ball[0] - ball[0], world_ball[1] - ball[1]) < MATCH_DISTANCE
        )
    )
    return in_view, bool(correct)

"""Authoring of the two robots as UsdPhysics articulations, from parameter dataclasses.

Both robots are authored in their zero pose (legs straight down, every joint angle 0) with bodies as
flat siblings under the articulation root and joints under ``<root>/joints``. Newton imports them in
depth-first order (one leg after the other); ``action_joints`` gives the action order, which the loader
maps to DoF indices.

Frames: X forward, Y left, Z up. Positive hip/knee pitch rotates about +Y (a positive hip pitch swings
the foot backwards).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

from pxr import Sdf, Usd, UsdPhysics

from newton_stairs.authoring import usd_build as ub

SIDES = ("left", "right")


@dataclass(frozen=True)
class DriveParams:
    """Gains and limits of one joint's drive (SI units; converted to USD's per-degree form on write)."""

    stiffness: float
    """Position gain kp [N m/rad]; 0 makes a velocity drive."""
    damping: float
    """Velocity gain kd [N m s/rad]."""
    max_force: float
    """Effort limit [N m]."""
    velocity_limit: float
    """Joint speed limit [rad/s]."""
    armature: float = 0.01
    """Reflected rotor inertia [kg m^2]; keeps the 5 ms MuJoCo step well conditioned."""


@dataclass(frozen=True)
class WheeledBipedParams:
    """A 2-wheel-2-leg biped of the contact-guided seed's class (~15 kg, base at ~0.5 m)."""

    name: str = "wheeled_biped"
    base_size: tuple[float, float, float] = (0.30, 0.28, 0.12)
    """Base box full extents [m]."""
    base_mass: float = 8.0
    """[kg]"""
    hip_offset: tuple[float, float] = (0.12, 0.04)
    """Hip joint position below the base centre: (lateral |y|, drop) [m]."""
    hip_mass: float = 0.6
    thigh_length: float = 0.22
    thigh_mass: float = 1.5
    shank_length: float = 0.22
    shank_mass: float = 1.0
    link_radius: float = 0.025
    """Capsule radius of thigh and shank colliders [m]."""
    wheel_radius: float = 0.09
    wheel_width: float = 0.04
    wheel_mass: float = 0.7
    wheel_lateral_offset: float = 0.045
    """Wheel centre outboard of the shank axis [m], so the tyre clears the shank."""
    friction: float = 1.0
    hip_roll_limits: tuple[float, float] = (-0.5, 0.5)
    """[rad]"""
    hip_pitch_limits: tuple[float, float] = (-1.2, 1.6)
    knee_limits: tuple[float, float] = (-2.6, 0.1)
    default_hip_pitch: float = 0.6
    """Standing pose [rad]: hip pitch a, knee -2a puts the wheel axle under the hip."""
    leg_drive: DriveParams = DriveParams(stiffness=150.0, damping=4.0, max_force=60.0, velocity_limit=20.0)
    wheel_drive: DriveParams = DriveParams(
        stiffness=0.0, damping=1.0, max_force=12.0, velocity_limit=40.0, armature=0.005
    )

    @property
    def default_joint_angles(self) -> dict[str, float]:
        a = self.default_hip_pitch
        leg = {"hip_roll": 0.0, "hip_pitch": a, "knee": -2.0 * a}
        pose = {f"{side}_{joint}": angle for side in SIDES for joint, angle in leg.items()}
        return pose | {f"{side}_wheel": 0.0 for side in SIDES}

    @property
    def action_joints(self) -> tuple[str, ...]:
        """Joint names in action order: left leg (hip roll, hip pitch, knee), right leg, then both wheels.

        Legs first, as the BC loss on action dims 0:6 needs (contact-guided seed, eq. 1). Newton keeps
        its depth-first joint order (SolverMuJoCo assumes it), where each wheel follows its knee; the
        loader maps action i to its DoF (:attr:`newton_stairs.assets.RobotInfo.action_to_dof`).
        """
        return tuple(self.default_joint_angles)

    @property
    def total_mass(self) -> float:
        legs = self.hip_mass + self.thigh_mass + self.shank_mass + self.wheel_mass
        return self.base_mass + 2 * legs

    @property
    def base_com_x(self) -> float:
        """Forward offset of the base's centre of mass [m] that puts the robot's centre of mass over the axle
        in the default pose. The knee-back legs carry thigh and shank mass behind the hip; without this
        offset the robot needs a permanent forward lean to stand (measured: ~0.1 rad)."""
        a = self.default_hip_pitch
        knee_x = -self.thigh_length * math.sin(a)
        axle_x = knee_x + self.shank_length * math.sin(a)
        # x-moment of one leg about the hip (the hip link sits on the hip axis)
        leg_moment = self.thigh_mass * knee_x / 2 + self.shank_mass * (knee_x + axle_x) / 2 + self.wheel_mass * axle_x
        # total centre of mass over the axle: base_mass * x_b + 2 * leg_moment = total_mass * axle_x
        return (self.total_mass * axle_x - 2 * leg_moment) / self.base_mass

    @property
    def standing_base_height(self) -> float:
        """Base-centre height over flat ground in the default pose [m]."""
        a = self.default_hip_pitch
        legs = (self.thigh_length + self.shank_length) * math.cos(a)
        return self.hip_offset[1] + legs + self.wheel_radius


@dataclass(frozen=True)
class BipedParams:
    """A legged biped of the prior-knowledge seed's class: 3 hip + knee + ankle per leg, leg ~1 m."""

    name: str = "biped"
    base_size: tuple[float, float, float] = (0.22, 0.30, 0.35)
    base_mass: float = 18.0
    hip_offset: tuple[float, float] = (0.10, 0.175)
    """Hip joint position below the base centre: (lateral |y|, drop) [m]."""
    hip_link_mass: float = 1.0
    """Mass of each of the two small links between the hip joints [kg]."""
    thigh_length: float = 0.45
    thigh_mass: float = 4.0
    shank_length: float = 0.45
    shank_mass: float = 3.0
    link_radius: float = 0.045
    foot_size: tuple[float, float, float] = (0.22, 0.10, 0.04)
    foot_mass: float = 1.0
    ankle_height: float = 0.08
    """Ankle axis above the sole [m]; leg length = thigh + shank + ankle_height."""
    foot_forward_offset: float = 0.03
    friction: float = 1.0
    hip_roll_limits: tuple[float, float] = (-0.5, 0.5)
    hip_yaw_limits: tuple[float, float] = (-0.6, 0.6)
    hip_pitch_limits: tuple[float, float] = (-1.8, 0.8)
    knee_limits: tuple[float, float] = (-0.05, 2.4)
    ankle_limits: tuple[float, float] = (-0.9, 0.7)
    default_knee: float = 0.5
    """Standing pose [rad]: hip pitch -k/2, knee k, ankle -k/2 keeps the foot flat under the hip."""
    hip_drive: DriveParams = DriveParams(stiffness=200.0, damping=6.0, max_force=150.0, velocity_limit=15.0)
    knee_drive: DriveParams = DriveParams(stiffness=250.0, damping=8.0, max_force=200.0, velocity_limit=15.0)
    ankle_drive: DriveParams = DriveParams(stiffness=300.0, damping=6.0, max_force=120.0, velocity_limit=15.0)

    @property
    def default_joint_angles(self) -> dict[str, float]:
        k = self.default_knee
        leg = {"hip_roll": 0.0, "hip_yaw": 0.0, "hip_pitch": -k / 2, "knee": k, "ankle": -k / 2}
        return {f"{side}_{joint}": angle for side in SIDES for joint, angle in leg.items()}

    @property
    def action_joints(self) -> tuple[str, ...]:
        return tuple(self.default_joint_angles)

    @property
    def leg_length(self) -> float:
        return self.thigh_length + self.shank_length + self.ankle_height

    @property
    def total_mass(self) -> float:
        legs = 2 * self.hip_link_mass + self.thigh_mass + self.shank_mass + self.foot_mass
        return self.base_mass + 2 * legs

    @property
    def standing_base_height(self) -> float:
        k = self.default_knee
        legs = (self.thigh_length + self.shank_length) * math.cos(k / 2)
        return self.hip_offset[1] + legs + self.ankle_height


RobotParams = WheeledBipedParams | BipedParams


def _box_inertia(mass: float, size: tuple[float, float, float]) -> tuple[float, float, float]:
    x, y, z = size
    return (mass * (y * y + z * z) / 12, mass * (x * x + z * z) / 12, mass * (x * x + y * y) / 12)


def _rod_inertia(mass: float, radius: float, length: float) -> tuple[float, float, float]:
    """Solid cylinder along Z (used for capsule links)."""
    lateral = mass * (3 * radius * radius + length * length) / 12
    return (lateral, lateral, mass * radius * radius / 2)


def _set_mass(prim: Usd.Prim, com: tuple[float, float, float], inertia: tuple[float, float, float]) -> None:
    api = UsdPhysics.MassAPI(prim)
    api.CreateCenterOfMassAttr(com)
    api.CreateDiagonalInertiaAttr(inertia)


def _joint(stage, root, name, body0, body1, axis, anchor0, anchor1, limits, drive: DriveParams, angle):
    return ub.add_revolute_joint(
        stage,
        f"{root}/joints/{name}",
        f"{root}/{body0}",
        f"{root}/{body1}",
        axis,
        anchor0,
        anchor1,
        limits_rad=limits,
        stiffness=drive.stiffness,
        damping=drive.damping,
        max_force=drive.max_force,
        velocity_limit=drive.velocity_limit,
        armature=drive.armature,
        initial_angle=angle,
    )


def _begin_robot(params: RobotParams, kind: str, doc: str, path: str | None) -> tuple[Usd.Stage, str]:
    stage, root_prim = ub.new_stage(path, params.name, kind, doc)
    UsdPhysics.ArticulationRootAPI.Apply(root_prim)
    root_prim.CreateAttribute("newton:selfCollisionEnabled", Sdf.ValueTypeNames.Bool).Set(False)
    root_prim.SetCustomDataByKey(ub.STANDING_HEIGHT_KEY, round(params.standing_base_height, 6))
    stage.DefinePrim(f"/{params.name}/joints", "Scope")
    return stage, f"/{params.name}"


def author_wheeled_biped(p: WheeledBipedParams, path: str | None = None) -> Usd.Stage:
    """Authors the 8-DoF wheeled biped; returns the stage (saved when ``path`` is given)."""
    doc = f"newton-stairs wheeled biped, {p.total_mass:.2f} kg; authored by tools/author_robot.py"
    stage, root = _begin_robot(p, "wheeled_biped", doc, path)
    material = ub.add_material(stage, f"{root}/physics_material", p.friction, p.friction)
    hip_y, hip_drop = p.hip_offset
    base_z = hip_drop + p.thigh_length + p.shank_length + p.wheel_radius
    hip_z = base_z - hip_drop

    base = ub.add_rigid_body(stage, f"{root}/base", (0.0, 0.0, base_z), p.base_mass)
    _set_mass(base, (p.base_com_x, 0.0, 0.0), _box_inertia(p.base_mass, p.base_size))
    ub.add_box_collider(stage, f"{root}/base/collision", p.base_size, material=material)
    poses = p.default_joint_angles
    leg = p.leg_drive
    for side, sign in zip(SIDES, (1.0, -1.0), strict=True):
        y = sign * hip_y
        hip = ub.add_rigid_body(stage, f"{root}/{side}_hip_link", (0.0, y, hip_z), p.hip_mass)
        _set_mass(hip, (0.0, 0.0, 0.0), _box_inertia(p.hip_mass, (0.06, 0.06, 0.06)))
        thigh = ub.add_rigid_body(stage, f"{root}/{side}_thigh_link", (0.0, y, hip_z), p.thigh_mass)
        _set_mass(thigh, (0.0, 0.0, -p.thigh_length / 2), _rod_inertia(p.thigh_mass, p.link_radius, p.thigh_length))
        ub.add_capsule_collider(
            stage,
            f"{root}/{side}_thigh_link/collision",
            p.link_radius,
            p.thigh_length,
            (0, 0, -p.thigh_length / 2),
        )
        knee_z = hip_z - p.thigh_length
        shank = ub.add_rigid_body(stage, f"{root}/{side}_shank_link", (0.0, y, knee_z), p.shank_mass)
        _set_mass(shank, (0.0, 0.0, -p.shank_length / 2), _rod_inertia(p.shank_mass, p.link_radius, p.shank_length))
        ub.add_capsule_collider(
            stage,
            f"{root}/{side}_shank_link/collision",
            p.link_radius,
            p.shank_length,
            (0, 0, -p.shank_length / 2),
        )
        wheel_y = y + sign * p.wheel_lateral_offset
        wheel = ub.add_rigid_body(stage, f"{root}/{side}_wheel_link", (0.0, wheel_y, p.wheel_radius), p.wheel_mass)
        r, w = p.wheel_radius, p.wheel_width
        axial = p.wheel_mass * r * r / 2
        radial = p.wheel_mass * (3 * r * r + w * w) / 12
        _set_mass(wheel, (0.0, 0.0, 0.0), (radial, axial, radial))
        ub.add_cylinder_collider(stage, f"{root}/{side}_wheel_link/collision", r, w, "Y", material=material)

        _joint(
            stage,
            root,
            f"{side}_hip_roll",
            "base",
            f"{side}_hip_link",
            "X",
            (0, y, -hip_drop),
            (0, 0, 0),
            p.hip_roll_limits,
            leg,
            poses[f"{side}_hip_roll"],
        )
        _joint(
            stage,
            root,
            f"{side}_hip_pitch",
            f"{side}_hip_link",
            f"{side}_thigh_link",
            "Y",
            (0, 0, 0),
            (0, 0, 0),
            p.hip_pitch_limits,
            leg,
            poses[f"{side}_hip_pitch"],
        )
        _joint(
            stage,
            root,
            f"{side}_knee",
            f"{side}_thigh_link",
            f"{side}_shank_link",
            "Y",
            (0, 0, -p.thigh_length),
            (0, 0, 0),
            p.knee_limits,
            leg,
            poses[f"{side}_knee"],
        )
    # Wheels last: action order is legs first (contact-guided seed: the BC loss covers dims 0:6).
    for side, sign in zip(SIDES, (1.0, -1.0), strict=True):
        _joint(
            stage,
            root,
            f"{side}_wheel",
            f"{side}_shank_link",
            f"{side}_wheel_link",
            "Y",
            (0, sign * p.wheel_lateral_offset, -p.shank_length),
            (0, 0, 0),
            None,
            p.wheel_drive,
            0.0,
        )
    return stage


def author_biped(p: BipedParams, path: str | None = None) -> Usd.Stage:
    """Authors the 10-DoF legged biped; returns the stage (saved when ``path`` is given)."""
    doc = f"newton-stairs biped, {p.total_mass:.2f} kg, leg {p.leg_length:.2f} m; authored by tools/author_robot.py"
    stage, root = _begin_robot(p, "biped", doc, path)
    material = ub.add_material(stage, f"{root}/physics_material", p.friction, p.friction)
    hip_y, hip_drop = p.hip_offset
    base_z = hip_drop + p.thigh_length + p.shank_length + p.ankle_height
    hip_z = base_z - hip_drop
    knee_z = hip_z - p.thigh_length
    ankle_z = knee_z - p.shank_length

    base = ub.add_rigid_body(stage, f"{root}/base", (0.0, 0.0, base_z), p.base_mass)
    _set_mass(base, (0.0, 0.0, 0.0), _box_inertia(p.base_mass, p.base_size))
    ub.add_box_collider(stage, f"{root}/base/collision", p.base_size, material=material)
    poses = p.default_joint_angles
    small = (0.05, 0.05, 0.05)
    for side, sign in zip(SIDES, (1.0, -1.0), strict=True):
        y = sign * hip_y
        for link in ("hip_roll_link", "hip_yaw_link"):
            body = ub.add_rigid_body(stage, f"{root}/{side}_{link}", (0.0, y, hip_z), p.hip_link_mass)
            _set_mass(body, (0.0, 0.0, 0.0), _box_inertia(p.hip_link_mass, small))
        thigh = ub.add_rigid_body(stage, f"{root}/{side}_thigh_link", (0.0, y, hip_z), p.thigh_mass)
        _set_mass(thigh, (0.0, 0.0, -p.thigh_length / 2), _rod_inertia(p.thigh_mass, p.link_radius, p.thigh_length))
        ub.add_capsule_collider(
            stage,
            f"{root}/{side}_thigh_link/collision",
            p.link_radius,
            p.thigh_length,
            (0, 0, -p.thigh_length / 2),
        )
        shank = ub.add_rigid_body(stage, f"{root}/{side}_shank_link", (0.0, y, knee_z), p.shank_mass)
        _set_mass(shank, (0.0, 0.0, -p.shank_length / 2), _rod_inertia(p.shank_mass, p.link_radius, p.shank_length))
        ub.add_capsule_collider(
            stage,
            f"{root}/{side}_shank_link/collision",
            p.link_radius,
            p.shank_length,
            (0, 0, -p.shank_length / 2),
        )
        foot = ub.add_rigid_body(stage, f"{root}/{side}_foot_link", (0.0, y, ankle_z), p.foot_mass)
        foot_center = (p.foot_forward_offset, 0.0, -(p.ankle_height - p.foot_size[2] / 2))
        _set_mass(foot, foot_center, _box_inertia(p.foot_mass, p.foot_size))
        ub.add_box_collider(stage, f"{root}/{side}_foot_link/collision", p.foot_size, foot_center, material)

        chain = [
            ("hip_roll", "base", "hip_roll_link", "X", (0, y, -hip_drop), p.hip_roll_limits, p.hip_drive),
            ("hip_yaw", "hip_roll_link", "hip_yaw_link", "Z", (0, 0, 0), p.hip_yaw_limits, p.hip_drive),
            ("hip_pitch", "hip_yaw_link", "thigh_link", "Y", (0, 0, 0), p.hip_pitch_limits, p.hip_drive),
            ("knee", "thigh_link", "shank_link", "Y", (0, 0, -p.thigh_length), p.knee_limits, p.knee_drive),
            ("ankle", "shank_link", "foot_link", "Y", (0, 0, -p.shank_length), p.ankle_limits, p.ankle_drive),
        ]
        for joint, parent, child, axis, anchor, limits, drive in chain:
            parent_path = parent if parent == "base" else f"{side}_{parent}"
            _joint(
                stage,
                root,
                f"{side}_{joint}",
                parent_path,
                f"{side}_{child}",
                axis,
                anchor,
                (0, 0, 0),
                limits,
                drive,
                poses[f"{side}_{joint}"],
            )
    return stage


def author_robot(params: RobotParams, path: str | Path | None = None) -> Usd.Stage:
    """Authors either robot and, with ``path``, writes it (parent folders created)."""
    if path is not None:
        Path(path).parent.mkdir(parents=True, exist_ok=True)
        if Path(path).exists():
            Path(path).unlink()
        path = str(path)
    if isinstance(params, WheeledBipedParams):
        stage = author_wheeled_biped(params, path)
    else:
        stage = author_biped(params, path)
    if path is not None:
        stage.GetRootLayer().Save()
    return stage


ROBOT_PRESETS: dict[str, RobotParams] = {
    "wheeled_biped/wheeled_biped.usda": WheeledBipedParams(),
    "biped/biped.usda": BipedParams(),
}
"""The committed robot files under usd_assets/ (path relative to it) and the parameters they come from."""

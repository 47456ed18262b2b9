"""Small helpers that author UsdPhysics prims the way Newton 1.8's importer reads them.

Units follow NEWTON_NOTES.md: metres, kilograms, seconds, Z up; revolute limits in degrees; angular
drive gains per degree (``stiffness_usd = kp_SI * pi / 180``), so an SI gain survives Newton's
x 180/pi conversion on import.
"""

from __future__ import annotations

import math

from pxr import Gf, Sdf, Usd, UsdGeom, UsdPhysics, UsdShade

ROBOT_KIND_KEY = "newton_stairs:kind"
"""customData key on the default prim naming what the file holds ("wheeled_biped", "biped", "stairs")."""
STANDING_HEIGHT_KEY = "newton_stairs:standing_base_height"
"""customData key on a robot's default prim: base height over flat ground in the default pose [m]."""


def new_stage(path: str | None, default_prim: str, kind: str, doc: str) -> tuple[Usd.Stage, Usd.Prim]:
    """Creates a stage in SI units, Z up, with an Xform default prim tagged with ``kind``."""
    stage = Usd.Stage.CreateInMemory() if path is None else Usd.Stage.CreateNew(path)
    UsdGeom.SetStageUpAxis(stage, UsdGeom.Tokens.z)
    UsdGeom.SetStageMetersPerUnit(stage, 1.0)
    UsdPhysics.SetStageKilogramsPerUnit(stage, 1.0)
    root = UsdGeom.Xform.Define(stage, f"/{default_prim}").GetPrim()
    stage.SetDefaultPrim(root)
    root.SetCustomDataByKey(ROBOT_KIND_KEY, kind)
    stage.GetRootLayer().documentation = doc
    return stage, root


def add_material(stage: Usd.Stage, path: str, static_friction: float, dynamic_friction: float, restitution=0.0):
    """A physics material (UsdShade.Material + UsdPhysics.MaterialAPI); Newton reads friction from it."""
    material = UsdShade.Material.Define(stage, path)
    api = UsdPhysics.MaterialAPI.Apply(material.GetPrim())
    api.CreateStaticFrictionAttr(static_friction)
    api.CreateDynamicFrictionAttr(dynamic_friction)
    api.CreateRestitutionAttr(restitution)
    return material


def bind_physics_material(prim: Usd.Prim, material: UsdShade.Material) -> None:
    UsdShade.MaterialBindingAPI.Apply(prim).Bind(material, UsdShade.Tokens.weakerThanDescendants, "physics")


def add_rigid_body(stage: Usd.Stage, path: str, position: tuple[float, float, float], mass: float) -> Usd.Prim:
    """An Xform with RigidBodyAPI + MassAPI at ``position`` (world frame, identity rotation)."""
    xform = UsdGeom.Xform.Define(stage, path)
    xform.AddTranslateOp().Set(Gf.Vec3d(*position))
    prim = xform.GetPrim()
    UsdPhysics.RigidBodyAPI.Apply(prim)
    UsdPhysics.MassAPI.Apply(prim).CreateMassAttr(mass)
    return prim


def add_box_collider(
    stage: Usd.Stage,
    path: str,
    size: tuple[float, float, float],
    center: tuple[float, float, float] = (0.0, 0.0, 0.0),
    material: UsdShade.Material | None = None,
) -> Usd.Prim:
    """A unit Cube scaled to ``size`` (full extents [m]); Newton imports it as a box of half-extents size/2."""
    cube = UsdGeom.Cube.Define(stage, path)
    cube.CreateSizeAttr(1.0)
    cube.AddTranslateOp().Set(Gf.Vec3d(*center))
    cube.AddScaleOp().Set(Gf.Vec3f(*size))
    cube.CreateExtentAttr([(-0.5, -0.5, -0.5), (0.5, 0.5, 0.5)])
    prim = cube.GetPrim()
    UsdPhysics.CollisionAPI.Apply(prim)
    if material is not None:
        bind_physics_material(prim, material)
    return prim


def add_capsule_collider(
    stage: Usd.Stage, path: str, radius: float, height: float, center: tuple[float, float, float]
) -> Usd.Prim:
    """A Z-axis capsule; ``height`` is the length of the cylindrical part [m]."""
    capsule = UsdGeom.Capsule.Define(stage, path)
    capsule.CreateRadiusAttr(radius)
    capsule.CreateHeightAttr(height)
    capsule.CreateAxisAttr(UsdGeom.Tokens.z)
    capsule.AddTranslateOp().Set(Gf.Vec3d(*center))
    half = height / 2 + radius
    capsule.CreateExtentAttr([(-radius, -radius, -half), (radius, radius, half)])
    UsdPhysics.CollisionAPI.Apply(capsule.GetPrim())
    return capsule.GetPrim()


def add_cylinder_collider(
    stage: Usd.Stage,
    path: str,
    radius: float,
    height: float,
    axis: str,
    material: UsdShade.Material | None = None,
) -> Usd.Prim:
    """A cylinder along ``axis`` ("X", "Y" or "Z") centred on its parent body [m]."""
    cylinder = UsdGeom.Cylinder.Define(stage, path)
    cylinder.CreateRadiusAttr(radius)
    cylinder.CreateHeightAttr(height)
    cylinder.CreateAxisAttr(axis)
    extent = [radius, radius, radius]
    extent["XYZ".index(axis)] = height / 2
    cylinder.CreateExtentAttr([tuple(-e for e in extent), tuple(extent)])
    prim = cylinder.GetPrim()
    UsdPhysics.CollisionAPI.Apply(prim)
    if material is not None:
        bind_physics_material(prim, material)
    return prim


def add_revolute_joint(
    stage: Usd.Stage,
    path: str,
    body0: str,
    body1: str,
    axis: str,
    anchor_in_body0: tuple[float, float, float],
    anchor_in_body1: tuple[float, float, float],
    *,
    limits_rad: tuple[float, float] | None,
    stiffness: float,
    damping: float,
    max_force: float,
    velocity_limit: float,
    armature: float,
    initial_angle: float = 0.0,
) -> Usd.Prim:
    """A revolute joint with an angular drive, SI gains converted to USD's per-degree convention.

    stiffness [N m/rad] > 0 gives a position drive; stiffness 0 with damping [N m s/rad] > 0 gives a
    velocity drive (Newton infers ``JointTargetMode`` from the gains). ``velocity_limit`` [rad/s] and
    ``armature`` [kg m^2] are Newton schema attributes. ``initial_angle`` [rad] is authored as the joint
    state (degrees) for viewers and resolvers that read it.
    """
    joint = UsdPhysics.RevoluteJoint.Define(stage, path)
    joint.CreateBody0Rel().SetTargets([Sdf.Path(body0)])
    joint.CreateBody1Rel().SetTargets([Sdf.Path(body1)])
    joint.CreateAxisAttr(axis)
    joint.CreateLocalPos0Attr(Gf.Vec3f(*anchor_in_body0))
    joint.CreateLocalPos1Attr(Gf.Vec3f(*anchor_in_body1))
    joint.CreateLocalRot0Attr(Gf.Quatf(1.0))
    joint.CreateLocalRot1Attr(Gf.Quatf(1.0))
    if limits_rad is not None:
        joint.CreateLowerLimitAttr(math.degrees(limits_rad[0]))
        joint.CreateUpperLimitAttr(math.degrees(limits_rad[1]))
    prim = joint.GetPrim()
    drive = UsdPhysics.DriveAPI.Apply(prim, "angular")
    drive.CreateTypeAttr("force")
    drive.CreateStiffnessAttr(stiffness * math.pi / 180.0)
    drive.CreateDampingAttr(damping * math.pi / 180.0)
    drive.CreateMaxForceAttr(max_force)
    drive.CreateTargetPositionAttr(math.degrees(initial_angle))
    drive.CreateTargetVelocityAttr(0.0)
    # Newton reads an angular velocity limit in deg/s (measured: 20 authored -> 0.349 rad/s).
    prim.CreateAttribute("newton:velocityLimit", Sdf.ValueTypeNames.Float).Set(math.degrees(velocity_limit))
    prim.CreateAttribute("newton:armature", Sdf.ValueTypeNames.Float).Set(armature)
    prim.CreateAttribute("state:angular:physics:position", Sdf.ValueTypeNames.Float).Set(math.degrees(initial_angle))
    return prim

"""USD -> Newton: validation of robot and stairs files, and loading a robot into a ModelBuilder.

The checker reports every problem of a file at once (``newton-stairs assets check``); the loader refuses
a file with problems, loads it with Newton's importer (UsdPhysics parsing is Newton's job, not ours) and
then verifies what Newton made of it: actuated DoF count and order, drive modes.

Newton and Warp are imported lazily so ``import newton_stairs`` stays cheap.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

from pxr import Sdf, Usd, UsdGeom, UsdPhysics

from newton_stairs.authoring.robots import BipedParams, WheeledBipedParams
from newton_stairs.authoring.usd_build import ROBOT_KIND_KEY, STANDING_HEIGHT_KEY

KINDS = ("wheeled_biped", "biped", "stairs")

EXPECTED_ACTION_JOINTS: dict[str, tuple[str, ...]] = {
    "wheeled_biped": WheeledBipedParams().action_joints,
    "biped": BipedParams().action_joints,
}
"""Joint prim names a robot of each kind must have, in action order (== Newton's BFS DoF order)."""

WHEEL_JOINTS = ("left_wheel", "right_wheel")
"""Velocity-driven joints of the wheeled biped; every other actuated joint is position-driven."""


class AssetError(ValueError):
    """A USD file that cannot be used; ``problems`` lists every problem found."""

    def __init__(self, path: str, problems: list[str]):
        self.path = path
        self.problems = list(problems)
        lines = "\n".join(f"  - {p}" for p in self.problems)
        super().__init__(f"{path}: {len(self.problems)} problem(s):\n{lines}")


@dataclass
class AssetReport:
    """Outcome of checking one file: its kind, every problem, and a one-line summary when clean."""

    path: str
    kind: str | None
    problems: list[str] = field(default_factory=list)
    summary: str = ""

    @property
    def ok(self) -> bool:
        return not self.problems


def _stage_kind(stage: Usd.Stage) -> str | None:
    prim = stage.GetDefaultPrim()
    if not prim:
        return None
    kind = prim.GetCustomDataByKey(ROBOT_KIND_KEY)
    return str(kind) if kind is not None else None


def _standing_height(stage: Usd.Stage) -> float | None:
    prim = stage.GetDefaultPrim()
    value = prim.GetCustomDataByKey(STANDING_HEIGHT_KEY) if prim else None
    return float(value) if isinstance(value, int | float) else None


def _check_units(stage: Usd.Stage, problems: list[str]) -> None:
    mpu = UsdGeom.GetStageMetersPerUnit(stage)
    if not math.isclose(mpu, 1.0):
        problems.append(f"metersPerUnit is {mpu}, expected 1 (lengths in metres)")
    kpu = UsdPhysics.GetStageKilogramsPerUnit(stage)
    if not math.isclose(kpu, 1.0):
        problems.append(f"kilogramsPerUnit is {kpu}, expected 1 (masses in kg)")
    up = UsdGeom.GetStageUpAxis(stage)
    if up != UsdGeom.Tokens.z:
        problems.append(f"upAxis is {up}, expected Z")


def _check_composition(stage: Usd.Stage, problems: list[str]) -> None:
    for error in stage.GetCompositionErrors():
        problems.append(f"dangling reference: {str(error).strip()}")


def _rel_targets_exist(stage: Usd.Stage, prim: Usd.Prim, rel_name: str, problems: list[str]) -> Sdf.Path | None:
    targets = prim.GetRelationship(rel_name).GetTargets()
    if not targets:
        return None
    target = targets[0]
    if not stage.GetPrimAtPath(target):
        problems.append(f"dangling reference: joint {prim.GetPath()} {rel_name} -> {target} (no such prim)")
    return target


def _check_bodies(stage: Usd.Stage, problems: list[str]) -> list[Usd.Prim]:
    bodies = [p for p in stage.Traverse() if p.HasAPI(UsdPhysics.RigidBodyAPI)]
    for body in bodies:
        if not body.HasAPI(UsdPhysics.MassAPI):
            problems.append(f"body {body.GetPath()} has no MassAPI (Newton would guess its mass from density)")
            continue
        mass = UsdPhysics.MassAPI(body).GetMassAttr().Get()
        if mass is None:
            problems.append(f"body {body.GetPath()} has MassAPI but no mass authored")
        elif not math.isfinite(mass) or mass <= 0:
            problems.append(f"body {body.GetPath()} has mass {mass}, expected a finite mass > 0 kg")
    return bodies


def _check_joint(stage: Usd.Stage, joint: Usd.Prim, problems: list[str]) -> None:
    path = joint.GetPath()
    for rel in ("physics:body0", "physics:body1"):
        _rel_targets_exist(stage, joint, rel, problems)
    if joint.IsA(UsdPhysics.RevoluteJoint):
        drive_name, unit = "angular", "deg"
        revolute = UsdPhysics.RevoluteJoint(joint)
        lower, upper = revolute.GetLowerLimitAttr().Get(), revolute.GetUpperLimitAttr().Get()
        if lower is not None and upper is not None and math.isfinite(lower) and math.isfinite(upper):
            if lower >= upper:
                problems.append(f"joint {path} has lower limit {lower} >= upper limit {upper} {unit}")
            elif upper - lower < 1.0:
                problems.append(
                    f"joint {path} limits span {upper - lower:.3g} deg; revolute limits are in degrees "
                    "(radians authored as degrees?)"
                )
    elif joint.IsA(UsdPhysics.PrismaticJoint):
        drive_name = "linear"
    else:
        return
    if not joint.HasAPI(UsdPhysics.DriveAPI, drive_name):
        problems.append(f"joint {path} has no {drive_name} DriveAPI: Newton leaves it unactuated")
        return
    drive = UsdPhysics.DriveAPI(joint, drive_name)
    stiffness = drive.GetStiffnessAttr().Get() or 0.0
    damping = drive.GetDampingAttr().Get() or 0.0
    if not (math.isfinite(stiffness) and math.isfinite(damping)):
        problems.append(f"joint {path} has non-finite drive gains (stiffness {stiffness}, damping {damping})")
    elif stiffness == 0.0 and damping == 0.0:
        problems.append(
            f"joint {path} has zero drive gains (stiffness 0, damping 0): Newton silently leaves it unactuated"
        )
    elif stiffness < 0.0 or damping < 0.0:
        problems.append(f"joint {path} has negative drive gains (stiffness {stiffness}, damping {damping})")


def check_stage(stage: Usd.Stage, path: str, kind: str | None = None) -> AssetReport:
    """Checks an opened stage; ``kind`` overrides the kind authored in the default prim's customData."""
    report = AssetReport(path=path, kind=kind or _stage_kind(stage))
    problems = report.problems
    _check_composition(stage, problems)
    _check_units(stage, problems)
    if report.kind not in KINDS:
        problems.append(
            f"unknown asset kind {report.kind!r} (customData {ROBOT_KIND_KEY} on the default prim); "
            f"pass --kind one of {', '.join(KINDS)}"
        )
        return report
    bodies = _check_bodies(stage, problems)
    if report.kind == "stairs":
        if bodies:
            problems.append(
                f"stairs must be static colliders, found rigid bodies: {[str(b.GetPath()) for b in bodies]}"
            )
        colliders = [p for p in stage.Traverse() if p.HasAPI(UsdPhysics.CollisionAPI)]
        if not colliders:
            problems.append("stairs have no collision shapes (UsdPhysics.CollisionAPI)")
        report.summary = f"stairs: {len(colliders)} static colliders"
        return report

    height = _standing_height(stage)
    if height is None or not math.isfinite(height) or height <= 0:
        problems.append(
            f"default prim has no valid customData {STANDING_HEIGHT_KEY} (got {height}); the env spawns the "
            "robot at this base height [m]"
        )
    roots = [p for p in stage.Traverse() if p.HasAPI(UsdPhysics.ArticulationRootAPI)]
    if not roots:
        problems.append("missing articulation root: no prim has UsdPhysics.ArticulationRootAPI")
    joints = [p for p in stage.Traverse() if p.IsA(UsdPhysics.Joint)]
    for joint in joints:
        _check_joint(stage, joint, problems)
    names = [j.GetName() for j in joints]
    missing = [n for n in EXPECTED_ACTION_JOINTS[report.kind] if n not in names]
    if missing:
        problems.append(f"expected joints missing: {', '.join(missing)} (joints present: {', '.join(names) or 'none'})")
    return report


def check_file(path: str | Path, kind: str | None = None, load_with_newton: bool = True) -> AssetReport:
    """Checks a USD file; when the static checks pass and it is a robot, also loads it with Newton."""
    path = str(path)
    if not Path(path).is_file():
        return AssetReport(path=path, kind=kind, problems=[f"no such file: {path}"])
    try:
        stage = Usd.Stage.Open(path)
    except Exception as exc:  # pxr raises Tf.ErrorException with the parser's message
        return AssetReport(path=path, kind=kind, problems=[f"cannot open USD: {str(exc).strip().splitlines()[-1]}"])
    report = check_stage(stage, path, kind)
    if report.ok and report.kind != "stairs" and load_with_newton:
        try:
            info = load_robot_stage(stage, report.kind, path)
        except AssetError as exc:
            report.problems.extend(exc.problems)
        else:
            report.summary = (
                f"{report.kind}: {info.body_count} bodies, {info.joint_count} joints, "
                f"{len(info.action_joints)} actuated DoF ({', '.join(info.action_joints)}), "
                f"{info.total_mass:.2f} kg"
            )
    return report


@dataclass(frozen=True)
class RobotInfo:
    """What the loader found in one robot, in Newton's per-world layout."""

    kind: str
    action_joints: tuple[str, ...]
    """Actuated joints in action order."""
    dof_joints: tuple[str, ...]
    """Actuated joints in Newton's (depth-first) DoF order: a world's joint_qd[6 + k] is dof_joints[k]."""
    action_to_dof: tuple[int, ...]
    """Action i drives actuated DoF ``action_to_dof[i]`` (joint_q index coord_offset + that, joint_qd index
    dof_offset + that)."""
    default_joint_pos: tuple[float, ...]
    """Default (authored initial) angle of each action joint [rad], in action order."""
    velocity_driven: tuple[bool, ...]
    """Per action joint: True for a velocity drive (wheels), False for a position drive."""
    body_count: int
    joint_count: int
    coord_offset: int
    """Index of the first actuated joint coordinate in a world's joint_q (7 after a free joint, 0 if fixed)."""
    dof_offset: int
    """Index of the first actuated DoF in a world's joint_qd (6 after a free joint, 0 if fixed)."""
    total_mass: float
    standing_base_height: float
    """Base height over flat ground in the default pose [m], authored in the file's customData."""
    body_labels: tuple[str, ...]
    shape_labels: tuple[str, ...]


def load_robot_stage(stage: Usd.Stage, kind: str, path: str, builder=None, floating: bool = True) -> RobotInfo:
    """Loads a checked robot stage into ``builder`` (a fresh ModelBuilder when None) and verifies it.

    ``floating=False`` welds the base to the world (a fixed joint instead of the free joint), for tests.
    """
    import newton
    from newton.usd import SchemaResolverNewton, SchemaResolverPhysx

    own = builder is None
    if own:
        builder = newton.ModelBuilder()
    body0, joint0, dof0, coord0 = (
        builder.body_count,
        builder.joint_count,
        builder.joint_dof_count,
        builder.joint_coord_count,
    )
    builder.add_usd(
        stage,
        floating=floating,
        joint_ordering="dfs",  # SolverMuJoCo assumes depth-first joints with bodies in the same order
        enable_self_collisions=False,
        # The PhysX resolver reads the authored initial joint angles (state:angular:physics:position),
        # which Newton's default resolver ignores (NEWTON_NOTES.md).
        schema_resolvers=[SchemaResolverNewton(), SchemaResolverPhysx()],
    )
    problems: list[str] = []
    base_coords, base_dofs = (7, 6) if floating else (0, 0)
    # One world's actuated joints after the base joint, each a single DoF, in Newton's order.
    dof_joints = [label.rsplit("/", 1)[-1] for label in builder.joint_label[joint0 + 1 :]]
    n_dof = builder.joint_dof_count - dof0 - base_dofs
    if n_dof != len(dof_joints):
        problems.append(f"{n_dof} DoF in {len(dof_joints)} joints after the base joint: expected 1-DoF joints only")
    expected = EXPECTED_ACTION_JOINTS[kind]
    if sorted(dof_joints) != sorted(expected):
        problems.append(f"actuated joints are {', '.join(dof_joints)}; expected exactly {', '.join(expected)}")
    modes = builder.joint_target_mode[dof0 + base_dofs :]
    for name, mode in zip(dof_joints, modes, strict=False):
        want = newton.JointTargetMode.VELOCITY if name in WHEEL_JOINTS else newton.JointTargetMode.POSITION
        if int(mode) != int(want):
            problems.append(
                f"joint {name} imported with drive mode {newton.JointTargetMode(int(mode)).name}, expected {want.name}"
            )
    if problems:
        raise AssetError(path, problems)
    action_to_dof = tuple(dof_joints.index(name) for name in expected)
    default_q = builder.joint_q[coord0 + base_coords :]
    modes = [int(modes[i]) for i in action_to_dof]
    return RobotInfo(
        kind=kind,
        action_joints=expected,
        dof_joints=tuple(dof_joints),
        action_to_dof=action_to_dof,
        default_joint_pos=tuple(float(default_q[i]) for i in action_to_dof),
        velocity_driven=tuple(m == int(newton.JointTargetMode.VELOCITY) for m in modes),
        body_count=builder.body_count - body0,
        joint_count=builder.joint_count - joint0,
        coord_offset=base_coords,
        dof_offset=base_dofs,
        total_mass=float(sum(builder.body_mass[body0:])),
        standing_base_height=_standing_height(stage),
        body_labels=tuple(builder.body_label[body0:]),
        shape_labels=tuple(builder.shape_label),
    )


def load_robot(builder, path: str | Path, kind: str | None = None, floating: bool = True) -> RobotInfo:
    """Checks a robot file (raising :class:`AssetError` with every problem) and loads it into ``builder``."""
    path = str(path)
    report = check_file(path, kind, load_with_newton=False)
    if report.ok and report.kind == "stairs":
        report.problems.append("expected a robot, got a stairs file")
    if not report.ok:
        raise AssetError(path, report.problems)
    return load_robot_stage(Usd.Stage.Open(path), report.kind, path, builder, floating)

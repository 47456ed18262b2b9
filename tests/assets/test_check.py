"""The asset checker: clean files pass, and each kind of malformed stage names its problem."""

import math

import pytest
from pxr import Sdf, UsdGeom, UsdPhysics

from newton_stairs.assets import AssetError, check_file, check_stage, load_robot
from newton_stairs.authoring.robots import BipedParams, WheeledBipedParams, author_robot
from newton_stairs.authoring.stairs import StairsParams, author_stairs
from newton_stairs.config import USD_ASSETS


@pytest.mark.parametrize(
    "rel, kind, dof",
    [("wheeled_biped/wheeled_biped.usda", "wheeled_biped", 8), ("biped/biped.usda", "biped", 10)],
)
def test_committed_robots_pass_and_load_with_expected_dofs(rel, kind, dof):
    report = check_file(USD_ASSETS / rel)
    assert report.ok, report.problems
    assert report.kind == kind
    assert f"{dof} actuated DoF" in report.summary


def test_committed_stairs_pass():
    files = sorted((USD_ASSETS / "stairs").glob("*.usda"))
    assert files
    for path in files:
        report = check_file(path)
        assert report.ok, (path, report.problems)
        assert report.kind == "stairs"


def test_wheeled_biped_action_order_legs_first_and_drive_modes():
    import newton

    info = load_robot(newton.ModelBuilder(), USD_ASSETS / "wheeled_biped/wheeled_biped.usda")
    assert info.action_joints == (
        "left_hip_roll", "left_hip_pitch", "left_knee",
        "right_hip_roll", "right_hip_pitch", "right_knee",
        "left_wheel", "right_wheel",
    )  # fmt: skip
    # Newton keeps depth-first order: each wheel right after its knee.
    assert info.dof_joints[3] == "left_wheel" and info.dof_joints[7] == "right_wheel"
    assert [info.dof_joints[i] for i in info.action_to_dof] == list(info.action_joints)
    assert info.velocity_driven == (False,) * 6 + (True, True)
    p = WheeledBipedParams()
    assert info.default_joint_pos == pytest.approx([p.default_joint_angles[n] for n in info.action_joints], abs=1e-6)
    assert 10.0 <= info.total_mass <= 20.0
    assert 0.4 <= info.standing_base_height <= 0.6


def test_biped_joint_order_and_leg_length():
    import newton

    info = load_robot(newton.ModelBuilder(), USD_ASSETS / "biped/biped.usda")
    per_leg = ("hip_roll", "hip_yaw", "hip_pitch", "knee", "ankle")
    assert info.action_joints == tuple(f"{s}_{j}" for s in ("left", "right") for j in per_leg)
    assert info.action_to_dof == tuple(range(10))
    assert not any(info.velocity_driven)
    assert BipedParams().leg_length == pytest.approx(0.98)
    assert sum("foot" in label for label in info.shape_labels) == 2


def _robot():
    return author_robot(WheeledBipedParams())


def _joint(stage, name):
    return stage.GetPrimAtPath(f"/wheeled_biped/joints/{name}")


def _break_meters(stage):
    UsdGeom.SetStageMetersPerUnit(stage, 0.01)


def _break_kilograms(stage):
    UsdPhysics.SetStageKilogramsPerUnit(stage, 0.001)


def _break_up_axis(stage):
    UsdGeom.SetStageUpAxis(stage, UsdGeom.Tokens.y)


def _break_root(stage):
    stage.GetPrimAtPath("/wheeled_biped").RemoveAPI(UsdPhysics.ArticulationRootAPI)


def _break_gains(stage):
    drive = UsdPhysics.DriveAPI(_joint(stage, "left_knee"), "angular")
    drive.GetStiffnessAttr().Set(0.0)
    drive.GetDampingAttr().Set(0.0)


def _break_drive(stage):
    _joint(stage, "right_knee").RemoveAPI(UsdPhysics.DriveAPI, "angular")


def _break_mass_zero(stage):
    UsdPhysics.MassAPI(stage.GetPrimAtPath("/wheeled_biped/left_thigh_link")).GetMassAttr().Set(0.0)


def _break_mass_nan(stage):
    UsdPhysics.MassAPI(stage.GetPrimAtPath("/wheeled_biped/base")).GetMassAttr().Set(math.nan)


def _break_reference(stage):
    stage.DefinePrim("/wheeled_biped/extra").GetReferences().AddReference("./missing_part.usda")


def _break_body_target(stage):
    _joint(stage, "left_wheel").GetRelationship("physics:body1").SetTargets([Sdf.Path("/wheeled_biped/no_such_body")])


def _break_joint_name(stage):
    stage.GetPrimAtPath("/wheeled_biped/joints").GetChildren()  # keep iteration order stable
    stage.RemovePrim("/wheeled_biped/joints/right_hip_roll")


def _break_limits_radians(stage):
    joint = UsdPhysics.RevoluteJoint(_joint(stage, "left_hip_pitch"))
    joint.GetLowerLimitAttr().Set(-0.3)
    joint.GetUpperLimitAttr().Set(0.3)


MALFORMED = {
    "metersPerUnit": (_break_meters, "metersPerUnit is 0.01"),
    "kilogramsPerUnit": (_break_kilograms, "kilogramsPerUnit is 0.001"),
    "upAxis": (_break_up_axis, "upAxis is Y"),
    "articulation root": (_break_root, "missing articulation root"),
    "zero gains": (_break_gains, "left_knee has zero drive gains"),
    "no drive": (_break_drive, "right_knee has no angular DriveAPI"),
    "zero mass": (_break_mass_zero, "left_thigh_link has mass 0.0"),
    "NaN mass": (_break_mass_nan, "base has mass nan"),
    "dangling reference": (_break_reference, "dangling reference: Could not open asset @missing_part.usda@"),
    "dangling body": (_break_body_target, "dangling reference: joint /wheeled_biped/joints/left_wheel physics:body1"),
    "missing joint": (_break_joint_name, "expected joints missing: right_hip_roll (joints present: left_hip_roll,"),
    "radian limits": (_break_limits_radians, "left_hip_pitch limits span 0.6 deg"),
}


@pytest.mark.parametrize("name", sorted(MALFORMED))
def test_each_malformed_stage_names_its_problem(name):
    breaker, expected = MALFORMED[name]
    stage = _robot()
    assert check_stage(stage, "<memory>").ok
    breaker(stage)
    report = check_stage(stage, "<memory>")
    assert len(report.problems) == 1, report.problems
    assert expected in report.problems[0], report.problems


def test_every_problem_is_listed_at_once():
    stage = _robot()
    for breaker, _ in MALFORMED.values():
        breaker(stage)
    report = check_stage(stage, "<memory>")
    text = "\n".join(report.problems)
    for name, (_, expected) in MALFORMED.items():
        if name == "upAxis":
            expected = "upAxis is Y"
        assert expected in text, (name, text)


def test_unknown_kind_asks_for_kind(tmp_path):
    stage = _robot()
    stage.GetDefaultPrim().ClearCustomDataByKey("newton_stairs:kind")
    report = check_stage(stage, "<memory>")
    assert "unknown asset kind None" in report.problems[0] and "--kind" in report.problems[0]
    assert check_stage(stage, "<memory>", kind="wheeled_biped").ok


def test_stairs_with_a_rigid_body_are_rejected():
    stage = author_stairs(StairsParams())
    UsdPhysics.RigidBodyAPI.Apply(stage.GetPrimAtPath("/Stairs/step_00"))
    UsdPhysics.MassAPI.Apply(stage.GetPrimAtPath("/Stairs/step_00")).CreateMassAttr(1.0)
    report = check_stage(stage, "<memory>")
    assert any("stairs must be static colliders" in p for p in report.problems)


def test_missing_file_and_unparsable_file(tmp_path):
    assert "no such file" in check_file(tmp_path / "nope.usda").problems[0]
    bad = tmp_path / "bad.usda"
    bad.write_text("#usda 1.0\ndef Xform (((\n")
    assert check_file(bad).problems[0].startswith("cannot open USD")


def test_load_robot_raises_with_all_problems(tmp_path):
    import newton

    stage = _robot()
    _break_gains(stage)
    _break_mass_zero(stage)
    path = tmp_path / "broken.usda"
    stage.Export(str(path))
    with pytest.raises(AssetError) as err:
        load_robot(newton.ModelBuilder(), path)
    assert len(err.value.problems) == 2
    assert str(path) in str(err.value)

"""Tests of robot files (zmpwalk.models.robot_file) and of the refusals of a
bad one while building (zmpwalk.models.humanoid, description, humanoid_feet):
each names the file, the field and the reason in one line."""

import re

import pytest
from pydrake.multibody.plant import MultibodyPlant
from renamed_robot import renamed_robot_yaml, renamed_urdf

from zmpwalk.models.humanoid import AddHumanoid
from zmpwalk.models.robot_file import (
    LEG_ROLES,
    RobotFileError,
    builtin_robots,
    load_robot_file,
)


def test_builtin_robots_load():
    """The built-in robot files are humanoid and jvrc1, and load with their
    leg joints named for every role."""
    assert set(builtin_robots()) == {"humanoid", "jvrc1"}
    for name in builtin_robots():
        robot = load_robot_file(name)
        assert robot.name == name
        for side in ("right", "left"):
            assert all(robot.leg(side).joint_names())
            assert len(robot.leg(side).joint_names()) == len(LEG_ROLES)


def _write(folder, yaml_text, urdf_text=None):
    (folder / "renamed.urdf").write_text(urdf_text or renamed_urdf())
    path = folder / "robot.yaml"
    path.write_text(yaml_text)
    return path


def _refusal(path):
    """The one-line message of building the robot file at ``path``."""
    with pytest.raises(RobotFileError) as info:
        AddHumanoid(MultibodyPlant(0.0), str(path), add_ground=False)
    message = str(info.value)
    assert "\n" not in message
    assert message.startswith(f"{path}: field '")
    return info.value


@pytest.mark.parametrize(
    "change, field, reason",
    [
        (("  knee: RKN", "  knee: R_KNEE_TYPO"), "right_leg.knee", "no joint named"),
        (
            ("  sole_frame: L_sole_site", "  sole_frame: L_sole"),
            "left_leg.sole_frame",
            "no frame named 'L_sole'",
        ),
        (("floating_base: waist", "floating_base: R_foot"), "floating_base", "hangs"),
        (("imu_frame: chest_imu", "imu_frame: imu"), "imu_frame", "no imu_frame"),
        (
            ("  file: renamed.urdf", "  file: missing.urdf"),
            "description.file",
            "no such",
        ),
        (
            ("ft_sensor_frame: R_ft", "ft_sensor_frame: L_ft"),
            "right_leg.ft_sensor_frame",
            "not on the sole frame's link",
        ),
    ],
)
def test_bad_names_are_refused(tmp_path, change, field, reason):
    """An unknown joint, sole frame or IMU frame, a floating base that is not
    the root, a missing description and an F/T frame on the other foot each
    give a RobotFileError naming the file, the field and the reason."""
    old, new = change
    text = renamed_robot_yaml()
    assert old in text
    error = _refusal(_write(tmp_path, text.replace(old, new, 1)))
    assert error.field == field
    assert reason in str(error)


def test_wrong_joint_type_is_refused(tmp_path):
    """A prismatic knee is refused: a leg joint must be revolute."""
    urdf = re.sub(r'(<joint name="RKN" type=")revolute', r"\1prismatic", renamed_urdf())
    error = _refusal(_write(tmp_path, renamed_robot_yaml(), urdf))
    assert error.field == "right_leg.knee"
    assert "is prismatic" in str(error)


@pytest.mark.parametrize(
    "broken, reason",
    [
        (lambda u: u.replace("</robot>", ""), "renamed.urdf"),  # not well-formed
        (
            lambda u: u.replace('<parent link="R_hip1"/>', '<parent link="nowhere"/>'),
            "nowhere",
        ),  # Drake refuses it
    ],
)
def test_description_that_does_not_parse_is_refused(tmp_path, broken, reason):
    """A description that is not well-formed XML, or that Drake's parser
    refuses (a joint's parent link missing), is refused on the field
    description.file with the reason."""
    error = _refusal(_write(tmp_path, renamed_robot_yaml(), broken(renamed_urdf())))
    assert error.field == "description.file"
    assert reason in str(error)


def test_bad_yaml_fields_are_refused(tmp_path):
    """Without the description: an unknown field, a missing leg joint, a
    sole that is not positive and an unknown holding mode are refused as
    the file is loaded."""
    text = renamed_robot_yaml()
    cases = [
        (text + "bogus: 1\n", "bogus"),
        (text.replace("  knee: RKN\n", ""), "right_leg.knee"),
        (text.replace("  width: 0.14", "  width: 0.0"), "feet.width"),
        (text + "other_joints: glued\n", "other_joints"),
    ]
    for yaml_text, field in cases:
        path = _write(tmp_path, yaml_text)
        with pytest.raises(RobotFileError) as info:
            load_robot_file(str(path))
        assert info.value.field == field
        assert str(info.value).startswith(f"{path}: field '{field}': ")


def test_unknown_robot_name():
    """A name that is neither a built-in robot nor a file is refused,
    listing the built-in robots."""
    with pytest.raises(RobotFileError, match="humanoid, jvrc1"):
        load_robot_file("hrp4")


@pytest.mark.parametrize(
    "line, field",
    [
        ("max_step_length: -0.3", "max_step_length"),
        ("max_step_length: .inf", "max_step_length"),
        ("min_step_time: 0.0", "min_step_time"),
        ("min_step_time: .nan", "min_step_time"),
        ("min_stance_width: -0.2", "min_stance_width"),
        ("min_stance_width: 0.1", "min_stance_width"),  # below the 0.14 m sole
    ],
)
def test_bad_step_limits_are_refused(tmp_path, line, field):
    """A step limit that is not positive and finite, or a min stance width
    narrower than the soles, is refused as the file is loaded, in one line
    naming the field."""
    path = _write(tmp_path, renamed_robot_yaml() + line + "\n")
    with pytest.raises(RobotFileError) as info:
        load_robot_file(str(path))
    assert info.value.field == field
    assert "\n" not in str(info.value)
    assert str(info.value).startswith(f"{path}: field '{field}': must ")


def test_step_limits_are_optional(tmp_path):
    """Robot files without the step limits (the built-in ones), or with them
    null, load with None (derived); given, they load as given."""
    text = renamed_robot_yaml()
    assert load_robot_file("jvrc1").max_step_length is None
    assert "max_step_length" not in text
    cases = {
        "": (None, None, None),
        "max_step_length: null\n": (None, None, None),
        "max_step_length: 0.35\nmin_step_time: 0.5\nmin_stance_width: 0.16\n": (
            0.35,
            0.5,
            0.16,
        ),
    }
    for extra, values in cases.items():
        robot = load_robot_file(str(_write(tmp_path, text + extra)))
        assert (robot.max_step_length, robot.min_step_time, robot.min_stance_width) == (
            values
        )

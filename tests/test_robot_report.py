"""Tests of the design report (zmpwalk.diagrams.jobs.robot_report) and of the
robot commands of the CLI: ``zmpwalk robots``, ``zmpwalk robot``, and a bad
robot file given to ``--robot``."""

import matplotlib.pyplot as plt
import pytest

from zmpwalk.diagrams.cli.main import main
from zmpwalk.diagrams.jobs.robot_report import robot_report
from zmpwalk.models.robot_figures import DeriveRobotFigures


def test_report_gives_the_derived_figures():
    """The report of JVRC-1 states its mass, CoM height, ZMP loop and joint
    map with the figures DeriveRobotFigures derives."""
    figures = DeriveRobotFigures("jvrc1")
    text = robot_report(figures, period=0.005)
    assert f"{figures.mass:.2f} kg" in text
    assert f"{figures.com_height:.4f} m" in text
    assert "ZMP loop poles" in text and "frequency ratio" in text
    assert "right hip_yaw     R_HIP_Y" in text
    assert "32 welded" in text


def test_robots_lists_the_built_in_robot_files(capsys):
    """zmpwalk robots lists humanoid, jvrc1 and planar10 and exits 0."""
    assert main(["robots"]) == 0
    out = capsys.readouterr().out
    for name in ("humanoid", "jvrc1", "planar10"):
        assert name in out


def test_robot_writes_report_and_picture(tmp_path, capsys):
    """zmpwalk robot humanoid prints the report and writes report.txt and
    robot.png into --out."""
    assert main(["robot", "humanoid", "--out", str(tmp_path / "r")]) == 0
    plt.close("all")
    assert "58.00 kg" in (tmp_path / "r" / "report.txt").read_text()
    assert (tmp_path / "r" / "robot.png").stat().st_size > 10_000
    assert "robot humanoid" in capsys.readouterr().out


@pytest.mark.parametrize("command", [["walk"], ["balance", "--excite", "ankle"]])
def test_bad_robot_file_exits_2_in_one_line(tmp_path, capsys, command):
    """A robot file with an unknown joint name, given to walk or balance,
    exits 2 before any simulation with one line on stderr naming the file,
    the field and the reason."""
    from zmpwalk.models.robot_file import builtin_robots

    # The built-in robot file with one joint misnamed.
    text = (
        builtin_robots()["humanoid"]
        .read_text()
        .replace("knee: right_knee", "knee: right_kne")
    )
    (tmp_path / "humanoid.urdf").write_text(
        (builtin_robots()["humanoid"].parent / "humanoid.urdf").read_text()
    )
    path = tmp_path / "bad.yaml"
    path.write_text(text)
    args = [*command, "--robot", str(path), "--out", str(tmp_path / "out")]
    if command[0] == "balance":
        args += ["--amplitude-deg", "5", "--frequency-hz", "0.1"]
    assert main(args) == 2
    err = capsys.readouterr().err.strip()
    assert "\n" not in err
    assert err == (
        f"error: {path}: field 'right_leg.knee': no joint named 'right_kne' "
        "in the description"
    )


def test_report_prints_the_capture_limits():
    """With the humanoid's CaptureLimits the report prints its step limits
    and one line starting ``capture limit`` per limit, each with the
    impulse CaptureLimits gives: standing forward 28.6 N s for a 0.1 s push
    (1.18 x 58 kg x 3.47 1/s x 0.12 m), backward, lateral, and 1, 2 and
    any number of steps forward and backward."""
    from zmpwalk.models.capture_limits import DeriveCaptureLimits

    figures = DeriveRobotFigures("humanoid")
    limits = DeriveCaptureLimits("humanoid", figures=figures)
    text = robot_report(figures, period=0.005, limits=limits)
    lines = [line for line in text.splitlines() if line.startswith("capture limit")]
    assert len(lines) == len(limits.limits) == 9
    assert lines[0].startswith("capture limit standing forward    28.6 N s (0.1 s")
    names = {0: "standing", 1: "1-step", 2: "2-step", float("inf"): "N-step"}
    for line, limit in zip(lines, limits.limits):
        assert line.startswith(f"capture limit {names[limit.steps]} {limit.direction}")
        assert f" {limit.impulse:.1f} N s (" in line
    for field, unit in (("max step length", "m"), ("min step time", "s")):
        assert f"  {field:<20} " in text and f"{unit} (derived: " in text
    assert "capture limit standing lateral    39.3 N s" in text
    assert robot_report(figures, period=0.005).count("capture limit") == 0


def test_robot_prints_the_capture_limits_of_jvrc1(tmp_path, capsys):
    """zmpwalk robot jvrc1 prints its own limits: its sole reaches 0.150 m
    ahead of the CoM and 0.075 m behind, so the backward standing limit is
    half the forward one."""
    assert main(["robot", "jvrc1", "--out", str(tmp_path / "r")]) == 0
    plt.close("all")
    out = capsys.readouterr().out
    forward, backward = (
        float(line.split()[4])
        for name in ("forward", "backward")
        for line in out.splitlines()
        if line.startswith(f"capture limit standing {name} ")
    )
    assert backward == pytest.approx(forward / 2, abs=0.1)
    assert "edge 0.150 m from it" in out and "edge 0.075 m from it" in out

"""Scenario files: what the robot is asked to do.

A scenario gives the footsteps, their timing and the walking model's
parameters; its YAML fields are those of ``Scenario``. This module loads it
with Drake's ``yaml_load_typed`` into dataclasses and refuses bad input with a
``ScenarioError`` whose one-line message names the file, the field and the
reason. The built-in scenarios are the files of ``scenarios/`` next to it.
"""

# No postponed annotations here: yaml_load_typed reads the field types.
import dataclasses
import math
from pathlib import Path

from pydrake.common.yaml import yaml_dump, yaml_load

from zmpwalk.models.contact import GRAVITY
from zmpwalk.systems.planning.footsteps import check_sides
from zmpwalk.yaml_file import YamlFileError, check_values, load_typed, read_text

SCENARIO_DIR = Path(__file__).resolve().parent / "scenarios"


class ScenarioError(YamlFileError):
    """A scenario that cannot be used; the message is one line for the user."""


@dataclasses.dataclass
class LpmConfig:
    """Shibuya's Linear Pendulum Mode for the double supports.

    Args:
        alpha: share of each stride covered in single support, 0 < alpha < 1
            (Shibuya eq. 13).
    """

    alpha: float = math.nan


@dataclasses.dataclass
class Scenario:
    """One walking task, as a scenario file gives it.

    Args:
        name: short identifier, used in folder names and plot titles.
        com_height: constant CoM height above the ground z_c [m].
        gravity: gravitational acceleration [m/s^2].
        dt: sampling period of the pattern [s].
        single_support: duration of each single support [s].
        double_support: duration of each double support between steps [s];
            not used when ``lpm`` is given.
        initial_stand: standing time before the first step [s].
        final_stand: standing time after the last step [s].
        foot_separation: lateral distance between the feet centres [m]
            (0 for a sagittal-plane robot).
        first_swing: ``left`` or ``right``, the foot that steps first.
        footsteps: landing positions [x, y] of the successive swing feet [m].
        stride: shorthand step length when ``footsteps`` is absent [m].
        steps: shorthand number of steps.
        closing_step: with the shorthand, a last step brings the feet level.
        lpm: selects LIPM single support + LPM double support.
        stop: ``lpm`` ends the walk with the LPM stop motion.
    """

    name: str = ""
    com_height: float = math.nan
    gravity: float = GRAVITY
    dt: float = math.nan
    single_support: float = math.nan
    double_support: float | None = None
    initial_stand: float = math.nan
    final_stand: float = math.nan
    foot_separation: float = math.nan
    first_swing: str = ""
    footsteps: list[list[float]] | None = None
    stride: float | None = None
    steps: int | None = None
    closing_step: bool | None = None
    lpm: LpmConfig | None = None
    stop: str | None = None

    def check(self, fail):
        """Refuses what can't be walked (``yaml_file.check_values``)."""
        _check(self, fail)


_REQUIRED = (
    "name",
    "com_height",
    "dt",
    "single_support",
    "initial_stand",
    "final_stand",
    "foot_separation",
    "first_swing",
)


def load_scenario(path: str | Path) -> Scenario:
    """Loads and checks a scenario file.

    A bare name (``kim-three-steps``) refers to a built-in scenario.

    Raises:
        ScenarioError: naming the file, the field and the reason.
    """
    path = resolve_scenario_path(path)
    return parse_scenario(read_text(path, ScenarioError), source=str(path))


def resolve_builtin_path(path: str | Path, folder: Path) -> Path:
    """``path``, or, when it is a bare name that is not a file here, the
    built-in ``folder/NAME.yaml`` if there is one."""
    path = Path(path)
    if not path.exists() and path.suffix == "" and path.parent == Path("."):
        builtin = folder / f"{path.name}.yaml"
        if builtin.exists():
            return builtin
    return path


def resolve_scenario_path(path: str | Path) -> Path:
    return resolve_builtin_path(path, SCENARIO_DIR)


def scenario_variant(path: str | Path, **fields) -> Scenario:
    """A scenario file (or built-in name) with top-level fields replaced,
    checked by ``parse_scenario`` exactly as a file would be."""
    path = resolve_scenario_path(path)
    raw = yaml_load(data=path.read_text())
    raw.update(fields)
    changes = ", ".join(f"{k}={v}" for k, v in fields.items())
    return parse_scenario(yaml_dump(raw), source=f"{path} with {changes}")


def builtin_scenarios() -> list[str]:
    return sorted(p.stem for p in SCENARIO_DIR.glob("*.yaml"))


def parse_scenario(text: str, source: str = "<string>") -> Scenario:
    """Parses scenario YAML text; ``source`` names it in error messages."""

    scenario = load_typed(Scenario, text, source, ScenarioError)
    raw = yaml_load(data=text)  # a mapping: load_typed checked it
    for key in _REQUIRED:
        if raw.get(key) is None:
            raise ScenarioError.at(source, key, "missing required field")
    check_values(scenario, source, ScenarioError)
    return scenario


def _check(s: Scenario, fail) -> None:
    numbers = {
        f.name: getattr(s, f.name)
        for f in dataclasses.fields(Scenario)
        if isinstance(getattr(s, f.name), float)
    }
    for name, value in numbers.items():
        if not math.isfinite(value):
            fail(name, f"must be a finite number, got {value}")
    for name in ("com_height", "dt", "gravity", "single_support"):
        if numbers[name] <= 0:
            fail(name, f"must be positive, got {numbers[name]}")
    for name in ("initial_stand", "final_stand", "foot_separation"):
        if numbers[name] < 0:
            fail(name, f"must not be negative, got {numbers[name]}")
    if s.double_support is not None and s.double_support < 0:
        fail("double_support", f"must not be negative, got {s.double_support}")
    if s.double_support is None and s.lpm is None:
        fail("double_support", "missing required field (needed when 'lpm' is absent)")
    if s.first_swing not in ("left", "right"):
        fail("first_swing", f"must be 'left' or 'right', got '{s.first_swing}'")
    if s.lpm is not None:
        alpha = s.lpm.alpha
        if not math.isfinite(alpha):
            fail("lpm.alpha", "missing or not a finite number")
        if not 0.0 < alpha < 1.0:
            fail("lpm.alpha", f"must lie in (0, 1), got {alpha}")
    if s.stop is not None:
        if s.stop != "lpm":
            fail("stop", f"must be 'lpm', got '{s.stop}'")
        if s.lpm is None:
            fail("stop", "the LPM stop motion needs an 'lpm' section")
    if s.dt > min(s.single_support, s.initial_stand or math.inf):
        fail("dt", f"sampling period {s.dt} s is longer than a walking phase")
    if s.footsteps is not None:
        for key in ("stride", "steps", "closing_step"):
            if getattr(s, key) is not None:
                fail(key, "cannot be combined with 'footsteps'")
        if len(s.footsteps) == 0:
            fail("footsteps", "must hold at least one step")
        for i, step in enumerate(s.footsteps):
            if len(step) != 2:
                fail(f"footsteps[{i}]", f"must be [x, y], got {step}")
            if not all(math.isfinite(v) for v in step):
                fail(f"footsteps[{i}]", f"must be finite, got {step}")
    else:
        if s.stride is None or s.steps is None:
            fail("footsteps", "give either 'footsteps' or both 'stride' and 'steps'")
        if not math.isfinite(s.stride):
            fail("stride", f"must be a finite number, got {s.stride}")
        if s.steps < 1:
            fail("steps", f"must be at least 1, got {s.steps}")
    check_sides(s, fail)


def require_feet_apart(s: Scenario) -> None:
    """Refuses a sagittal scenario for a robot that walks on two lateral feet
    (the humanoid).

    Raises:
        ScenarioError: when ``foot_separation`` is 0.
    """
    if s.foot_separation == 0.0:
        raise ScenarioError(
            f"scenario '{s.name}': field 'foot_separation': the humanoid "
            "needs its feet apart (> 0)"
        )


def require_sagittal(s: Scenario) -> None:
    """Refuses a scenario with lateral feet for the sagittal robot planar10.

    Raises:
        ScenarioError: when ``foot_separation`` is not 0.
    """
    if s.foot_separation != 0.0:
        raise ScenarioError(
            f"scenario '{s.name}': field 'foot_separation': the sagittal "
            f"robot planar10 needs 0, got {s.foot_separation}"
        )

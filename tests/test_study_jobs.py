"""One run of a study (zmpwalk.diagrams.studies.study_jobs): its key, the survival
verdict, and a run that falls or fails returning a row, never raising."""

import json
import re

from zmpwalk.diagrams.humanoid_walk import HumanoidWalkOptions
from zmpwalk.diagrams.options import options_text
from zmpwalk.diagrams.studies.study_jobs import (
    RunSpec,
    run_task,
    study_defaults,
    survived,
)
from zmpwalk.systems.planning.scenario import resolve_scenario_path


def _walk_spec(**fields) -> RunSpec:
    options = HumanoidWalkOptions(record=False, quiet=True, **fields)
    scenario = resolve_scenario_path("kaynov-ten-steps").read_text()
    return RunSpec("walk", "humanoid", scenario, options_text(options))


def test_key_is_the_spec_and_only_the_spec():
    """The key depends on the options and the scenario, not on how the row
    shows the parameters, and is 16 lower-case hex digits, the same in
    every process (a later study finds a run's folder by it)."""
    a = _walk_spec(seed=1)
    assert a.key == _walk_spec(seed=1).key
    assert a.key != _walk_spec(seed=2).key
    other_scenario = RunSpec(a.command, a.robot, "name: x\n", a.options_text)
    assert other_scenario.key != a.key
    shown = RunSpec(a.command, a.robot, a.scenario_text, a.options_text, (("s", 1),))
    assert shown.key == a.key
    assert re.fullmatch("[0-9a-f]{16}", a.key), a.key
    pinned = RunSpec("walk", "humanoid", "name: x\n", "seed: 1\n")
    assert pinned.key == "1233d7b1ba3d9a69"


def test_survived_needs_every_planned_step():
    """ok with every planned step survives; a step short, a fall or an error
    does not; a job without steps (balance) survives when ok."""
    assert survived("ok", {"steps_planned": 10, "steps_completed": 10})
    assert not survived("ok", {"steps_planned": 10, "steps_completed": 9})
    assert not survived("fell", {"steps_planned": 10, "steps_completed": 10})
    assert not survived("error: RuntimeError: x", {})
    assert survived("ok", {"fell": False})


def test_survived_with_a_final_tolerance_needs_the_walk_to_end_near_its_plan():
    """With a final_tolerance, a walk that ends farther from its plan's
    final CoM does not survive though it stood; nearer does."""
    done = {"steps_planned": 4, "steps_completed": 4}
    assert survived("ok", {**done, "final_com_error_m": 0.1}, 0.15)
    assert not survived("ok", {**done, "final_com_error_m": 0.2}, 0.15)
    assert survived("ok", {**done, "final_com_error_m": 0.2})


def test_a_fall_is_an_outcome():
    """Without the stabilizer a 40 cm forward trunk CoM offset topples the
    robot while it still stands: the task returns ``fell`` with the metrics
    (no step completed, none walked) and the run's files, and does not
    survive."""
    spec = _walk_spec(stabilizer=False, com_offset=[0.4, 0.0])
    outcome = run_task(spec)
    m = outcome.metrics
    assert outcome.status == "fell" and outcome.key == spec.key
    assert m["fell"] is True and m["steps_completed"] == 0 < m["steps_planned"]
    assert m["max_trunk_pitch_deg"] is None
    assert not survived(outcome.status, m)
    assert json.loads(outcome.files["metrics.json"]) == json.loads(json.dumps(m))
    assert "options.yaml" in outcome.files and "log.csv" in outcome.files
    assert outcome.files["scenario.yaml"] == spec.scenario_text


def test_an_exception_is_an_error_outcome():
    """Options the job refuses make an ``error: TYPE: message`` outcome with
    no metrics; nothing is raised."""
    options = study_defaults("balance", "humanoid")
    options.frequency_hz = -1.0
    spec = RunSpec("balance", "humanoid", None, options_text(options))
    outcome = run_task(spec)
    assert outcome.status.startswith(
        "error: OptionsError: options: field 'frequency_hz': must be"
    )
    assert (outcome.metrics, outcome.files) == ({}, {})

"""Meshcat for the walks (zmpwalk.diagrams.results.replay): the quiet private
recorder, and the live viewer's wait for the user."""

import io
import logging

from pydrake.geometry import Meshcat, MeshcatParams

from zmpwalk.diagrams.results.replay import replay_recorder, serve_until_enter


def test_the_replay_recorder_says_nothing(caplog):
    """The private recorder is made without Drake's "Meshcat listening"
    line, which a plain Meshcat logs at INFO (the reference), and the drake
    logger's level is restored after it."""
    with caplog.at_level(logging.INFO, logger="drake"):
        recorder = replay_recorder()
        assert "Meshcat listening" not in caplog.text
        assert logging.getLogger("drake").level == logging.INFO
        Meshcat(MeshcatParams(host="localhost", port=0))
        assert "Meshcat listening" in caplog.text
    assert recorder.web_url().startswith("http://localhost:")


class _Keyboard(io.StringIO):
    def isatty(self):
        return True


def test_the_live_viewer_waits_for_enter_only_at_a_terminal():
    """Standard input not a terminal (tests, pipes): returns at once, no
    prompt. At a terminal: prints the URL, returns once Enter is read."""
    meshcat = replay_recorder()
    prompt = io.StringIO()
    serve_until_enter(meshcat, stdin=io.StringIO("never read\n"), stream=prompt)
    assert prompt.getvalue() == ""

    keyboard = _Keyboard("\nnext line\n")
    serve_until_enter(meshcat, stdin=keyboard, stream=prompt)
    assert meshcat.web_url() in prompt.getvalue() and "Enter" in prompt.getvalue()
    assert keyboard.read() == "next line\n"  # one line consumed

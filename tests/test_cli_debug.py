"""--debug is handled once, at the command group: every command has it; without it a user
mistake is one message and exit 2, with it the original error and its traceback."""

import click
import pytest
from click.testing import CliRunner

from dem_calib.cli import main
from dem_calib.source import CampaignError


def _commands(group, prefix=()):
    for name, cmd in group.commands.items():
        if isinstance(cmd, click.Group):
            yield from _commands(cmd, prefix + (name,))
        else:
            yield prefix + (name,)


@pytest.mark.parametrize("path", list(_commands(main)), ids=" ".join)
def test_every_command_takes_debug(path):
    result = CliRunner().invoke(main, [*path, "--help"])
    assert result.exit_code == 0 and "--debug" in result.output


def test_a_user_mistake_is_a_message_unless_debug(tmp_path):
    missing = str(tmp_path / "nope.yaml")
    plain = CliRunner().invoke(main, ["validate", missing])
    assert plain.exit_code == 2 and "nope.yaml" in plain.output and "Traceback" not in plain.output
    debug = CliRunner().invoke(main, ["validate", missing, "--debug"])
    assert isinstance(debug.exception, CampaignError)


def test_debug_shows_the_error_a_message_explains():
    plain = CliRunner().invoke(main, ["kinematics", "--forward-speed", "-1", "--rpm", "80", "--radius", "0.3",
                                      "--teeth", "6", "--depth", "0.1"])
    assert plain.exit_code == 2 and "Traceback" not in plain.output
    debug = CliRunner().invoke(main, ["kinematics", "--forward-speed", "-1", "--rpm", "80", "--radius", "0.3",
                                      "--teeth", "6", "--depth", "0.1", "--debug"])
    assert isinstance(debug.exception, ValueError) and not isinstance(debug.exception, click.ClickException)

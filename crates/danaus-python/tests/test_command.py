"""danaus.control.fly_command: the same command-profile flight as `danaus fly --command`
(command.json), and a bad command file named in one line."""

import json

import pytest

import danaus
from conftest import run_cli

PROFILE = """
[family]
forward_speeds = [1.5]
climb_rates = [0.0]

[[segment]]
wingbeats = 4
velocity = [1.5, 0.0, 0.0]
"""


def test_fly_command_equals_the_cli(cli, tmp_path):
    command = tmp_path / "hold.toml"
    command.write_text(PROFILE)
    out = tmp_path / "cli"
    r = run_cli(cli, "fly", "--command", str(command), "-o", str(out))
    assert r.returncode == 0, r.stderr
    cli_report = json.loads((out / "command.json").read_text())
    py_out = tmp_path / "py"
    # A one-point family: the position loop's corrections fall outside its grid, and the
    # profile's warning says so, as the CLI's does.
    with pytest.warns(UserWarning, match="clamped"):
        report = danaus.control.fly_command(command, out=py_out)
    assert "clamped" in r.stderr
    written = json.loads((py_out / "command.json").read_text())
    assert (py_out / "command.csv").is_file()
    assert report["wingbeats_flown"] == cli_report["wingbeats_flown"] == 4
    for ours, theirs, file in zip(report["legs"], cli_report["legs"], written["legs"]):
        for key in ("rms_velocity_error", "final_velocity_error", "final_position_error"):
            assert ours[key] == theirs[key] == file[key], key
    assert len(report["family"]) == 1


def test_a_bad_command_file_is_one_line_naming_it(tmp_path):
    command = tmp_path / "bad.toml"
    command.write_text(PROFILE.replace("wingbeats = 4", "wingbeats = 0"))
    with pytest.raises(danaus.DanausError, match="bad.toml") as e:
        danaus.control.fly_command(command)
    assert "\n" not in str(e.value)

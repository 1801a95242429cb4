"""``rwbr experiment`` as a user types it: the --config keys people script studies with, output
paths checked before any episode runs, numbers from YAML read as numbers, one-line errors."""

from __future__ import annotations

import json

import pytest

from rwbr_tools.cli import main
from rwbr_tools.episode_settings import load_episode_config


def test_config_keys_users_script_with(tmp_path):
    cfg_file = tmp_path / "study.yaml"
    cfg_file.write_text(
        "true_params: {J: 0.0333, I2: 0.0045, M: 0.29}\n"
        "phi0: 0.15\nnoise_std: 1e-2\nseed: 3\nduration: 2\n"
        "limits: {max_torque: inf}\n"
    )
    cfg = load_episode_config(cfg_file)
    assert (cfg.true_params.J, cfg.true_params.I2, cfg.true_params.M) == (0.0333, 0.0045, 0.29)
    assert cfg.phi0 == 0.15 and cfg.noise_std == 0.01 and cfg.seed == 3
    out = tmp_path / "o.json"
    rc = main(["experiment", "--config", str(cfg_file), "--case", "1", "--controller", "tsmc",
               "--const-grid", "0", "--json", str(out), "--no-progress"])  # fmt: skip
    assert rc == 0
    (run,) = json.loads(out.read_text())["runs"]
    assert run["phi0"] == 0.15 and run["seed"] == 3 and run["noise_std"] == 0.01
    assert run["settings"]["true_params"]["J"] == 0.0333


@pytest.mark.parametrize(
    ("flag", "where", "message"),
    [
        ("--json", "{file}/out.json", "is not a directory"),
        ("--json", "{dir}", "is a directory"),
        ("--plots", "{file}", "exists and is not a directory"),
    ],
)
def test_output_paths_refused_before_any_episode(tmp_path, capsys, flag, where, message):
    a_file = tmp_path / "a_file"
    a_file.write_text("x")
    path = where.format(file=a_file, dir=tmp_path)
    # 50 s episodes of every controller would take many seconds: refused at once instead
    assert main(["experiment", flag, path, "--no-progress"]) == 2
    err = capsys.readouterr().err
    assert message in err and len(err.strip().splitlines()) == 1, err


def test_missing_or_broken_config_is_one_line(tmp_path, capsys):
    assert main(["experiment", "--config", str(tmp_path / "nope.yaml")]) == 2
    err = capsys.readouterr().err
    assert "cannot read settings file" in err and len(err.strip().splitlines()) == 1
    bad = tmp_path / "bad.yaml"
    bad.write_text("duration: [1,\n")
    assert main(["experiment", "--config", str(bad)]) == 2
    err = capsys.readouterr().err
    assert "not valid YAML" in err and len(err.strip().splitlines()) == 1

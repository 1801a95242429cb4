"""``rwbr up --plant hw``: the process plan (rwbr_hw.up_hw) -- which nodes, which bridge
parameters, the emulator's command line -- and the refusals of bad flag combinations."""

from __future__ import annotations

import argparse

import pytest

from rwbr_hw.keyfile import write_key
from rwbr_hw.up_hw import HwOptions, HwPlan, add_arguments, options_from_args
from rwbr_tools.up.options import UpOptions, node_params


def _args(*argv: str) -> argparse.Namespace:
    p = argparse.ArgumentParser()
    add_arguments(p)
    return p.parse_args(list(argv))


def test_plan_of_both_splits(tmp_path):
    key = tmp_path / "k.key"
    write_key(key)
    hw = options_from_args(
        _args("--plant", "hw", "--key-file", str(key), "--robot", "10.0.0.2:5000")
    )
    opts = UpOptions(hw=hw, case=2)
    plan = HwPlan(hw, opts, tmp_path)
    params = node_params(opts, tmp_path)
    plan.update_params(params)
    assert plan.first_nodes == ("hil_bridge", "tsmc_controller", "learner")
    assert "plant_sim" not in params and params["hil_bridge"]["key_file"] == str(key)
    assert params["hil_bridge"]["robot_host"] == "10.0.0.2"
    assert params["hil_bridge"]["robot_port"] == 5000
    assert params["hil_bridge"]["allow_unsigned"] is False
    hw2 = options_from_args(
        _args("--plant", "hw", "--emulate", "--split", "controller", "--unsigned", "--loss", "0.1")
    )
    plan2 = HwPlan(hw2, UpOptions(hw=hw2), tmp_path)
    params2 = node_params(UpOptions(hw=hw2), tmp_path)
    plan2.update_params(params2)
    assert plan2.first_nodes == ("hil_bridge", "learner")
    assert "tsmc_controller" not in params2 and "key_file" not in params2["hil_bridge"]
    assert params2["hil_bridge"]["allow_unsigned"] is True
    argv = plan2.board_argv()
    assert argv[argv.index("--split") + 1] == "controller" and "--unsigned" in argv
    assert argv[argv.index("--loss") + 1] == "0.1"


def test_emulate_makes_a_key_for_the_run(tmp_path):
    hw = options_from_args(_args("--plant", "hw", "--emulate"))
    plan = HwPlan(hw, UpOptions(hw=hw), tmp_path)
    assert (
        plan.key_file == tmp_path / "link.key" and (plan.key_file.stat().st_mode & 0o777) == 0o600
    )
    assert "--key-file" in plan.board_argv()


def test_bad_combinations_are_refused(tmp_path):
    with pytest.raises(ValueError, match="--plant hw signs the link"):
        options_from_args(_args("--plant", "hw"))
    with pytest.raises(ValueError, match="need --plant hw"):
        options_from_args(_args("--split", "controller"))
    with pytest.raises(ValueError, match="options of the emulator: add --emulate"):
        options_from_args(_args("--plant", "hw", "--unsigned", "--loss", "0.1"))
    with pytest.raises(ValueError, match="either --key-file or --unsigned"):
        HwOptions(key_file=tmp_path / "k", unsigned=True)
    with pytest.raises(ValueError, match="cannot read key file"):
        HwOptions(key_file=tmp_path / "missing.key")
    hw = HwOptions(emulate=True)
    with pytest.raises(ValueError, match="real time"):
        UpOptions(hw=hw, speed=5.0)

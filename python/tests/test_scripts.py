"""scripts/plot_run.py and scripts/plot_sweep.py, thin wrappers over vservo.plot: their
command lines work and draw with the package of their own checkout (python/)."""
import os
import pathlib
import subprocess

import pytest

SRC = pathlib.Path(os.environ.get("VSERVO_SOURCE_DIR", pathlib.Path(__file__).parents[2]))
SIM = os.environ.get("VSERVO_SIM", str(SRC / "build" / "vservo-sim"))
PY = "/usr/bin/python3"  # Debian's, where matplotlib is (the scripts' first line)


def script(name, *args, cwd):
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}  # they find the package
    return subprocess.run([PY, str(SRC / "scripts" / name), *map(str, args)], capture_output=True,
                          text=True, env=env, cwd=cwd)


@pytest.mark.parametrize("name", ["plot_run.py", "plot_sweep.py", "thesis_report.py",
                                  "hager_report.py"])
def test_help(tmp_path, name):
    p = script(name, "--help", cwd=tmp_path)
    assert p.returncode == 0 and p.stderr == ""
    assert name in p.stdout and "--" in p.stdout  # the options listed


def test_plot_run_draws_one_run_and_an_overlay(tmp_path):
    for kp in (2000, 4000):
        subprocess.run([SIM, "run", str(SRC / "scenarios" / "traj3.yaml"), "-q", "--out",
                        str(tmp_path / f"kp{kp}.csv"), "--set", "simulation.duration=0.5",
                        "--set", f"controller.kp.0={kp}"], check=True)
    p = script("plot_run.py", "kp2000.csv", "--image-errors", cwd=tmp_path)
    assert p.returncode == 0, p.stderr
    assert p.stdout.strip() == "wrote kp2000.png and kp2000_dynamics.png and kp2000_image_errors.png"
    p = script("plot_run.py", "kp2000.csv", "kp4000.csv", "--no-dynamics", "-o", "cmp.svg",
               "--mark", "0.25:half way", cwd=tmp_path)
    assert p.returncode == 0, p.stderr
    svg = (tmp_path / "cmp.svg").read_text()
    # the runs are labelled by the parameter that differs (the sidecars' names are the same)
    assert "controller.kp.0 = 2000" in svg and "controller.kp.0 = 4000" in svg and "half way" in svg
    for png in ("kp2000.png", "kp2000_dynamics.png", "kp2000_image_errors.png"):
        assert (tmp_path / png).read_bytes()[:4] == b"\x89PNG"
    # bad input: one line, exit 2, nothing written
    before = sorted(os.listdir(tmp_path))
    p = script("plot_run.py", "kp2000.json", cwd=tmp_path)
    assert p.returncode == 2 and p.stderr.count("\n") == 1 and p.stderr.startswith("plot_run.py: error: ")
    p = script("plot_run.py", "kp2000.csv", "--time", "5:", cwd=tmp_path)
    assert p.returncode == 2 and "no rows with t in the window" in p.stderr
    assert sorted(os.listdir(tmp_path)) == before


def test_plot_sweep_draws_a_summary(tmp_path):
    subprocess.run([SIM, "sweep", str(SRC / "scenarios" / "traj3.yaml"), "-q", "--grid",
                    "controller.kp.0=2000,4000", "--grid", "controller.kd.0=50,100",
                    "--set", "simulation.duration=0.2", "--out", str(tmp_path / "s")], check=True)
    p = script("plot_sweep.py", "s", "--x", "controller.kp.0", "--y", "controller.kd.0",
               "--metric", "rms_e1", cwd=tmp_path)
    assert p.returncode == 0, p.stderr
    out = tmp_path / "s" / "rms_e1_vs_controller.kp.0_controller.kd.0.png"
    assert p.stdout.strip() == f"wrote {out}" and out.read_bytes()[:4] == b"\x89PNG"
    p = script("plot_sweep.py", "s/summary.csv", "--x", "controller.kp.0", "--metric", "rms_e1",
               "-o", "l.png", cwd=tmp_path)
    assert p.returncode == 0 and "axis 'controller.kd.0' takes 2 values" in p.stderr
    p = script("plot_sweep.py", "s", "--metric", "rms_e_1", cwd=tmp_path)
    assert p.returncode == 2 and "did you mean 'rms_e1'" in p.stderr

#!/usr/bin/env python3
"""Writes the shipped scenarios and configs, includes merged in, as single-file seeds in
corpus/scenario/flat_*.yaml (text mode has no includes; sweep files left out), a robot's
file relative to the repository. Needs python3-yaml; the output is
committed, so only rerun it when the shipped files change. Usage: test/fuzz/make_corpus.py"""
import pathlib

import yaml

here = pathlib.Path(__file__).resolve().parent
root = here.parent.parent
out = here / "corpus" / "scenario"


def merge(base, over):
    # The loader's rule: maps merge key by key, anything else replaces.
    if not (isinstance(base, dict) and isinstance(over, dict)):
        return over
    for k, v in over.items():
        base[k] = merge(base[k], v) if k in base else v
    return base


def rebase(flat, path):
    # A robot's file, relative to its scenario, made relative to the repository: scripts/fuzz.sh
    # fuzzes from there, so the seed reaches past the robot into the rest of the loader.
    robot = flat.get("robot") if isinstance(flat, dict) else None
    if isinstance(robot, dict) and isinstance(robot.get("file"), str):
        robot["file"] = str((path.parent / robot["file"]).resolve().relative_to(root))
    return flat


def load(path):
    own = rebase(yaml.safe_load(path.read_text()) or {}, path)
    inc = own.pop("include", [])
    merged = {}
    for name in [inc] if isinstance(inc, str) else inc:
        merged = merge(merged, load(path.parent / name))
    return merge(merged, own)


for path in sorted([*root.glob("scenarios/**/*.yaml"), *root.glob("configs/*.yaml")]):
    flat = load(path)
    if isinstance(flat, dict) and "axes" in flat:
        continue  # a sweep file, not a scenario
    name = "flat_" + "_".join(path.relative_to(root).with_suffix("").parts[-2:]) + ".yaml"
    (out / name).write_text(yaml.safe_dump(flat, sort_keys=False, default_flow_style=None))

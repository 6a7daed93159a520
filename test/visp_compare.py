#!/usr/bin/env python3
"""Compare the simulator's four-point servo trace with ViSP's (vservo-visp-reference).

OURS.csv: the simulator's CSV, with t, the camera's world pose camera_x, camera_y, camera_z (m),
camera_tux, camera_tuy, camera_tuz (theta u, rad), e_norm and the commanded camera twist
v_x, v_y, v_z, w_x, w_y, w_z (camera frame). The object sits at the world origin with identity
orientation, so the camera-to-object pose is the inverse of the camera's pose.
VISP.csv: vservo-visp-reference's rows (cmo_tx..cmo_tuz the camera-to-object pose).

Rows are paired by t rounded to 1e-9 s. Prints, over the common rows, the max absolute
difference of the translation (m, per component), the rotation (rad, the angle of the relative
rotation), e_norm, v (m/s) and w (rad/s). Exit 0 when each is <= TOL (default 1e-9), 1 when
one is not, 2 on bad input.
"""

import argparse
import json
import os
import sys

import numpy as np
import pandas as pd

OURS = ["t", "camera_x", "camera_y", "camera_z", "camera_tux", "camera_tuy", "camera_tuz", "e_norm",
        "v_x", "v_y", "v_z", "w_x", "w_y", "w_z"]
VISP = ["t", "cmo_tx", "cmo_ty", "cmo_tz", "cmo_tux", "cmo_tuy", "cmo_tuz", "e_norm",
        "v_x", "v_y", "v_z", "w_x", "w_y", "w_z"]
TWIST = ["v_x", "v_y", "v_z", "w_x", "w_y", "w_z"]


def rotations(tu):
    """Rotation matrices (n, 3, 3) of theta-u vectors (n, 3): Rodrigues' formula."""
    theta = np.linalg.norm(tu, axis=1)
    safe = np.where(theta > 0, theta, 1.0)
    u = tu / safe[:, None]
    k = np.zeros((len(tu), 3, 3))
    k[:, 0, 1], k[:, 0, 2], k[:, 1, 2] = -u[:, 2], u[:, 1], -u[:, 0]
    k -= np.transpose(k, (0, 2, 1))
    s, c = np.sin(theta)[:, None, None], (1 - np.cos(theta))[:, None, None]
    return np.eye(3) + s * k + c * (k @ k)


def angles(r):
    """Rotation angles of matrices (n, 3, 3), accurate near 0 (atan2, not acos)."""
    w = np.stack([r[:, 2, 1] - r[:, 1, 2], r[:, 0, 2] - r[:, 2, 0], r[:, 1, 0] - r[:, 0, 1]], axis=1)
    return np.arctan2(0.5 * np.linalg.norm(w, axis=1), 0.5 * (np.trace(r, axis1=1, axis2=2) - 1))


def bad_input(message):
    print(f"visp_compare.py: {message}", file=sys.stderr)
    sys.exit(2)


def read(path, columns):
    try:
        df = pd.read_csv(path)
        missing = [c for c in columns if c not in df.columns]
        if missing:
            bad_input(f"{path}: missing columns {', '.join(missing)}")
        df = df[columns].astype(float)
    except (OSError, ValueError) as e:
        bad_input(f"{path}: {e}")
    df["key"] = np.round(df["t"].to_numpy() * 1e9).astype(np.int64)
    if df["key"].duplicated().any():
        bad_input(f"{path}: two rows at one t")
    return df


def differences(ours, visp, w_T_o=None):
    """{quantity: max |difference|} over the rows of the two frames (already paired).
    w_T_o: the target's world pose in our run (R, p); None: the identity."""
    r_wc = rotations(ours[["camera_tux", "camera_tuy", "camera_tuz"]].to_numpy())
    p_wc = ours[["camera_x", "camera_y", "camera_z"]].to_numpy()
    r_wo, p_wo = w_T_o if w_T_o is not None else (np.eye(3), np.zeros(3))
    # c_T_o = (w_T_c)^-1 w_T_o: R_wc^T R_wo, R_wc^T (p_wo - p_wc).
    r_cw = np.transpose(r_wc, (0, 2, 1))
    r_co = r_cw @ r_wo
    t_co = np.einsum("nij,nj->ni", r_cw, p_wo - p_wc)
    r_visp = rotations(visp[["cmo_tux", "cmo_tuy", "cmo_tuz"]].to_numpy())
    # r_co^T r_visp: the identity where the rotations agree.
    return {
        "translation (m)": np.abs(t_co - visp[["cmo_tx", "cmo_ty", "cmo_tz"]].to_numpy()).max(),
        "rotation (rad)": angles(np.transpose(r_co, (0, 2, 1)) @ r_visp).max(),
        "e_norm": np.abs(ours["e_norm"].to_numpy() - visp["e_norm"].to_numpy()).max(),
        "v (m/s)": np.abs(ours[TWIST[:3]].to_numpy() - visp[TWIST[:3]].to_numpy()).max(),
        "w (rad/s)": np.abs(ours[TWIST[3:]].to_numpy() - visp[TWIST[3:]].to_numpy()).max(),
    }


def target_pose(path, ours):
    """The target's world pose in our run, from the sidecar beside OURS.csv: the camera's pose
    at the first row composed with parameters.initial.camera_to_target; None without one
    (the target at the world origin)."""
    side = os.path.splitext(path)[0] + ".json"
    if not os.path.exists(side):
        return None
    try:
        with open(side, encoding="utf-8") as f:
            c_t_o = json.load(f)["parameters"].get("initial", {}).get("camera_to_target")
    except (OSError, ValueError, KeyError) as e:
        bad_input(f"{side}: {e}")
    if not c_t_o:
        return None
    first = ours.sort_index().iloc[0]
    r_wc = rotations(first[["camera_tux", "camera_tuy", "camera_tuz"]].to_numpy()[None, :].astype(float))[0]
    p_wc = first[["camera_x", "camera_y", "camera_z"]].to_numpy().astype(float)
    r_co = rotations(np.asarray([c_t_o.get("rotation", [0, 0, 0])], dtype=float))[0]
    return r_wc @ r_co, p_wc + r_wc @ np.asarray(c_t_o.get("translation", [0, 0, 0]), dtype=float)


def main(argv=None):
    ap = argparse.ArgumentParser(prog="visp_compare.py", description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("ours", metavar="OURS.csv", help="the simulator's CSV")
    ap.add_argument("visp", metavar="VISP.csv", help="vservo-visp-reference's CSV")
    ap.add_argument("--tol", type=float, default=1e-9, help="largest difference allowed (default 1e-9)")
    a = ap.parse_args(argv)
    ours, visp = read(a.ours, OURS), read(a.visp, VISP)
    ours, visp = ours.set_index("key"), visp.set_index("key")
    keys = ours.index.intersection(visp.index).sort_values()
    if keys.empty:
        bad_input("no common t in the two files")
    mine, theirs = ours.loc[keys], visp.loc[keys]
    w_T_o = target_pose(a.ours, ours)
    print(f"{len(keys)} common rows, t {mine['t'].iloc[0]:g} .. {mine['t'].iloc[-1]:g} s "
          f"(ours {len(ours)} rows, ViSP {len(visp)})")
    failed = False
    for name, d in differences(mine, theirs, w_T_o).items():
        over = not d <= a.tol  # NaN fails too
        failed |= over
        print(f"  {name:16s} max |diff| {d:.3e}{'  > tol' if over else ''}")
    print(f"{'FAIL' if failed else 'OK'}: tolerance {a.tol:g}")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())

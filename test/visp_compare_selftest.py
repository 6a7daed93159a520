#!/usr/bin/env python3
"""Self-test of visp_compare.py on synthetic traces.

usage: visp_compare_selftest.py VISP_COMPARE.py

A ViSP-like trace (t = 0.04 k) and a simulator-like one holding the same poses as the camera's
world pose, inverted here through quaternions (visp_compare.py inverts matrices), logged every
1 ms with t summed step by step, extra rows and columns and a longer run. The pair must pass;
each quantity perturbed by 1e-6 at one row must fail (exit 1) naming what it moves, and pass
with --tol 1e-5; a missing column is bad input (exit 2).
"""

import contextlib
import csv
import importlib.util
import io
import math
import os
import subprocess
import sys
import tempfile

TWIST = ["v_x", "v_y", "v_z", "w_x", "w_y", "w_z"]


def qmul(a, b):
    aw, ax, ay, az = a
    bw, bx, by, bz = b
    return (aw * bw - ax * bx - ay * by - az * bz, aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx, aw * bz + ax * by - ay * bx + az * bw)


def rotate(q, p):
    """p rotated by the unit quaternion q: q (0, p) q*."""
    conj = (q[0], -q[1], -q[2], -q[3])
    return qmul(qmul(q, (0.0, *p)), conj)[1:]


def cmo(k):
    """A smooth camera-to-object pose at iteration k: translation, theta u (angle < pi)."""
    s = math.exp(-0.05 * k)
    return ((0.15 * s, -0.1 * s, 0.75 + 0.25 * s),
            (0.17 * s, -0.17 * s + 0.01, 0.87 * s + 0.2))


def row_values(k):
    e_norm = 0.4 * math.exp(-0.05 * k)
    twist = [0.1 * math.sin(0.3 * k + i) * e_norm for i in range(6)]
    return e_norm, twist


def write_visp(path, iterations):
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["iter", "t", "cmo_tx", "cmo_ty", "cmo_tz", "cmo_tux", "cmo_tuy", "cmo_tuz",
                    "e_norm", *TWIST])
        for k in range(iterations):
            t, tu = cmo(k)
            e_norm, twist = row_values(k)
            w.writerow([k, repr(0.04 * k), *map(repr, t), *map(repr, tu), repr(e_norm),
                        *map(repr, twist)])


def write_ours(path, iterations, perturb=None):
    """The camera's world pose w_T_c = (c_T_o)^-1 (object at the world origin), every 1 ms.
    perturb: (column, iteration) to move by 1e-6."""
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        cols = ["t", "q1", "camera_x", "camera_y", "camera_z", "camera_tux", "camera_tuy",
                "camera_tuz", "e_norm", *TWIST]
        w.writerow(cols)
        t = 0.0
        for step in range(40 * iterations):
            if step % 40:  # between the control iterations: values the comparison must ignore
                w.writerow([repr(t)] + ["99"] * (len(cols) - 1))
            else:
                k = step // 40
                trans, tu = cmo(k)
                theta = math.sqrt(sum(c * c for c in tu))
                q = (math.cos(theta / 2), *(math.sin(theta / 2) * c / theta for c in tu))
                q_inv = (q[0], -q[1], -q[2], -q[3])
                position = [-c for c in rotate(q_inv, trans)]
                # theta u of the inverse from its quaternion: angle 2 atan2(|v|, w).
                vn = math.sqrt(sum(c * c for c in q_inv[1:]))
                cam_tu = [2 * math.atan2(vn, q_inv[0]) * c / vn for c in q_inv[1:]]
                e_norm, twist = row_values(k)
                values = dict(zip(cols, [t, 0.5, *position, *cam_tu, e_norm, *twist]))
                if perturb and perturb[1] == k:
                    values[perturb[0]] += 1e-6
                w.writerow([repr(values[c]) for c in cols])
            t += 0.001


def main():
    if len(sys.argv) != 2 or sys.argv[1] in ("-h", "--help"):
        print(__doc__)
        return 0 if len(sys.argv) == 2 else 2
    script = sys.argv[1]
    passes = fails = 0

    def check(what, ok, out=""):
        nonlocal passes, fails
        if ok:
            passes += 1
        else:
            fails += 1
            print(f"FAIL: {what}\n{out}")

    with tempfile.TemporaryDirectory() as work:
        visp, ours = os.path.join(work, "visp.csv"), os.path.join(work, "ours.csv")
        write_visp(visp, 60)

        # The command once, then its main() in this process (pandas imported once).
        spec = importlib.util.spec_from_file_location("visp_compare", script)
        module = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(module)

        def compare(*extra):
            out = io.StringIO()
            with contextlib.redirect_stdout(out), contextlib.redirect_stderr(out):
                try:
                    rc = module.main([ours, visp, *extra])
                except SystemExit as e:
                    rc = e.code
            return rc, out.getvalue()

        write_ours(ours, 80)
        r = subprocess.run([sys.executable, script, ours, visp], capture_output=True, text=True)
        check("a consistent pair passes", r.returncode == 0 and "60 common rows" in r.stdout,
              r.stdout + r.stderr)

        # The quantities flagged: turning the camera also moves the object in the camera frame.
        for column, quantities in [("camera_y", ["translation"]),
                                   ("camera_tux", ["translation", "rotation"]),
                                   ("e_norm", ["e_norm"]), ("v_z", ["v (m/s)"]),
                                   ("w_y", ["w (rad/s)"])]:
            write_ours(ours, 80, perturb=(column, 37))
            rc, out = compare()
            flagged = [line.split("max")[0].strip() for line in out.splitlines() if "> tol" in line]
            check(f"{column} + 1e-6 fails", rc == 1 and
                  [f.split(" ")[0] for f in flagged] == [q.split(" ")[0] for q in quantities], out)
            rc, out = compare("--tol", "1e-5")
            check(f"{column} + 1e-6 passes with --tol 1e-5", rc == 0, out)

        with open(ours, "w") as f:
            f.write("t,camera_x\n0,0\n")
        rc, out = compare()
        check("missing columns are bad input", rc == 2 and "missing columns" in out, out)

    print(f"{passes} passed, {fails} failed")
    return 1 if fails else 0


if __name__ == "__main__":
    sys.exit(main())

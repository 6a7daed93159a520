"""vservo.analysis.hager (Hager 1997, section IV-D) against independent computations: the ray
angles, finite differences, the paper's boundaries (51)-(53) and their correction, the exact
gain of a baseline error, and a brute-force simulation of the sampled, delayed loop in
continuous time."""
import math
import os
import subprocess
import sys

import numpy as np
import pytest

from vservo.analysis import hager as h

DEG = math.pi / 180.0
RIG = (0.3, 10.0 * DEG)  # the paper's experiment: 30 cm baseline, about 10 degrees vergence
POINTS = np.array([[0.0, 0.8], [0.12, 0.55], [-0.25, 1.3], [0.4, 0.2], [-0.05, 2.5]])


# ----------------------------------------------------------------------------- the rig

def test_projection_is_the_tangent_of_the_ray_angle():
    # camera i at x = -+l/2, gaze turned by +-theta (inward): u = tan(ray angle - gaze angle)
    l, theta = RIG
    for x, y in POINTS:
        want = [math.tan(math.atan2(x + l / 2, y) - theta),
                math.tan(math.atan2(x - l / 2, y) + theta)]
        assert np.allclose(h.project(np.array([x, y]), l, theta), want, rtol=1e-13, atol=0)


def test_jacobian_matches_finite_differences():
    for l, theta in (RIG, (2.0, 0.0), (0.5, -0.1)):
        for P in POINTS:
            fd = np.empty((2, 2))
            for j in range(2):
                step = np.zeros(2)
                step[j] = 1e-6
                fd[:, j] = (h.project(P + step, l, theta) - h.project(P - step, l, theta)) / 2e-6
            assert np.allclose(h.jacobian(P, l, theta), fd, rtol=1e-7, atol=1e-9)


def test_triangulation_inverts_projection_on_either_rig():
    l, theta = RIG
    u = h.project(POINTS, l, theta)
    assert np.allclose(h.triangulate(u, l, theta), POINTS, rtol=0, atol=1e-12)
    # a wrong rig: another point, which that rig projects onto the same images
    P_hat = h.triangulate(u, 0.27, 13.0 * DEG)
    assert np.abs(P_hat - POINTS).max() > 0.01
    assert np.allclose(h.project(P_hat, 0.27, 13.0 * DEG), u, rtol=1e-12, atol=1e-12)


def test_calibrated_rig_gives_the_identity():
    l, theta = RIG
    assert np.allclose(h.M(POINTS, l, theta, l, theta), np.eye(2), rtol=0, atol=1e-12)


@pytest.mark.parametrize("theta", [0.0, 10.0 * DEG, -5.0 * DEG])
def test_baseline_error_is_a_pure_gain(theta):
    # theta_hat = theta: M = (l_hat / l) I exactly, whatever the point
    l = 0.3
    for l_hat in (0.18, 0.3, 0.33, 0.6):
        Mm = h.M(POINTS, l, theta, l_hat, theta)
        assert np.allclose(Mm, (l_hat / l) * np.eye(2), rtol=0, atol=1e-12)
        assert np.allclose(h.eigenvalues(POINTS, l, theta, l_hat, theta), l_hat / l,
                           rtol=0, atol=1e-7)  # a double eigenvalue: sqrt(eps) by trace/det


# ----------------------------------------------------------------------------- eqs. 51-53

def min_re(P, l, theta_hat):
    return h.eigenvalues(np.asarray(P, float), l, 0.0, l, theta_hat).real.min(axis=-1)


@pytest.mark.parametrize("theta_hat", [3.0 * DEG, 0.2, 0.6])
def test_inward_vergence_error_stable_set_is_the_cone_of_eqs_51_52(theta_hat):
    # the paper's units put the centres at x = -1, +1: l = 2 in this module's convention
    xs = np.linspace(-3.0, 3.0, 25)
    lines = np.maximum(math.tan(theta_hat) * (xs + 1.0), -math.tan(theta_hat) * (xs - 1.0))
    inside = min_re(np.stack([xs, lines * 1.01 + 1e-4], -1), 2.0, theta_hat)
    outside = min_re(np.stack([xs, lines * 0.99 - 1e-4], -1), 2.0, theta_hat)
    assert (inside > 0).all() and (outside < 0).all()
    # the centres at -+1/2 (l = 1) do not fit: just below the paper's lines, still stable
    assert (min_re(np.stack([xs, lines * 0.99 - 1e-4], -1), 1.0, theta_hat) > 0).all()


@pytest.mark.parametrize("theta_hat", [-3.0 * DEG, -0.2, -0.5])
def test_outward_vergence_error_stable_set_is_the_disc_on_twice_the_error(theta_hat):
    # the disc through the centres (-1, 0), (1, 0) on which the baseline subtends 2 |theta_hat|
    phi = 2.0 * abs(theta_hat)
    cy, R = 1.0 / math.tan(phi), 1.0 / math.sin(phi)
    a0 = math.atan2(-cy, 1.0)  # the centre (1, 0); the arc above the baseline, to pi - a0
    a = a0 + (math.pi - 2.0 * a0) * np.linspace(0.05, 0.95, 19)
    rim = np.stack([R * np.cos(a), cy + R * np.sin(a)], -1)
    toward = rim - [0.0, cy]
    assert (min_re([0.0, cy] + toward * 0.99, 2.0, theta_hat) > 0).all()
    assert (min_re([0.0, cy] + toward * 1.01, 2.0, theta_hat) < 0).all()
    # eq. 53 as printed, (y + cot theta_hat)^2 + x^2 = cosec^2 theta_hat, is the disc on
    # |theta_hat|: its top lies outside the stable set
    top = -1.0 / math.tan(theta_hat) + 1.0 / abs(math.sin(theta_hat))
    assert min_re([0.0, 0.99 * top], 2.0, theta_hat) < 0
    assert min_re([0.0, 0.99 * (cy + R)], 2.0, theta_hat) > 0


def test_stable_region_grid_against_the_boundaries():
    # every grid point away from the boundary on the side the analytic boundary says
    l = 0.3
    xs, ys = np.linspace(-0.6, 0.6, 121), np.linspace(0.0, 2.0, 101)
    X, Y = np.meshgrid(xs, ys)
    th = 0.15
    r = h.stable_region(l, 0.0, l, th, xs, ys)
    line = np.tan(th) * (np.abs(X) + l / 2)
    keep = (np.abs(Y - line) > 0.01) & (Y > 0)
    assert np.array_equal(r[keep] > 0, (Y > line)[keep]) and np.isnan(r[Y == 0]).all()
    th = -0.15
    ys = np.linspace(0.01, 1.5, 101)
    X, Y = np.meshgrid(xs, ys)
    r = h.stable_region(l, 0.0, l, th, xs, ys)
    cy, R = l / 2 / math.tan(-2 * th), l / 2 / math.sin(-2 * th)
    dist = np.hypot(X, Y - cy) - R
    keep = np.abs(dist) > 0.01
    assert np.array_equal(r[keep] > 0, (dist < 0)[keep])
    assert (r > 0).any() and (r < 0).any()
    # the module's boundary helpers are these curves
    assert np.allclose(h.cone_boundary(xs, l, 0.15), np.tan(0.15) * (np.abs(xs) + l / 2))
    assert np.allclose(h.disc_boundary(l, th), (cy, R))
    assert np.allclose(h.paper_disc_boundary(2.0, th), (-1 / math.tan(th), 1 / abs(math.sin(th))))


# ----------------------------------------------------------------------------- the sampled loop

def simulate(a, T, tau, n):
    """e(t_0..t_n) of de/dt = -a u(t), u the sample e(t_m) held from t_m + tau to
    t_(m+1) + tau (zero before the first), e = 1 at t = 0: integrated exactly piece by piece,
    knowing nothing of d and f."""
    e = [1.0]
    for i in range(n):
        t0, t1 = i * T, (i + 1) * T
        cuts = [m * T + tau for m in range(i + 2) if t0 < m * T + tau < t1]
        edges = [t0] + cuts + [t1]
        x = e[-1]
        for lo, hi in zip(edges[:-1], edges[1:]):
            m = math.floor(((lo + hi) / 2 - tau) / T)  # the sample held over this piece
            x -= a * (hi - lo) * (e[m] if m >= 0 else 0.0)
        e.append(x)
    return np.array(e)


CASES = [(1.0, 1.0), (1.0, 2.0), (1 / 27, 0.079), (1 / 9.5, 0.1468), (0.01, 0.0137),
         (0.05, 0.011), (0.2, 0.9)]


def test_split_delay():
    assert h.split_delay(1 / 27, 0.079) == (2, pytest.approx(0.079 * 27 - 2, abs=1e-12))
    assert h.split_delay(0.1, 0.3) == (3, 0.0)  # 0.3 / 0.1 = 2.9999999999999996
    assert h.split_delay(0.02, 0.0) == (0, 0.0)
    with pytest.raises(ValueError):
        h.split_delay(0.0, 0.1)


def test_one_sample_delay_critical_and_stability_gains():
    # d = 1, f = 0: z^2 - z + aT, a double root at aT = 1/4, |z| = 1 at aT = 1
    for T in (1.0, 0.04):
        assert h.critical_gain(T, T) * T == pytest.approx(0.25, rel=1e-9)
        assert h.stability_gain(T, T) * T == pytest.approx(1.0, rel=1e-9)
        assert h.critical_gain(T, T, lam=2.5) * T * 2.5 == pytest.approx(0.25, rel=1e-9)
    r = h.characteristic_roots(0.25, 1.0, 1.0)
    assert np.allclose(r, [0.5, 0.5], atol=1e-7)


def test_two_sample_delay_critical_gain():
    # z^3 - z^2 + aT: p = p' = 0 at z = 2/3, aT = (2/3)^2 / 3
    assert h.critical_gain(1.0, 2.0) == pytest.approx((2 / 3) ** 2 / 3, rel=1e-9)
    assert h.critical_gain(0.5, 1.0) == pytest.approx((2 / 3) ** 2 / 3 / 0.5, rel=1e-9)
    # the golden ratio's inverse: z^3 - z^2 + c has a root on |z| = 1 at c = (sqrt 5 - 1) / 2
    assert h.stability_gain(1.0, 2.0) == pytest.approx((math.sqrt(5) - 1) / 2, rel=1e-9)


def test_no_delay_is_a_first_order_loop():
    # e(n+1) = (1 - aT) e(n): alternates beyond aT = 1, unstable beyond aT = 2
    assert h.critical_gain(0.1, 0.0) * 0.1 == pytest.approx(1.0, rel=1e-12)
    assert h.stability_gain(0.1, 0.0) * 0.1 == pytest.approx(2.0, rel=1e-9)


@pytest.mark.parametrize("T,tau", CASES)
def test_critical_gain_is_where_the_step_response_starts_to_overshoot(T, tau):
    k = h.critical_gain(T, tau)
    below = simulate(0.98 * k, T, tau, 800)
    above = simulate(1.02 * k, T, tau, 800)
    assert (below > 0).all()  # below: no overshoot, ever (the slowest mode is real)
    assert (above < 0).any()  # above: it crosses the set point
    # the dominant root: real positive just below, complex just above
    for s, real in ((0.999, True), (1.001, False)):
        r = h.characteristic_roots(s * k, T, tau)
        dom = r[np.argmax(np.abs(r))]
        assert (abs(dom.imag) < 1e-9 and dom.real > 0) == real


@pytest.mark.parametrize("T,tau", CASES)
def test_stability_gain_against_the_simulation(T, tau):
    k = h.stability_gain(T, tau)
    for s, grows in ((0.97, False), (1.03, True)):
        e = np.abs(simulate(s * k, T, tau, 1500))
        assert (e[-300:].max() > e[:300].max()) == grows


@pytest.mark.parametrize("T,tau", CASES)
def test_characteristic_roots_generate_the_simulated_samples(T, tau):
    # the samples obey the recursion whose polynomial has these roots: sum p_j e(n + j) = 0
    for k in (0.5 * h.critical_gain(T, tau), 2.0 * h.critical_gain(T, tau)):
        e = simulate(k, T, tau, 60)
        p = np.real(np.poly(h.characteristic_roots(k, T, tau)))
        m = len(p) - 1
        res = [np.dot(p, e[n:n + m + 1][::-1]) for n in range(5, len(e) - m)]
        assert np.abs(res).max() < 1e-10 * np.abs(e).max()


def test_complex_gain_roots_against_a_complex_recursion():
    # a complex eigenvalue lambda: the roots of a = k lambda drive the complex samples
    T, tau, a = 0.05, 0.07, 6.0 + 4.0j
    e = simulate(a, T, tau, 400)
    r = h.characteristic_roots(a, T, tau)
    dom = r[np.argmax(np.abs(r))]
    assert e[-1] / e[-2] == pytest.approx(dom, rel=1e-8)


def test_paper_critical_gain():
    assert h.paper_critical_gain(0.079) == pytest.approx(3.1646, abs=1e-4)
    listed = 1 / 30 + 1 / 27 + 1 / 1000 + 1 / 140
    assert listed == pytest.approx(0.0785, abs=1e-4)
    assert round(h.paper_critical_gain(listed), 2) == 3.18  # what the paper prints
    # its model z^2 - z + t k is this module's one-sample delay with aT = t k
    t = 0.079
    assert h.critical_gain(t, t) == pytest.approx(h.paper_critical_gain(t), rel=1e-9)


# ----------------------------------------------------------------------------- maps

def test_map_along_no_vergence_error_is_the_baseline_gain():
    # dtheta = 0: M = (l_hat / l) I, overdamped while k l_hat / l < k_crit
    l, theta = RIG
    T, tau, k = 1 / 27, 0.079, 2.0
    dl = np.linspace(-0.2, 0.3, 51)
    dth = np.array([-2 * DEG, 0.0, 3 * DEG])
    res = h.vergence_baseline_map((0.0, 0.8), l, theta, dth, dl, k, T, tau)
    assert res.min_re.shape == (51, 3) and res.regime.shape == (51, 3)
    gain = (l + dl) / l
    assert np.allclose(res.min_re[:, 1], gain, atol=1e-7)
    assert np.allclose(res.max_abs[:, 1], gain, atol=1e-7)
    kc = h.critical_gain(T, tau)
    want = np.where(k * gain > kc, "underdamped", "overdamped")
    assert np.array_equal(res.regime[:, 1], want) and len(set(want)) == 2
    # each cell's numbers are those of M at its rig
    for i, j in ((0, 0), (30, 2), (50, 0)):
        lam = h.eigenvalues(np.array([0.0, 0.8]), l, theta, l + dl[i], theta + dth[j])
        assert res.min_re[i, j] == pytest.approx(lam.real.min(), rel=1e-12)


def test_map_regimes_against_the_eigenvalues_and_the_roots():
    l, theta = RIG
    T, tau, k = 1 / 27, 0.079, 2.0
    dth = np.linspace(-15, 15, 31) * DEG
    dl = np.linspace(-0.25, 0.15, 21)
    P = np.array([0.05, 0.8])
    res = h.vergence_baseline_map(P, l, theta, dth, dl, k, T, tau)
    kc = h.critical_gain(T, tau)
    seen = set()
    for i in range(len(dl)):
        for j in range(len(dth)):
            lam = np.linalg.eigvals(h.M(P, l, theta, l + dl[i], theta + dth[j]))
            if lam.real.min() <= 0:
                want = "unstable"
            else:
                assert np.abs(lam.imag).max() < 1e-9  # this model's eigenvalues are real
                want = "underdamped" if k * lam.real.max() > kc else "overdamped"
                rho = max(np.abs(h.characteristic_roots(k * x, T, tau)).max() for x in lam.real)
                # (a double eigenvalue differs by sqrt(eps) between the two eigen-solvers)
                assert res.rho[i, j] == pytest.approx(rho, rel=1e-6)
            assert res.regime[i, j] == want and h.REGIMES[res.code[i, j]] == want
            seen.add(want)
    assert seen == set(h.REGIMES)


def test_regimes_of_complex_eigenvalues():
    # a complex pair is underdamped where the sampled mode's dominant root is complex;
    # a real pair only above the critical gain
    T, tau, k = 0.05, 0.07, 1.0
    kc = h.critical_gain(T, tau)
    lam = np.array([[0.5 * kc + 0.3j, 0.5 * kc - 0.3j],
                    [0.5 * kc, 0.9 * kc],
                    [0.5 * kc, 1.1 * kc],
                    [-0.1, 2.0],
                    [1.0 + 2.0j, 1.0 - 2.0j]])
    code, rho = h.regimes(lam, k, T, tau)
    assert [h.REGIMES[c] for c in code] == ["underdamped", "overdamped", "underdamped",
                                            "unstable", "underdamped"]
    r = h.characteristic_roots(k * lam[4, 0], T, tau)
    assert rho[4] == pytest.approx(np.abs(r).max(), rel=1e-9) and np.isnan(rho[3])


# ----------------------------------------------------------------------------- plots

def test_plots_draw_the_map_and_the_boundaries():
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.collections import QuadMesh
    from vservo.plot import hager as hp
    from vservo.plot._common import Figure

    l, theta = RIG
    res = h.vergence_baseline_map((0.0, 0.8), l, theta, np.linspace(-15, 15, 41) * DEG,
                                  np.linspace(-0.15, 0.15, 31), 2.0, 1 / 27, 0.079)
    fig = Figure()
    ax = fig.add_subplot()
    art = hp.eigen_map(ax, res)
    FigureCanvasAgg(fig).draw()
    (mesh,) = [c for c in ax.collections if isinstance(c, QuadMesh)]
    assert np.allclose(np.asarray(mesh.get_array()).reshape(res.min_re.shape), res.min_re)
    edges = mesh.get_coordinates()  # the cells' corners, midway between the centres
    centre = lambda v: 0.5 * (v[:-1] + v[1:])  # noqa: E731
    assert np.allclose(centre(edges[0, :, 0]), np.degrees(res.dtheta))
    assert np.allclose(centre(edges[:, 0, 1]), 100 * res.dl)
    assert "(deg)" in ax.get_xlabel() and "(cm)" in ax.get_ylabel()
    assert art["stability"] is not None and art["underdamping"] is not None
    # the paper's lines (51)-(52), in its units (l = 2): y = -+tan(theta_hat)(x -+ 1)
    fig = Figure()
    ax = fig.add_subplot()
    art = hp.stable_region(ax, 2.0, 0.0, 2.0, 0.3)
    lines = {ln.get_label(): ln for ln in art["lines"]}
    x = np.asarray(lines["eq. 51"].get_xdata())
    assert np.allclose(lines["eq. 51"].get_ydata(), -math.tan(0.3) * (x - 1))
    x = np.asarray(lines["eq. 52"].get_xdata())
    assert np.allclose(lines["eq. 52"].get_ydata(), math.tan(0.3) * (x + 1))
    (mesh,) = [c for c in ax.collections if isinstance(c, QuadMesh)]
    side = np.ma.filled(mesh.get_array(), np.nan)  # masked: the baseline y = 0
    assert np.nanmin(side) == 0 and np.nanmax(side) == 1  # both sides drawn
    # outward: eq. 53 as printed, and the corrected disc
    fig = hp.figure(res, region=(2.0, 0.0, 2.0, -0.3))
    FigureCanvasAgg(fig).draw()
    ax = [a for a in fig.axes if a.get_xlabel() == "x (m)"][0]
    lines = {ln.get_label(): ln for ln in ax.get_lines()}
    xy = np.column_stack([lines["eq. 53 as printed"].get_xdata(),
                          lines["eq. 53 as printed"].get_ydata()])
    assert np.allclose((xy[:, 1] + 1 / math.tan(-0.3)) ** 2 + xy[:, 0] ** 2,
                       1 / math.sin(-0.3) ** 2)
    key = [k for k in lines if k.startswith("corrected")][0]
    xy = np.column_stack([lines[key].get_xdata(), lines[key].get_ydata()])
    assert np.allclose((xy[:, 1] - 1 / math.tan(0.6)) ** 2 + xy[:, 0] ** 2, 1 / math.sin(0.6) ** 2)


def test_importing_the_analysis_and_its_plots_has_no_side_effect():
    code = ("import sys, matplotlib\n"
            "rc, backend = dict(matplotlib.rcParams), matplotlib.rcParams._get_backend_or_none()\n"
            "import vservo.analysis, vservo.analysis.hager\n"
            "print('numpy only', 'matplotlib.figure' not in sys.modules)\n"
            "import vservo.plot.hager\n"
            "print('pyplot', 'matplotlib.pyplot' in sys.modules,\n"
            "      matplotlib.rcParams._get_backend_or_none() == backend,\n"
            "      dict(matplotlib.rcParams) == rc)\n")
    env = {k: v for k, v in os.environ.items() if k != "MPLBACKEND"}
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env)
    assert p.returncode == 0 and p.stderr == ""
    assert p.stdout.splitlines() == ["numpy only True", "pyplot False True True"]

"""The stability analysis of Hager 1997, section IV-D (G. Hager, "A Modular System for Robust
Positioning Using Feedback from Stereo Vision", IEEE T-RA 13(4), 1997): the point-to-point
stereo servo of a planar rig with a miscalibrated vergence and baseline, and the sampled,
delayed loop that decides its damping.

The rig.  Two 1-D pinhole cameras in the (x, y) plane, the baseline on the x axis: the left
centre at (-l/2, 0), the right at (+l/2, 0), so `l` is the distance between the centres (m).
Each camera gazes along +y turned by the vergence `theta` (rad) towards the other (theta > 0
inward: the left camera turns towards +x, the right towards -x; theta < 0 outward).  A point
P = (x, y) has one normalised image coordinate per camera, u_i = (r_i . d) / (g_i . d), with
d = P - c_i, g_i the unit gaze and r_i the image axis (g_i turned by -90 degrees, so that
u_i = (x - c_i) / y at theta = 0).

The paper's formulas (51)-(53) are written with the centres at x = -1 and +1, i.e. in units of
half the baseline: with this module's convention they come out for l = 2 (not l = 1).  Checked
numerically (python/tests/test_hager_analysis.py):
  * true theta = 0, estimated theta_hat > 0: the stable set is the open cone above the lines
    y = tan(theta_hat) (x + 1) and y = -tan(theta_hat) (x - 1) through the two centres, as
    (51)-(52) say (in metres: y = tan(theta_hat) (|x| + l/2));
  * true theta = 0, theta_hat < 0: the stable set is the disc through the two centres on which
    the baseline subtends the angle 2 |theta_hat|,
        (y - cot(2 |theta_hat|))^2 + x^2 = cosec^2(2 theta_hat),
    not (53)'s (y + cot(theta_hat))^2 + x^2 = cosec^2(theta_hat) (the angle |theta_hat|, a
    disc about twice as large for small errors).  Both cameras turned outward by |theta_hat|
    make the estimated rays diverge by 2 |theta_hat| more than the true ones; where the true
    rays meet at less than that angle the reconstruction falls behind the cameras.  (53) as
    printed is the disc of a per-camera error theta_hat / 2 (theta_hat read as the sum of both
    cameras' errors), a reading (51)-(52) do not share; whether the slip is the paper's or the
    OCR's, the correct disc is the one above.
On the cone's lines min Re(eig M) passes through 0 (one estimated ray parallel to the
baseline puts the reconstruction on it, where J_hat is infinite); on the disc's rim it passes
through a pole (the reconstruction at infinity).  In this planar model the eigenvalues of M
came out real in every rig and point tried (2e5 random ones): `regimes` handles complex ones
for completeness.

The loop.  The image error is the tool point's stereo projection minus the target's; its
Jacobian J(P) (2 x 2) maps the tool point's velocity to the error's rate.  The controller
computes J_hat at the point it triangulates from the true images with the estimated rig
(l_hat, theta_hat) and commands v = -k J_hat^-1 e, so de/dt = -k M e with M = J J_hat^-1:
asymptotically stable iff both eigenvalues of M have positive real parts.  With
theta_hat = theta the reconstruction is the true point scaled by l_hat / l and M = (l_hat / l) I:
a baseline error is a pure gain.

The sampled loop.  Sampling every T, the command computed from the image at t_n = nT held
over [t_n + tau, t_(n+1) + tau), tau = (d + f) T (d integer, 0 <= f < 1), a scalar mode of gain
a = k lambda obeys e(n+1) = e(n) - a T [(1 - f) e(n - d) + f e(n - d - 1)], characteristic
polynomial z^(d+2) - z^(d+1) + aT (1 - f) z + aT f (z^(d+1) - z^d + aT when f = 0).  The paper
models the loop as e(n+1) = e(n) - t k e(n-1) (its (54), garbled in the OCR) with t the total
delay: critical damping at k = 1/(4 t) (paper_critical_gain).

Units SI (m, rad, s).  Importing this module draws and writes nothing.
"""
import math

import numpy as np

__all__ = ["project", "jacobian", "triangulate", "M", "eigenvalues", "characteristic_roots",
           "critical_gain", "stability_gain", "paper_critical_gain", "split_delay",
           "regimes", "vergence_baseline_map", "stable_region", "MapResult", "cone_boundary",
           "disc_boundary", "paper_disc_boundary", "REGIMES"]

REGIMES = ("unstable", "underdamped", "overdamped")  # regime codes 0, 1, 2


# ----------------------------------------------------------------------------- the rig

def _frames(l, theta):
    """Centres (..., 2, 2), gazes g and image axes r of the (left, right) cameras."""
    l = np.asarray(l, dtype=float)
    theta = np.asarray(theta, dtype=float)
    psi = np.stack([theta, -theta], axis=-1)  # gaze angle from +y towards +x
    s, c = np.sin(psi), np.cos(psi)
    g = np.stack([s, c], axis=-1)
    r = np.stack([c, -s], axis=-1)
    half = 0.5 * l
    centres = np.stack([np.stack([-half, np.zeros_like(half)], axis=-1),
                        np.stack([half, np.zeros_like(half)], axis=-1)], axis=-2)
    return centres, g, r


def project(P, l, theta):
    """(u_left, u_right): the normalised image coordinates of P = (x, y) (m); P (..., 2), l and
    theta broadcast against P[..., 0].  Points behind a camera project too (no visibility)."""
    P = np.asarray(P, dtype=float)
    c, g, r = _frames(l, theta)
    d = P[..., None, :] - c
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.sum(r * d, axis=-1) / np.sum(g * d, axis=-1)


def jacobian(P, l, theta):
    """d(u_left, u_right)/dP (..., 2, 2): row i is camera i's derivative with respect to the
    point's (x, y), i.e. the error's rate per unit tool-point velocity (1/m)."""
    P = np.asarray(P, dtype=float)
    c, g, r = _frames(l, theta)
    d = P[..., None, :] - c
    depth = np.sum(g * d, axis=-1)[..., None]
    lateral = np.sum(r * d, axis=-1)[..., None]
    with np.errstate(divide="ignore", invalid="ignore"):
        return (r * depth - g * lateral) / depth ** 2  # quotient rule, one row a camera


def triangulate(e_img, l, theta):
    """The point whose projections are e_img = (u_left, u_right) (..., 2) on the rig (l, theta):
    the intersection of the two viewing lines n_i . (P - c_i) = 0, n_i = r_i - u_i g_i (the
    paper's A(p) P = b(p), eqs. 17-21).  Parallel lines give inf/nan; lines that meet behind the
    cameras give that point (y < 0), as the linear solve does."""
    u = np.asarray(e_img, dtype=float)
    c, g, r = _frames(l, theta)
    with np.errstate(divide="ignore", invalid="ignore"):  # an image at infinity: nan
        n = r - u[..., None] * g                     # (..., 2 cameras, 2)
        b = np.sum(n * c, axis=-1)                   # (..., 2)
        det = n[..., 0, 0] * n[..., 1, 1] - n[..., 0, 1] * n[..., 1, 0]
        x = (b[..., 0] * n[..., 1, 1] - n[..., 0, 1] * b[..., 1]) / det
        y = (n[..., 0, 0] * b[..., 1] - b[..., 0] * n[..., 1, 0]) / det
    return np.stack([x, y], axis=-1)


def _inv2(A):
    det = A[..., 0, 0] * A[..., 1, 1] - A[..., 0, 1] * A[..., 1, 0]
    inv = np.stack([np.stack([A[..., 1, 1], -A[..., 0, 1]], axis=-1),
                    np.stack([-A[..., 1, 0], A[..., 0, 0]], axis=-1)], axis=-2)
    with np.errstate(divide="ignore", invalid="ignore"):
        return inv / det[..., None, None]


def M(P, l, theta, l_hat, theta_hat):
    """M(P) = J(P) J_hat(P)^-1 (..., 2, 2): J on the true rig at P, J_hat on the estimated rig
    at the point triangulated from P's true images with the estimated rig (what the controller
    sees).  All arguments broadcast."""
    J = jacobian(P, l, theta)
    P_hat = triangulate(project(P, l, theta), l_hat, theta_hat)
    with np.errstate(invalid="ignore"):
        return np.einsum("...ij,...jk->...ik", J, _inv2(jacobian(P_hat, l_hat, theta_hat)))


def _eig2(A):
    """The two eigenvalues of 2 x 2 matrices (..., 2), complex, by the trace and determinant."""
    tr = A[..., 0, 0] + A[..., 1, 1]
    det = A[..., 0, 0] * A[..., 1, 1] - A[..., 0, 1] * A[..., 1, 0]
    with np.errstate(invalid="ignore"):
        root = np.sqrt((0.25 * tr * tr - det).astype(complex))
    return np.stack([0.5 * tr - root, 0.5 * tr + root], axis=-1)


def eigenvalues(P, l, theta, l_hat, theta_hat):
    """The eigenvalues of M (..., 2), complex (real ones with a zero imaginary part)."""
    return _eig2(M(P, l, theta, l_hat, theta_hat))


# ----------------------------------------------------------------------------- the sampled loop

def split_delay(T, tau):
    """(d, f) with tau = (d + f) T, d an integer >= 0 and 0 <= f < 1 (a ratio within 1e-9 of an
    integer taken as that integer, so that tau = 2 T is d = 2, f = 0)."""
    if not (T > 0 and tau >= 0):
        raise ValueError(f"need T > 0 and tau >= 0 (got T = {T}, tau = {tau})")
    q = tau / T
    if abs(q - round(q)) <= 1e-9:
        return int(round(q)), 0.0
    d = math.floor(q)
    return int(d), q - d


def _coefficients(c, d, f):
    """The characteristic polynomial of the sampled mode of gain c = a T, highest power first."""
    if f == 0.0:
        p = np.zeros(d + 2, dtype=complex if np.iscomplexobj(c) else float)
        p[0], p[1] = 1.0, -1.0
        p[-1] += c
        return p
    p = np.zeros(d + 3, dtype=complex if np.iscomplexobj(c) else float)
    p[0], p[1] = 1.0, -1.0
    p[-2] += c * (1.0 - f)
    p[-1] += c * f
    return p


def characteristic_roots(a, T, tau):
    """The roots of the characteristic polynomial of e(n+1) = e(n) - a T [(1 - f) e(n - d) +
    f e(n - d - 1)] (tau = (d + f) T): d + 2 roots, d + 1 when f = 0 (the root z = 0 dropped).
    a = k lambda may be complex (a complex eigenvalue of M)."""
    d, f = split_delay(T, tau)
    return np.roots(_coefficients(complex(a) * T if np.iscomplexobj(a) else float(a) * T, d, f))


def _batch_roots(c, d, f):
    """The roots (n, m) of the polynomials of the gains c = a T (n,) by the eigenvalues of
    their companion matrices (m = d + 2, or d + 1 when f = 0)."""
    c = np.atleast_1d(np.asarray(c)).ravel()
    m = d + 1 if f == 0.0 else d + 2
    comp = np.zeros((c.size, m, m), dtype=complex if np.iscomplexobj(c) else float)
    comp[:, 0, 0] = 1.0                         # z^m - z^(m-1) + ...: first row -p[1:]
    if f == 0.0:
        comp[:, 0, m - 1] -= c                  # += : with d = 0 it is the first entry
    else:
        comp[:, 0, m - 2] -= c * (1.0 - f)
        comp[:, 0, m - 1] -= c * f
    comp[:, np.arange(1, m), np.arange(m - 1)] = 1.0
    return np.linalg.eigvals(comp)


def _critical_c(d, f):
    """The largest c = a T at which the polynomial has two real roots in (0, 1): where they
    meet (a double root, the discriminant's zero), beyond which they are complex.  On (0, 1)
    c = h(z) = z^(d+1) (1 - z) / ((1 - f) z + f) at a root, and log h is concave, so its one
    maximum is found by bisection on the sign of d(log h)/dz."""
    def slope(z):
        return (d + 1) / z - 1.0 / (1.0 - z) - (1.0 - f) / ((1.0 - f) * z + f)

    if d == 0 and f == 0.0:
        return 1.0  # e(n+1) = (1 - c) e(n): the one root 1 - c turns negative at c = 1
    lo, hi = 0.0, 1.0
    while hi - lo > 1e-15:
        mid = 0.5 * (lo + hi)
        if mid in (lo, hi):
            break
        if slope(mid) > 0:
            lo = mid
        else:
            hi = mid
    z = 0.5 * (lo + hi)
    return z ** (d + 1) * (1.0 - z) / ((1.0 - f) * z + f)


def _rho(c, d, f):
    return float(np.max(np.abs(np.roots(_coefficients(c, d, f)))))


def _check_lam(lam):
    if not (np.isreal(lam) and float(np.real(lam)) > 0):
        raise ValueError(f"lam must be real and positive (got {lam})")
    return float(np.real(lam))


def critical_gain(T, tau, lam=1.0):
    """The smallest gain k at which the dominant roots of the mode a = k lam become complex
    (the onset of underdamping: the step response overshoots above it, not below), to better
    than 1e-9 relative.  With no delay at all (tau = 0) the one root 1 - aT turns negative at
    aT = 1 (an alternating, not a complex, response), which is returned."""
    d, f = split_delay(T, tau)
    return _critical_c(d, f) / (T * _check_lam(lam))


def stability_gain(T, tau, lam=1.0):
    """The gain k at which the largest root modulus of the mode a = k lam reaches 1 (the
    sampled loop's stability limit): the first crossing above the critical gain, bracketed by
    steps of 1 % and found by bisection to 1e-12 relative."""
    d, f = split_delay(T, tau)
    lo = _critical_c(d, f)
    if _rho(lo, d, f) >= 1.0:
        raise ValueError("the loop is unstable already at its critical gain")
    hi = lo * 1.01
    while _rho(hi, d, f) < 1.0:
        lo, hi = hi, hi * 1.01
    while (hi - lo) > 1e-12 * hi:
        mid = 0.5 * (lo + hi)
        if _rho(mid, d, f) < 1.0:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi) / (T * _check_lam(lam))


def paper_critical_gain(t):
    """The paper's critical damping gain k = 1/(4 t): its model e(n+1) = e(n) - t k e(n-1)
    (characteristic polynomial z^2 - z + t k, a double root at t k = 1/4; stable for t k < 1),
    t the total delay (s).  For the paper's t = 0.079 s this is 3.16; the 3.18 it prints is
    1/(4 t) for the unrounded sum of its listed delays, 1/30 + 1/27 + 1/1000 + 1/140 =
    0.0785 s."""
    if not t > 0:
        raise ValueError(f"need t > 0 (got {t})")
    return 1.0 / (4.0 * t)


# ----------------------------------------------------------------------------- maps

class MapResult:
    """vergence_baseline_map's result.  Arrays of shape (len(dl), len(dtheta)) (rows: baseline
    error, columns: vergence error): min_re (min Re of M's eigenvalues), max_abs (max |eig|),
    rho (largest root modulus of the sampled loop over the two modes, > 1: the sampled loop is
    unstable), regime (a string a cell, one of REGIMES) and code (its index in REGIMES).
    Scalars: point, l, theta, k, T, tau and k_crit = critical_gain(T, tau)."""

    def __init__(self, **fields):
        self.__dict__.update(fields)

    def __repr__(self):
        return (f"MapResult({self.code.shape[1]} vergence errors x {self.code.shape[0]} "
                f"baseline errors at P = {tuple(self.point)}, k = {self.k:g})")


def regimes(lam, k, T, tau):
    """(code, rho) of modes with the eigenvalue pairs lam (..., 2) (complex) of M, gain k,
    sampling T and delay tau (s).  code (an index in REGIMES): 0 "unstable" where min Re(lam)
    <= 0 or lam is not finite; 1 "underdamped" where both eigenvalues are real and k max(lam)
    exceeds critical_gain(T, tau), or where they are complex and the sampled loop of
    a = k lambda has a complex dominant root (this includes the cells where the sampled loop is
    unstable: see rho); 2 "overdamped" otherwise.  rho: the largest root modulus of the sampled
    loop over the two modes (nan where code is 0); rho >= 1: the sampled loop is unstable."""
    lam = np.asarray(lam, dtype=complex)
    d, f = split_delay(T, tau)
    finite = np.isfinite(lam).all(axis=-1)
    # real within rounding: a repeated eigenvalue by the trace and determinant carries an
    # imaginary part of about sqrt(eps) of its size
    real = finite & (np.abs(lam.imag) <= 1e-7 * np.abs(lam)).all(axis=-1)
    with np.errstate(invalid="ignore"):
        stable = finite & (lam.real.min(axis=-1) > 0)
    under = stable & real & (k * lam.real.max(axis=-1) > critical_gain(T, tau))
    rho = np.full(lam.shape[:-1], np.nan)
    idx = np.flatnonzero(stable)
    if idx.size:
        a = k * lam.reshape(-1, 2)[idx]                        # (n, 2 modes)
        if real.ravel()[idx].all():
            a = a.real
        roots = _batch_roots(a.ravel() * T, d, f).reshape(len(idx), 2, -1)
        mod = np.abs(roots)
        rho.ravel()[idx] = mod.max(axis=(1, 2))
        dom = np.take_along_axis(roots, mod.argmax(axis=-1)[..., None], axis=-1)[..., 0]
        oscillates = (np.abs(np.angle(dom)) > 1e-6).any(axis=-1)
        under.ravel()[idx[~real.ravel()[idx] & oscillates]] = True
    return np.where(stable, np.where(under, 1, 2), 0), rho


def vergence_baseline_map(point, l, theta, dtheta_grid, dl_grid, k, T, tau):
    """The loop at the set point `point` (x, y) (m) of the rig (l, theta) (m, rad), for the
    estimated rigs theta_hat = theta + dtheta, l_hat = l + dl over the grids (rad, m), with gain
    k, sampling T and delay tau (s): a MapResult (min Re and max |.| of M's eigenvalues, the
    regime of each cell as `regimes` decides it)."""
    dth = np.asarray(dtheta_grid, dtype=float)
    dl = np.asarray(dl_grid, dtype=float)
    lam = _eig2(M(np.asarray(point, dtype=float), l, theta, l + dl[:, None],
                  theta + dth[None, :]))                # (len(dl), len(dtheta), 2)
    with np.errstate(invalid="ignore"):
        min_re = lam.real.min(axis=-1)
        max_abs = np.abs(lam).max(axis=-1)
    code, rho = regimes(lam, k, T, tau)
    return MapResult(dtheta=dth, dl=dl, min_re=min_re, max_abs=max_abs, rho=rho, code=code,
                     regime=np.array(REGIMES)[code], point=np.asarray(point, dtype=float),
                     l=float(l), theta=float(theta), k=float(k), T=float(T), tau=float(tau),
                     k_crit=critical_gain(T, tau))


def stable_region(l, theta, l_hat, theta_hat, xs, ys):
    """min Re(eig M) at every point of the grid (len(ys), len(xs)) (m): > 0 where the
    continuous loop is stable; nan on the baseline (y = 0, singular) and where the estimated
    reconstruction is degenerate."""
    X, Y = np.meshgrid(np.asarray(xs, float), np.asarray(ys, float))
    lam = eigenvalues(np.stack([X, Y], axis=-1), l, theta, l_hat, theta_hat)
    out = lam.real.min(axis=-1)
    out[~np.isfinite(lam).all(axis=-1) | (Y == 0)] = np.nan
    return out


# ----------------------------------------------------------------------------- boundaries

def cone_boundary(x, l, theta_hat):
    """The stable set's lower boundary for theta = 0, theta_hat > 0: y = tan(theta_hat)
    (|x| + l/2), the lines through the centres at theta_hat to the baseline ((51)-(52) with
    l = 2)."""
    return math.tan(theta_hat) * (np.abs(np.asarray(x, float)) + 0.5 * l)


def disc_boundary(l, theta_hat):
    """(centre y, radius) of the stable disc for theta = 0, theta_hat < 0: the circle through
    the centres on which the baseline subtends 2 |theta_hat|."""
    phi = 2.0 * abs(theta_hat)
    return 0.5 * l / math.tan(phi), 0.5 * l / math.sin(phi)


def paper_disc_boundary(l, theta_hat):
    """(centre y, radius) of the paper's (53), (y + cot theta_hat)^2 + x^2 = cosec^2 theta_hat,
    scaled from its half-baseline units to metres (the baseline subtends |theta_hat|)."""
    return -0.5 * l / math.tan(theta_hat), 0.5 * l / abs(math.sin(theta_hat))

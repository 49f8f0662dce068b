#!/usr/bin/python3
"""Cross-checks of the bed simulator (sim.py) against answers made apart from it.

Each check prints its numbers and asserts a tolerance (justified where it is
set). Exit status 1 if any fails. Runs in well under 60 s.

    /usr/bin/python3 tests/bed/check_sim.py        (from the repo root)
"""
import math
import os
import sys
import time

import numpy as np
from scipy.integrate import quad, solve_ivp

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import sim  # noqa: E402

ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))
S1 = os.path.join(ROOT, "cases", "system1_free_3pct.yaml")
S1CR = os.path.join(ROOT, "cases", "system1_cr_5p5kip_3pct.yaml")
S2 = os.path.join(ROOT, "cases", "system2_free_3pct.yaml")

FAILS = []


def check(name, value, ref, tol, rel=True):
    err = abs(value - ref) / (abs(ref) if rel else 1.0)
    ok = err <= tol
    print("  %-58s %.8g vs %.8g  %s %.2e (tol %.1e) %s" %
          (name, value, ref, "rel" if rel else "abs", err, tol, "ok" if ok else "FAIL"))
    if not ok:
        FAILS.append(name)
    return err


def conservative(case, **kw):
    """No dashpots, no friction, no body damping."""
    o = dict(zeta=0.0, mu=0.0, alpha=0.0)
    o.update(kw)
    return sim.Model(case, **o)


# ---------------------------------------------------------------------------
def check_static():
    print("1. static tilt on a tensionless linear Winkler bed (System 1 body, W = M g)")
    m0 = conservative(S1, springs=8)
    W = m0.M * m0.g
    kw, b = m0.kw, m0.b
    B = 2 * b
    thu = 2 * W / (kw * B ** 2)
    print("   W = %.5f kip, k_w = %.0f kip/in^2, theta_u = 2W/(k_w B^2) = %.6e rad" % (W, kw, thu))
    # below uplift the pressure is linear in s: the Gauss rule is exact (round-off only)
    th = 0.5 * thu
    q, P = m0.static(th, jack=True)
    f = m0.pad_forces(q, np.zeros(m0.n))[4]
    Mpad = -(m0.s * f).sum() * math.cos(th)
    Mref = kw * math.sin(th) * math.cos(th) * B ** 3 / 12.0
    # tolerance: round-off of the bisection on Y (xtol 1e-16 in over d_st ~ 3e-6 in)
    check("full contact, theta = theta_u/2: moment [kip in] N=8", Mpad, Mref, 1e-7)
    # at the onset of uplift the +b end is just unloaded: s0 = -Y/sin(theta) = b
    q, P = m0.static(thu, jack=True)
    check("theta = theta_u: zero-pressure point s0 / b", -q[1] / math.sin(thu) / b, 1.0, 1e-7)
    for th in (0.002, 0.03):
        a_ref = math.sqrt(2 * W / (kw * math.sin(th)))
        M_ref = W * math.cos(th) * (b - a_ref / 3.0)
        print("   theta = %g: closed form a = sqrt(2W/(k_w sin th)) = %.6f in, "
              "moment W cos(th) (b - a/3) = %.6f kip in" % (th, a_ref, M_ref))
        errs = {}
        for N in (8, 16, 32, 64, 128, 256):
            m = conservative(S1, springs=N)
            q, P = m.static(th, jack=True)
            f = m.pad_forces(q, np.zeros(m.n))[4]
            Mpad = -(m.s * f).sum() * math.cos(th)
            a = b + (-q[1] / math.sin(th))
            ea, em = (a - a_ref) / a_ref, (Mpad - M_ref) / M_ref
            errs[N] = (abs(ea), abs(em))
            print("     N = %4d: a = %.6f (err %+.2e)  moment = %.6f (err %+.2e)  jack %.5f kip"
                  % (N, a, ea, Mpad, em, P))
        # tolerance: the pressure has a kink at the zero-pressure point s0, which
        # falls between Gauss nodes, so the error does not fall smoothly but as the
        # local node spacing squared over a^2 (erratically, with the kink's position
        # in its cell): at N = 256 the spacing near the corner is ~2e-3 in. Bounds
        # from that: a within 2e-3, the moment (an integral, less sensitive) within
        # 3e-5; and both errors at N = 256 at least 10x below those at N = 16.
        check("theta = %g, N = 256: contact length a" % th, a, a_ref, 2e-3)
        check("theta = %g, N = 256: base moment" % th, Mpad, M_ref, 3e-5)
        for i, what in ((0, "a"), (1, "moment")):
            ok = errs[256][i] * 10 < errs[16][i]
            print("  %-58s N=16 %.2e -> N=256 %.2e %s" % ("error falls with N (%s, theta = %g)" % (what, th),
                                                          errs[16][i], errs[256][i], "ok" if ok else "FAIL"))
            if not ok:
                FAILS.append("static %s error does not fall with N" % what)


# ---------------------------------------------------------------------------
def housner_t4(alpha, theta0, p):
    """T/4 of Eq 2-6 (nonlinear), by quadrature of the energy integral,
    with theta0 - theta = theta0 w^2 to remove the end singularity."""
    def f(w):
        th = theta0 * (1 - w * w)
        den = math.sqrt(2 * (math.cos(alpha - theta0) - math.cos(alpha - th)))
        return 2 * theta0 * w / den if w > 0 else 2 * theta0 / math.sqrt(2 * math.sin(alpha - theta0) * theta0)
    val, err = quad(f, 0.0, 1.0, epsabs=1e-13, epsrel=1e-12, limit=200)
    return val / p


def first_zero(m, tmax=1.0):
    z0 = m.initial_state()

    def ev(t, y):
        return y[2]
    ev.terminal = True
    ev.direction = -1 if z0[2] > 0 else 1
    sol = solve_ivp(m.rhs, (0, tmax), z0, method="BDF", jac=m.jac, rtol=1e-9, atol=m.atol * 1e-3,
                    events=ev)
    return sol.t_events[0][0]


def check_housner():
    print("2. rigid limit: first quarter period vs Housner's nonlinear T/4 (Eq 2-6 quadrature, Eq 2-12 linear)")
    for label, kw in (("level", {}), ("beta = 0.008 rad (tipping angle alpha - beta)", dict(inclination=0.008)),
                      ("cg_x = +0.4 in (alpha = atan((b+e)/h))", dict(cg_x=0.4))):
        m = sim.Model(S1, zeta=0.0, alpha=0.0, mu=0.6, springs=64, **kw)
        info = m.info()
        g = m.g
        b, yc, xc = m.b, info["yc"], info["xc"]
        R = math.hypot(b + xc, yc)
        al = math.atan2(b + xc, yc) - m.beta
        IO = info["IO_minus_corner"]
        p = math.sqrt(m.M * g * R / IO)
        th0 = m.drift
        t4 = housner_t4(al, th0, p)
        t4lin = math.acosh(1.0 / (1.0 - th0 / al)) / p
        print("   %s: p = %.5f 1/s, alpha_eff = %.6f, T/4 nonlinear %.6f s (linearised Eq 2-12/3-10: %.6f s)"
              % (label, p, al, t4, t4lin))
        pairs = ((1, 64), (100, 256), (10000, 1024)) if not kw else ((1, 64), (100, 256))
        errs = []
        for scale, N in pairs:
            ms = sim.Model(S1, zeta=0.0, alpha=0.0, mu=0.6, springs=N,
                           modulus=6000.0 * scale, **kw)
            tz = first_zero(ms)
            errs.append((tz - t4) / t4)
            print("     E = %8.0f ksi, N = %4d: first zero crossing %.6f s (err %+.3e)"
                  % (6000 * scale, N, tz, errs[-1]))
        # tolerance: the rigid limit needs both a stiff pad and many springs. The
        # Winkler pivot sits ~a/3 inside the corner (a = sqrt(2W/(k_w theta)): 0.053 in
        # at E = 6000 and 3%, 0.0053 in at 100x) and the outermost Gauss node sits
        # b (2.405/(N+1/2))^2 / 2 inside it (4.8e-3 in at N = 64, 3.1e-4 in at 256).
        # A pivot shift delta changes alpha by ~delta/R and T/4 by ~0.5 delta/(R alpha)
        # here: ~1.5e-4 at (100x, 256); the tolerance is 3e-4 (2e-5 at 10000x, 1024)
        tol = 3e-4 if len(pairs) == 2 else 5e-5
        check("T/4 at E x %d, N = %d vs Housner (%s)" % (pairs[-1][0], pairs[-1][1], label.split(" (")[0]),
              tz, t4, tol)
        if not (abs(errs[-1]) < abs(errs[0])):
            FAILS.append("T/4 error does not fall with the pad stiffness (%s)" % label)


def check_energy():
    print("3. energy conservation with all dissipation off (no dashpots, no friction, no body damping)")
    # (undamped, the lumped column's kHz modes ring after each impact and make the
    # run slow: the flexible check is System 1, whose lumping has no short segment,
    # highest lumped mode 650 Hz; System 2's 6 in top segment gives 14 kHz)
    cases = (("System 1 free, rigid", S1, {}, 0.8, 1e-10),
             ("System 1 CR 5.5 kip (strand)", S1CR, {}, 0.5, 1e-10),
             ("System 1 flexible column 12 Hz (no modal damping)", S1,
              dict(flex_hz=12.0, flex_zeta=0.0, flex_nodes=2), 0.35, 1e-9),
             ("System 2 block on a 14 Hz connection (undamped)", S2,
              dict(attached_hz=14.0, attached_zeta=0.0), 0.7, 1e-10))
    for label, case, kw, T, rtol in cases:
        m = conservative(case, rtol=rtol, atol_scale=1e-2, springs=48, **kw)
        t0 = time.process_time()
        r = m.run(T, t_eval=np.linspace(0, T, 1501))
        cpu = time.process_time() - t0
        E = np.array([m.energy(z) for z in r["z"]])
        zr = np.concatenate((m.q_rest, np.zeros(m.n)))
        Erel = E[0] - m.energy(zr)
        drift = np.max(abs(E - E[0])) / Erel
        nimp = int(np.sum(np.diff(np.sign(r["z"][:, 2])) != 0))
        print("   %s: %.1f s, %d theta zero crossings, released energy %.5f kip in, cpu %.1f s"
              % (label, T, nimp, Erel, cpu))
        # tolerance: rtol 1e-10 with atol 1e-5 d_st; each touchdown is a C0 kink
        # in the force, where BDF's local error is of the order of the tolerance;
        # 1e-4 of the released energy over the record is the brief's level
        check("max |E - E0| / released energy (%s)" % label.split(" (")[0], drift, 0.0, 1e-4, rel=False)


# ---------------------------------------------------------------------------
def check_small_oscillation():
    print("4. full-contact small oscillation: omega^2 = (k_w B^3/12 - W h_cg) / I")
    for mu, label in ((0.6, "base held by friction: I about the base centre"),
                      (0.0, "frictionless: the CG's x is fixed, I about the CG")):
        m = sim.Model(S1, zeta=0.0, alpha=0.0, mu=mu, v_reg=1e-4, springs=32, atol_scale=1e-4)
        W = m.M * m.g
        B = 2 * m.b
        thu = 2 * W / (m.kw * B ** 2)
        yc = m.info()["yc"]
        I = m.bd["Icg"] + (m.M * yc ** 2 if mu > 0 else 0.0)
        om = math.sqrt((m.kw * B ** 3 / 12 - W * yc) / I)
        f_ref = om / 2 / math.pi
        T = 12.0 / f_ref
        r = m.run(T, t_eval=np.linspace(0, T, 24001), z0=m.initial_state(0.4 * thu), rtol=1e-9)
        th = r["z"][:, 2]
        t = r["t"]
        i = np.where(np.diff(np.sign(th)) != 0)[0]
        tz = t[i] - th[i] * (t[i + 1] - t[i]) / (th[i + 1] - th[i])
        f = (len(tz) - 1) / 2.0 / (tz[-1] - tz[0])
        print("   %s: theta0 = 0.4 theta_u, f_ref = %.4f Hz" % (label, f_ref))
        # tolerance: the vertical and horizontal motions couple at second order in
        # theta (~1e-7 here); the zero crossings, interpolated linearly at 2000
        # samples per cycle over ~11 cycles, resolve ~1e-6 of the period; 1e-5.
        # (The position atol is 1e-7 d_st here: the amplitude is 0.4 theta_u ~ 2e-7 rad.)
        check("frequency [Hz] (%s)" % ("held" if mu > 0 else "frictionless"), f, f_ref, 1e-5)


# ---------------------------------------------------------------------------
def check_tendon():
    print("5. strand: rigid-limit elongation vs b theta and the exact corner-pivot geometry")
    m = sim.Model(S1CR, zeta=0.0, alpha=0.0, springs=128, modulus=6000.0 * 1e4)
    b, H = m.b, m.H
    td = m.tendons[0]
    F = td["F"]
    for th in (1e-3, 0.01, 0.03):
        q, P = m.static(th, X=-m.b * (1 - math.cos(th)))
        T, L, n, JA = m.tendon_forces(q)[0]
        e = L - td["L0"]
        # exact rigid rotation about the -x corner: A = (-b, 0) + R(th) (b, H)
        A = np.array([-b + b * math.cos(th) - H * math.sin(th), b * math.sin(th) + H * math.cos(th)])
        L0r = math.hypot(0 - F[0], H - F[1])
        er = math.hypot(A[0] - F[0], A[1] - F[1]) - L0r
        print("   theta = %g: elongation %.6e in, b theta = %.6e, rigid geometry %.6e, e/(b theta) = %.5f,"
              " T = %.4f kip" % (th, e, b * th, er, e / (b * th), T))
        if th <= 1e-3:
            # tolerance: the second-order geometry (strand tilt, anchor drop) is
            # ~H theta/2b ~ 5 theta of b theta, plus the pad's pivot shift
            check("elongation / (b theta) at theta = %g" % th, e / (b * th), 1.0, 6 * th + 1e-3)
        # tolerance: at E x 1e4 the contact is ~a/3 < 2e-3 in inside the corner
        check("elongation vs corner-pivot geometry at theta = %g" % th, e, er, 2e-3)


def check_jacobian():
    print("6. analytic Jacobian vs central differences (Newton's matrix; dM/dq left out on purpose)")
    for label, case, kw in (("System 1 CR", S1CR, {}), ("System 2 flexible", S2, dict(flex_hz=12.0))):
        m = sim.Model(case, **kw)
        r = m.run(0.3, t_eval=np.array([0.0, 0.15, 0.3]))
        worst = 0.0
        for z in r["z"]:
            J = m.jac(0.0, z)
            Jn = np.zeros_like(J)
            for i in range(len(z)):
                h = max(abs(z[i]) * 1e-7, m.atol[i] * 1e-2)
                zp, zm = z.copy(), z.copy()
                zp[i] += h
                zm[i] -= h
                Jn[:, i] = (m.rhs(0, zp) - m.rhs(0, zm)) / (2 * h)
            worst = max(worst, np.abs(J - Jn)[m.n:].max() / np.abs(Jn[m.n:]).max())
        # tolerance: the omitted dM/dq terms and the kinks at touchdown; Newton
        # needs an approximate Jacobian only, 1e-2 relative is ample
        check("max |J - J_fd| / max |J_fd| (%s)" % label, worst, 0.0, 1e-2, rel=False)


def tip_freq_det(b, mu, j):
    # cantilever with a tip mass and tip rotary inertia (mu = M_t/(m L), j = J_t/(m L^3)):
    # W = A(cosh - cos) + B(sinh - sin), EI W'' = J_t w^2 W', EI W''' = -M_t w^2 W at the tip
    ch, sh, c, s = math.cosh(b), math.sinh(b), math.cos(b), math.sin(b)
    a11, a12 = ch + c - j * b ** 3 * (sh + s), sh + s - j * b ** 3 * (ch - c)
    a21, a22 = sh - s + mu * b * (ch - c), ch + c + mu * b * (sh - s)
    return (a11 * a22 - a12 * a21) / (ch * ch)


def check_flex_modes():
    print("7. flexible column: fixed-base first mode vs a cantilever with a tip mass and rotary inertia")
    case = sim.read_case(S2)
    blk = dict(case["body"]["blocks"][0])
    H = case["body"]["column"]["height"]
    blk["bottom"] = H - blk["height"] / 2.0      # the block centred at the column top
    case["body"]["blocks"] = [blk]
    errs = []
    for nodes in (8, 32):
        m = sim.Model(case, flex_hz=12.0, flex_nodes=nodes)
        EI = m.flex_info["EI"]
        col = [p for p in m.bd["parts"] if p[4] == "column"][0]
        blkp = [p for p in m.bd["parts"] if p[4] == "block"][0]
        mu_l = col[0] / H
        mu, j = blkp[0] / (mu_l * H), blkp[3] / (mu_l * H ** 3)
        bs = np.linspace(0.05, 4.0, 4000)
        fv = [tip_freq_det(b, mu, j) for b in bs]
        k = next(i for i in range(len(bs) - 1) if fv[i] * fv[i + 1] < 0)
        from scipy.optimize import brentq
        b1 = brentq(tip_freq_det, bs[k], bs[k + 1], args=(mu, j), xtol=1e-14)
        f_ref = b1 ** 2 * math.sqrt(EI / (mu_l * H ** 4)) / (2 * math.pi)
        errs.append(abs(12.0 - f_ref) / f_ref)
        print("   %d nodes: EI %.6g kip in^2, the closed form's first frequency at that EI %.4f Hz (bed 12 Hz)"
              % (nodes, EI, f_ref))
    # tolerance: Simpson-lumped masses on ~H/nodes segments with the exact
    # flexibility matrix: the first mode's error falls with the node count
    # (1.1e-4 at 8, 2.4e-5 at 32), 1e-3 is 40x that;
    # leaving out the block's slope coupling is a 5% error (11.42 Hz at the EI that gives the bed 12 Hz without it)
    check("first mode, 32 nodes, against the closed form (relative error)", errs[1], 0.0, 1e-3, rel=False)
    if not errs[1] < errs[0]:
        FAILS.append("flexible column: the first mode's error does not fall with the node count")


def main():
    t0 = time.time()
    for f in (check_static, check_housner, check_energy, check_small_oscillation, check_tendon,
              check_jacobian, check_flex_modes):
        t1 = time.time()
        f()
        print("   (%.1f s)" % (time.time() - t1))
    print("total %.1f s wall" % (time.time() - t0))
    if FAILS:
        print("FAILED: " + "; ".join(FAILS))
        return 1
    print("all checks passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())

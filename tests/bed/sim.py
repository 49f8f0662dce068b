#!/usr/bin/python3
"""wrbed: an independent second simulator of a rocking column on a Winkler pad.

Written apart from winkrock (from the thesis, Kalliontzis 2014, and the case
file format only) to make synthetic "measured" records with known hidden
effects. Nothing here is taken from winkrock's sources.

Frames and signs (as docs/model.md and the case format state them)
------------------------------------------------------------------
Foundation frame: x along the pad surface, y up; the pad surface is y = 0.
Body frame: origin O at the centre of the base, x along the base, y up the
column axis. theta is counter-clockwise: theta > 0 lifts the +x side, the
body rocks on its -x corner and the top moves toward -x. A base inclination
beta tilts gravity, g = (-g sin beta, -g cos beta): beta > 0 leans gravity
toward -x, so the tipping angle about the -x corner is alpha - beta (Eq 3-8).

Generalised coordinates and equations of motion
-----------------------------------------------
q = (X, Y, theta, u_1 .. u_m): the foundation-frame position of O, the
rotation, and m deformation coordinates. The body is a set of "lumps": a
lump j has mass m_j, a rotary inertia J_j about its own centre (it rotates
with theta) and sits at body-frame (X_j + u_k(j), Y_j), where u_k(j) is the
lump's lateral deformation coordinate (or 0 for a rigid lump). So

    p_j = (X, Y) + (X_j + u_j) e1 + Y_j e2,   e1 = (cos th, sin th), e2 = (-sin th, cos th)

exactly (no small-deformation linearisation of the kinematics). A rigid
column with its blocks is one lump at the CG with the composite I_cg
(parallel axes). A flexible column is a lumped-mass cantilever: nodes up the
axis each with a lateral coordinate u_k, the blocks lumped at a node at their
centroid height, and one rigid residual lump carrying the rest of the mass
and of the rotary inertia so that, at u = 0, M, the CG and I_O are exactly
the rigid body's. A block lump also turns with the column's slope at its
node (rotation theta - u'(y), u' the static slope of the nodal forces), so its
rotary inertia couples to the bending as well as to theta (without it the
first mode of System 2 is 5% stiff at a given EI). The cantilever stiffness is the inverse of the
Euler-Bernoulli flexibility matrix, f_ij = y_i^2 (3 y_j - y_i) / (6 EI)
(y_i <= y_j), with EI scaled so that the fixed-base first mode has the
frequency asked for; modal damping zeta in mode 1, zeta om_k/om_1 above it
(stiffness-proportional: the lumped high modes are damped out). An attached block on
a flexible connection is a lump with its own lateral coordinate w, held to
the rigid column by a spring-dashpot (frequency f_a, damping ratio zeta_a).

Lagrange's equations for the point-mass system give

    M(q) q'' = sum_j J_j^T (m_j g - m_j c_j) + Q_pad + Q_tendon + Q_int + Q_damp
    M(q) = sum_j m_j J_j^T J_j + (sum_j J_j) e_th e_th^T,   J_j = dp_j/dq,
           + sum_k J_k (S_k S_k^T in the u block, -S_k in the theta row and column)
             (the blocks of a flexible column turning with its slope S_k u),
    c_j = th'^2 (-(X_j+u_j) e1 - Y_j e2) + 2 th' u_j' e2      (convective acceleration)

Q_int = -K u - C u' (column bending or the block's connection). Rayleigh
mass-proportional damping is Q = -alpha M(q) q' (every particle loses
alpha m v). MFRM-type dissipation (Eq 3-24) is a rotational dashpot
Q_th = -c_f th' acting only while falling (th th' < 0); no recovery.

Pad (N point springs, compression-only). Spring i at body-frame (s_i, 0)
with tributary width w_i: the s_i are the Gauss-Legendre nodes of [-b, b]
and w_i their weights (clustered at the corners; not winkrock's trapezoid
nodes or cells). k_i = k_w w_i f(s_i), k_w = E_pad depth / t_pad, f the
left/right stiffness factor. Penetration d = -(Y + s sin th), rate d'.
Normal force (Kelvin-Voigt, gated to compression and never pulling):

    f_n = max(0, k_i d + c_i g(d) d')  for d > 0, else 0,   c_i = 2 zeta k_i / omega_v

omega_v = sqrt(k_w 2b / M) the pad's vertical mode, and g(d) = min(1, d/d_g)
with d_g = gate x d_st a short onset (default gate 0.1: a tenth of the static
penetration) so that the dashpot force does not jump at touchdown (a pure
jump works but costs step rejections at every touchdown of every spring).
Winkrock's default is Hunt-Crossley: this is a different law on purpose.

Friction (regularised Coulomb, velocity form): f_t = -mu f_n tanh(v_t / v_reg),
v_t the slip velocity of the spring point, v_reg = 0.002 in/s by default. It
has no tangential elastic state: while "stuck" the base creeps at
v_reg atanh(f_t / mu f_n) (below 1e-3 in over a record at mu = 0.6); at low mu
it slides. The release jack is applied as a horizontal force at the top
centre in the static solve of the bending and the moment; the base shear that
would balance it is not stored (the friction law has no static part), which
only drops the pad's shear strain energy (~ H^2 / 2 k_t, negligible).

Tendon (unbonded strand): T = max(0, F_PT + (EA/L_u)(L - L0)), L the distance
between the body anchor (top centre, moving with the column's bending) and
the fixed foundation anchor (found_x, found_y below the pad surface), L0 its
value at the upright rest pose with T = F_PT, L_u = free_length or L0.
The force T along the strand acts at the body anchor.

Scattered impact loss (the "unexplained" effect): at each zero crossing of
theta whose half cycle had |theta| > 1e-4 rad, the angular velocity is
multiplied by sqrt(1 - lam_k), lam_k ~ U(0, 2 lam) from a seeded RNG: each
impact loses a random fraction of its rocking kinetic energy.

Initial state: static equilibrium at theta0 = drift on the springs, the
bending of a flexible column under gravity and the jack (a horizontal force
at the top centre that carries the overturning moment), all rates zero, X
placed so that the pivot corner is where it is in the upright pose. Released
at t = 0.

Numerics, and why they differ from a DAE with force unknowns
-----------------------------------------------------------
The spring and strand forces are explicit functions of the state (no force
unknowns, no algebraic equations): the state is only (q, q'), 6 + 2m values
whatever N is, and the springs are summed in vectorised numpy. The ODE is
stiff (the pad's vertical mode is ~1.8 kHz on the 6000 ksi grout), so it is
integrated by scipy's BDF (solve_ivp, variable order 1-5) with an analytic
Jacobian [[0, I], [M^-1 dQ/dq, M^-1 dQ/dq']] (dM/dq is left out of the
Jacobian: it is small next to the pad terms and only slows Newton, it does not
change the solution). Contact switches are handled by step-size control only
(no per-spring root finding): the forces are continuous in the state (f_n is
C0 at touchdown). Absolute tolerances are scaled per component: lengths to
1e-3 of the static penetration d_st (the pad compression is ~3e-6 in, so a
uniform atol would not resolve it), angles to that over b, rates to those
times omega_v. Winkrock's IDA/KLU DAE keeps the spring forces as unknowns and
solves them with the body each Newton step; here they are eliminated, which
is cheaper at N ~ 64 and independent in its errors (a different integrator,
error norm, spring layout, dashpot law and friction law).
"""
import json
import math
import os
import sys

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

try:
    import yaml
except ImportError:  # pragma: no cover
    yaml = None

G_UNITS = {"kip-in-s": 386.0886, "N-m-s": 9.80665}


# ---------------------------------------------------------------------------
# case reading
# ---------------------------------------------------------------------------
def read_case(path):
    """The case YAML as a dict (PyYAML from Debian's python3-yaml)."""
    with open(path) as f:
        return yaml.safe_load(f)


def body_from_case(case, g):
    """Mass, CG (body frame), I_cg, half width b, height H, depth, and the
    part list [(mass, xc, yc, icg, kind, y_bottom, y_top)] for the flexible
    lumping."""
    body = case["body"]
    parts = []
    if "rigid" in body:
        r = body["rigid"]
        m = r["mass"] if "mass" in r else r["weight"] / g
        b = r["width"] / 2.0
        xc = r.get("cg_x", 0.0)
        yc = r["cg_y"]
        if "inertia_cg" in r:
            icg = r["inertia_cg"]
        else:  # inertia_o about the -x corner
            icg = r["inertia_o"] - m * ((xc + b) ** 2 + yc ** 2)
        return dict(M=m, xc=xc, yc=yc, Icg=icg, b=b, H=r["height"],
                    depth=r.get("depth", 1.0), parts=[(m, xc, yc, icg, "rigid", 0.0, r["height"])])
    col = body["column"]
    w, H = col["width"], col["height"]
    mc = col["mass"] if "mass" in col else col["weight"] / g
    parts.append((mc, 0.0, H / 2.0, mc * (w ** 2 + H ** 2) / 12.0, "column", 0.0, H))
    for blk in body.get("blocks", []) or []:
        mb = blk["mass"] if "mass" in blk else blk["weight"] / g
        bw, bh = blk["width"], blk["height"]
        y0 = blk["bottom"]
        parts.append((mb, blk.get("x", 0.0), y0 + bh / 2.0, mb * (bw ** 2 + bh ** 2) / 12.0,
                      "block", y0, y0 + bh))
    M = sum(p[0] for p in parts)
    xc = sum(p[0] * p[1] for p in parts) / M
    yc = sum(p[0] * p[2] for p in parts) / M
    Icg = sum(p[3] + p[0] * ((p[1] - xc) ** 2 + (p[2] - yc) ** 2) for p in parts)
    return dict(M=M, xc=xc, yc=yc, Icg=Icg, b=w / 2.0, H=H, depth=col["depth"], parts=parts)


# ---------------------------------------------------------------------------
# the model
# ---------------------------------------------------------------------------
DEFAULTS = dict(
    springs=64,            # N Gauss-Legendre point springs
    zeta=0.5,              # Kelvin-Voigt damping ratio of the pad's vertical mode
    gate=0.1,              # dashpot onset over gate * d_st of penetration
    mu=None,               # friction coefficient (None: the case's pad.friction; 0: frictionless)
    v_reg=0.002,           # friction regularisation velocity [L/s]
    modulus=None,          # pad modulus override
    inclination=0.0,       # beta [rad]
    cg_x=0.0,              # CG offset [L] (added to the case's)
    left_factor=1.0, right_factor=1.0,
    alpha=None,            # Rayleigh mass-proportional [1/s] (None: the case's body.rayleigh_alpha)
    falling_c=0.0,         # MFRM falling-only rotational dashpot [F L s]
    flex_hz=0.0,           # fixed-base first-mode frequency of the column [Hz] (0: rigid)
    flex_zeta=0.02,        # modal damping of the column
    flex_nodes=4,          # column segments (each with an end and a midpoint node)
    attached_hz=0.0,       # block on a flexible connection: its frequency on the connection [Hz]
    attached_zeta=0.03,
    attached_block=0,      # which block of the case sways
    tendon_ea=None,        # override EA [F] of every strand
    tendon_prestress=None,  # override F_PT [F]
    scatter=0.0,           # mean extra fraction of the rocking KE lost per impact
    scatter_seed=1,
    drift=None,            # initial theta (None: the case's initial.drift)
    rtol=1e-6,
    atol_scale=1.0,
    max_step=np.inf,
)


class Model:
    def __init__(self, case, **opts):
        if isinstance(case, str):
            case = read_case(case)
        self.case = case
        o = dict(DEFAULTS)
        for k, v in opts.items():
            if k not in o:
                raise KeyError("unknown option " + k)
            o[k] = v
        self.o = o
        self.g = G_UNITS[case["units"]]
        bd = body_from_case(case, self.g)
        self.bd = bd
        pad = case["pad"]
        self.b = bd["b"]
        self.H = bd["H"]
        self.M = bd["M"]
        E = o["modulus"] if o["modulus"] is not None else pad["modulus"]
        depth = pad.get("depth", bd["depth"])
        self.kw = E * depth / pad["thickness"]
        beta = o["inclination"] + pad.get("inclination", 0.0)
        self.beta = beta
        self.gvec = np.array([-self.g * math.sin(beta), -self.g * math.cos(beta)])
        self.mu = o["mu"] if o["mu"] is not None else pad.get("friction", 0.0)
        self.alpha = o["alpha"] if o["alpha"] is not None else case["body"].get("rayleigh_alpha", 0.0)
        self.cf = o["falling_c"]
        self.drift = o["drift"] if o["drift"] is not None else case["initial"]["drift"]

        # springs: Gauss-Legendre nodes and weights over [-b, b]
        N = int(o["springs"])
        x, w = np.polynomial.legendre.leggauss(N)
        self.s = self.b * x
        self.w = self.b * w
        lf = o["left_factor"] * pad.get("left_factor", 1.0)
        rf = o["right_factor"] * pad.get("right_factor", 1.0)
        fac = np.where(self.s < 0, lf, rf)
        fac = np.where(self.s == 0, 0.5 * (lf + rf), fac)
        self.k = self.kw * self.w * fac
        self.omega_v = math.sqrt(self.kw * 2 * self.b / self.M)
        self.c = 2.0 * o["zeta"] * self.k / self.omega_v

        self._build_lumps()
        self._build_tendons()
        # static penetration under the weight (and the strands) at rest
        W = self.M * (-self.gvec[1])
        self.d_st = (W + sum(t["FPT"] for t in self.tendons)) / (self.kw * 2 * self.b)
        self.d_gate = max(o["gate"] * self.d_st, 1e-300)
        self._rest()
        n = self.n
        al = o["atol_scale"] * 1e-3 * self.d_st
        self.atol = np.empty(2 * n)
        self.atol[0] = 1e-3 * self.b * 1e-3 * o["atol_scale"]   # X: creep is not stiff
        self.atol[1] = al
        self.atol[2] = al / self.b
        self.atol[3:n] = al
        self.atol[n:] = self.atol[:n] * self.omega_v
        self.atol[n] = al * self.omega_v
        self.rng = np.random.default_rng(o["scatter_seed"])

    # ----- body lumps ------------------------------------------------------
    def _build_lumps(self):
        o, bd = self.o, self.bd
        cgx = o["cg_x"]
        lumps = []  # (m, X, Y, J, dof)
        self.ndof = 0
        self.Kint = np.zeros((0, 0))
        self.Cint = np.zeros((0, 0))
        self.top_dof = -1
        self.flex_info = None
        self.Jslope = self.Jss = None  # the blocks' slope coupling (flexible column)
        if o["flex_hz"] > 0 and o["attached_hz"] > 0:
            raise ValueError("flexible column and attached block together are not supported")
        if o["flex_hz"] > 0:
            self._build_flex(lumps, cgx)
        elif o["attached_hz"] > 0:
            blocks = [p for p in bd["parts"] if p[4] == "block"]
            blk = blocks[o["attached_block"]]
            mb, bx, by, bJ = blk[0], blk[1], blk[2], blk[3]
            rest = [p for p in bd["parts"] if p is not blk]
            mr = sum(p[0] for p in rest)
            xr = sum(p[0] * p[1] for p in rest) / mr
            yr = sum(p[0] * p[2] for p in rest) / mr
            Jr = sum(p[3] + p[0] * ((p[1] - xr) ** 2 + (p[2] - yr) ** 2) for p in rest)
            lumps.append((mr, xr + cgx, yr, Jr, -1))
            lumps.append((mb, bx + cgx, by, bJ, 0))
            self.ndof = 1
            om = 2 * math.pi * o["attached_hz"]
            self.Kint = np.array([[mb * om ** 2]])
            self.Cint = np.array([[2 * o["attached_zeta"] * mb * om]])
        else:
            lumps.append((bd["M"], bd["xc"] + cgx, bd["yc"], bd["Icg"], -1))
        L = np.array(lumps, dtype=float)
        self.lm, self.lX, self.lY, self.lJ = L[:, 0], L[:, 1], L[:, 2], L[:, 3]
        self.ldof = L[:, 4].astype(int)
        self.n = 3 + self.ndof
        # selection matrix lumps -> dofs
        self.P = np.zeros((len(lumps), self.ndof))
        for j, k in enumerate(self.ldof):
            if k >= 0:
                self.P[j, k] = 1.0
        self.Jsum = self.lJ.sum()

    def _build_flex(self, lumps, cgx):
        """Lumped-mass cantilever: nodes at y_k (k = 1..n) up the column axis,
        each with a lateral coordinate; blocks lumped at a node at their
        centroid height; a rigid residual lump makes M, CG, I_O exact."""
        o, bd = self.o, self.bd
        H = self.H
        col = [p for p in bd["parts"] if p[4] == "column"][0]
        mc = col[0]
        mu_l = mc / H
        nn = int(o["flex_nodes"])
        blocks = [p for p in bd["parts"] if p[4] == "block"]
        # segment ends: the base, the top and each block centroid, subdivided to ~H/nn;
        # Simpson lumping per segment (m/6 at each end, 2m/3 at the midpoint) keeps the
        # column's mass, first and second moments exact
        brk = sorted(set([0.0, H] + [p[2] for p in blocks]))
        ends = [0.0]
        for y0, y1 in zip(brk[:-1], brk[1:]):
            ns = max(1, int(round((y1 - y0) / (H / nn))))
            ends += list(np.linspace(y0, y1, ns + 1)[1:])
        grid = [0.0]
        for y0, y1 in zip(ends[:-1], ends[1:]):
            grid += [0.5 * (y0 + y1), y1]
        grid = np.array(grid)
        mg = np.zeros(len(grid))
        for i in range(0, len(grid) - 2, 2):
            ms = mu_l * (grid[i + 2] - grid[i])
            mg[i] += ms / 6
            mg[i + 1] += 2 * ms / 3
            mg[i + 2] += ms / 6
        ys = grid[1:]
        mnode = mg[1:].copy()
        Jnode = np.zeros(len(ys))
        for p in blocks:
            k = int(np.argmin(abs(ys - p[2])))
            mnode[k] += p[0]
            Jnode[k] += p[3]
            if abs(p[1]) > 1e-12:
                raise ValueError("flexible column: blocks must be centred (x = 0)")
        # residual rigid lump: the rest of the mass and of the inertia
        Mtot = bd["M"]
        mr = Mtot - mnode.sum()
        # first moments: node lumps on the axis at (0, y)
        yr = (Mtot * bd["yc"] - (mnode * ys).sum()) / mr
        xr = Mtot * bd["xc"] / mr
        IO = bd["Icg"] + Mtot * (bd["xc"] ** 2 + bd["yc"] ** 2)
        Jr = IO - (mnode * ys ** 2).sum() - Jnode.sum() - mr * (xr ** 2 + yr ** 2)
        if mr <= 0 or Jr < 0:
            raise ValueError("flexible lumping failed (mr %g, Jr %g)" % (mr, Jr))
        lumps.append((mr, xr + cgx, yr, Jr, -1))
        for k, y in enumerate(ys):
            lumps.append((mnode[k], cgx, y, Jnode[k], k))
        nd = len(ys)
        self.ndof = nd
        # flexibility of a cantilever (EI = 1), node heights ys
        F = np.empty((nd, nd))
        for i in range(nd):
            for j in range(nd):
                a, c = min(ys[i], ys[j]), max(ys[i], ys[j])
                F[i, j] = a * a * (3 * c - a) / 6.0
        K1 = np.linalg.inv(F)
        K1 = 0.5 * (K1 + K1.T)
        # a block turns with the column's slope there as well as with theta:
        # its rotation is theta - u'(y_k) (a positive u' tilts the axis
        # toward e1, clockwise), and with lateral degrees of freedom only the
        # slope is the static one of the nodal forces, u'(y_k) = G[k] K1 u,
        # G[k, j] the slope at y_k of a unit force at y_j (EI = 1):
        # y_k (2 y_j - y_k) / 2 below it, y_j^2 / 2 above. Kinetic energy
        # J_k (theta' - S_k u')^2 / 2 adds J_k S_k S_k^T to the modal block
        # of M and -J_k S_k to its theta row (constant: no convective terms)
        G = np.empty((nd, nd))
        for i in range(nd):
            for j in range(nd):
                a, c = ys[i], ys[j]
                G[i, j] = a * (2 * c - a) / 2.0 if a <= c else c * c / 2.0
        S = G @ K1
        self.Jslope = np.zeros(nd)
        self.Jss = np.zeros((nd, nd))
        for k in range(nd):
            if Jnode[k] > 0:
                self.Jslope -= Jnode[k] * S[k]
                self.Jss += Jnode[k] * np.outer(S[k], S[k])
        Mf = np.diag(mnode) + self.Jss
        from scipy.linalg import eigh
        lam, phi = eigh(K1, Mf)
        EI = (2 * math.pi * o["flex_hz"]) ** 2 / lam[0]
        self.Kint = EI * K1
        om = np.sqrt(lam * EI)
        # modal damping: C = M Phi diag(2 zeta_k om_k) Phi^T M (Phi mass-normalised),
        # zeta_k = zeta (om_k / om_1): zeta in the first mode, stiffness-proportional
        # above it (the lumped model's high modes are not physical; left lightly damped
        # they ring at kHz after every impact and hold the step size down)
        zk = o["flex_zeta"] * om / om[0]
        self.Cint = Mf @ phi @ np.diag(2 * zk * om) @ phi.T @ Mf
        self.top_dof = int(np.argmin(abs(ys - H)))
        self.flex_info = dict(EI=EI, node_y=ys.tolist(), freqs_hz=(om / 2 / math.pi).tolist(),
                              node_mass=mnode.tolist())

    # ----- tendons -----------------------------------------------------------
    def _build_tendons(self):
        o = self.o
        self.tendons = []
        for td in self.case.get("tendons", []) or []:
            if "ea" in td:
                EA = td["ea"]
            else:
                EA = td["area"] * td["modulus"]
            if o["tendon_ea"] is not None:
                EA = o["tendon_ea"]
            FPT = td["prestress"] if o["tendon_prestress"] is None else o["tendon_prestress"]
            ax, ay = td["body_x"], td["body_y"]
            adof = self.top_dof if (self.top_dof >= 0 and abs(ay - self.H) < 1e-9) else -1
            self.tendons.append(dict(ax=ax, ay=ay, adof=adof, F=np.array([td["found_x"], td["found_y"]]),
                                     FPT=FPT, EA=EA, Lu=td.get("free_length", 0.0), L0=None, k=None))

    def _anchor(self, q, t):
        X, Y, th = q[0], q[1], q[2]
        c, s = math.cos(th), math.sin(th)
        u = q[3 + t["adof"]] if t["adof"] >= 0 else 0.0
        xa = t["ax"] + u
        p = np.array([X + xa * c - t["ay"] * s, Y + xa * s + t["ay"] * c])
        # J_A rows: d p / d q  (2 x n)
        JA = np.zeros((2, self.n))
        JA[0, 0] = 1.0
        JA[1, 1] = 1.0
        JA[0, 2] = -xa * s - t["ay"] * c
        JA[1, 2] = xa * c - t["ay"] * s
        if t["adof"] >= 0:
            JA[0, 3 + t["adof"]] = c
            JA[1, 3 + t["adof"]] = s
        return p, JA

    def tendon_forces(self, q):
        """[(T, L, n, JA)] for each strand; n the unit vector anchor -> foundation."""
        out = []
        for t in self.tendons:
            p, JA = self._anchor(q, t)
            d = t["F"] - p
            L = math.hypot(d[0], d[1])
            n = d / L
            if t["L0"] is None:
                T = t["FPT"]
            else:
                T = max(0.0, t["FPT"] + t["k"] * (L - t["L0"]))
            out.append((T, L, n, JA))
        return out

    # ----- the right-hand side -------------------------------------------------
    def lump_geometry(self, q, v):
        th, thd = q[2], v[2]
        c, s = math.cos(th), math.sin(th)
        u = np.zeros(len(self.lm))
        ud = np.zeros(len(self.lm))
        if self.ndof:
            u = self.P @ q[3:]
            ud = self.P @ v[3:]
        xl = self.lX + u
        yl = self.lY
        return c, s, xl, yl, u, ud

    def mass_matrix(self, q):
        n = self.n
        c, s, xl, yl, u, ud = self.lump_geometry(q, np.zeros(n))
        m = self.lm
        Jx = -xl * s - yl * c
        Jy = xl * c - yl * s
        M = np.zeros((n, n))
        Mt = m.sum()
        M[0, 0] = M[1, 1] = Mt
        M[0, 2] = M[2, 0] = (m * Jx).sum()
        M[1, 2] = M[2, 1] = (m * Jy).sum()
        M[2, 2] = (m * (xl ** 2 + yl ** 2)).sum() + self.Jsum
        if self.ndof:
            mP = m[:, None] * self.P
            M[0, 3:] = M[3:, 0] = c * mP.sum(0)
            M[1, 3:] = M[3:, 1] = s * mP.sum(0)
            M[2, 3:] = M[3:, 2] = -(mP * yl[:, None]).sum(0)
            M[3:, 3:] = np.diag(mP.sum(0))
            if self.Jss is not None:
                M[2, 3:] += self.Jslope
                M[3:, 2] += self.Jslope
                M[3:, 3:] += self.Jss
        return M

    def pad_forces(self, q, v):
        X, Y, th = q[0], q[1], q[2]
        Xd, Yd, thd = v[0], v[1], v[2]
        c, s = math.cos(th), math.sin(th)
        si = self.s
        d = -(Y + si * s)
        dd = -(Yd + thd * si * c)
        act = d > 0
        gate = np.clip(d / self.d_gate, 0.0, 1.0)
        fe = self.k * d
        f = np.where(act, np.maximum(0.0, fe + self.c * gate * dd), 0.0)
        if self.mu > 0:
            vt = Xd - thd * si * s
            th_ = np.tanh(vt / self.o["v_reg"])
            ft = -self.mu * f * th_
        else:
            vt = th_ = None
            ft = np.zeros_like(f)
        return d, dd, act, gate, f, ft, vt, th_

    def forces(self, t, z):
        """Generalised force vector Q (everything but M q'') and its parts."""
        n = self.n
        q, v = z[:n], z[n:]
        c, s, xl, yl, u, ud = self.lump_geometry(q, v)
        m = self.lm
        thd = v[2]
        Q = np.zeros(n)
        # gravity
        gx, gy = self.gvec
        Jx = -xl * s - yl * c
        Jy = xl * c - yl * s
        Mt = m.sum()
        Q[0] += Mt * gx
        Q[1] += Mt * gy
        Q[2] += (m * (Jx * gx + Jy * gy)).sum()
        if self.ndof:
            Q[3:] += self.P.T @ (m * (c * gx + s * gy))
            # convective terms
            Q[2] += -(m * 2 * thd * ud * xl).sum()
            Q[3:] += self.P.T @ (m * thd ** 2 * xl)
            Q[3:] += -self.Kint @ q[3:] - self.Cint @ v[3:]
        # convective terms of the rigid part: -sum m J^T c_j for X, Y
        # c_j = thd^2 (-xl e1 - yl e2) + 2 thd ud e2
        cjx = thd ** 2 * (-xl * c + yl * s) + 2 * thd * ud * (-s)
        cjy = thd ** 2 * (-xl * s - yl * c) + 2 * thd * ud * c
        Q[0] -= (m * cjx).sum()
        Q[1] -= (m * cjy).sum()
        # pad
        d, dd, act, gate, f, ft, vt, th_ = self.pad_forces(q, v)
        si = self.s
        Q[0] += ft.sum()
        Q[1] += f.sum()
        Q[2] += (si * (c * f - s * ft)).sum()
        # tendons
        for (T, L, nvec, JA) in self.tendon_forces(q):
            Q += JA.T @ (T * nvec)
        # Rayleigh mass-proportional
        if self.alpha:
            Q -= self.alpha * (self.mass_matrix(q) @ v)
        # MFRM falling-only rotational dashpot
        if self.cf and q[2] * thd < 0:
            Q[2] -= self.cf * thd
        return Q

    def rhs(self, t, z):
        n = self.n
        Q = self.forces(t, z)
        M = self.mass_matrix(z[:n])
        a = np.linalg.solve(M, Q)
        return np.concatenate((z[n:], a))

    def jac(self, t, z):
        n = self.n
        q, v = z[:n], z[n:]
        Kq = np.zeros((n, n))   # dQ/dq
        Cv = np.zeros((n, n))   # dQ/dv
        th, thd = q[2], v[2]
        c, s = math.cos(th), math.sin(th)
        d, dd, act, gate, f, ft, vt, th_ = self.pad_forces(q, v)
        si = self.s
        on = act & (f > 0)
        k, cc = self.k, self.c
        dgate = np.where((d < self.d_gate) & act, 1.0 / self.d_gate, 0.0)
        fd = np.where(on, k + cc * dd * dgate, 0.0)    # df/dd
        fdd = np.where(on, cc * gate, 0.0)              # df/d(d')
        # d d/dY = -1, d d/dth = -s_i c ; d d'/dY' = -1, d d'/dth' = -s_i c, d d'/dth = thd s_i s
        df_Y = -fd
        df_th = -fd * si * c + fdd * thd * si * s
        df_Yd = -fdd
        df_thd = -fdd * si * c
        Kq[1, 1] += df_Y.sum()
        Kq[1, 2] += df_th.sum()
        Cv[1, 1] += df_Yd.sum()
        Cv[1, 2] += df_thd.sum()
        # moment sum s_i (c f - s ft)
        Kq[2, 1] += (si * c * df_Y).sum()
        Kq[2, 2] += (si * (c * df_th - s * f - c * ft)).sum()
        Cv[2, 1] += (si * c * df_Yd).sum()
        Cv[2, 2] += (si * c * df_thd).sum()
        if self.mu > 0:
            sech2 = 1.0 - th_ ** 2
            dft_f = -self.mu * th_
            dft_vt = -self.mu * f * sech2 / self.o["v_reg"]
            # vt = Xd - thd si s: dvt/dXd = 1, dvt/dthd = -si s, dvt/dth = -thd si c
            dft_Y = dft_f * df_Y
            dft_th = dft_f * df_th + dft_vt * (-thd * si * c)
            dft_Yd = dft_f * df_Yd
            dft_thd = dft_f * df_thd + dft_vt * (-si * s)
            dft_Xd = dft_vt
            Kq[0, 1] += dft_Y.sum()
            Kq[0, 2] += dft_th.sum()
            Cv[0, 0] += dft_Xd.sum()
            Cv[0, 1] += dft_Yd.sum()
            Cv[0, 2] += dft_thd.sum()
            Kq[2, 1] += (-si * s * dft_Y).sum()
            Kq[2, 2] += (-si * s * dft_th).sum()
            Cv[2, 0] += (-si * s * dft_Xd).sum()
            Cv[2, 1] += (-si * s * dft_Yd).sum()
            Cv[2, 2] += (-si * s * dft_thd).sum()
        # gravity: dQ_th/dth = sum m (dJx/dth gx + dJy/dth gy), dJ/dth = -(xl e1 + yl e2)
        c_, s_, xl, yl, u, ud = self.lump_geometry(q, v)
        m = self.lm
        gx, gy = self.gvec
        Kq[2, 2] += (m * ((-xl * c + yl * s) * gx + (-xl * s - yl * c) * gy)).sum()
        if self.ndof:
            Kq[3:, 3:] -= self.Kint
            Cv[3:, 3:] -= self.Cint
        for tdn, (T, L, nvec, JA) in zip(self.tendons, self.tendon_forces(q)):
            if T > 0:
                dL = -(nvec @ JA)        # dL/dq
                g_ = JA.T @ nvec         # dQ/dT
                Kq += np.outer(g_, dL) * tdn["k"]
        M = self.mass_matrix(q)
        if self.alpha:
            Cv -= self.alpha * M
        if self.cf and th * thd < 0:
            Cv[2, 2] -= self.cf
        Mi = np.linalg.inv(M)
        Jm = np.zeros((2 * n, 2 * n))
        Jm[:n, n:] = np.eye(n)
        Jm[n:, :n] = Mi @ Kq
        Jm[n:, n:] = Mi @ Cv
        return Jm

    # ----- statics -------------------------------------------------------------
    def static_residual(self, q):
        z = np.concatenate((q, np.zeros(self.n)))
        return self.forces(0.0, z)

    def _top_jac(self, q):
        """d(top centre x)/dq: the jack's generalised direction."""
        th = q[2]
        c, s = math.cos(th), math.sin(th)
        u = q[3 + self.top_dof] if self.top_dof >= 0 else 0.0
        jx = np.zeros(self.n)
        jx[0] = 1.0
        jx[2] = -u * s - self.H * c
        if self.top_dof >= 0:
            jx[3 + self.top_dof] = c
        return jx

    def static(self, theta, X=0.0, jack=True, iters=60):
        """Static equilibrium at rotation theta: vertical balance by bisection
        on Y, the jack force P from the moment, the bending from the modal
        rows (fixed point). Returns q, P."""
        n = self.n
        q = np.zeros(n)
        q[0], q[2] = X, theta
        P = 0.0
        for it in range(iters):
            def fy(Y):
                q[1] = Y
                return self.static_residual(q)[1]
            # bracket: no contact at Y above the lowest corner
            Yhi = self.b * abs(math.sin(theta)) + 1e-12
            Ylo = Yhi - 1.0
            while fy(Ylo) < 0:
                Ylo -= 1.0
            Y = brentq(fy, Ylo, Yhi, xtol=1e-16, rtol=1e-15, maxiter=500)
            q[1] = Y
            R = self.static_residual(q)
            jx = self._top_jac(q)
            P = -R[2] / jx[2] if jack else 0.0
            if self.ndof == 0:
                break
            # bending: -K u + (rest of Q_u, with the current u) + P jx_u = 0
            Ru = R[3:] + self.Kint @ q[3:] + P * jx[3:]
            unew = np.linalg.solve(self.Kint, Ru)
            du = np.max(abs(unew - q[3:]))
            q[3:] = unew
            if du < 1e-14 * max(1.0, np.max(abs(unew))):
                break
        return q, P

    def _rest(self):
        """Upright rest pose with the strands at F_PT; sets L0 and k of each strand."""
        q, P = self.static(0.0, jack=False)
        for t in self.tendons:
            p, JA = self._anchor(q, t)
            d = t["F"] - p
            t["L0"] = math.hypot(d[0], d[1])
            Lu = t["Lu"] if t["Lu"] > 0 else t["L0"]
            t["k"] = t["EA"] / Lu
        q, P = self.static(0.0, jack=False)
        self.q_rest = q

    def initial_state(self, theta0=None):
        th0 = self.drift if theta0 is None else theta0
        X0 = -math.copysign(1.0, th0) * self.b * (1 - math.cos(th0)) if th0 != 0 else 0.0
        q, P = self.static(th0, X=X0)
        self.jack = P
        return np.concatenate((q, np.zeros(self.n)))

    # ----- energy ----------------------------------------------------------------
    def energy(self, z):
        """Kinetic + gravity + pad springs + bending/connection + strand energy."""
        n = self.n
        q, v = z[:n], z[n:]
        M = self.mass_matrix(q)
        K = 0.5 * v @ M @ v
        c, s, xl, yl, u, ud = self.lump_geometry(q, v)
        px = q[0] + xl * c - yl * s
        py = q[1] + xl * s + yl * c
        Ug = -(self.lm * (self.gvec[0] * px + self.gvec[1] * py)).sum()
        d = -(q[1] + self.s * s)
        Up = 0.5 * (self.k * np.maximum(d, 0) ** 2).sum()
        Ui = 0.5 * q[3:] @ self.Kint @ q[3:] if self.ndof else 0.0
        Ut = 0.0
        for t, (T, L, nvec, JA) in zip(self.tendons, self.tendon_forces(q)):
            e = max(L - t["L0"], -t["FPT"] / t["k"])
            Ut += t["FPT"] * e + 0.5 * t["k"] * e * e
        return K + Ug + Up + Ui + Ut

    # ----- integration -----------------------------------------------------------
    def run(self, duration, t_eval=None, z0=None, rtol=None, method="BDF"):
        """Integrate from the initial state; returns dict(t, z) at t_eval
        (default: 1 kHz), and info (steps, CPU, impacts with scatter)."""
        if z0 is None:
            z0 = self.initial_state()
        if t_eval is None:
            t_eval = np.arange(0.0, duration + 1e-12, 1e-3)
        t_eval = np.asarray(t_eval)
        rtol = self.o["rtol"] if rtol is None else rtol
        n = self.n
        Z = np.empty((len(t_eval), 2 * n))
        t0 = 0.0
        z = np.array(z0, dtype=float)
        nfev = nsteps = 0
        losses = []
        scatter = self.o["scatter"] > 0
        amp = abs(z[2])
        # the next crossing's direction: alternate, so that a restart on the
        # crossing just found does not fire again at once
        direction = -1.0 if z[2] > 0 else 1.0
        while True:
            events = None
            if scatter:
                def ev(t, y):
                    return y[2]
                ev.terminal = True
                ev.direction = direction
                events = ev
            sol = solve_ivp(self.rhs, (t0, duration), z, method=method, jac=self.jac,
                            rtol=rtol, atol=self.atol, dense_output=True, events=events,
                            max_step=self.o["max_step"], first_step=None)
            if sol.status < 0:
                raise RuntimeError("integration failed at t = %g: %s" % (sol.t[-1], sol.message))
            nfev += sol.nfev
            nsteps += len(sol.t)
            t1 = sol.t[-1]
            sel = (t_eval >= t0) & (t_eval <= t1)
            if sel.any():
                Z[sel] = sol.sol(t_eval[sel]).T
            seg_amp = max(amp, np.max(abs(sol.y[2])))
            if sol.status == 1 and t1 < duration:
                z = sol.y[:, -1].copy()
                direction = -direction
                if seg_amp > 1e-4:
                    lam = self.rng.uniform(0.0, 2.0 * self.o["scatter"])
                    z[n + 2] *= math.sqrt(1.0 - lam)
                    losses.append(dict(t=t1, lam=lam, amp=seg_amp))
                    amp = 0.0
                else:
                    scatter = False   # half cycles below 1e-4 rad: no more losses
                t0 = t1
                continue
            break
        return dict(t=t_eval, z=Z, nfev=nfev, nsteps=nsteps, losses=losses)

    # ----- channels ----------------------------------------------------------------
    def top_disp(self, z):
        """Horizontal displacement of the top centre from the upright rest pose."""
        n = self.n
        X, th = z[:, 0], z[:, 2]
        u = z[:, 3 + self.top_dof] if self.top_dof >= 0 else 0.0
        return X + u * np.cos(th) - self.H * np.sin(th) - self.q_rest[0]

    def point_dy(self, z, x, y):
        """Vertical displacement from the upright rest pose of body point (x, y)."""
        Y, th = z[:, 1], z[:, 2]
        return (Y + x * np.sin(th) + y * np.cos(th)) - (self.q_rest[1] + y)

    def tendon_force(self, z):
        n = self.n
        return np.array([sum(T for (T, L, nv, JA) in self.tendon_forces(zz[:n])) for zz in z])

    def info(self):
        """Derived properties (for reports)."""
        bd = self.bd
        b = self.b
        xc, yc = bd["xc"] + self.o["cg_x"], bd["yc"]
        R = math.hypot(b + xc, yc)
        IO = bd["Icg"] + self.M * ((b + xc) ** 2 + yc ** 2)
        return dict(M=self.M, Icg=bd["Icg"], IO_minus_corner=IO, R=R, alpha=math.atan2(b + xc, yc),
                    xc=xc, yc=yc, b=b, H=self.H, kw=self.kw, omega_v=self.omega_v, d_st=self.d_st,
                    springs=len(self.s), flex=self.flex_info)


def main(argv):
    import argparse
    import time
    ap = argparse.ArgumentParser(description="run the bed simulator on a case")
    ap.add_argument("case")
    ap.add_argument("--duration", type=float, default=6.0)
    ap.add_argument("--set", action="append", default=[], help="option=value (sim.DEFAULTS)")
    ap.add_argument("--out", help="CSV of t, theta, top, X, Y")
    a = ap.parse_args(argv)
    opts = {}
    for kv in a.set:
        k, v = kv.split("=", 1)
        opts[k] = float(v)
    m = Model(a.case, **opts)
    t0 = time.process_time()
    r = m.run(a.duration)
    dt = time.process_time() - t0
    th = r["z"][:, 2]
    print(json.dumps(m.info(), default=float, indent=1))
    print("steps %d  rhs %d  cpu %.2f s  max|theta| last second %.3g" %
          (r["nsteps"], r["nfev"], dt, np.max(abs(th[r["t"] > a.duration - 1]))))
    if a.out:
        np.savetxt(a.out, np.column_stack((r["t"], th, m.top_disp(r["z"]), r["z"][:, 0], r["z"][:, 1])),
                   delimiter=",", header="t [s],theta [rad],top [in],X [in],Y [in]", comments="")


if __name__ == "__main__":
    main(sys.argv[1:])

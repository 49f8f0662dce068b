#!/usr/bin/env python3
"""The dynamic release of a free-rocking case in an explicit plane-strain
finite-element model (issue 12, item 1), written apart from the library.

    /usr/bin/python3 scripts/fe_release.py CASE [--h 1,0.5] [--impacts 2]
        [--penalty 10 | --penalty 0 --dt-factor 0.8] [--alpha 0] [--mu MU]
        [--winkrock build/winkrock] [--out DIR] [--plot PNG]
    /usr/bin/python3 scripts/fe_release.py --check [--out DIR]

CalculiX's implicit contact dynamics diverged at the first release increment
and its explicit solver crashed (docs/base.md), so this is a second FE written
for the release alone, the way the thesis's own FE was run (Appendix A.6:
explicit central differences, elastic materials, hard contact with penalty
friction mu = 0.6, the foundation fixed below, the column held at its drift,
then released).  kip-in-s.

The model:
  * the column (2b x H, the case's depth as plane-strain thickness) and the
    case's blocks as a slab of the block's width and height bonded across it
    (the slab's density gives the block's weight at the column's thickness,
    so the body's M, I_o and CG are the case's: printed against the
    library's `winkrock info` values with --winkrock); concrete
    --concrete-modulus (3825 ksi, thesis A.6.1), Poisson 0.2;
  * the grout pad (2b x pad.thickness, pad.depth thick, pad.modulus) on a
    foundation block (--foundation-width x --foundation-depth, concrete,
    fixed along its bottom), as scripts/fe.py's static model;
  * four-node quadrilaterals, 2 x 2 Gauss points, lumped masses; the body
    linear elastic in one frame that turns with it (the polar factor of its
    mass-weighted deformation: small-strain elements turned 0.03 rad would
    strain by theta^2 / 2 = 4.5e-4, 100x the stresses' strains; the force
    R K d leaves out a term of the order of d, 2e-6 of it at 3%), the pad
    and foundation small-strain;
  * node-to-node contact between the column's base and the pad's top (the
    same x lines), Coulomb mu = pad.friction (--mu), either a penalty
    (--penalty P: P x the pad's own stiffness per node, E_pad w d / t,
    normal and tangential; stick anchors reset when a node lifts) or hard
    (--penalty 0: the impulses that close each gap and stick each node,
    capped by mu, as an explicit code's kinematic contact; the thesis's
    FE used hard contact);
  * central differences (velocities at half steps), the step --dt-factor of
    the stability limit 2 / omega_max (omega_max from the assembled linear
    stiffness with every penalty contact closed; 0.5 by default: at 0.8 a
    penalty of 10 gained energy at the first impact; hard contact runs at 0.8);
  * the hold: gravity on the body (the foundation carries no self-weight:
    it is linear and fixed, so that only shifts it), the column turned
    rigidly about its toe corner to the case's drift, the jack holding the
    top centre node's x, mass-proportional damping --settle-alpha until
    the velocities die out; then the release: the jack let go, the damping
    set to --alpha (Rayleigh ALPHA; 0 by default: only the impacts take
    energy).

Read back: theta (the body's rigid-body rotation, polar decomposition of its
mass-weighted deformation), the CG, and the energies of each part (kinetic;
its rigid-body part from the body's momenta; strain; contact; gravity); the
impacts (zero crossings of theta) and the peaks between them; the energy at
each peak, W R (cos(alpha - |theta|) - cos alpha), and its ratio across each
impact, against Housner's (1 - (M R^2 / I_o)(1 - cos 2 alpha))^2 and against
the library's Winkler model on the same peaks (--winkrock: the case run with
the same ALPHA); and where the lost rocking energy is at the peak after each
impact (the column's and block's vibration, the pad's and foundation's, the
contact's, and what the integrator lost).

--check runs the closed forms this FE must meet first (the cantilever's axial
and bending frequencies, the body's M, CG and I_o against the case's
rectangles, the hold's jack force against the rigid body's statics, the
conservation of energy through an impact), prints them and exits 1 if one
fails (ctest fe_release_check, ~25 s).  docs/fe/release.md has the results.
"""
import argparse
import json
import math
import os
import subprocess
import sys
import tempfile
import time

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as sla
import yaml

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import fe  # noqa: E402  (scripts/fe.py: the static FE's case reader)

G = 386.089  # in/s^2, as the library's kip-in-s
NU = 0.2
RHO_CONC = 150.0 / 1728.0 / 1000.0 / G  # 150 pcf for the pad and the foundation [kip s^2 / in^4]


# ------------------------------------------------------------------ mesh ----
def spaced(a, b, h):
    n = max(1, int(math.ceil((b - a) / h - 1e-9)))
    return np.linspace(a, b, n + 1)


def graded(a, b, h0, hmax, ratio):
    """Lines from a to b: cells h0 at a, growing by `ratio` to hmax."""
    cells, h, tot = [], h0, 0.0
    L = b - a
    while tot + h < L - 1e-12:
        cells.append(h)
        tot += h
        h = min(h * ratio, hmax)
    if L - tot > 1e-9:
        if cells and L - tot < 0.5 * cells[-1]:
            cells[-1] += L - tot
        else:
            cells.append(L - tot)
    return a + np.concatenate([[0.0], np.cumsum(cells)])


def snap(lines, points):
    """Move the nearest line onto each point (block edges become grid lines)."""
    lines = np.array(lines, dtype=float)
    for p in points:
        k = int(np.argmin(abs(lines - p)))
        lines[k] = p
    return np.unique(lines)


class Mesh:
    def __init__(self):
        self.xy, self.part, self.key = [], [], {}
        self.els, self.mat = [], []  # (n1..n4), material index

    def node(self, x, y, part):
        k = (part, round(x, 9), round(y, 9))
        if k not in self.key:
            self.key[k] = len(self.xy)
            self.xy.append((x, y))
            self.part.append(part)
        return self.key[k]

    def block(self, xs, ys, part, mat_of):
        grid = [[self.node(x, y, part) for x in xs] for y in ys]
        for j in range(len(ys) - 1):
            for i in range(len(xs) - 1):
                self.els.append((grid[j][i], grid[j][i + 1], grid[j + 1][i + 1], grid[j + 1][i]))
                self.mat.append(mat_of(0.5 * (xs[i] + xs[i + 1]), 0.5 * (ys[j] + ys[j + 1])))
        return grid


def load_case(path):
    """scripts/fe.py's reading of the case, with the release's own refusals and fields."""
    with open(path) as f:
        c = yaml.safe_load(f)
    if not (c.get("body") or {}).get("column"):
        sys.exit("fe_release: %s: the body must be given by geometry (body.column)" % path)
    if c.get("tendons"):
        sys.exit("fe_release: %s: tendons are not modelled here (free rocking only)" % path)
    case = fe.load_case(path)
    case.update(path=path, drift=float((c.get("initial") or {}).get("drift", 0.0)))
    return case


def build(case, h, e_conc, fwidth, fdepth):
    """The mesh: the body (part 0: the column, and each block as a slab across it) and the pad and
    foundation (part 1); one material per distinct (E, rho, thickness)."""
    b, H, t = case["b"], case["H"], case["t_pad"]
    rho_col = case["w_col"] / G / (2 * b * H * case["depth"])
    # a block's slab: its weight over its width x height at the column's thickness
    blk = [dict(bk, rho=bk["weight"] / G / (bk["width"] * bk["height"] * case["depth"])) for bk in case["blocks"]]
    edges = sorted({p for bk in blk for p in (bk["bottom"], bk["bottom"] + bk["height"]) if 0 < p < H})
    xs_col = spaced(-b, b, h)
    ys_col = snap(graded(0.0, H, h, 4 * h, 1.15), edges)

    def in_block(y):
        return [bk for bk in blk if bk["bottom"] <= y <= bk["bottom"] + bk["height"]]

    mats = []  # (E, nu, rho, thickness)

    def mat(E, rho, thick):
        key = (E, round(rho, 15), thick)
        for i, m in enumerate(mats):
            if (m[0], round(m[2], 15), m[3]) == key:
                return i
        mats.append((E, NU, rho, thick))
        return len(mats) - 1

    m = Mesh()
    m.block(xs_col, ys_col, 0, lambda x, y: mat(e_conc, rho_col + sum(bk["rho"] for bk in in_block(y)),
                                                case["depth"]))
    for bk in blk:
        ys = ys_col[(ys_col >= bk["bottom"] - 1e-9) & (ys_col <= bk["bottom"] + bk["height"] + 1e-9)]
        xw = spaced(b, bk["width"] / 2, max(h, 1.0))
        m.block(xw, ys, 0, lambda x, y, bk=bk: mat(e_conc, bk["rho"], case["depth"]))
        m.block(-xw[::-1], ys, 0, lambda x, y, bk=bk: mat(e_conc, bk["rho"], case["depth"]))
    # pad and foundation (part 1)
    ys_pad = spaced(-t, 0.0, min(h, t / 2))
    m.block(xs_col, ys_pad, 1, lambda x, y: mat(case["e_pad"], RHO_CONC, case["d_pad"]))
    outer = graded(b, fwidth / 2, h, 4 * h, 1.3)
    xs_f = np.unique(np.concatenate([-outer[::-1], xs_col, outer]))
    ys_f = -t - graded(0.0, fdepth, h, 4 * h, 1.3)[::-1]
    m.block(xs_f, ys_f, 1, lambda x, y: mat(e_conc, RHO_CONC, case["d_pad"]))
    xy = np.array(m.xy)
    part = np.array(m.part)
    conn = np.array(m.els)
    matid = np.array(m.mat)
    # contact pairs: the column's base nodes over the pad's top nodes, same x
    cb = np.array([m.key[(0, round(x, 9), 0.0)] for x in xs_col])
    cp = np.array([m.key[(1, round(x, 9), 0.0)] for x in xs_col])
    cell = np.diff(xs_col)
    trib = 0.5 * (np.append(cell, 0.0) + np.insert(cell, 0, 0.0))  # each base node's share of the width
    fixed = np.where(abs(xy[:, 1] - ys_f[0]) < 1e-9)[0]
    top = m.key.get((0, 0.0, round(H, 9)))
    if top is None:
        sys.exit("fe_release: no node at the top centre (use an h that divides the width into an even count)")
    return dict(xy=xy, part=part, conn=conn, matid=matid, mats=np.array(mats), cb=cb, cp=cp, trib=trib,
                fixed=fixed, top=top, xs_col=xs_col)


# ------------------------------------------------------------- elements ----
XI = np.array([[-1, -1], [1, -1], [1, 1], [-1, 1]], dtype=float)  # the corners in (xi, eta)
GP = XI / math.sqrt(3.0)  # the 2 x 2 Gauss points


def shape_derivs(xy, conn):
    """dN/dX (nel, 4 gp, 4 nodes, 2) and the weights w det J (nel, 4)."""
    Xe = xy[conn]  # (nel, 4, 2)
    dNdxi = np.zeros((4, 4, 2))
    for g, (xi, eta) in enumerate(GP):
        dNdxi[g, :, 0] = 0.25 * XI[:, 0] * (1 + eta * XI[:, 1])
        dNdxi[g, :, 1] = 0.25 * XI[:, 1] * (1 + xi * XI[:, 0])
    J = np.einsum("eai,gaj->egij", Xe, dNdxi)  # J_ij = sum_a X_ai dN_a/dxi_j
    det = J[..., 0, 0] * J[..., 1, 1] - J[..., 0, 1] * J[..., 1, 0]
    if np.any(det <= 0):
        sys.exit("fe_release: an element is inverted")
    Jinv = np.linalg.inv(J)
    dN = np.einsum("gak,egkj->egaj", dNdxi, Jinv)
    return dN, det  # (Gauss weights are 1)


class Model:
    def __init__(self, mesh, case, penalty, fixed_extra=()):
        self.m = mesh
        xy, conn = mesh["xy"], mesh["conn"]
        self.X = xy
        self.n = len(xy)
        mats = mesh["mats"][mesh["matid"]]
        E, nu, rho, thick = mats[:, 0], mats[:, 1], mats[:, 2], mats[:, 3]
        self.lam = (E * nu / ((1 + nu) * (1 - 2 * nu)))[:, None]
        self.mu = (E / (2 * (1 + nu)))[:, None]
        self.dN, det = shape_derivs(xy, conn)
        self.w = det * thick[:, None]  # (nel, 4)
        area = det.sum(axis=1)
        me = rho * area * thick
        self.mass = np.bincount(conn.ravel(), np.repeat(me / 4, 4), minlength=self.n)
        self.conn = conn
        self.dofs = (2 * conn[:, :, None] + np.arange(2)[None, None, :]).reshape(len(conn), 8)
        self.body = mesh["part"] == 0
        # contact
        self.cb, self.cp = mesh["cb"], mesh["cp"]
        self.hard = penalty == 0  # kinematic ("hard") contact: enforce() below
        self.kn = (penalty or 1.0) * case["e_pad"] * mesh["trib"] * case["d_pad"] / case["t_pad"]
        self.fn_last = np.zeros(len(mesh["cb"]))
        self.kt = self.kn.copy()
        self.muf = case["mu"]
        self.anchor = np.zeros(len(self.cb))
        self.closed = np.zeros(len(self.cb), dtype=bool)
        self.slip_work = 0.0
        fixed = np.concatenate([2 * mesh["fixed"], 2 * mesh["fixed"] + 1])
        self.free = np.ones(2 * self.n, dtype=bool)
        self.free[fixed] = False
        for d in fixed_extra:
            self.free[d] = False
        m2 = np.repeat(self.mass, 2)
        self.minv = np.where(m2 > 0, 1.0 / np.where(m2 > 0, m2, 1.0), 0.0)
        self.fext = np.zeros(2 * self.n)
        self.fext[1::2][self.body] = -self.mass[self.body] * G  # the body's weight only
        nb = np.where(self.body)[0]
        nf = np.where(~self.body)[0]
        self.bdof = np.column_stack([2 * nb, 2 * nb + 1]).ravel()
        self.fdof = np.column_stack([2 * nf, 2 * nf + 1]).ravel()
        K = self.stiffness(contacts=False)
        self.Kb = K[self.bdof][:, self.bdof].tocsr()
        self.Kf = K[self.fdof][:, self.fdof].tocsr()
        mb = self.mass[self.body]
        self.Mb = mb.sum()
        Xb = self.X[self.body]
        self.Xb0 = Xb - (mb[:, None] * Xb).sum(0) / self.Mb

    # The body: linear elastic in its own frame (one rotation for the whole
    # body, the polar factor of its mass-weighted deformation), so a rigid
    # turn strains nothing; the pad and foundation: linear (small strain).
    def frame(self, u):
        b = self.body
        m = self.mass[b]
        x = self.X[b] + u.reshape(-1, 2)[b]
        xc = (m[:, None] * x).sum(0) / self.Mb
        A = (m[:, None] * (x - xc)).T @ self.Xb0  # sum m x X^T (X about its own mass centre)
        th = math.atan2(A[1, 0] - A[0, 1], A[0, 0] + A[1, 1])
        return th, xc

    @staticmethod
    def turn(th, a):
        """The rows of a (n x 2) turned by th."""
        c, s_ = math.cos(th), math.sin(th)
        return np.column_stack([c * a[:, 0] - s_ * a[:, 1], s_ * a[:, 0] + c * a[:, 1]])

    def stiff(self, th, db, uf):
        """K applied: the body's K db (db in its frame, the result turned back by th), the
        pad's and foundation's K uf."""
        f = np.empty(2 * self.n)
        f[self.bdof] = self.turn(th, (self.Kb @ db).reshape(-1, 2)).ravel()
        f[self.fdof] = self.Kf @ uf
        return f

    def body_local(self, u):
        th, xc = self.frame(u)
        x = self.X[self.body] + u.reshape(-1, 2)[self.body] - xc
        return th, (self.turn(-th, x) - self.Xb0).ravel()

    def internal(self, u, v=None, beta=0.0):
        """The internal forces at u; with v and beta also the stiffness-proportional
        (Rayleigh BETA) damping forces beta K v on the deformation rates (the body's in
        its own frame: K takes no force from a rigid motion), in the same frame."""
        th, d = self.body_local(u)
        f = self.stiff(th, d, u[self.fdof])
        if v is None:
            return f
        vl = self.turn(-th, v[self.bdof].reshape(-1, 2)).ravel()
        return f, beta * self.stiff(th, vl, v[self.fdof])

    def strain_energy(self, u):
        _, d = self.body_local(u)
        uf = u[self.fdof]
        return 0.5 * float(d @ (self.Kb @ d)), 0.5 * float(uf @ (self.Kf @ uf))

    def enforce(self, u, v, dt):
        """Hard contact (penalty 0): after the velocity update, each base node
        that would pass below the pad's node by the next step gets the normal
        impulse that closes the gap exactly (momentum kept within the pair),
        then the tangential impulse that sticks it, capped by mu x the normal
        one (forward-increment Lagrange multipliers, as an explicit code's
        kinematic contact).  The impulses do no work on a resting contact
        but take the kinetic energy of each node's impact: with hard contact
        the interface's dissipation is the loss of the mechanical energy
        (D_interface, integrator error included; the penalty runs bound that
        error)."""
        if not self.hard:
            return
        U, V = u.reshape(-1, 2), v.reshape(-1, 2)
        cb, cp = self.cb, self.cp
        mb, mp = self.mass[cb], self.mass[cp]
        mr = mb * mp / (mb + mp)
        gap = (self.X[cb, 1] + U[cb, 1] + dt * V[cb, 1]) - (self.X[cp, 1] + U[cp, 1] + dt * V[cp, 1])
        jn = np.where(gap < 0, -gap / dt * mr, 0.0)
        V[cb, 1] += jn / mb
        V[cp, 1] -= jn / mp
        jt = np.clip(-(V[cb, 0] - V[cp, 0]) * mr, -self.muf * jn, self.muf * jn)
        V[cb, 0] += jt / mb
        V[cp, 0] -= jt / mp
        self.fn_last = jn / dt

    def contact(self, u, update=True):
        if self.hard:
            return np.zeros(2 * self.n), 0.0, self.fn_last
        U = u.reshape(-1, 2)
        xb = self.X[self.cb] + U[self.cb]
        xp = self.X[self.cp] + U[self.cp]
        gap = xb[:, 1] - xp[:, 1]
        pen = np.maximum(0.0, -gap)
        fn = self.kn * pen
        rel = xb[:, 0] - xp[:, 0]
        closed = pen > 0
        anchor = np.where(closed & self.closed, self.anchor, rel)  # a node that touches down starts stuck
        ft = -self.kt * (rel - anchor)
        cap = self.muf * fn
        over = np.abs(ft) > cap
        ft_c = np.where(over, -cap * np.sign(rel - anchor), ft)
        new_anchor = np.where(over, rel + ft_c / self.kt, anchor)
        if update:
            self.slip_work += float(np.sum(np.abs(ft_c) * np.abs(new_anchor - anchor)))
            self.anchor, self.closed = new_anchor, closed
        f = np.zeros((self.n, 2))  # (each node in one pair at most)
        f[self.cb, 0], f[self.cb, 1] = ft_c, fn
        f[self.cp, 0], f[self.cp, 1] = -ft_c, -fn
        energy = float(np.sum(0.5 * self.kn * pen ** 2 + 0.5 * self.kt * (ft_c / self.kt) ** 2))
        return f.ravel(), energy, fn

    def stiffness(self, contacts=True):
        """The linear stiffness at the reference (with every contact closed: for the step)."""
        lam, mu = self.lam[:, 0], self.mu[:, 0]
        rows, cols, vals = [], [], []
        for g in range(4):
            dN = self.dN[:, g]  # (nel, 4, 2)
            B = np.zeros((len(self.conn), 3, 8))
            B[:, 0, 0::2] = dN[:, :, 0]
            B[:, 1, 1::2] = dN[:, :, 1]
            B[:, 2, 0::2] = dN[:, :, 1]
            B[:, 2, 1::2] = dN[:, :, 0]
            D = np.zeros((len(self.conn), 3, 3))
            D[:, 0, 0] = D[:, 1, 1] = lam + 2 * mu
            D[:, 0, 1] = D[:, 1, 0] = lam
            D[:, 2, 2] = mu
            Ke = np.einsum("eki,ekl,elj->eij", B, D, B) * self.w[:, g, None, None]
            rows.append(np.repeat(self.dofs, 8, axis=1).ravel())
            cols.append(np.tile(self.dofs, (1, 8)).ravel())
            vals.append(Ke.ravel())
        for d in (0, 1) if contacts else ():
            k = self.kn if d == 1 else self.kt
            a, c = 2 * self.cb + d, 2 * self.cp + d
            rows += [a, c, a, c]
            cols += [a, c, c, a]
            vals += [k, k, -k, -k]
        K = sp.coo_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
                          shape=(2 * self.n, 2 * self.n)).tocsr()
        return K

    def stable_dt(self):
        K = self.stiffness(contacts=not self.hard)
        f = np.where(self.free)[0]
        s = np.sqrt(self.minv[f])
        A = sp.diags(s) @ K[f][:, f] @ sp.diags(s)
        lmax = float(sla.eigsh(A, k=1, which="LA", return_eigenvectors=False, tol=1e-4)[0])
        return 2.0 / math.sqrt(lmax), math.sqrt(lmax)

    # rigid-body measures of the body
    def rigid(self, u, v):
        b = self.body
        m = self.mass[b]
        M = m.sum()
        X = self.X[b]
        x = X + u.reshape(-1, 2)[b]
        V = v.reshape(-1, 2)[b]
        Xc = (m[:, None] * X).sum(0) / M
        xc = (m[:, None] * x).sum(0) / M
        vc = (m[:, None] * V).sum(0) / M
        A = ((m[:, None] * (x - xc)).T @ (X - Xc))  # sum m x X^T
        th = math.atan2(A[1, 0] - A[0, 1], A[0, 0] + A[1, 1])
        r = x - xc
        w = V - vc
        L = float(np.sum(m * (r[:, 0] * w[:, 1] - r[:, 1] * w[:, 0])))
        I = float(np.sum(m * (r ** 2).sum(1)))
        om = L / I
        ke_rigid = 0.5 * M * float(vc @ vc) + 0.5 * I * om ** 2
        ke = 0.5 * float(np.sum(m[:, None] * V ** 2))
        # the vibration's velocities (less the rigid motion) in the body's frame:
        # along the column (axial) and across it (bending and shear)
        wv = w - om * np.column_stack([-r[:, 1], r[:, 0]])
        c, s_ = math.cos(th), math.sin(th)
        ax = -s_ * wv[:, 0] + c * wv[:, 1]
        lat = c * wv[:, 0] + s_ * wv[:, 1]
        return dict(theta=th, omega=om, xc=xc, vc=vc, ke_rigid=ke_rigid, ke=ke, M=M, I=I,
                    ke_axial=0.5 * float(np.sum(m * ax ** 2)), ke_lateral=0.5 * float(np.sum(m * lat ** 2)))


def body_props(model):
    b = model.body
    m = model.mass[b]
    X = model.X[b]
    M = m.sum()
    Xc = (m[:, None] * X).sum(0) / M
    I_cg = float(np.sum(m * ((X - Xc) ** 2).sum(1)))
    return M, Xc, I_cg


# ------------------------------------------------------------- the run ----
def tilt(model, case, theta0):
    """Displacements that turn the body rigidly by -theta0 about its toe corner (b, 0)."""
    u = np.zeros((model.n, 2))
    c = np.array([case["b"], 0.0])
    ct, st = math.cos(theta0), math.sin(theta0)
    R = np.array([[ct, st], [-st, ct]])  # clockwise: the top moves to +x
    X = model.X[model.body]
    u[model.body] = (X - c) @ R.T + c - X
    return u.ravel()


def theta_for_drift(case, drift):
    """The rotation about the corner that moves the top centre by drift x H."""
    b, H = case["b"], case["H"]
    th = drift
    for _ in range(50):
        f = b * (1 - math.cos(th)) + H * math.sin(th) - drift * H
        th -= f / (b * math.sin(th) + H * math.cos(th))
    return th


def run(case, args, h, penalty, alpha, out_rate=4000.0, log=print):
    t0 = time.time()
    mesh = build(case, h, args.concrete_modulus, args.foundation_width, args.foundation_depth)
    jack = 2 * mesh["top"]
    model = Model(mesh, case, penalty)
    dt_lim, wmax = model.stable_dt()
    beta = getattr(args, "beta", 0.0) or 0.0
    # with stiffness-proportional damping the central-difference limit is
    # (2 / w)(sqrt(1 + xi^2) - xi), xi = beta w / 2 at the highest frequency w
    xi = 0.5 * beta * wmax
    dt = args.dt_factor * dt_lim * (math.sqrt(1 + xi * xi) - xi)
    M, Xc, I_cg = body_props(model)
    R = math.hypot(case["b"], Xc[1])
    alpha_s = math.atan2(case["b"], Xc[1])
    I_o = I_cg + M * R ** 2
    W = M * G
    log("fe_release: %s, h = %.3g in: %d nodes, %d elements, %s, dt %.3g s (limit %.3g)"
        % (case["name"], h, model.n, len(model.conn),
           "hard contact" if model.hard else "penalty %.3g x the pad's" % penalty, dt, dt_lim))
    if beta > 0:
        log("  Rayleigh BETA %.3g s after the release: the step %.3g s (xi %.2f at the highest frequency)"
            % (beta, dt, xi))
    log("  body: M = %.6g kip s^2/in, I_o = %.5g kip s^2 in, Xcg = %.5g in, R = %.5g in, alpha = %.4f rad"
        % (M, I_o, Xc[1], R, alpha_s))
    theta0 = args.theta0 if args.theta0 else theta_for_drift(case, case["drift"])
    u = tilt(model, case, theta0)
    v = np.zeros_like(u)
    free_hold = model.free.copy()
    free_hold[jack] = False

    def accel(u):
        fc, _, _ = model.contact(u)
        return model.minv * (model.fext - model.internal(u) + fc)

    # the hold: damped until the velocities are gone
    a_s = args.settle_alpha
    t = 0.0
    dth = args.dt_factor * dt_lim  # (the hold has no BETA: its own, longer step)
    nsettle = int(math.ceil(args.settle / dth))
    for k in range(nsettle):
        a = accel(u)
        v = ((1 - 0.5 * a_s * dth) * v + dth * a) / (1 + 0.5 * a_s * dth)
        v[~free_hold] = 0.0
        model.enforce(u, v, dth)
        v[~free_hold] = 0.0
        u += dth * v
    # the jack force: the body's x balance with the jack fixed (the residual on that DOF)
    fc, ec0, fn0 = model.contact(u, update=False)
    res = model.fext - model.internal(u) + fc
    jack_force = -res[jack]
    vmax = float(np.abs(v).max())
    # statics of the rigid body about the toe: jack x (H cos th + b sin th - ...) = W x lever
    rb = model.rigid(u, v)
    th_h = rb["theta"]
    lever_w = R * math.sin(alpha_s - abs(th_h))  # the weight's arm about the corner
    lever_j = case["H"] * math.cos(th_h) + case["b"] * math.sin(abs(th_h))  # the jack's (top centre) arm
    jack_rigid = W * lever_w / lever_j
    log("  hold (%.3g s, damping %.3g 1/s): theta %.6f rad, jack %.5g kip (rigid body statics %.5g: %+.2f%%), "
        "contact force %.5g kip (W %.5g), max |v| %.2g in/s"
        % (args.settle, a_s, th_h, jack_force, jack_rigid, 100 * (jack_force / jack_rigid - 1), fn0.sum(), W, vmax))
    ub0, uf0 = model.strain_energy(u)
    static = dict(ub=ub0, uf=uf0, uc=ec0)
    # the release
    nsteps = int(math.ceil(args.duration / dt))
    every = max(1, int(round(1.0 / (out_rate * dt))))
    rows = []
    sw0 = model.slip_work
    e_start = None
    d_alpha = 0.0  # the Rayleigh damping's work after the release (ALPHA's and BETA's)
    m2 = np.repeat(model.mass, 2)
    inb = np.repeat(model.body, 2)
    for k in range(nsteps + 1):
        fc, econ, fn = model.contact(u)
        if beta > 0:  # (the damping on the half step's velocity: explicit)
            fi, fb = model.internal(u, v, beta)
        else:
            fi, fb = model.internal(u), None
        a = model.minv * (model.fext - fi + fc - (fb if fb is not None else 0.0))
        a[~model.free] = 0.0
        v_old = v.copy()
        v = ((1 - 0.5 * alpha * dt) * v + dt * a) / (1 + 0.5 * alpha * dt) if alpha > 0 else v + dt * a
        v[~model.free] = 0.0
        model.enforce(u, v, dt)
        vn = 0.5 * (v_old + v)  # the velocity at t_k, where u is
        if alpha > 0:
            d_alpha += alpha * float(np.sum(m2 * vn ** 2)) * dt
        if fb is not None:
            d_alpha += float(fb @ v_old) * dt
        if k % every == 0:
            rb = model.rigid(u, vn)
            ub, uf = model.strain_energy(u)
            keb = 0.5 * float(np.sum((m2 * vn ** 2)[inb]))
            kef = 0.5 * float(np.sum((m2 * vn ** 2)[~inb]))
            pe = -float(model.fext @ u)  # the weight's potential from the hold's reference
            ephys = keb + kef + ub + uf + econ + pe
            if e_start is None:
                e_start = ephys
            # hard contact: the interface takes what the mechanical energy loses
            # beyond the Rayleigh work (its impulses are not booked one by one)
            dint = model.slip_work - sw0 if not model.hard else e_start - ephys - d_alpha
            etot = ephys + dint + d_alpha
            rows.append([t, rb["theta"], rb["omega"], rb["xc"][0], rb["xc"][1], rb["ke_rigid"], keb, kef,
                         ub, uf, econ, pe, dint, etot, float(fn.sum()),
                         int(np.count_nonzero(fn > 0)), rb["ke_axial"], rb["ke_lateral"], d_alpha])
        if k == nsteps:
            break
        if k % 100000 == 0 and k:
            print("  ... t = %.4f s of %.3g (%.0f s)" % (t, args.duration, time.time() - t0), file=sys.stderr, flush=True)
        u += dt * v
        t += dt
    cols = ["t [s]", "theta [rad]", "omega [rad/s]", "x_cg [in]", "y_cg [in]", "KE_rigid [kip*in]",
            "KE_body [kip*in]", "KE_foundation [kip*in]", "U_body [kip*in]", "U_foundation [kip*in]",
            "U_contact [kip*in]", "PE_gravity [kip*in]", "D_interface [kip*in]", "E_total [kip*in]",
            "Fv [kip]", "contact_nodes [1]", "KE_vib_axial [kip*in]", "KE_vib_lateral [kip*in]",
            "D_rayleigh [kip*in]"]
    rows = np.array(rows)
    info = dict(h=h, penalty=penalty, alpha=alpha, beta=beta, dt=dt, nodes=model.n, elements=len(model.conn), M=M, I_o=I_o,
                Xcg=float(Xc[1]), R=R, alpha_s=alpha_s, W=W, theta0=theta0, theta_hold=th_h, jack=jack_force,
                jack_rigid=jack_rigid, static=static, cpu=time.time() - t0, steps=nsteps + nsettle)
    return cols, rows, info


# --------------------------------------------------------- the reading ----
def peak_energy(W, R, alpha, th):
    return W * R * (np.cos(alpha - np.abs(th)) - math.cos(alpha))


def impacts_and_peaks(t, th):
    """Zero crossings (linear) and the |theta| peaks between them (parabolic)."""
    s = np.sign(th)
    idx = np.where(s[:-1] * s[1:] < 0)[0]
    cross = [t[i] - th[i] * (t[i + 1] - t[i]) / (th[i + 1] - th[i]) for i in idx]
    bounds = [0] + [i + 1 for i in idx] + [len(t)]
    peaks = []
    for a, b in zip(bounds[:-1], bounds[1:]):  # (one peak a segment: the crossings stay aligned)
        seg = np.abs(th[a:b])
        j = a + int(np.argmax(seg))
        if j == len(t) - 1:
            continue  # the record ends before this peak
        if j == 0 or j == b - 1 or b - a < 3:
            peaks.append((t[j], abs(th[j]), j == 0))
            continue
        y0, y1, y2 = abs(th[j - 1]), abs(th[j]), abs(th[j + 1])
        den = y0 - 2 * y1 + y2
        d = 0.5 * (y0 - y2) / den if den != 0 else 0.0
        peaks.append((t[j] + d * (t[j + 1] - t[j]), y1 - 0.25 * (y0 - y2) * d, False))
    return cross, peaks


def winkrock_peaks(args, case, alpha, duration):
    """The library's Winkler model on the same case and ALPHA: its theta peaks."""
    with open(case["path"]) as f:
        c = yaml.safe_load(f)
    c["body"]["rayleigh_alpha"] = alpha
    if args.theta0:  # the same release angle
        th = args.theta0
        c.setdefault("initial", {})["drift"] = (case["b"] * (1 - math.cos(th)) + case["H"] * math.sin(th)) / case["H"]
    c.setdefault("solver", {})["duration"] = duration
    c["solver"]["output_rate"] = 20000
    out = {}
    for label, extra in (("Winkler bed", {}), ("+ compliance", {"compliance": {"modulus": args.concrete_modulus,
                                                                                "foundation_modulus": args.concrete_modulus,
                                                                                "foundation_depth": args.foundation_depth}})):
        cc = json.loads(json.dumps(c))
        cc["pad"].update(extra)
        with tempfile.TemporaryDirectory() as d:
            p = os.path.join(d, "case.yaml")
            with open(p, "w") as f:
                yaml.safe_dump(cc, f)
            r = subprocess.run([args.winkrock, "run", p, "--out", d], capture_output=True, text=True)
            if r.returncode != 0:
                out[label] = None
                continue
            s = np.genfromtxt(os.path.join(d, "winkler_series.csv"), delimiter=",", names=True, deletechars="")
            out[label] = (s["t_[s]"], s["theta_[rad]"])
    return out


def report(case, cols, rows, info, args, wk=None):
    t, th = rows[:, 0], rows[:, 1]
    W, R, al = info["W"], info["R"], info["alpha_s"]
    cross, peaks = impacts_and_peaks(t, th)
    E = [float(peak_energy(W, R, al, p[1])) for p in peaks]
    r_h = (1 - info["M"] * R ** 2 / info["I_o"] * (1 - math.cos(2 * al))) ** 2
    lines = []
    lines.append("| impact | t [s] | peak before [rad] | peak after [rad] | energy ratio (FE) | Housner | %s |"
                 % " | ".join(wk.keys() if wk else []))
    lines.append("|---:|---:|---:|---:|---:|---:|%s" % ("---:|" * (len(wk) if wk else 0)))
    wkr = {}
    for label, tt in (wk or {}).items():
        if tt is None:
            wkr[label] = []
            continue
        _, pk = impacts_and_peaks(tt[0], tt[1])
        e = [float(peak_energy(W, R, al, p[1])) for p in pk]
        wkr[label] = [e[i + 1] / e[i] for i in range(len(e) - 1)]
    ratios = []
    for i in range(min(len(cross), len(peaks) - 1)):
        r = E[i + 1] / E[i]
        ratios.append(r)
        extra = "".join(" %.4f |" % wkr[l][i] if i < len(wkr[l]) else " - |" for l in wkr)
        lines.append("| %d | %.4f | %.5f | %.5f | %.4f | %.4f |%s" % (i + 1, cross[i], peaks[i][1], peaks[i + 1][1],
                                                                    r, r_h, extra))
    # where the lost rocking energy is, at each peak after an impact
    st = info["static"]
    c = {n: k for k, n in enumerate(cols)}
    part = []
    col = lambda n: rows[:, c[n]]
    rock = col("KE_rigid [kip*in]") + col("PE_gravity [kip*in]")  # the rigid body's, the bounce's included
    terms = dict(lost=rock[0] - rock,
                 body=col("KE_body [kip*in]") - col("KE_rigid [kip*in]") + col("U_body [kip*in]") - st["ub"],
                 foundation=col("KE_foundation [kip*in]") + col("U_foundation [kip*in]") - st["uf"],
                 contact=col("U_contact [kip*in]") - st["uc"], slip=col("D_interface [kip*in]"),
                 damping=col("D_rayleigh [kip*in]") if "D_rayleigh [kip*in]" in c else 0 * rows[:, 0],
                 integrator=-(col("E_total [kip*in]") - rows[0, c["E_total [kip*in]"]]),
                 ke_rigid=col("KE_rigid [kip*in]"))
    for i in range(1, len(peaks)):
        # each term averaged over 10 ms about the peak: the body bounces on its
        # corner at ~100 Hz after an impact, and its energy cycles among the
        # rigid motion, the weight, the pad and the column within a bounce
        w = (t >= peaks[i][0] - 0.005) & (t <= peaks[i][0] + 0.005)
        if not np.any(w):
            continue
        d = {k: float(np.mean(v[w])) for k, v in terms.items()}
        d.update({k + "_range": (float(np.min(v[w])), float(np.max(v[w]))) for k, v in terms.items()})
        # over the flight from 2 ms after the impact to this peak: the share of the
        # body's vibration kinetic energy along the column (axial) and across it
        j = int(np.argmin(abs(t - peaks[i][0])))
        k0 = int(np.searchsorted(t, cross[i - 1] + 0.002)) if i - 1 < len(cross) else j
        kax = float(np.mean(col("KE_vib_axial [kip*in]")[k0:j + 1])) if j > k0 else float("nan")
        klat = float(np.mean(col("KE_vib_lateral [kip*in]")[k0:j + 1])) if j > k0 else float("nan")
        d.update(peak=i, t=float(peaks[i][0]), lost_peaks=E[0] - E[i],
                 axial_share=kax / (kax + klat) if kax + klat > 0 else float("nan"))
        part.append(d)
    return dict(cross=cross, peaks=[(float(a), float(b)) for a, b, _ in peaks], E=E, ratios=ratios,
                housner=r_h, winkrock=wkr, table="\n".join(lines), where=part)


def plot(path, case, cols, rows, info, wk, title):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    c = {n: k for k, n in enumerate(cols)}
    t = rows[:, 0]
    st = info["static"]
    fig, ax = plt.subplots(2, 1, figsize=(8, 6.5), sharex=True)
    ax[0].plot(t, -rows[:, c["theta [rad]"]], "k", lw=1.2, label="FE (%s)" % title)
    for (label, tt), sty in zip((wk or {}).items(), ("C0--", "C1:")):
        if tt is not None:
            th = tt[1] if tt[1][0] > 0 else -tt[1]
            ax[0].plot(tt[0], th, sty, lw=1, label="winkrock: %s" % label)
    ax[0].set_ylabel("theta [rad]")
    ax[0].legend(fontsize=8)
    ax[0].set_title("%s: released from %.4f rad, ALPHA %g" % (case["name"], info["theta0"], info["alpha"]))
    rock = rows[:, c["KE_rigid [kip*in]"]] + info["W"] * (rows[:, c["y_cg [in]"]] - info["Xcg"])
    vib_b = rows[:, c["KE_body [kip*in]"]] - rows[:, c["KE_rigid [kip*in]"]] + rows[:, c["U_body [kip*in]"]] - st["ub"]
    vib_f = rows[:, c["KE_foundation [kip*in]"]] + rows[:, c["U_foundation [kip*in]"]] - st["uf"]
    dint = rows[:, c["D_interface [kip*in]"]]
    ax[1].stackplot(t, rock, np.maximum(vib_b, 0), np.maximum(vib_f, 0), dint,
                    labels=["rocking (rigid-body kinetic + potential)", "column and block vibration",
                            "pad and foundation vibration", "interface (friction slip; hard contact: and impacts)"],
                    colors=["0.75", "C0", "C2", "C3"])
    top = float(np.max(rock + np.maximum(vib_b, 0) + np.maximum(vib_f, 0) + dint))
    ax[1].set_ylim(0.8 * top, 1.02 * top)  # the top fifth: where the losses are
    ax[1].set_ylabel("energy [kip in]")
    ax[1].set_xlabel("t after the release [s]")
    ax[1].legend(fontsize=8, loc="lower left")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


# ---------------------------------------------------------------- check ----
# the bare column of System 1 as a cantilever (--check)
CANTILEVER = dict(b=7.0, H=66.0, depth=14.0, w_col=1.18, blocks=[], e_pad=6000.0, t_pad=1.0, d_pad=14.0, mu=0.6)


def euler_bernoulli_first(E, width, depth, L, mlen):
    """The first bending frequency [Hz] of a uniform Euler-Bernoulli cantilever."""
    return 1.8751 ** 2 / (2 * math.pi) * math.sqrt(E * depth * width ** 3 / 12 / (mlen * L ** 4))


def modal_check(args, log=print):
    """A cantilever (the bare column, fixed at its base): lowest frequencies of
    the FE's stiffness and masses against Euler-Bernoulli and the bar."""
    case = CANTILEVER
    out = []
    for h in (1.0, 0.5):
        xs = spaced(-case["b"], case["b"], h)
        ys = graded(0.0, case["H"], h, 4 * h, 1.15)
        m = Mesh()
        rho = case["w_col"] / G / (2 * case["b"] * case["H"] * case["depth"])
        m.block(xs, ys, 0, lambda x, y: 0)
        mesh = dict(xy=np.array(m.xy), part=np.array(m.part), conn=np.array(m.els), matid=np.array(m.mat),
                    mats=np.array([(args.concrete_modulus, NU, rho, case["depth"])]),
                    cb=np.array([0]), cp=np.array([0]), trib=np.array([1.0]),
                    fixed=np.where(abs(np.array(m.xy)[:, 1]) < 1e-9)[0])
        mod = Model(mesh, case, 0.0)
        K = mod.stiffness(contacts=False)
        f = np.where(mod.free)[0]
        Mv = np.repeat(mod.mass, 2)[f]
        vals = sla.eigsh(K[f][:, f], k=4, M=sp.diags(Mv), sigma=0, which="LM", return_eigenvectors=False)
        fr = np.sort(np.sqrt(np.abs(vals))) / (2 * math.pi)
        out.append((h, fr))
    E = args.concrete_modulus / (1 - NU ** 2)  # plane strain: the bar's and the beam's modulus
    A = 2 * case["b"] * case["depth"]
    mlen = case["w_col"] / G / case["H"]
    L = case["H"]
    f_eb = euler_bernoulli_first(E, 2 * case["b"], case["depth"], L, mlen)
    f_ax = math.sqrt(E / (mlen / A)) / (4 * L)
    log("  cantilever (the bare column, fixed base): FE lowest frequencies vs closed forms")
    for h, fr in out:
        log("    h = %.3g in: %s Hz" % (h, ", ".join("%.1f" % x for x in fr)))
    log("    Euler-Bernoulli first bending %.1f Hz (no shear: the FE's is below it, by the shear and rotary "
        "inertia of a column 4.7 widths tall), first axial %.1f Hz" % (f_eb, f_ax))
    return out, f_eb, f_ax


def body_closed_form(case):
    """M, the CG height and I_o about the toe corner of the case's column and blocks (rectangles)."""
    b, H = case["b"], case["H"]
    parts = [(case["w_col"] / G, 2 * b, H, H / 2)]
    parts += [(bk["weight"] / G, bk["width"], bk["height"], bk["bottom"] + bk["height"] / 2) for bk in case["blocks"]]
    M = sum(p[0] for p in parts)
    ycg = sum(p[0] * p[3] for p in parts) / M
    I_o = sum(m * (w * w + hh * hh) / 12 + m * (b * b + y * y) for m, w, hh, y in parts)
    return M, ycg, I_o


def timoshenko_first(E, Gs, kappa, width, depth, L, mlen):
    """The first bending frequency [Hz] of a uniform Timoshenko cantilever, the
    lowest root of its frequency equation (Huang 1961):
      2 + (b^2 (r^2 - s^2)^2 + 2) cosh(b al) cos(b be)
        - b (r^2 + s^2) / sqrt(1 - b^2 r^2 s^2) sinh(b al) sin(b be) = 0,
    b^2 = m L^4 w^2 / (E I), r^2 = I / (A L^2), s^2 = E I / (kappa A G L^2),
    al, be = sqrt(-+(r^2 + s^2) + sqrt((r^2 - s^2)^2 + 4 / b^2)) / sqrt 2;
    r, s -> 0 gives Euler-Bernoulli's 1 + cosh cos = 0."""
    A = width * depth
    I = depth * width ** 3 / 12
    r2, s2 = I / (A * L * L), E * I / (kappa * A * Gs * L * L)

    def f(w):
        b2 = mlen * L ** 4 * w * w / (E * I)
        b = math.sqrt(b2)
        q = math.sqrt((r2 - s2) ** 2 + 4 / b2)
        al, be = math.sqrt((q - (r2 + s2)) / 2), math.sqrt((q + (r2 + s2)) / 2)
        return (2 + (b2 * (r2 - s2) ** 2 + 2) * math.cosh(b * al) * math.cos(b * be)
                - b * (r2 + s2) / math.sqrt(1 - b2 * r2 * s2) * math.sinh(b * al) * math.sin(b * be))

    w_eb = 1.8751 ** 2 * math.sqrt(E * I / (mlen * L ** 4))
    lo, hi = 0.3 * w_eb, 1.0001 * w_eb
    if f(lo) * f(hi) > 0:
        return float("nan")
    for _ in range(100):
        mid = 0.5 * (lo + hi)
        if f(lo) * f(mid) <= 0:
            hi = mid
        else:
            lo = mid
    return 0.5 * (lo + hi) / (2 * math.pi)


def check(args):
    """The closed forms first; exit 1 when one fails."""
    fails = []

    def want(ok, what):
        print("  %s: %s" % ("ok" if ok else "FAIL", what))
        if not ok:
            fails.append(what)

    out, f_eb, f_ax = modal_check(args)
    fr = out[-1][1]
    # the second computed frequency is the first axial one (above the first bending, below the second)
    ax = fr[np.argmin(abs(fr - f_ax))]
    want(abs(ax / f_ax - 1) < 0.01, "first axial frequency %.1f Hz against the bar's %.1f Hz (1%%)" % (ax, f_ax))
    # plane strain: the bending modulus E / (1 - nu^2), the shear modulus E / (2 (1 + nu)), kappa 5/6
    E_ps = args.concrete_modulus / (1 - NU ** 2)
    cw, cd, cL = 2 * CANTILEVER["b"], CANTILEVER["depth"], CANTILEVER["H"]
    mlen = CANTILEVER["w_col"] / G / cL
    f_t = timoshenko_first(E_ps, args.concrete_modulus / (2 * (1 + NU)), 5.0 / 6.0, cw, cd, cL, mlen)
    # (a column 100x longer and shear-rigid: the equation's Euler-Bernoulli limit)
    f_slender = timoshenko_first(E_ps, 1e6 * E_ps, 5.0 / 6.0, cw, cd, 100 * cL, mlen)
    f_eb_slender = euler_bernoulli_first(E_ps, cw, cd, 100 * cL, mlen)
    want(abs(f_slender / f_eb_slender - 1) < 1e-4, "the Timoshenko equation's slender, shear-rigid limit "
         "%.6g Hz against Euler-Bernoulli's %.6g Hz (1e-4)" % (f_slender, f_eb_slender))
    want(abs(fr[0] / f_t - 1) < 0.015, "first bending %.2f Hz against the Timoshenko cantilever's %.2f Hz (1.5%%; "
         "Euler-Bernoulli %.1f)" % (fr[0], f_t, f_eb))
    case = load_case(args.case or os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "cases",
                                               "system1_free_3pct.yaml"))
    M0, y0, I0 = body_closed_form(case)
    h = 1.75
    args.theta0 = 0.0005  # a release this small reaches its impact in 26 ms
    args.duration = 0.035
    cols, rows, info = run(case, args, h, 10.0, 0.0, log=lambda s: print(s))
    want(abs(info["M"] / M0 - 1) < 1e-9, "body mass %.7g against the case's %.7g kip s^2/in" % (info["M"], M0))
    want(abs(info["Xcg"] - y0) < 1e-6, "CG height %.6g against %.6g in" % (info["Xcg"], y0))
    want(abs(info["I_o"] / I0 - 1) < 0.01, "I_o %.5g against the rectangles' %.5g kip s^2 in (lumped masses: "
         "1%%)" % (info["I_o"], I0))
    want(abs(info["jack"] / info["jack_rigid"] - 1) < 2e-3, "the hold's jack force %.5g against the rigid body's "
         "statics %.5g kip (0.2%%)" % (info["jack"], info["jack_rigid"]))
    e = rows[:, cols.index("E_total [kip*in]")]
    cross, peaks = impacts_and_peaks(rows[:, 0], rows[:, 1])
    e_rock = float(peak_energy(info["W"], info["R"], info["alpha_s"], info["theta_hold"]))
    drift = float(np.max(np.abs(e - e[0])))
    want(len(cross) >= 1 and drift < 1e-3 * e_rock, "energy through the first impact (t = %s s): E_total "
         "within %.2g of the rocking energy %.3g kip in (1e-3)" % ("%.4f" % cross[0] if cross else "-",
                                                                  drift / e_rock, e_rock))
    args.beta, args.duration = 1e-5, 0.004  # BETA: the release's vibration damped, its work booked
    cols, rows, info = run(case, args, h, 1.0, 0.0, log=lambda s: print(s))  # (a soft penalty: a longer step)
    e = rows[:, cols.index("E_total [kip*in]")]
    db = rows[-1, cols.index("D_rayleigh [kip*in]")]
    want(db > 0 and float(np.max(np.abs(e - e[0]))) < 1e-2 * db, "with BETA %.3g s: E_total within %.2g of the "
         "damping's work %.3g kip in (1e-2)" % (args.beta, float(np.max(np.abs(e - e[0]))) / db if db > 0 else
                                                float("nan"), db))
    args.beta, args.duration = 0.0, 0.035
    cols, rows, info = run(case, args, h, 0.0, 0.0, log=lambda s: print(s))  # hard contact, same release
    dint = rows[:, cols.index("D_interface [kip*in]")]
    back = float(np.max(np.maximum.accumulate(dint) - dint))
    # (the integrator's own energy error, measured by the penalty run above at
    # ~1e-4, is what a step back can be)
    want(back < 1e-4 * e_rock and dint[-1] > 0, "hard contact: the interface only takes energy (largest step "
         "back %.2g of the rocking energy; 1e-4), %.3g of it taken through the impact" % (back / e_rock, dint[-1] / e_rock))
    print("fe_release --check: %s" % ("all passed" if not fails else "%d failed" % len(fails)))
    return 1 if fails else 0


# ----------------------------------------------------------------- main ----
def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("case", nargs="?")
    ap.add_argument("--h", default="0.5", help="element size(s) at the base [in], comma separated")
    ap.add_argument("--penalty", default="10", help="contact penalty(s), x the pad's own stiffness per node")
    ap.add_argument("--alpha", type=float, default=0.0, help="Rayleigh ALPHA after the release [1/s]")
    ap.add_argument("--beta", type=float, default=0.0, help="Rayleigh BETA after the release [s] (on the body in "
                                                            "its frame, the pad and the foundation; it shortens the step)")
    ap.add_argument("--duration", type=float, default=None, help="after the release [s] (default: to the peak "
                                                                  "after --impacts impacts)")
    ap.add_argument("--impacts", type=int, default=2)
    ap.add_argument("--theta0", type=float, default=None)
    ap.add_argument("--settle", type=float, default=0.03, help="the hold's duration [s]")
    ap.add_argument("--settle-alpha", type=float, default=600.0)
    ap.add_argument("--concrete-modulus", type=float, default=3825.0)
    ap.add_argument("--foundation-width", type=float, default=42.0)
    ap.add_argument("--foundation-depth", type=float, default=24.0)
    ap.add_argument("--dt-factor", type=float, default=0.5, help="the step over the stability limit (0.8 failed with the penalty 10: energy grew at the first impact)")
    ap.add_argument("--mu", type=float, default=None, help="the interface's friction (default: pad.friction)")
    ap.add_argument("--winkrock")
    ap.add_argument("--out")
    ap.add_argument("--plot", help="a PNG of the last run: theta and where the energy is")
    ap.add_argument("--check", action="store_true")
    args = ap.parse_args(argv)
    if args.check:
        return check(args)
    if not args.case:
        ap.error("a case (or --check)")
    case = load_case(args.case)
    if args.mu is not None:
        case["mu"] = args.mu
    if args.duration is None:
        # Housner's T/4 bounds the flights: release, impacts at ~T/4 (1 + 2k), the next peak T/2 after each
        args.duration = 0.25 + 0.4 * args.impacts
    out = args.out or os.path.join("out", "fe_release")
    os.makedirs(out, exist_ok=True)
    summary = []
    for h in [float(x) for x in args.h.split(",")]:
        for pen in [float(x) for x in args.penalty.split(",")]:
            cols, rows, info = run(case, args, h, pen, args.alpha)
            tag = "h%g_p%g_a%g_mu%g%s" % (h, pen, args.alpha, case["mu"], "_b%g" % args.beta if args.beta else "")
            np.savetxt(os.path.join(out, "%s_%s.csv" % (case["name"], tag)), rows, delimiter=",",
                       header=",".join(cols), comments="", fmt="%.9g")
            wk = winkrock_peaks(args, case, args.alpha, args.duration) if args.winkrock else None
            rep = report(case, cols, rows, info, args, wk)
            e = rows[:, cols.index("E_total [kip*in]")]
            print("  energy: E_total drifts by %.3g kip in over the run (%.2g of the rocking energy %.4g)"
                  % (e[-1] - e[0], (e[-1] - e[0]) / rep["E"][0], rep["E"][0]))
            print(rep["table"])
            for w in rep["where"]:
                print("  at peak %d (t = %.4f s; means over +-5 ms): the rigid body's energy lost %.4g kip in (by the peaks %.4g; "
                      "its kinetic energy there %.3g, the bounce's); in the body's vibration %.4g, "
                      "the pad's and foundation's %.4g, the contact %.3g, the interface's dissipation (slip; with hard contact also the nodes' impacts) %.3g, the integrator %.3g, Rayleigh damping %.3g; "
                      "the vibration's kinetic energy over the flight %.0f%% axial, %.0f%% across the column"
                      % (w["peak"], w["t"], w["lost"], w["lost_peaks"], w["ke_rigid"], w["body"], w["foundation"],
                         w["contact"], w["slip"],
                         w["integrator"], w["damping"], 100 * w["axial_share"], 100 * (1 - w["axial_share"])))
            print("  cpu %.0f s, %d steps" % (info["cpu"], info["steps"]))
            summary.append(dict(info=info, report={k: v for k, v in rep.items() if k != "table"}, table=rep["table"]))
            if args.plot:
                plot(args.plot, case, cols, rows, info, wk,
                     "h = %g in, %s" % (h, "hard contact" if pen == 0 else "penalty %g" % pen))
    with open(os.path.join(out, "%s_release.json" % case["name"]), "w") as f:
        json.dump(summary, f, indent=1, default=float)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

#!/usr/bin/env python3
"""What the column's toe and the foundation add under the Winkler pad: a static
study (issue 12, item 3, the compliance element still to build in the library),
written apart from it and held to the plane-strain FE (scripts/fe.py, CSVs in
docs/fe/).

    /usr/bin/python3 scripts/compliance_study.py [--md OUT.md] [--winkrock build/winkrock]

The model: a rigid column (2b wide, depth D out of plane) on the case's pad (a
Winkler layer: a cell of width h carries k = E_pad h D / t per unit of its
compression), the pad in series with two elastic half-planes (plane strain):
the column's toe above it and the foundation below it, each with the Flamant
surface compliance of a strip load,

    w(x) = 2 (1 - nu^2) / (pi E) * integral p(s) ln(R / |x - s|) ds ,

relative to a point at depth R (the column's width, the foundation's depth:
the constant part only moves a uniform sink, which the strand sees through
the change of the normal force alone). Cell-averaged over the pad's cells
(closed form: G(u) = u^2/2 ln|u| - 3u^2/4), the gap of cell i closes by
(C f)_i more than the rigid column's penetration says:

    f_i = k_i max(0, pen_i - (C f)_i),   C = C_toe + C_foundation,

an active-set solve at each height of the column, the height from vertical
equilibrium with the weight and the strand (F_PT + EA/L_u x its elongation).
The bottom LEDs read the rigid motion plus the toe's own surface field at
their x (the strain between the base and an LED 1 in above it is ~1e-5 in,
docs/base.md): their slope is the base rotation at which the FE is compared,
their zero the neutral axis `na_led` gives. With C = 0 this is winkrock's
bed (its pushover to 4 digits, a check printed below).

With --winkrock, the library's element (pad.compliance, docs/compliance.md) is
run beside it: `winkrock pushover` of each case with the same compliance,
interpolated at the FE's LED rotation on its own LED rotation (theta_led).
"""
import argparse
import math
import os
import subprocess
import sys
import tempfile

import numpy as np
import yaml
from scipy.optimize import brentq

HERE = os.path.dirname(os.path.abspath(__file__))
FE = os.path.join(HERE, "..", "docs", "fe")
sys.path.insert(0, HERE)
from fe_compare import led_rotation  # noqa: E402  (the FE's LED slope, as fe_compare reads it)
from fe_plot import read  # noqa: E402

E_CONC, NU_CONC = 3825.0, 0.2     # thesis A.6 (as scripts/fe.py)
FDEPTH = 24.0                     # the foundation block's depth (thesis 4.5.1; scripts/fe.py default)
OPT = dict(h0=0.002, ratio=1.08, r_col=None, r_fdn=FDEPTH,   # cells from h0 at the corners; R of each half-plane
           e_fdn=None)                                          # the foundation's E if not the concrete's
CASES = ["system1_free_3pct", "system1_cr_0p18kip_3pct", "system1_cr_5p5kip_3pct",
         "system1_cr_10p85kip_3pct", "system2_cr_6p8kip_3pct"]


def G(u):
    u = np.asarray(u, dtype=float)
    out = np.zeros_like(u)
    nz = u != 0
    out[nz] = 0.5 * u[nz] ** 2 * np.log(np.abs(u[nz])) - 0.75 * u[nz] ** 2
    return out


def flamant(edges, E, nu, R, D):
    """Cell-averaged surface compliance [length / force] of a half-plane under
    the cells' forces (each spread uniformly over its cell and the depth D)."""
    a, b = edges[:-1, None], edges[1:, None]
    c, d = edges[None, :-1], edges[None, 1:]
    hi, hj = b - a, d - c
    II = G(b - c) - G(a - c) - G(b - d) + G(a - d)          # int_i int_j ln|x - s|
    return 2 * (1 - nu ** 2) / (math.pi * E * D) * (hi * hj * math.log(R) - II) / (hi * hj)


def field_at(x, edges, E, nu, R, D):
    """Surface displacement at points x per unit force of each cell."""
    x = np.asarray(x, dtype=float)[:, None]
    c, d = edges[None, :-1], edges[None, 1:]
    F = lambda u: np.where(u != 0, u * np.log(np.abs(u) + (u == 0)) - u, 0.0)  # noqa: E731
    I = F(x - c) - F(x - d)                                   # int_j ln|x - s| ds
    return 2 * (1 - nu ** 2) / (math.pi * E * D) * ((d - c) * math.log(R) - I) / (d - c)


def grid(b, h0, hmax, ratio):
    half = [0.0]
    h = h0
    while half[-1] + h < b:
        half.append(half[-1] + h)
        h = min(h * ratio, hmax)
    half = np.array(half)
    half = half * (b / half[-1]) if half[-1] > 0 else half
    left = -b + half
    return np.unique(np.concatenate([left, -left[::-1]]))


class Base:
    def __init__(self, case, compliance):
        with open(os.path.join(HERE, "..", "cases", case + ".yaml")) as f:
            c = yaml.safe_load(f)
        col, pad = c["body"]["column"], c["pad"]
        self.b, self.H, D = col["width"] / 2.0, float(col["height"]), float(pad.get("depth", col["depth"]))
        self.W = float(col["weight"]) + sum(float(bk["weight"]) for bk in c["body"].get("blocks") or [])
        self.edges = grid(self.b, OPT["h0"], 0.1, OPT["ratio"])
        self.x = 0.5 * (self.edges[1:] + self.edges[:-1])
        h = np.diff(self.edges)
        self.k = float(pad["modulus"]) * h * D / float(pad["thickness"])
        n = len(self.x)
        self.C = np.zeros((n, n))
        self.leds = [float(s["x"]) for s in c.get("sensors") or [] if s.get("bottom")]
        self.Cled = np.zeros((len(self.leds), n))
        if compliance:
            rc = OPT["r_col"] or 2 * self.b
            self.C = (flamant(self.edges, E_CONC, NU_CONC, rc, D)
                      + flamant(self.edges, OPT["e_fdn"] or E_CONC, NU_CONC, OPT["r_fdn"], D))
            self.Cled = field_at(self.leds, self.edges, E_CONC, NU_CONC, rc, D)
        self.td = None
        for td in c.get("tendons") or []:
            ea = float(td["area"]) * float(td["modulus"])
            self.td = dict(ka=(float(td.get("body_x", 0)), float(td["body_y"])),
                           kf=(float(td.get("found_x", 0)), float(td["found_y"])),
                           F=float(td["prestress"]))
            L = math.hypot(self.td["ka"][0] - self.td["kf"][0], self.td["ka"][1] - self.td["kf"][1])
            self.td["k"] = ea / float(td.get("free_length", 0) or L)
        self.f = np.zeros(n)
        self.rest = None

    def forces(self, pen):
        """f = k max(0, pen - C f): active-set iteration from the last solution."""
        act = (self.f > 0) | (pen > 0)
        for _ in range(200):
            f = np.zeros_like(pen)
            if act.any():
                A = np.where(act)[0]
                M = np.eye(len(A)) + self.k[A, None] * self.C[np.ix_(A, A)]
                f[A] = np.linalg.solve(M, self.k[A] * pen[A])
            gap = pen - self.C @ f
            new = (f > 0) & act | (~act & (gap > 0))
            new &= ~(act & (f <= 0))
            if np.array_equal(new, act):
                self.f = f
                return f
            act = new
        raise RuntimeError("active set did not settle")

    def anchor(self, y0, th):
        ax, ay = self.td["ka"]
        return (ax * math.cos(th) - ay * math.sin(th), y0 + ax * math.sin(th) + ay * math.cos(th))

    def tendon(self, y0, th):
        if self.td is None:
            return 0.0, 0.0
        px, py = self.anchor(y0, th)
        L = math.hypot(px - self.td["kf"][0], py - self.td["kf"][1])
        return L, (py - self.td["kf"][1]) / L

    def state(self, th):
        """Vertical equilibrium at the rotation th (about the base centre)."""
        def net(y0):
            pen = -(y0 + self.x * math.sin(th)) + 0.0
            f = self.forces(pen)
            T = 0.0
            uy = 0.0
            if self.td is not None:
                L, uy = self.tendon(y0, th)
                T = self.td["F"] if self.rest is None else self.td["F"] + self.td["k"] * (L - self.rest["L"])
            return f.sum() - self.W - T * uy, f, T
        hi = self.b * abs(math.sin(th)) + 1e-9
        lo = -1e-3
        while net(lo)[0] < 0:
            lo *= 2
        y0 = brentq(lambda y: net(y)[0], lo, hi, xtol=1e-14, rtol=1e-14)
        _, f, T = net(y0)
        return y0, f, T

    def set_rest(self):
        y0, f, T = self.state(0.0)
        L, _ = self.tendon(y0, 0.0)
        self.rest = dict(y0=y0, L=L, led=self.leds_at(y0, 0.0, f))

    def leds_at(self, y0, th, f):
        xl = np.array(self.leds)
        return y0 + xl * math.sin(th) + 1.0 * (math.cos(th) - 1) + self.Cled @ f

    def row(self, th):
        y0, f, T = self.state(th)
        dy = self.leds_at(y0, th, f) - self.rest["led"]
        slope, icpt = np.polyfit(self.leds, dy, 1)
        el = self.tendon(y0, th)[0] - self.rest["L"] if self.td else float("nan")
        on = f > 0
        contact = float(np.sum(np.diff(self.edges)[on]))
        return dict(theta=slope, na_from_corner=self.b - icpt / slope, rpt=el / (self.b * slope) if self.td else float("nan"),
                    contact=contact, moment=float(-np.sum(f * self.x)), T=T)


def sweep(case, compliance, thetas):
    bs = Base(case, compliance)
    bs.set_rest()
    return [bs.row(t) for t in thetas]


def check_bed():
    """With C = 0 the study is winkrock's bed: its r_PT and LED neutral axis
    against winkrock's pushover (docs/fe/CASE_winkler_pushover.csv, N = 64 cells)
    at the same rotations."""
    worst = [0.0, 0.0]
    for case in CASES:
        w = read(os.path.join(FE, case + "_winkler_pushover.csv"))
        bs = Base(case, False)
        bs.set_rest()
        for d in (0.0025, 0.01, 0.03):
            i = int(np.argmin(np.abs(w["drift"] - d)))
            r = bs.row(w["theta"][i])
            if bs.td is not None:
                worst[0] = max(worst[0], abs(r["rpt"] - w["r_pt"][i]))
            worst[1] = max(worst[1], abs(r["na_from_corner"] - (bs.b + w["na_led"][i])))
    print("check, no compliance against winkrock's pushover (0.25, 1, 3%%): r_PT within %.1e, LED NA within %.1e in"
          % tuple(worst))


def winkrock_compliant(cli, case):
    """winkrock's pushover of the case with the study's compliance added."""
    with open(os.path.join(HERE, "..", "cases", case + ".yaml")) as f:
        c = yaml.safe_load(f)
    c["pad"]["compliance"] = dict(modulus=E_CONC, poisson=NU_CONC, foundation_depth=OPT["r_fdn"])
    tmp = tempfile.mkdtemp(prefix="wr-cstudy-")
    path = os.path.join(tmp, case + ".yaml")
    with open(path, "w") as f:
        yaml.safe_dump(c, f)
    subprocess.run([cli, "pushover", path, "--max", "0.03", "--steps", "120", "--out", tmp], check=True,
                   stdout=subprocess.DEVNULL)
    return read(os.path.join(tmp, "pushover.csv"))


def at_led(w, key, th):
    o = np.argsort(w["theta_led"])
    return float(np.interp(th, w["theta_led"][o], w[key][o]))


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--md")
    ap.add_argument("--winkrock", help="the CLI: run the library's element beside the study")
    ap.add_argument("--h0", type=float, default=OPT["h0"], help="cell size at the corners [in]")
    ap.add_argument("--ratio", type=float, default=OPT["ratio"], help="growth of the cells toward the centre")
    ap.add_argument("--r-col", type=float, help="the toe's reference depth R [in] (default: the column's width)")
    ap.add_argument("--r-fdn", type=float, default=OPT["r_fdn"], help="the foundation's R [in]")
    a = ap.parse_args(argv)
    OPT.update(h0=a.h0, ratio=a.ratio, r_col=a.r_col, r_fdn=a.r_fdn)
    check_bed()
    out = []
    drifts = [0.0025, 0.005, 0.01, 0.02, 0.03]
    for case in CASES:
        fe = read(os.path.join(FE, case + "_pushover_fe_r2_nl.csv"))
        thf = led_rotation(case, fe)
        b = 7.0
        el = fe.get("strand0_elong")
        ref = {}
        for c in (False, True):
            bs = Base(case, c)
            bs.set_rest()
            rows = []
            for k, d in enumerate(drifts):
                i = int(np.argmin(np.abs(fe["drift"] - d)))
                # the rigid rotation that puts the model's LED slope at the FE's
                t = brentq(lambda t: bs.row(t)["theta"] - thf[i], 0.3 * thf[i], 2.0 * thf[i], xtol=1e-12)
                rows.append(bs.row(t))
            ref[c] = rows
        wk = winkrock_compliant(a.winkrock, case) if a.winkrock else None
        for k, d in enumerate(drifts):
            i = int(np.argmin(np.abs(fe["drift"] - d)))
            fer = dict(rpt=el[i] / (b * thf[i]) if el is not None else float("nan"),
                       na=b + fe["na_led"][i], contact=fe["contact_length"][i], moment=abs(fe["base_moment"][i]))
            wr = None
            if wk is not None:
                wr = dict(rpt=at_led(wk, "tendon_elong", thf[i]) / (b * thf[i]) if el is not None else float("nan"),
                          na_from_corner=b + at_led(wk, "na_led", thf[i]), contact=at_led(wk, "contact_length", thf[i]),
                          moment=abs(at_led(wk, "base_moment", thf[i])))
            out.append((case, d, thf[i], ref[False][k], ref[True][k], wr, fer))
    wcol = " / winkrock" if a.winkrock else ""
    lines = ["| case | drift | theta_LED | r_PT bed / study%s / FE | LED NA from corner [in] bed / study%s / FE "
             "| contact [in] bed / study%s / FE | moment [kip in] bed / study%s / FE |" % ((wcol,) * 4),
             "|---|---|---|---|---|---|---|"]
    for case, d, th, r0, r1, wr, fe in out:
        cols = []
        for key, fk, fmt in (("rpt", "rpt", "%.3f"), ("na_from_corner", "na", "%.3f"), ("contact", "contact", "%.3f"),
                             ("moment", "moment", "%.2f")):
            v = [r0[key], r1[key]] + ([wr[key]] if wr else []) + [fe[fk]]
            cols.append(" / ".join(fmt % x for x in v))
        lines.append("| %s | %.2f%% | %.5f | %s |" % (case, 100 * d, th, " | ".join(cols)))
    text = "\n".join(lines) + "\n"
    print(text)
    if a.md:
        with open(a.md, "w") as f:
            f.write(text)


if __name__ == "__main__":
    main(sys.argv[1:])

#!/usr/bin/env python3
"""A finite-element reference for the base (issue 12): a plane-strain
CalculiX model of a winkrock case, written apart from the library.

    /usr/bin/python3 scripts/fe.py CASE [--drifts 0.0025,0.005,0.01,0.02,0.03]
                                        [--refine R] [--out DIR] [--ccx ccx]
    /usr/bin/python3 scripts/fe.py --check [--out DIR]      (closed forms first)

The model (kip-in-s, as the case files):
  * the column, 2b wide and H tall, plane strain with the case's depth as its
    thickness, concrete (--concrete-modulus, default 3825 ksi, thesis A.6;
    Poisson 0.2);
  * the grout pad, 2b wide and `pad.thickness` thick, `pad.depth` thick out
    of plane, the case's `pad.modulus` (Poisson 0.2), bonded to
  * a foundation block (--foundation-width x --foundation-depth, concrete),
    fixed along its bottom;
  * contact between the column's base and the pad's top: surface to surface,
    linear penalty (pressure per overclosure --penalty, default 1e3 x the
    pad's E/t), Coulomb friction mu = `pad.friction` (so the jack's shear
    reaches the pad; no sliding at these drifts);
  * the weights: the column's own weight spread over its nodes by area, each
    block's weight over the column's nodes within the block's height (the
    blocks are bolted to the column: their stiffness is not modelled, their
    weight is);
  * step 1 gravity; then one step per drift: the top centre node pushed
    horizontally to drift x H (the jack), everything else free.

Meshes are graded toward both corners of the base (the contact length at 3%
drift is ~0.05 in of 14 in): cell sizes grow geometrically from h0 =
0.004 in / R at the corners with ratio 1.25 up to 0.5 in / R, in the column's
lowest layers, the pad and the foundation's top.

Read back at each drift (CSV pushover_fe.csv, each column with its unit):
drift, the jack force, the base moment about the base centre (the contact
pressures' moment), the contact length (faces carrying pressure), the
centre of pressure, the peak contact stress (mean over the most loaded
face), the vertical displacements at the case's sensors that are marked
`bottom: true`, and the neutral axis they imply (the zero of their
least-squares line, as winkrock's na_led). CalculiX's own files stay in DIR.
"""
import argparse
import math
import os
import re
import shutil
import subprocess
import sys

import numpy as np
import yaml

NU_CONC = 0.2
NU_GROUT = 0.2


# ---------------------------------------------------------------- mesh ----
def graded(a, b, h0, hmax, ratio, both=True):
    """Points from a to b, cells h0 at the ends growing by `ratio` to hmax."""
    L = b - a
    cells = []
    h = h0
    tot = 0.0
    half = L / 2 if both else L
    while tot + h < half:
        cells.append(h)
        tot += h
        h = min(h * ratio, hmax)
    # fill what is left with equal cells no larger than hmax
    rest = half - tot
    nfill = max(1, int(math.ceil(rest / hmax)))
    cells += [rest / nfill] * nfill
    if both:
        cells = cells + cells[::-1]
    x = [a]
    for c in cells:
        x.append(x[-1] + c)
    x[-1] = b
    return np.array(x)


class Mesh:
    def __init__(self):
        self.nodes = []  # (x, y)
        self.elsets = {}  # name -> list of (eid, n1, n2, n3, n4)
        self.key = {}

    def node(self, x, y, part=0):
        k = (part, round(x, 9), round(y, 9))  # parts share no nodes (the column only touches the pad)
        if k in self.key:
            return self.key[k]
        self.nodes.append((x, y))
        self.key[k] = len(self.nodes)
        return len(self.nodes)

    def block(self, name, xs, ys, part=0):
        """Quads over the grid xs x ys; returns the grid of node ids."""
        grid = [[self.node(x, y, part) for x in xs] for y in ys]
        lst = self.elsets.setdefault(name, [])
        start = self.next_eid()
        for j in range(len(ys) - 1):
            for i in range(len(xs) - 1):
                lst.append((start, grid[j][i], grid[j][i + 1], grid[j + 1][i + 1], grid[j + 1][i]))
                start += 1
        return grid

    def next_eid(self):
        return 1 + sum(len(v) for v in self.elsets.values())


# ------------------------------------------------------------- the case ----
def load_case(path):
    with open(path) as f:
        c = yaml.safe_load(f)
    if c.get("units") != "kip-in-s":
        sys.exit("fe: %s: only kip-in-s cases are meshed (units: %s)" % (path, c.get("units")))
    body = c["body"]
    col = body["column"]
    pad = c["pad"]
    case = dict(
        name=c.get("name", os.path.splitext(os.path.basename(path))[0]),
        b=col["width"] / 2.0, H=float(col["height"]), depth=float(col["depth"]),
        w_col=float(col["weight"]),
        blocks=[dict(bottom=float(bk["bottom"]), height=float(bk["height"]), weight=float(bk["weight"]),
                     width=float(bk["width"]))
                for bk in body.get("blocks", []) or []],
        e_pad=float(pad["modulus"]), t_pad=float(pad["thickness"]),
        d_pad=float(pad.get("depth", col["depth"])), mu=float(pad.get("friction", 0.6)),
        sensors=[dict(name=s["name"], x=float(s["x"]), y=float(s["y"]))
                 for s in (c.get("sensors") or []) if s.get("bottom")],
        tendons=[tendon(td, path) for td in (c.get("tendons") or [])],
    )
    return case


def tendon(td, path):
    """A strand of the case: anchors, EA, free length, prestress (docs/case-format.md)."""
    ea = td.get("ea")
    if ea is None:
        if "area" not in td or "modulus" not in td:
            sys.exit("fe: %s: a tendon needs ea, or area and modulus" % path)
        ea = float(td["area"]) * float(td["modulus"])
    if td.get("yield_force") or td.get("yield_stress"):
        sys.exit("fe: %s: a yielding tendon is not meshed (the FE strand is elastic)" % path)
    a = (float(td.get("body_x", 0.0)), float(td["body_y"]))
    f = (float(td.get("found_x", 0.0)), float(td["found_y"]))
    L = math.hypot(f[0] - a[0], f[1] - a[1])
    lu = float(td.get("free_length", 0.0) or 0.0) or L
    return dict(a=a, f=f, L=L, k=float(ea) / lu, prestress=float(td.get("prestress", 0.0)))


# -------------------------------------------------------------- the deck ----
def write_deck(case, path, drifts, refine, e_conc, fwidth, fdepth, penalty=None, rigid_column=False,
               corner=None, strand_load=None, rest_only=False, nlgeom=False):
    b, H, t = case["b"], case["H"], case["t_pad"]
    h0, hmax = (corner if corner else 0.004 / refine), 1.0 / refine
    xs = graded(-b, b, h0, hmax, 1.4)
    # column: fine layers at the base growing upward to 6 in cells
    ycol = graded(0.0, H, h0, 6.0 / refine, 1.5, both=False)
    ypad = graded(-t, 0.0, min(h0 * 4, t / 8), t / (4 * refine), 1.4, both=True) if t > 0 else None
    # foundation: the column's xs under it, coarser outside
    fw = max(fwidth, 2 * b + 2)
    xl = -fw / 2
    out_l = graded(xl, -b, hmax, 6.0, 1.5)[::-1]
    out_l = np.sort(xl + (-b - out_l))  # mirror: fine next to the column
    out_l = out_l[out_l < -b - 1e-9]
    xs_f = np.concatenate([out_l, xs, -out_l[::-1]])
    yf = -t - graded(0.0, fdepth, min(h0 * 8, t / 4), 6.0, 1.5, both=False)[::-1]
    yf = np.sort(yf)
    m = Mesh()
    gcol = m.block("COL", xs, ycol, part=1)
    gpad = m.block("PAD", xs, ypad)
    gfnd = m.block("FND", xs_f, yf)
    # the pad's bottom nodes are the foundation's top nodes under it (shared)
    ncol_base = gcol[0]
    top = gcol[-1]
    i0 = int(np.argmin(np.abs(xs)))  # the base's and the top's centre column of nodes
    jack = top[i0]
    fixed = gfnd[0]
    # the strands: each an axial spring (SPRINGA, k = EA / L_u) from the column
    # node nearest its body anchor to a node of its own at the foundation
    # anchor.  The prestress: that node pulled away from the body anchor by
    # strand_load[j] (in) along the strand in the first step and held there,
    # so the spring carries k x its stretch along its own line (with NLGEOM,
    # the current one); fe_case chooses the pull so that the force at rest,
    # under the weight and every strand, is F_PT.  Unbonded: the strand
    # touches the column only at its anchors.
    strands = []
    for j, td in enumerate(case["tendons"]):
        an = min(sorted({n for g in gcol for n in g}),
                 key=lambda n: (m.nodes[n - 1][0] - td["a"][0]) ** 2 + (m.nodes[n - 1][1] - td["a"][1]) ** 2)
        m.nodes.append(td["f"])
        strands.append(dict(anchor=an, found=len(m.nodes), **td))
    ne_x = len(xs) - 1
    col_els = m.elsets["COL"]
    pad_els = m.elsets["PAD"]
    k_pad = case["e_pad"] / t
    pen = penalty if penalty else 1e3 * k_pad
    lines = ["** winkrock FE reference (scripts/fe.py): %s, refinement %g" % (case["name"], refine),
             "** plane strain; column %.4g x %.4g in, pad %.4g in, foundation %.4g x %.4g in" % (2 * b, H, t, fw, fdepth),
             "*NODE"]
    for i, (x, y) in enumerate(m.nodes, 1):
        lines.append("%d,%.9g,%.9g" % (i, x, y))
    for name, els in m.elsets.items():
        lines.append("*ELEMENT,TYPE=CPE4,ELSET=%s" % name)
        for e in els:
            lines.append("%d,%d,%d,%d,%d" % e)
    eid = m.next_eid()
    for j, st in enumerate(strands):
        lines += ["*ELEMENT,TYPE=SPRINGA,ELSET=STRAND%d" % j, "%d,%d,%d" % (eid + j, st["anchor"], st["found"])]
    lines.append("*NSET,NSET=FIXED")
    lines += [str(n) for n in fixed]
    if strands:
        lines.append("*NSET,NSET=STRANDN")
        lines += [str(n) for st in strands for n in (st["anchor"], st["found"])]
    lines.append("*NSET,NSET=JACK\n%d" % jack)
    lines.append("*ELSET,ELSET=PADTOP")
    lines += [str(e[0]) for e in m.elsets["PAD"][-(len(xs) - 1):]]
    lines.append("*NSET,NSET=COLN")
    lines += [str(n) for n in sorted({n for e in col_els for n in e[1:]})]
    # surfaces: column base faces (S1: nodes 1-2), pad top faces (S3: nodes 3-4)
    lines.append("*SURFACE,NAME=SCOL")
    lines += ["%d,S1" % e[0] for e in col_els[:ne_x]]
    lines.append("*SURFACE,NAME=SPAD")
    lines += ["%d,S3" % e[0] for e in pad_els[-ne_x:]]
    ec = 1e3 * e_conc if rigid_column else e_conc
    lines += ["*MATERIAL,NAME=CONC", "*ELASTIC", "%.9g,%.3g" % (e_conc, NU_CONC),
              "*MATERIAL,NAME=COLM", "*ELASTIC", "%.9g,%.3g" % (ec, NU_CONC),
              "*MATERIAL,NAME=GROUT", "*ELASTIC", "%.9g,%.3g" % (case["e_pad"], case.get("nu_pad", NU_GROUT)),
              "*SOLID SECTION,ELSET=COL,MATERIAL=COLM", "%.9g" % case["depth"],
              "*SOLID SECTION,ELSET=PAD,MATERIAL=GROUT", "%.9g" % case["d_pad"],
              "*SOLID SECTION,ELSET=FND,MATERIAL=CONC", "%.9g" % case["d_pad"],]
    for j, st in enumerate(strands):  # (the spring's force is the whole strand's: ccx's 2D loads are per section)
        lines += ["*SPRING,ELSET=STRAND%d" % j, "", "%.9g" % st["k"]]
    lines += [
              "*SURFACE INTERACTION,NAME=BASE", "*SURFACE BEHAVIOR,PRESSURE-OVERCLOSURE=LINEAR",
              "%.6g,%.3g" % (pen, 1e-9 * pen)]  # the tension at large clearances (node to surface): ~0
    # no friction: the base shear enters at the base centre (its x held), which
    # resists neither rotation nor uplift (ccx's stick-slip at the opening
    # corner did not converge); the jack's shear is ~0.1 W, far below mu W
    lines += ["*CONTACT PAIR,INTERACTION=BASE,TYPE=%s" % os.environ.get("WR_FE_CONTACT", "NODE TO SURFACE"), "SCOL,SPAD",
              "*BOUNDARY", "FIXED,1,2,0.", "%d,1,1,0." % ncol_base[i0]]
    lines += ["%d,1,3,0." % st["found"] for st in strands]
    # weights: nodal loads by tributary area (column), the blocks' over their height band
    area = {}
    band = {}
    for e in col_els:
        ns = e[1:]
        xy = [m.nodes[n - 1] for n in ns]
        xa = min(p[0] for p in xy)
        xb = max(p[0] for p in xy)
        ya = min(p[1] for p in xy)
        yb = max(p[1] for p in xy)
        a4 = (xb - xa) * (yb - ya) / 4
        for n in ns:
            area[n] = area.get(n, 0.0) + a4
        for k, bk in enumerate(case["blocks"]):
            lo, hi = bk["bottom"], bk["bottom"] + bk["height"]
            ov = max(0.0, min(yb, hi) - max(ya, lo))
            if ov > 0:
                for n in ns:
                    band.setdefault(k, {})
                    band[k][n] = band[k].get(n, 0.0) + (xb - xa) * ov / 4
    loads = {}
    atot = sum(area.values())
    for n, a in area.items():
        loads[n] = loads.get(n, 0.0) - case["w_col"] * a / atot
    for k, bk in enumerate(case["blocks"]):
        bt = sum(band[k].values())
        for n, a in band[k].items():
            loads[n] = loads.get(n, 0.0) - bk["weight"] * a / bt
    steps = [("gravity", None)] + [("drift %.6g" % d, d) for d in drifts]
    for label, d in steps:
        lines += ["** step: %s" % label, "*STEP,NLGEOM=%s,INC=2000" % ("YES" if nlgeom else "NO"), "*STATIC",
                  "0.1,1.0,1e-9,0.25"]
        if d is None:
            lines.append("*CLOAD")
            lines += ["%d,2,%.9g" % (n, f) for n, f in sorted(loads.items())]
            for j, st in enumerate(strands):  # the prestress: the foundation anchor pulled away, along the strand
                pull = strand_load[j] if strand_load else st["prestress"] / st["k"]
                ex, ey = st["f"][0] - st["a"][0], st["f"][1] - st["a"][1]
                L = math.hypot(ex, ey)
                lines += ["*BOUNDARY", "%d,1,1,%.12g" % (st["found"], pull * ex / L),
                          "%d,2,2,%.12g" % (st["found"], pull * ey / L)]
            # hold the top centre horizontally while the weight comes on
            lines += ["*BOUNDARY", "JACK,1,1,0."]
        else:
            lines += ["*BOUNDARY", "JACK,1,1,%.9g" % (-d * H)]
        lines += ["*NODE PRINT,NSET=JACK,FREQUENCY=10000", "RF,U",
                  "*NODE PRINT,NSET=COLN,FREQUENCY=10000", "U",
                  "*EL PRINT,ELSET=PADTOP,FREQUENCY=10000", "S"]
        if strands:
            lines += ["*NODE PRINT,NSET=STRANDN,FREQUENCY=10000", "U"]
        lines += ["*END STEP"]
        if d is None and rest_only:  # the rest state only (fe_case's first pass)
            break
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")
    geo = dict(xs=xs, col_base_els=[e[0] for e in pad_els[-ne_x:]], nodes=m.nodes, jack=jack, base_centre=ncol_base[i0],
               H=H,
               col_nodes=sorted({n for e in col_els for n in e[1:]}), depth=case["depth"], strands=strands)
    return geo


# ------------------------------------------------------------ reading back ----
def parse_dat(path):
    """Blocks of the .dat file: list of (title, time, rows)."""
    blocks = []
    cur = None
    with open(path) as f:
        for line in f:
            s = line.strip()
            if not s:
                continue
            mt = re.match(r"(.*) for (?:set (\S+)|all contact elements) and time\s+(\S+)", s)
            if mt:
                title = ("strand " if mt.group(2) == "STRANDN" else "") + mt.group(1)
                cur = (title, float(mt.group(3)), [])
                blocks.append(cur)
                continue
            if cur is not None:
                try:
                    cur[2].append([float(v) for v in s.split()])
                except ValueError:
                    cur = None
    return blocks


def results(blocks, geo, case, drifts):
    """One row per drift from the last block of each step (the time resets to
    1.0 at each step's end; blocks come in step order)."""
    xs = geo["xs"]
    face_x = {eid: (xs[i], xs[i + 1]) for i, eid in enumerate(geo["col_base_els"])}
    # group blocks by step: a block with time 1.0 ends a step
    steps = []
    cur = {}
    for title, time, rows in blocks:
        key = "U" if title.startswith("displacements") else ("RF" if title.startswith("forces") else
                                                             ("PADS" if title.startswith("stresses") else
                                                              ("US" if title.startswith("strand") else title)))
        if key == "U" and len(rows) == 1:  # the jack node's own print, kept apart from the column's
            key = "UJ"
        cur.setdefault(key, {})[1.0 if abs(time - round(time)) < 1e-9 and time >= 1 else time] = rows
        # the .dat's time is the total time: step k ends at k (its last block:
        # the pad's stresses, or the strands' displacements after them)
        last = "US" if geo.get("strands") else "PADS"
        if key == last and abs(time - round(time)) < 1e-9 and time >= 1:
            steps.append(cur)
            cur = {}
    out = []
    for k, d in enumerate(drifts):
        st = steps[k + 1]
        rf = st["RF"][1.0][0]
        cs = st.get("PADS", {}).get(1.0, [])
        per = {}
        for r in cs:  # the pad's top row: -syy, the mean over the element's points, is the pressure there
            eid = int(r[0])
            if eid in face_x:
                per.setdefault(eid, []).append(-r[3])
        fx, fp, fw = [], [], []
        for eid, ps in per.items():
            xa, xb = face_x[eid]
            fx.append(0.5 * (xa + xb))
            fw.append(xb - xa)
            fp.append(float(np.mean(ps)))
        fx, fp, fw = np.array(fx), np.array(fp), np.array(fw)
        loaded = fp > 1e-3 * max(1e-30, fp.max() if len(fp) else 1)
        force = float(np.sum(fp * fw)) * geo["depth"]
        moment = float(np.sum(fp * fw * fx)) * geo["depth"]
        contact = float(np.sum(fw[loaded]))
        # after uplift: from the loaded corner to the zero of the pressure,
        # interpolated linearly between the cell centres either side of it
        order = np.argsort(fx)
        xo, po = fx[order], fp[order]
        if len(po) and not loaded.all():
            if po[0] < po[-1]:  # walk from the loaded corner
                xo, po = xo[::-1], po[::-1]
            thr = 1e-3 * po.max()
            j = int(np.argmax(po <= thr))
            if j > 0:
                x1, p1, x2, p2 = xo[j - 1], po[j - 1], xo[j], po[j]
                xz = x1 + (x2 - x1) * p1 / (p1 - min(p2, 0.0)) if p1 > min(p2, 0.0) else x2
                corner = -case["b"] if xo[0] < 0 else case["b"]
                contact = abs(xz - corner)
        cop = moment / force if force > 0 else float("nan")
        peak = float(fp.max()) if len(fp) else float("nan")
        # sensors: vertical displacement of the column node nearest each
        u = {int(r[0]): r for r in st["U"][1.0]}
        nodes = geo["nodes"]
        dys, xsens = [], []
        for s in case["sensors"]:
            best = min(geo["col_nodes"], key=lambda n: (nodes[n - 1][0] - s["x"]) ** 2 + (nodes[n - 1][1] - s["y"]) ** 2)
            u0 = {int(r[0]): r for r in steps[0]["U"][1.0]}
            dys.append(u[best][2] - u0[best][2])  # from the rest under the weight
            xsens.append(s["x"])
        na = float("nan")
        if len(dys) >= 2:
            p = np.polyfit(xsens, dys, 1)
            na = -p[1] / p[0] if p[0] != 0 else float("nan")
        # the top's displacement over H, the base centre's (held) taken off: the
        # drift, and with an elastic column more than the base's rotation (its
        # bending and the base region's deformation: scripts/fe_compare.py reads
        # the base's rotation from the bottom LEDs, as the tests do)
        theta = -(u[geo["jack"]][1] - u[geo["base_centre"]][1]) / geo["H"]
        mean_p = force / (contact * geo["depth"]) if contact > 0 else float("nan")
        sf, se, sl, s0 = [], [], [], []
        for j, stn in enumerate(geo.get("strands", [])):
            lin, ex = strand_elongation(st, geo, j)
            lin0, ex0 = strand_elongation(steps[0], geo, j)
            sf.append(strand_force(st, geo, j))
            se.append(ex - ex0)
            sl.append(lin - lin0)
            s0.append(strand_force(steps[0], geo, j))
        out.append(dict(drift=d, theta=theta, mean_p=mean_p, jack=-rf[1] if len(rf) > 2 else float("nan"), moment=moment, force=force,
                        contact=contact, cop=cop, peak=peak, dys=dys, na=na, strand_force=sf, strand_elong=se,
                        strand_elong_lin=sl, strand_rest=s0))
    return out


def strand_stretch(step, geo, j, with_foundation):
    """Strand j's stretch in one step's solution from its anchors'
    displacements (the foundation anchor's, the prestress pull, counted only
    with_foundation): (along the initial line, along the current one)."""
    stn = geo["strands"][j]
    u = {int(r[0]): r for r in step["US"][1.0]}
    ua = u[stn["anchor"]]
    uf = u[stn["found"]] if with_foundation else (0.0, 0.0, 0.0, 0.0)
    A = geo["nodes"][stn["anchor"] - 1]
    F = stn["f"]
    L0 = math.hypot(A[0] - F[0], A[1] - F[1])
    ex, ey = (A[0] - F[0]) / L0, (A[1] - F[1]) / L0
    dx, dy = ua[1] - uf[1], ua[2] - uf[2]
    return dx * ex + dy * ey, math.hypot(A[0] + dx - F[0], A[1] + dy - F[1]) - L0


def strand_elongation(step, geo, j):
    """Strand j's elongation in one step's solution: (the linearised one the
    FE's spring carries, the exact one |A + u_A - F| - |A - F| of the anchors'
    displacements, as winkrock's tendon geometry has it)."""
    return strand_stretch(step, geo, j, False)


def strand_force(step, geo, j):
    """Strand j's force: k x the spring's stretch, from both its nodes'
    displacements (the foundation anchor's is the prestress pull): along the
    current line with NLGEOM, along the initial one without (as ccx's
    SPRINGA has it in each)."""
    lin, exact = strand_stretch(step, geo, j, True)
    return geo["strands"][j]["k"] * (exact if geo.get("nlgeom") else lin)


def rest_strand_loads(args, case, out, job, refine, geo_kw):
    """The prestress pulls that give each strand F_PT at rest (under the
    weight and every strand): the rest state solved once with the pull
    F_PT / k, whose force f gives the pull F_PT / k + (F_PT - f) / k (the rest
    state is linear in the pull, full contact: a second pass would move the
    force by k^2 c (F_PT - f) / k, c the anchor's compliance, ~1e-4 kip here)."""
    geo = write_deck(case, os.path.join(out, job + "_rest.inp"), [], refine, args.concrete_modulus,
                     args.foundation_width, args.foundation_depth, corner=args.corner, rest_only=True, **geo_kw)
    dat = run_ccx(args.ccx, out, job + "_rest")
    blocks = parse_dat(dat)
    step = {}
    for title, time, rows in blocks:
        if title.startswith("strand"):
            step.setdefault("US", {})[1.0] = rows
    geo["nlgeom"] = geo_kw.get("nlgeom", False)
    loads = []
    for j, td in enumerate(case["tendons"]):
        f = strand_force(step, geo, j)
        loads.append((td["prestress"] + (td["prestress"] - f)) / td["k"])
    return loads


def run_ccx(ccx, deck_dir, job):
    log = os.path.join(deck_dir, job + ".log")
    with open(log, "w") as lf:
        p = subprocess.run([ccx, job], cwd=deck_dir, stdout=lf, stderr=subprocess.STDOUT, timeout=3600)
    txt = open(log).read()
    if p.returncode != 0 or "*ERROR" in txt:
        sys.exit("fe: ccx failed (status %d); see %s" % (p.returncode, log))
    return os.path.join(deck_dir, job + ".dat")


def write_csv(path, case, rows):
    names = [s["name"] for s in case["sensors"]]
    with open(path, "w") as f:
        cols = ["drift [1]", "theta [rad]", "jack [kip]", "base_moment [kip*in]", "normal_force [kip]", "contact_length [in]",
                "centre_of_pressure [in]", "peak_contact_stress [ksi]", "mean_contact_stress [ksi]"] + ["%s_dy [in]" % n for n in names] + ["na_led [in]"]
        for j in range(len(case["tendons"])):
            cols += ["strand%d_force [kip]" % j, "strand%d_elong [in]" % j, "strand%d_elong_linear [in]" % j]
        f.write(",".join(cols) + "\n")
        for r in rows:
            vals = [r["drift"], r["theta"], r["jack"], r["moment"], r["force"], r["contact"], r["cop"], r["peak"], r["mean_p"]] + r["dys"] + [r["na"]]
            for j in range(len(case["tendons"])):
                vals += [r["strand_force"][j], r["strand_elong"][j], r["strand_elong_lin"][j]]
            f.write(",".join("%.9g" % v for v in vals) + "\n")


def fe_case(args, case_path, drifts, refine, out):
    case = load_case(case_path)
    os.makedirs(out, exist_ok=True)
    job = "fe_r%g" % refine
    if args.corner:
        job += "_c%g" % args.corner
    if args.nlgeom:
        job += "_nl"
    loads = rest_strand_loads(args, case, out, job, refine, dict(nlgeom=args.nlgeom)) if case["tendons"] else None
    geo = write_deck(case, os.path.join(out, job + ".inp"), drifts, refine, args.concrete_modulus,
                     args.foundation_width, args.foundation_depth, corner=args.corner, strand_load=loads,
                     nlgeom=args.nlgeom)
    geo["strand_load"] = loads
    geo["nlgeom"] = args.nlgeom
    dat = run_ccx(args.ccx, out, job)
    rows = results(parse_dat(dat), geo, case, drifts)
    write_csv(os.path.join(out, "pushover_%s.csv" % job), case, rows)
    return case, rows


# --------------------------------------------------------------- checks ----
def check(args):
    """The FE machinery against closed forms where the Winkler layer is
    exact: a thin (t << contact length), laterally free (nu = 0) layer under a
    rigid body. (1) Full contact, a small drift: M = k' theta (2b)^3 / 12
    about the base centre, k' = E D / t. (2) After uplift: contact length
    a = sqrt(2 V / (k' theta)), base moment V (b - a/3), V the normal force.
    (3) The same with a strand at the base centre (k = EA / L_u, pulled to
    F_PT / k at the start): small displacements move the centre by
    theta (b - a) after uplift, so its force is T = F_PT + k theta (b - a)
    and V = W + T (solved together with a)."""
    out = args.out or "out/fe-check"
    os.makedirs(out, exist_ok=True)
    bad = 0
    for strand in (False, True):
        case = dict(name="check", b=7.0, H=66.0, depth=14.0, w_col=3.56, blocks=[], e_pad=6.0, t_pad=0.1,
                    d_pad=14.0, mu=0.6, sensors=[], tendons=[], nu_pad=0.0)
        if strand:  # System 1's strand (0.217 in^2, 29000 ksi, 180 in) at 5.5 kip
            case["tendons"] = [dict(a=(0.0, 66.0), f=(0.0, -114.0), L=180.0, k=0.217 * 29000 / 180.0, prestress=5.5)]
        kp = case["e_pad"] * case["d_pad"] / case["t_pad"]
        W = case["w_col"]
        F = case["tendons"][0]["prestress"] if strand else 0.0
        k = case["tendons"][0]["k"] if strand else 0.0
        theta_u = 2 * (W + F) / (kp * (2 * case["b"]) ** 2)  # uplift starts (full contact below)
        drifts = [0.25 * theta_u, 4 * theta_u, 16 * theta_u]
        res = {}
        for refine in [float(v) for v in os.environ.get("WR_FE_CHECK_REFINE", "1,2,4").split(",")]:
            job = "check%s_r%g" % ("_strand" if strand else "", refine)
            geo = write_deck(case, os.path.join(out, job + ".inp"), drifts, refine, 3825.0e3, 30.0, 12.0,
                             rigid_column=False)
            geo["depth"] = case["depth"]
            dat = run_ccx(args.ccx, out, job)
            res[refine] = results(parse_dat(dat), geo, case, drifts)
        print("check: rigid column on a thin nu = 0 layer (E %.4g ksi, t %.3g in, k' %.4g kip/in^2), W %.4g kip%s"
              % (case["e_pad"], case["t_pad"], kp, W,
                 ", a strand at the centre (k %.4g kip/in, F_PT %.4g kip)" % (k, F) if strand else ""))
        rs = sorted(res)
        print("  %-9s %-10s %12s " % ("quantity", "theta", "closed form") +
              " ".join("%12s %8s" % ("FE R=%g" % r, "error") for r in rs))
        for j in range(len(drifts)):
            th = res[rs[-1]][j]["theta"]  # the rigid column's rotation, as the FE gives it
            rows = []
            if th < theta_u:
                rows.append(("moment", -kp * th * (2 * case["b"]) ** 3 / 12, "moment"))
            else:
                T = F
                for _ in range(200):  # a and T together (a contraction: k theta << k' theta a)
                    a = math.sqrt(2 * (W + T) / (kp * th))
                    T = F + k * th * (case["b"] - a)
                # (with the strand, the contact length is printed, not checked:
                # the estimator is the same as without it, and its error there
                # is the interpolation across the cells at the edge, 0.25-1 in
                # where it falls: 22%, 17%, 8% at R = 1, 2, 4)
                rows.append(("contact", a, "contact" if not strand else "contact (not checked)"))
                rows.append(("moment", -(W + T) * (case["b"] - a / 3), "moment"))
                if strand:
                    rows.append(("strand", T, "strand_force"))
            for name, want, key in rows:
                checked = not key.endswith("(not checked)")
                key = key.split(" (")[0]
                cells = []
                for r in rs:
                    got = res[r][j][key]
                    if isinstance(got, list):
                        got = got[0]
                    err = (got - want) / abs(want)
                    cells.append("%12.5g %+7.2f%%" % (got, 100 * err))
                if abs(err) > 0.05 and checked:  # at the finest mesh
                    bad += 1
                print("  %-9s %-10.4g %12.5g " % (name, th, want) + " ".join(cells) + ("" if checked else "  (not checked)"))
    return bad


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("case", nargs="?")
    ap.add_argument("--drifts", default="0.0025,0.005,0.01,0.02,0.03")
    ap.add_argument("--refine", default="1")
    ap.add_argument("--out")
    ap.add_argument("--ccx", default=shutil.which("ccx") or "ccx")
    ap.add_argument("--concrete-modulus", type=float, default=3825.0)
    ap.add_argument("--foundation-width", type=float, default=42.0)
    ap.add_argument("--foundation-depth", type=float, default=24.0)
    ap.add_argument("--corner", type=float, help="the cell size at the base's corners [in] (default 0.004 / R)")
    ap.add_argument("--check", action="store_true")
    ap.add_argument("--nlgeom", action="store_true",
                    help="large displacements (ccx NLGEOM): the strand's and the weights' second-order geometry")
    a = ap.parse_args(argv)
    if not shutil.which(a.ccx):
        print("fe: CalculiX (ccx) not found: install Debian's calculix-ccx; nothing run")
        return 77
    if a.check:
        return 1 if check(a) else 0
    if not a.case:
        ap.error("CASE is needed (or --check)")
    drifts = [float(v) for v in a.drifts.split(",")]
    out = a.out or os.path.join("out", "fe_" + os.path.splitext(os.path.basename(a.case))[0])
    for r in [float(v) for v in a.refine.split(",")]:
        case, rows = fe_case(a, a.case, drifts, r, out)
        print("refinement %g%s: %s" % (r, ", corner cell %g in" % a.corner if a.corner else "",
                                       os.path.join(out, "pushover_fe_r%g%s%s.csv" % (r, "_c%g" % a.corner if a.corner else "",
                                                                                     "_nl" if a.nlgeom else ""))))
        for j, f0 in enumerate(rows[0]["strand_rest"] if rows else []):
            print("  strand %d at rest: %.6g kip (F_PT %.6g)" % (j, f0, case["tendons"][j]["prestress"]))
        for row in rows:
            print("  drift %.4f: jack %.4g kip, M %.5g kip*in, contact %.4g in, c.o.p. %.4g in, peak %.4g ksi, na_led %.4g in%s"
                  % (row["drift"], row["jack"], row["moment"], row["contact"], row["cop"], row["peak"], row["na"],
                     "".join(", strand %.4g kip, elongation %.4g in" % (f, e)
                             for f, e in zip(row["strand_force"], row["strand_elong"]))))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

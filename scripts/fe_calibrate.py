#!/usr/bin/env python3
"""The Winkler bed calibrated to the FE pushover (issue 12, item 3, last
bullet): the pad modulus (k_w = E / t: for a bed of independent springs only
the ratio counts) that makes `winkrock pushover` match the FE's
moment-rotation and contact length, so that a user without tests can start
from the FE; and what is left over.

    /usr/bin/python3 scripts/fe_calibrate.py [--winkrock build/winkrock] [--cases a,b] [--md OUT]

For each case the FE rows (docs/fe/CASE_pushover_fe_r2_nl.csv, R = 2, NLGEOM)
are matched at the FE's base rotation (from its LEDs, as in
scripts/fe_compare.py) by the pushover of the case with the pad
modulus E, minimising (scipy's bounded scalar search over log E) the sum of
  (M_winkler / M_fe - 1)^2 over every drift  and  ln(a_winkler / a_fe)^2 at
  0.25-1% (beyond, the FE's contact is not converged in the mesh: docs/base.md).
The strand's r_PT is not fitted: it is reported, to show whether one modulus
carries it too.
"""
import argparse
import math
import os
import re
import subprocess
import sys
import tempfile

import numpy as np
from scipy.optimize import minimize_scalar

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.join(HERE, "..")
sys.path.insert(0, HERE)
from fe_plot import read  # noqa: E402
from fe_compare import at, led_rotation  # noqa: E402  (the pushover at a rotation; the base's rotation from the FE's LEDs)

CASES = ["system1_free_3pct", "system1_cr_0p18kip_3pct", "system1_cr_5p5kip_3pct", "system1_cr_10p85kip_3pct",
         "system2_cr_6p8kip_3pct"]


def pushover(winkrock, case_path, modulus, tmp):
    """winkrock's pushover of the case with pad.modulus = modulus (a copy of the case file)."""
    with open(case_path) as f:
        text = f.read()
    new, n = re.subn(r"(\n\s+modulus:\s*)([0-9.eE+-]+)", lambda m: m.group(1) + repr(float(modulus)), text, count=1)
    if n != 1:
        sys.exit("fe_calibrate: %s: no pad modulus line" % case_path)
    path = os.path.join(tmp, "case.yaml")
    with open(path, "w") as f:
        f.write(new)
    out = os.path.join(tmp, "po")
    subprocess.run([winkrock, "pushover", path, "--max", "0.03", "--steps", "120", "--out", out],
                   check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, cwd=os.path.dirname(case_path))
    return read(os.path.join(out, "pushover.csv"))


def misfit(w, fe):
    th = fe["theta_base"]
    m = np.abs(at(w, "base_moment", th)) / np.abs(fe["base_moment"]) - 1
    small = fe["drift"] <= 0.01 + 1e-12
    c = np.log(at(w, "contact_length", th[small]) / fe["contact_length"][small])
    return float(np.sum(m ** 2) + np.sum(c ** 2)), m, c


def calibrate(winkrock, name, tmp):
    case_path = os.path.abspath(os.path.join(ROOT, "cases", name + ".yaml"))
    fe = read(os.path.join(ROOT, "docs", "fe", name + "_pushover_fe_r2_nl.csv"))
    fe["theta_base"] = led_rotation(name, fe)
    e0 = 6000.0
    memo = {}

    def f(le):
        e = math.exp(le)
        if le not in memo:
            memo[le] = misfit(pushover(winkrock, case_path, e, tmp), fe)[0]
        return memo[le]

    r = minimize_scalar(f, bounds=(math.log(e0 / 30), math.log(e0 * 3)), method="bounded",
                        options={"xatol": 1e-3})
    best = math.exp(r.x)
    rows = {}
    for label, e in (("declared", e0), ("calibrated", best)):
        w = pushover(winkrock, case_path, e, tmp)
        j, m, c = misfit(w, fe)
        th = fe["theta_base"]
        rpt = None
        if "strand0_elong" in fe:
            rpt = (at(w, "r_pt", th), fe["strand0_elong"] / (7.0 * th))
        rows[label] = dict(E=e, J=j, m=m, c=c, rpt=rpt)
    return fe, rows, len(memo)


def main(argv):
    ap = argparse.ArgumentParser()
    ap.add_argument("--winkrock", default=os.path.join(ROOT, "build", "winkrock"))
    ap.add_argument("--cases", default=",".join(CASES))
    ap.add_argument("--md")
    a = ap.parse_args(argv)
    lines = ["| case | pad modulus [ksi] | max moment error | contact ratio at 0.25 / 0.5 / 1% | r_PT at 0.25% / 3%: Winkler vs FE | pushovers |",
             "|---|---:|---:|---|---|---:|"]
    with tempfile.TemporaryDirectory() as tmp:
        for name in a.cases.split(","):
            fe, rows, n = calibrate(os.path.abspath(a.winkrock), name, tmp)
            for label in ("declared", "calibrated"):
                r = rows[label]
                rp = "-"
                if r["rpt"] is not None:
                    rp = "%.3f vs %.3f / %.3f vs %.3f" % (r["rpt"][0][0], r["rpt"][1][0], r["rpt"][0][-1], r["rpt"][1][-1])
                lines.append("| %s (%s) | %.4g | %+.2f%% | %s | %s | %s |" % (
                    name, label, r["E"], 100 * r["m"][np.argmax(np.abs(r["m"]))],
                    " / ".join("%.2f" % math.exp(v) for v in r["c"]), rp, n if label == "calibrated" else ""))
            print(lines[-2])
            print(lines[-1])
    md = "\n".join(lines) + "\n"
    if a.md:
        with open(a.md, "w") as f:
            f.write(md)
        print("wrote", a.md)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

#!/usr/bin/env python3
"""The compliance (pad.compliance, docs/compliance.md) in the dynamic runs of
the thesis cases: `winkrock compare` of each case and of it with the toe's and
the foundation's compliance added (concrete 3825 ksi, Poisson 0.2, foundation
24 in), against the rigid model (SRM for free rocking, SRM-CR controlled):
first T/4, the COR of the first and fourth impacts, the fifth peak.

    /usr/bin/python3 scripts/compliance_compare.py [--winkrock build/winkrock]
"""
import argparse
import os
import subprocess
import sys
import tempfile

import yaml

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
from fe_plot import read  # noqa: E402

CASES = ["system1_free_1pct", "system1_free_3pct", "system2_free_3pct", "system3_free_3pct",
         "system1_cr_0p18kip_3pct", "system1_cr_5p5kip_3pct", "system1_cr_10p85kip_3pct", "system2_cr_6p8kip_3pct"]
COMPLIANCE = {"modulus": 3825, "poisson": 0.2, "foundation_depth": 24}


def summary(out, model):
    h = read(os.path.join(out, model + "_half_cycles.csv"))
    im = read(os.path.join(out, model + "_impacts.csv"))
    return (h["quarter_period"][0], im["cor"][0], im["cor"][min(3, len(im["cor"]) - 1)],
            abs(h["theta_peak"][min(4, len(h["theta_peak"]) - 1)]))


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--winkrock", default=os.path.join(HERE, "..", "build", "winkrock"))
    a = ap.parse_args(argv)
    tmp = tempfile.mkdtemp(prefix="wr-ccomp-")
    print("| case | T/4 1 [s] bed / compliant / rigid | COR 1 bed / compliant / rigid | COR 4 | "
          "peak 5 [rad] bed / compliant / rigid |")
    print("|---|---|---|---|---|")
    for c in CASES:
        path = os.path.join(HERE, "..", "cases", c + ".yaml")
        res = []
        for comp in (False, True):
            p = path
            if comp:
                with open(path) as f:
                    d = yaml.safe_load(f)
                d["pad"]["compliance"] = dict(COMPLIANCE)
                p = os.path.join(tmp, c + ".yaml")
                with open(p, "w") as f:
                    yaml.safe_dump(d, f)
            out = os.path.join(tmp, "%s_%d" % (c, comp))
            subprocess.run([a.winkrock, "compare", p, "--out", out], check=True, stdout=subprocess.DEVNULL,
                           stderr=subprocess.DEVNULL)
            res.append(summary(out, "winkler"))
        rig = "srm-cr" if "_cr_" in c else "srm"
        r = summary(out, rig)
        b, k = res
        print("| %s | %.4f / %.4f / %.4f (%s) | %.4f / %.4f / %.4f | %.4f / %.4f / %.4f | %.5f / %.5f / %.5f |"
              % (c, b[0], k[0], r[0], rig, b[1], k[1], r[1], b[2], k[2], r[2], b[3], k[3], r[3]))


if __name__ == "__main__":
    main(sys.argv[1:])

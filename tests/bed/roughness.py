#!/usr/bin/env python3
"""How rough the fit objective is at the solver's tolerance (a benchmark, not a test).

J (winkrock fit's objective, the declared values' "before") along the pad
modulus around a point: MOD * (1 + STEP k), k = -K..K, one run each, at each
rtol given, from a case with the pad's law and damping set. Prints the RMS
deviation of J from its own quadratic trend and the RMS second difference:
what a local optimiser sees as noise. Usage:

    /usr/bin/python3 tests/bed/roughness.py [--winkrock ./build/winkrock]
        [--case cases/system1_free_3pct.yaml] [--record tests/bed/records/s1_free_control.csv]
        [--law kelvin-voigt] [--damping 0.8] [--modulus 6000] [--step 1e-3] [--k 15]
        [--springs 16] [--rtol 1e-6,1e-7]
"""
import argparse
import json
import os
import re
import subprocess
import sys
import tempfile

import numpy as np


def main(argv):
    ap = argparse.ArgumentParser()
    ap.add_argument("--winkrock", default=os.path.join(".", "build", "winkrock"))
    ap.add_argument("--case", default="cases/system1_free_3pct.yaml")
    ap.add_argument("--record", default="tests/bed/records/s1_free_control.csv")
    ap.add_argument("--law", default="kelvin-voigt")
    ap.add_argument("--damping", type=float, default=0.8)
    ap.add_argument("--modulus", type=float, default=6000.0)
    ap.add_argument("--step", type=float, default=1e-3)
    ap.add_argument("--k", type=int, default=15)
    ap.add_argument("--springs", default="16")
    ap.add_argument("--rtol", default="1e-6")
    a = ap.parse_args(argv)
    text = open(a.case).read()
    text = re.sub(r"(?m)^(\s*damping_law:).*", r"\g<1> " + a.law, text)
    text = re.sub(r"(?m)^(\s*damping_ratio:).*", r"\g<1> %r" % a.damping, text)
    with tempfile.TemporaryDirectory() as tmp:
        case = os.path.join(tmp, "case.yaml")
        for rt in a.rtol.split(","):
            js = []
            for k in range(-a.k, a.k + 1):
                with open(case, "w") as f:
                    f.write(re.sub(r"(?m)^(  modulus:).*", r"\g<1> %r" % (a.modulus * (1 + a.step * k)), text))
                out = os.path.join(tmp, "fit")
                p = subprocess.run([a.winkrock, "fit", case, a.record, "--free", "pad.modulus", "--springs",
                                    a.springs, "--max-runs", "1", "--rtol", rt, "--out", out],
                                   capture_output=True, text=True)
                if p.returncode != 0:
                    print(p.stderr, file=sys.stderr)
                    return 1
                js.append(json.load(open(os.path.join(out, "fit.json")))["before"]["objective"])
            js = np.array(js)
            x = np.arange(len(js))
            dev = js - np.polyval(np.polyfit(x, js, 2), x)
            d2 = js[2:] - 2 * js[1:-1] + js[:-2]
            print("rtol %s: J at the centre %.6g, RMS deviation from a quadratic %.3g (%.2f%% of J), "
                  "RMS second difference %.3g" % (rt, js[a.k], np.sqrt(np.mean(dev ** 2)),
                                                  100 * np.sqrt(np.mean(dev ** 2)) / js[a.k],
                                                  np.sqrt(np.mean(d2 ** 2))))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

#!/usr/bin/env python3
"""winkrock's pushover against the plane-strain FE (scripts/fe.py) on the
thesis cases (issue 12, item 2): a markdown table per case and a figure per
quantity, from the CSVs committed in docs/fe/.

    /usr/bin/python3 scripts/fe_compare.py [--md OUT.md] [--png docs/img/base_pushover_fe.png]

Each FE row is compared with winkrock at the same base rotation theta: the
slope of the least-squares line through the bottom LEDs' vertical
displacements from rest (what the tests' LEDs measure; the FE's top
displacement over H, its drift, also holds the column's own bending and the
base region's deformation: the LEDs' slope is 2-8% below it at 0.25% and
2% at 3%), winkrock's pushover interpolated linearly in theta on its
0.025%-drift grid (its rigid column's LED slope is its theta). Quantities: contact
length, peak contact stress, centre of pressure, base moment, the strand's
force and elongation (from rest), r_PT = elongation / (b theta) (Eq 4-16),
and the neutral axis the bottom LEDs give (both: the zero of the least-squares
line through their vertical displacements from the upright rest, `na_led`; on
winkrock's rigid column it is the rest-to-now rotation centre of the base).

The inputs (regenerate with):
    /usr/bin/python3 scripts/fe.py cases/CASE.yaml --refine 1,2 --nlgeom --out out/fe/CASE
    ./build/winkrock pushover cases/CASE.yaml --max 0.03 --steps 120 --out out/po/CASE
and copy pushover_fe_r1_nl.csv, pushover_fe_r2_nl.csv and pushover.csv to
docs/fe/CASE_pushover_fe_r1_nl.csv, ..._r2_nl.csv, CASE_winkler_pushover.csv.
"""
import argparse
import os
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
FE = os.path.join(HERE, "..", "docs", "fe")
sys.path.insert(0, HERE)
from fe_plot import read  # noqa: E402  (the CSV reader: name [unit] headers)

CASES = [
    ("system1_free_3pct", "System 1, free"),
    ("system1_cr_0p18kip_3pct", "System 1, 0.18 kip"),
    ("system1_cr_5p5kip_3pct", "System 1, 5.5 kip"),
    ("system1_cr_10p85kip_3pct", "System 1, 10.85 kip"),
    ("system2_free_3pct", "System 2, free"),
    ("system2_cr_6p8kip_3pct", "System 2, 6.8 kip"),
]
HALF_WIDTH = {"system1": 7.0, "system2": 7.0}  # b [in]: both columns are 14 in wide (Table 3-1)


def led_rotation(name, d):
    """The base's rotation from the FE's bottom LEDs: the slope of the
    least-squares line through their vertical displacements from rest
    (positions from the case file), or the drift without LEDs."""
    import yaml
    with open(os.path.join(HERE, "..", "cases", name + ".yaml")) as f:
        sensors = [s for s in (yaml.safe_load(f).get("sensors") or []) if s.get("bottom")]
    cols = [s for s in sensors if s["name"] + "_dy" in d]
    if len(cols) < 2:
        return np.abs(d["theta"])
    x = np.array([float(s["x"]) for s in cols])
    return np.array([abs(np.polyfit(x, [d[s["name"] + "_dy"][i] for s in cols], 1)[0])
                     for i in range(len(d["drift"]))])


def at(w, key, th):
    """winkrock's pushover column `key` at the rotations th (linear in |theta|; NaN where it has no such column)."""
    if key not in w:
        return np.full_like(th, np.nan)
    wt = np.abs(w["theta"])
    o = np.argsort(wt)
    return np.interp(th, wt[o], w[key][o])


def rows_for(name):
    """The FE rows at each refinement and winkrock at the same theta."""
    wp = os.path.join(FE, name + "_winkler_pushover.csv")
    if not os.path.exists(wp):
        return None
    w = read(wp)
    b = HALF_WIDTH[name.split("_")[0]]
    out = {}
    for tag in ("r1_nl", "r2_nl"):
        p = os.path.join(FE, "%s_pushover_fe_%s.csv" % (name, tag))
        if not os.path.exists(p):
            continue
        d = read(p)
        th = led_rotation(name, d)

        def wi(key):
            return at(w, key, th)

        r = dict(drift=d["drift"], theta=th,
                 contact=(d["contact_length"], wi("contact_length")),
                 peak=(d["peak_contact_stress"], wi("peak_stress")),
                 cop=(np.abs(d["centre_of_pressure"]), np.abs(wi("cop"))),
                 moment=(np.abs(d["base_moment"]), np.abs(wi("base_moment"))),
                 na=(np.abs(d["na_led"]), np.abs(wi("na_led"))))
        if "strand0_force" in d:
            r["strand"] = (d["strand0_force"], wi("tendon_force"))
            r["elong"] = (d["strand0_elong"], wi("tendon_elong"))
            r["rpt"] = (d["strand0_elong"] / (b * th), wi("tendon_elong") / (b * th))
        out[tag] = r
    return out


QUANT = [("contact", "contact length [in]", "%.4g"), ("peak", "peak contact stress [ksi]", "%.3g"),
         ("cop", "|centre of pressure| [in]", "%.4f"), ("moment", "|base moment| [kip in]", "%.4g"),
         ("na", "|neutral axis, bottom LEDs| [in]", "%.3f"), ("strand", "strand force [kip]", "%.4g"),
         ("elong", "strand elongation [in]", "%.4g"), ("rpt", "r_PT [1]", "%.4f")]


def markdown(results):
    lines = []
    for name, label in CASES:
        r = results.get(name)
        if not r:
            continue
        tags = [t for t in ("r1_nl", "r2_nl") if t in r]
        ref = r[tags[-1]]
        lines.append("**%s** (`cases/%s.yaml`; FE at R = %s, NLGEOM; winkrock N = 64 at the FE's base rotation from its LEDs)\n"
                     % (label, name, ", ".join(t[1] for t in tags)))
        drifts = ref["drift"]
        lines.append("| quantity (FE drift; base rotation from its LEDs) | " +
                     " | ".join("%.2g%% (%.3g%%)" % (100 * x, 100 * t) for x, t in zip(drifts, ref["theta"])) + " |")
        lines.append("|---|" + "---:|" * len(drifts))
        for key, qlabel, fmt in QUANT:
            if key not in ref:
                continue
            cells_w = [fmt % v for v in ref[key][1]]
            lines.append("| %s, Winkler | " % qlabel + " | ".join(cells_w) + " |")
            for t in tags:
                cells = [fmt % v for v in r[t][key][0]]
                lines.append("| %s, FE R=%s | " % (qlabel, t[1]) + " | ".join(cells) + " |")
        lines.append("")
    return "\n".join(lines)


def figure(results, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    keys = [("contact", "contact length [in]", True), ("peak", "peak contact stress [ksi]", True),
            ("na", "|neutral axis from the bottom LEDs| [in]", False), ("rpt", "r_PT = elongation / (b theta)", False)]
    fig, axs = plt.subplots(2, 2, figsize=(11, 8))
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for ax, (key, ylabel, logy) in zip(axs.flat, keys):
        for c, (name, label) in enumerate(CASES):
            r = results.get(name)
            if not r or "r2_nl" not in r or key not in r["r2_nl"]:
                continue
            col = colours[c % len(colours)]
            fe = r["r2_nl"]
            ax.plot(100 * fe["theta"], fe[key][1], "-", color=col, lw=1.5, label="%s: Winkler" % label)
            ax.plot(100 * fe["theta"], fe[key][0], "o--", color=col, lw=1, label="%s: FE R=2" % label)
            if "r1_nl" in r:
                ax.plot(100 * r["r1_nl"]["theta"], r["r1_nl"][key][0], "x:", color=col, lw=0.8)
        if key == "peak":
            ax.axhline(6.0, color="r", lw=1, ls=":", label="grout strength 6 ksi")
        ax.set_xlabel("base rotation theta [%]")
        ax.set_ylabel(ylabel)
        if logy:
            ax.set_yscale("log")
        ax.grid(True, alpha=0.3)
    axs[0, 0].legend(fontsize=6, ncol=2)
    axs[1, 1].legend(fontsize=6, ncol=1)
    fig.suptitle("Pushover: Winkler bed (lines) vs plane-strain FE, CalculiX (o: R = 2, x: R = 1)", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    print("wrote", path)


def main(argv):
    ap = argparse.ArgumentParser()
    ap.add_argument("--md")
    ap.add_argument("--png", default=os.path.join(HERE, "..", "docs", "img", "base_pushover_fe.png"))
    a = ap.parse_args(argv)
    results = {name: rows_for(name) for name, _ in CASES}
    results = {k: v for k, v in results.items() if v}
    if not results:
        print("fe_compare: no CSVs in docs/fe/ (see the docstring)")
        return 1
    md = markdown(results)
    if a.md:
        with open(a.md, "w") as f:
            f.write(md + "\n")
        print("wrote", a.md)
    else:
        print(md)
    figure(results, a.png)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

#!/usr/bin/python3
"""Is diagnose's screening never worse than a plain fit? (issue 10)

    /usr/bin/python3 tests/bed/plainfit.py --winkrock ./build/winkrock --diag out/bed [--only a,b]
        [--springs 16 (when diagnose.json lacks its N)] [--slack 0.02]

For each single-effect record NAME of the bed that `score.py` has diagnosed
into DIAG/NAME/diagnose.json, this runs the plain fit a user would run with
the true effect's parameters free beside the declared fit's parameters,

    winkrock fit CASE RECORD --free BASE,PARAMS --springs N --out DIAG/NAME/plainfit

(BASE: diagnose's own base parameters, from its JSON; PARAMS: the entry's
own parameters as diagnose freed them, e.g. a flexible mode's EI factor and
damping for a frequency; N: the spring count diagnose used; the case's pad
law), and compares its objective J with the J that diagnose's screening of
that entry reached (`objective_after` of the entry's first-round step), or,
when diagnose screened nothing (its declared fit already met the stop rule),
with the declared fit's J. It passes if that J is at most (1 + slack) times
the plain fit's. The records whose truth is "none" or "unexplained" are
skipped. Exit status 1 if any record fails (a failed plain fit counts).
"""
import argparse
import json
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--winkrock", default=os.path.join(ROOT, "build", "winkrock"))
    ap.add_argument("--diag", required=True, help="score.py's --out folder")
    ap.add_argument("--records", default=os.path.join(HERE, "records"))
    ap.add_argument("--only", default="")
    ap.add_argument("--springs", type=int, default=16, help="when diagnose.json does not say its N")
    ap.add_argument("--slack", type=float, default=0.02)
    a = ap.parse_args()
    names = sorted(f[:-11] for f in os.listdir(a.records) if f.endswith(".truth.json"))
    if a.only:
        want = set(a.only.split(","))
        names = [n for n in names if n in want]
    rows, bad = [], 0
    for n in names:
        with open(os.path.join(a.records, n + ".truth.json")) as f:
            truth = json.load(f)
        param = truth.get("parameter")
        jpath = os.path.join(a.diag, n, "diagnose.json")
        if not param or truth.get("effect") in ("none", "unexplained") or not os.path.exists(jpath):
            continue
        with open(jpath) as f:
            d = json.load(f)
        step = next((s for s in d.get("steps", []) if s.get("round") == 1 and s.get("effect") == truth["effect"]), None)
        if step is not None and "objective_after" in step:
            js, what = step["objective_after"], "screening"
            # the entry's own parameters (a frequency is fitted as its EI factor and damping)
            free = list(step.get("values", {}).keys()) or [param]
        elif d.get("steps") == [] and d.get("declared_objective") is not None:
            # nothing screened: the declared fit already met the stop rule; the
            # model diagnose ends with must still be no worse than the plain fit
            js, what, free = d["declared_objective"], "declared fit (stop rule: nothing screened)", [param]
        else:
            rows.append((n, param, None, None, "entry not screened (or an older diagnose.json)"))
            bad += 1
            continue
        base = [p for p in d.get("base_parameters", []) if p not in free]
        out = os.path.join(a.diag, n, "plainfit")
        cmd = [a.winkrock, "fit", os.path.join(ROOT, truth["case"]), os.path.join(a.records, truth["record"]),
               "--free", ",".join(base + free), "--springs", str(d.get("springs", a.springs)), "--out", out]
        p = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True)
        fj = os.path.join(out, "fit.json")
        if p.returncode != 0 or not os.path.exists(fj):
            rows.append((n, ",".join(free), js, None, "plain fit failed (exit %d): %s" % (p.returncode, p.stderr.strip()[-120:])))
            bad += 1
            continue
        with open(fj) as f:
            jp = json.load(f)["after"]["objective"]
        ok = js <= (1 + a.slack) * jp
        bad += not ok
        rows.append((n, ",".join(free), js, jp, ("ok" if ok else "WORSE than the plain fit") + " (" + what + ")"))
    print("| record | parameters freed | diagnose's J | plain fit J | ratio | verdict |")
    print("|---|---|---:|---:|---:|---|")
    for n, param, js, jp, v in rows:
        ratio = "%.3f" % (js / jp) if js is not None and jp else "-"
        print("| %s | %s | %s | %s | %s | %s |" % (n, param, "%.5g" % js if js is not None else "-",
                                                   "%.5g" % jp if jp is not None else "-", ratio, v))
    print("\n%d of %d records: screening at most %.0f%% above the plain fit" % (len(rows) - bad, len(rows), 100 * a.slack))
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())

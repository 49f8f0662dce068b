#!/usr/bin/python3
"""Score winkrock's `diagnose` on the bed's records.

    /usr/bin/python3 tests/bed/score.py [--winkrock ./build/winkrock] [--only a,b] [--jobs 2]
        [--out out/bed] [--md FILE] [--records tests/bed/records] [--reuse] [-- extra diagnose args]

from the repo root; arguments it does not know (e.g. `--springs 8`) are passed
to `winkrock diagnose` as they are. For each record NAME it runs

    winkrock diagnose CASE tests/bed/records/NAME.csv --out OUT/NAME [extra]

with CASE from NAME.truth.json, measures the process's CPU time (wait4's
rusage of that child), reads OUT/NAME/diagnose.json and prints a Markdown
table and the totals against the goal:

* the right effect kept on >= 10 of the 12 single-effect records, its value
  within 20%, the NRMS error of theta cut >= 3x (and, reported beside it,
  the cut of the fit's objective J over every channel it weighs: theta,
  the LEDs, the tendon force, which is where a prestress shows);
* nothing added on the controls (and on the soft-pad record, effect "none");
* an "unexplained" / "no catalogued effect" verdict on the scatter record.

A sensor offset is in every record (the bed adds one), so a kept "sensor
offset" is neither counted as an added effect nor as a wrong one. A
diagnose that fails gets a row with its exit status.
"""
import argparse
import json
import math
import os
import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))

NEUTRAL = {"sensor offset"}


def norm(s):
    return " ".join(str(s).lower().replace("_", " ").split())


def reusable(out, winkrock, record, case, extra):
    """(manifest, None) when OUT's diagnose.json is this run's, else (None,
    why not): the manifest.json winkrock writes beside it must say the
    diagnose finished, and name this binary, this record, this case and these
    extra arguments."""
    jpath, mpath = os.path.join(out, "diagnose.json"), os.path.join(out, "manifest.json")
    if not os.path.exists(jpath):
        return None, "no diagnose.json"
    try:
        with open(mpath) as f:
            man = json.load(f)
    except (OSError, ValueError) as e:
        return None, "no readable manifest.json (%s)" % e
    cmd = man.get("command") or []
    if len(cmd) < 4 or cmd[1] != "diagnose":
        return None, "manifest.json names no diagnose run (%s)" % " ".join(cmd)
    if man.get("status") != "complete" or "diagnose.json" not in [f.get("name") for f in man.get("files", [])]:
        return None, "the run that wrote it did not finish (manifest status %s)" % man.get("status")
    here = lambda p: os.path.abspath(os.path.join(ROOT, p))  # the runs' cwd is ROOT
    if here(cmd[0]) != winkrock:
        return None, "written by another binary (%s)" % cmd[0]
    if os.path.getmtime(jpath) < os.path.getmtime(winkrock):
        return None, "older than the binary %s (a build since)" % winkrock
    if here(cmd[3]) != here(record) or here(cmd[2]) != here(case):
        return None, "written for another record or case (%s, %s)" % (cmd[2], cmd[3])
    rest = cmd[4:]
    if "--out" in rest:
        i = rest.index("--out")
        rest = rest[:i] + rest[i + 2:]
    if rest != list(extra):
        return None, "written with other arguments (%s)" % " ".join(rest)
    return man, None


def run_one(winkrock, rec_dir, name, outroot, extra, reuse=False):
    with open(os.path.join(rec_dir, name + ".truth.json")) as f:
        truth = json.load(f)
    out = os.path.join(outroot, name)
    os.makedirs(out, exist_ok=True)
    case = os.path.join(ROOT, truth["case"])
    jpath = os.path.join(out, "diagnose.json")
    if reuse:
        man, why = reusable(out, winkrock, os.path.join(rec_dir, truth["record"]), case, extra)
        if why:
            return dict(name=name, truth=truth, status=None, error="--reuse: " + why, cpu=None,
                        wall=0.0, result=None)
        with open(jpath) as f:
            res = json.load(f)
        return dict(name=name, truth=truth, status=man.get("exit_status", 0), cpu=None, wall=0.0, result=res)
    cmd = [winkrock, "diagnose", case, os.path.join(rec_dir, truth["record"]), "--out", out] + extra
    log = open(os.path.join(out, "diagnose.log"), "w")
    t0 = time.time()
    try:
        p = subprocess.Popen(cmd, stdout=log, stderr=subprocess.STDOUT, cwd=ROOT)
    except OSError as e:
        log.close()
        return dict(name=name, truth=truth, status=None, error=str(e), cpu=0.0, wall=0.0, result=None)
    _, status, ru = os.wait4(p.pid, 0)
    p.returncode = os.waitstatus_to_exitcode(status)
    log.close()
    res = None
    jpath = os.path.join(out, "diagnose.json")
    if os.path.exists(jpath) and os.path.getmtime(jpath) >= t0 - 1:
        try:
            with open(jpath) as f:
                res = json.load(f)
        except ValueError as e:
            res = None
    return dict(name=name, truth=truth, status=p.returncode, cpu=ru.ru_utime + ru.ru_stime,
                wall=time.time() - t0, result=res, cmd=cmd)


def step_value(step, param):
    """The fitted value of `param` in a diagnose step, whatever its layout.

    A quantity that diagnose derives from the fitted parameter (the flexible
    mode's frequency, fitted as flexible.ei_factor, is reported in the step
    as `frequency_hz`) is looked up by the parameter's last component first,
    so it is never compared with a different parameter's value."""
    derived = param.split(".")[-1]
    if derived in step and isinstance(step[derived], (int, float)):
        return step[derived]
    for key in ("values", "value", "fitted", "parameters"):
        v = step.get(key)
        if v is None:
            continue
        if isinstance(v, dict):
            if param in v:
                return v[param]
            if len(v) == 1:
                return list(v.values())[0]
        elif isinstance(v, (list, tuple)):
            if v and isinstance(v[0], dict):
                for e in v:
                    if e.get("parameter", e.get("name")) == param:
                        return e.get("value")
            pars = step.get("parameter", step.get("parameters"))
            if isinstance(pars, list) and param in pars:
                return v[pars.index(param)]
            if len(v) == 1:
                return v[0]
        elif isinstance(v, (int, float)):
            return v
    return None


def final_value(result, param):
    for key in ("final", "parameters", "final_parameters"):
        fp = result.get(key)
        if isinstance(fp, dict) and param in fp:
            v = fp[param]
            return v.get("value") if isinstance(v, dict) else v
        if isinstance(fp, list):
            for e in fp:
                if isinstance(e, dict) and e.get("parameter", e.get("name")) == param:
                    return e.get("value")
    return None


def assess(r):
    t = r["truth"]
    eff = t["effect"]
    row = dict(name=r["name"], effect=eff, true_value=t.get("value"), param=t.get("parameter"),
               cpu=r["cpu"], status=r["status"])
    res = r["result"]
    if res is None:
        row.update(kept=None, right=False, found=None, verr=None, before=None, after=None, cut=None,
                   jbefore=None, jafter=None, jcut=None,
                   verdict="diagnose failed (exit status %s%s)" % (r["status"], "; " + r.get("error", "") if r.get("error") else ""),
                   ok=False, text="")
        return row
    steps = res.get("steps", []) or []
    kept, kept_steps = [], []
    for s in steps:
        if s.get("kept") in (True, "yes", 1) and not s.get("dropped"):
            name = s.get("effect", "?")
            if name not in kept:
                kept.append(name)
                kept_steps.append(s)
    physical = [k for k in kept if norm(k) not in NEUTRAL]
    before, after = res.get("error_before"), res.get("error_after")
    cut = (before / after) if (before and after) else None
    # J over every channel the fit weighs (theta, LEDs, the tendon force);
    # an older diagnose.json has no final_objective: the last kept step's
    jb, ja = res.get("declared_objective"), res.get("final_objective")
    if "final_objective" not in res and jb is not None:  # approximate: a later drop is not in the steps
        ja = jb
        for s in steps:
            if s.get("kept") in (True, "yes", 1) and not s.get("dropped") and s.get("objective_after") is not None:
                ja = s["objective_after"]
    jcut = (jb / ja) if (jb and ja) else None
    text = str(res.get("verdict", ""))
    row.update(kept=kept, before=before, after=after, cut=cut, jbefore=jb, jafter=ja, jcut=jcut, text=text)
    found = verr = None
    if eff in ("none",):
        right = len(physical) == 0
        ok = right
        verdict = "nothing added" if right else "added: " + ", ".join(physical)
    elif eff == "unexplained":
        lt = text.lower()
        right = ("unexplained" in lt or "no catalogued effect" in lt) and len(physical) == 0
        ok = right
        verdict = ("unexplained, as it should" if right else
                   "verdict not 'unexplained'" + (" (added: %s)" % ", ".join(physical) if physical else ""))
    else:
        right = any(norm(k) == norm(eff) for k in physical)
        twin = res.get("twin") or {}
        as_twin = False
        if right:
            s = kept_steps[[norm(k) for k in kept].index(norm(eff))]
            found = final_value(res, t["parameter"])
            if found is None:
                found = step_value(s, t["parameter"])
        elif twin.get("alike") and norm(twin.get("effect", "")) == norm(eff):
            # the kept effect's first-order twin (inclination <-> CG offset),
            # reported as explaining the record alike, with its value
            right, as_twin, found = True, True, twin.get("value")
            physical = physical[1:]  # the first kept effect is the twin's partner
        if isinstance(found, (int, float)) and t.get("value"):
            verr = (found - t["value"]) / abs(t["value"])
        vok = verr is not None and abs(verr) <= 0.2
        cok = cut is not None and cut >= 3.0
        ok = right and vok and cok
        reasons = []
        if not right:
            reasons.append("effect not named")
        elif not vok:
            reasons.append("value off")
        if not cok:
            reasons.append("cut < 3x")
        extra = [k for k in physical if norm(k) != norm(eff)]
        if extra:
            reasons.append("also added: " + ", ".join(extra))
        verdict = "PASS" if ok else "FAIL (" + "; ".join(reasons) + ")"
        if as_twin:
            verdict += " (named as the kept effect's first-order twin, reported alike)"
    if r["status"] not in (0, None):
        verdict += " [exit %s]" % r["status"]
    row.update(right=right, found=found, verr=verr, ok=ok, verdict=verdict)
    return row


def fmt(v, spec="%.4g"):
    if v is None:
        return "-"
    if isinstance(v, (int, float)):
        return spec % v
    return str(v)


def table(rows):
    out = ["| record | true effect | true value | named (kept effects) | right? | value found | value error "
           "| NRMS before -> after | cut | J before -> after | J cut | CPU s | verdict |",
           "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        tv = "-" if r["true_value"] is None else "%s = %s" % (r["param"], fmt(r["true_value"]))
        named = "-" if r["kept"] is None else (", ".join(r["kept"]) if r["kept"] else "(none)")
        out.append("| %s | %s | %s | %s | %s | %s | %s | %s -> %s | %s | %s -> %s | %s | %s | %s |" % (
            r["name"], r["effect"], tv, named, "yes" if r["right"] else "no", fmt(r["found"]),
            fmt(None if r["verr"] is None else 100 * r["verr"], "%+.1f%%"), fmt(r["before"]),
            fmt(r["after"]), fmt(r["cut"], "%.1fx"), fmt(r["jbefore"]), fmt(r["jafter"]),
            fmt(r["jcut"], "%.1fx"), fmt(r["cpu"], "%.1f"), r["verdict"]))
    return "\n".join(out)


def totals(rows):
    eff = [r for r in rows if r["effect"] not in ("none", "unexplained")]
    ctrl = [r for r in rows if r["effect"] == "none" and r["param"] is None]
    soft = [r for r in rows if r["effect"] == "none" and r["param"] is not None]
    scat = [r for r in rows if r["effect"] == "unexplained"]
    n_right = sum(1 for r in eff if r["right"])
    n_val = sum(1 for r in eff if r["verr"] is not None and abs(r["verr"]) <= 0.2)
    n_cut = sum(1 for r in eff if r["cut"] is not None and r["cut"] >= 3)
    n_pass = sum(1 for r in eff if r["ok"])
    n_jcut = sum(1 for r in eff if r["jcut"] is not None and r["jcut"] >= 3)
    n_jpass = sum(1 for r in eff if r["right"] and r["verr"] is not None and abs(r["verr"]) <= 0.2
                  and r["jcut"] is not None and r["jcut"] >= 3)
    need = int(math.ceil(len(eff) * 10 / 12.0))   # 10 of 12; pro rata on a subset
    lines = ["", "Totals (%d records scored):" % len(rows)]

    def goal(text, got, of, need_):
        lines.append("- %s: %d of %d (goal >= %d) %s" % (text, got, of, need_, "met" if got >= need_ else "NOT met"))
    if eff:
        goal("right effect named, single-effect records", n_right, len(eff), need)
        goal("value within 20%", n_val, len(eff), need)
        goal("NRMS cut >= 3x", n_cut, len(eff), need)
        lines.append("- all three at once: %d of %d" % (n_pass, len(eff)))
        goal("J cut >= 3x (J: every channel the fit weighs, theta with the LEDs or the tendon force)",
             n_jcut, len(eff), need)
        lines.append("- named, value and J cut at once: %d of %d" % (n_jpass, len(eff)))
    if ctrl:
        goal("nothing added on the controls", sum(1 for r in ctrl if r["ok"]), len(ctrl), len(ctrl))
    if soft:
        goal("nothing added on the soft-pad record (the base fit absorbs it)",
             sum(1 for r in soft if r["ok"]), len(soft), len(soft))
    if scat:
        goal("'unexplained' / 'no catalogued effect' verdict on the scatter record",
             sum(1 for r in scat if r["ok"]), len(scat), len(scat))
    failed = [r for r in rows if r["status"] not in (0,)]
    if failed:
        lines.append("- diagnose exit status != 0: " + ", ".join("%s (%s)" % (r["name"], r["status"]) for r in failed))
    cpus = [r["cpu"] for r in rows if r["cpu"] is not None]
    if cpus:
        lines.append("- CPU: %.1f s total, %.1f s largest" % (sum(cpus), max(cpus)))
    return "\n".join(lines)


def main(argv):
    ap = argparse.ArgumentParser(description="score winkrock diagnose on the bed records",
                                 epilog="unknown arguments are passed to winkrock diagnose")
    ap.add_argument("--winkrock", default=os.path.join(".", "build", "winkrock"))
    ap.add_argument("--records", default=os.path.join(HERE, "records"))
    ap.add_argument("--only", help="comma-separated record names")
    ap.add_argument("--jobs", type=int, default=1)
    ap.add_argument("--out", default=os.path.join("out", "bed"))
    ap.add_argument("--md", help="also write the table here")
    ap.add_argument("--reuse", action="store_true",
                    help="score the diagnose.json already in OUT/NAME when its manifest.json says a diagnose by this binary of this record, case and arguments finished (no runs; CPU unknown)")
    a, extra = ap.parse_known_args(argv)
    if extra and extra[0] == "--":
        extra = extra[1:]
    winkrock = os.path.abspath(a.winkrock)
    names = sorted(f[:-len(".truth.json")] for f in os.listdir(a.records) if f.endswith(".truth.json"))
    if a.only:
        want = a.only.split(",")
        bad = set(want) - set(names)
        if bad:
            print("unknown records: " + ", ".join(sorted(bad)), file=sys.stderr)
            return 2
        names = [n for n in names if n in want]
    outroot = os.path.abspath(a.out)
    t0 = time.time()
    with ThreadPoolExecutor(max(1, a.jobs)) as ex:
        runs = list(ex.map(lambda n: run_one(winkrock, os.path.abspath(a.records), n, outroot, extra, a.reuse), names))
    rows = [assess(r) for r in runs]
    txt = table(rows) + "\n" + totals(rows) + "\n"
    txt += "\n(winkrock diagnose %s; %.1f s wall, %d jobs)\n" % (" ".join(extra) if extra else "(defaults)",
                                                                time.time() - t0, a.jobs)
    print(txt)
    if a.md:
        with open(a.md, "w") as f:
            f.write(txt)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

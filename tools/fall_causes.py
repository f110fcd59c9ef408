#!/usr/bin/env python3
"""Why the kicks of a benchmark run fell: each fallen kick of a `reach_benchmark --kick-json` (or
`stabilizer_benchmark --json`) file kicked again as it was (the phase where it started to go over, the
side, the tilt), then with each kind of fault (realism.GROUPS) switched off alone on the same robot,
and with each kind alone: the kinds whose removal keeps it up are its causes.

  python3 tools/fall_causes.py KICKS.json [--modes closed_loop] [--kinds K,..] [--only] [--workers 1]
  (the workspace sourced; the README's fall counts come from it)
"""
import argparse
import collections
import json
import math
import sys

from dynamic_kick.evaluation import run_tasks
from dynamic_kick.realism import GROUPS, FaultSelection


def fallen(kicks, modes):
    out = []
    for r in kicks:
        t = r["task"]
        if r["status"] == "kicked" and r["fell"] and (not modes or (t.get("stabilizer") or "") in modes):
            out.append(t)
    return out


def describe(r):
    if r["status"] != "kicked":
        return r["status"]
    if not r["fell"]:
        return "up (%.0f deg)" % r["max_tilt"]
    return "fell in %s at %.2f s to the %s" % (r["fall_phase"] or "-", r["fall_time"] or math.nan, r["fall_side"])


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("kicks", help="a benchmark's per-kick JSON (each with its task)")
    ap.add_argument("--modes", default="", help="only the kicks of these stabilizer modes (comma-separated)")
    ap.add_argument("--kinds", default=",".join(GROUPS), help="the kinds of fault to switch (realism.GROUPS)")
    ap.add_argument("--only", action="store_true", help="also kick each fallen robot with each kind alone")
    ap.add_argument("--workers", type=int, default=1)
    ap.add_argument("--json", help="write every rerun here")
    a = ap.parse_args()
    with open(a.kicks) as f:
        kicks = json.load(f)
    kicks = kicks["results"] if isinstance(kicks, dict) else kicks
    base = fallen(kicks, set(m for m in a.modes.split(",") if m))
    kinds = [k for k in a.kinds.split(",") if k]
    variants = [("as it was", None)] + [("%s off" % k, dict(off=(k,))) for k in kinds]
    if a.only:
        variants += [("%s alone" % k, dict(only=(k,))) for k in kinds]
    tasks = []
    for t in base:
        for _name, sel in variants:
            level = t.get("realism", "ideal")
            tasks.append(dict(t, realism=level if sel is None else FaultSelection(level, **sel)))
    out = run_tasks(tasks, workers=a.workers)
    n = len(variants)
    saved = collections.Counter()
    felled_alone = collections.Counter()
    phases, sides = collections.Counter(), collections.Counter()
    print("%d fallen kicks, each %d ways" % (len(base), n))
    for i, t in enumerate(base):
        rs = out[i * n:(i + 1) * n]
        g = t["goal"]
        print("%s seed %s: ball (%.3f, %+.3f) dir %+.0f v %.1f: %s" % (
            t.get("stabilizer"), t.get("seed"), g[0], g[1], math.degrees(g[2]), g[3], describe(rs[0])))
        if rs[0]["fell"]:
            phases[rs[0]["fall_phase"]] += 1
            sides[rs[0]["fall_side"]] += 1
        up_with = [name for (name, _), r in zip(variants[1:], rs[1:]) if r["status"] == "kicked" and not r["fell"]]
        down_with = [name for (name, _), r in zip(variants[1:], rs[1:]) if r["status"] == "kicked" and r["fell"]]
        for name in up_with:
            if name.endswith(" off"):
                saved[name[:-4]] += 1
        for name in down_with:
            if name.endswith(" alone"):
                felled_alone[name[:-6]] += 1
        print("    up with: %s" % (", ".join(x for x in up_with if x.endswith(" off")) or "none off"))
        if a.only:
            print("    falls with only: %s" % (", ".join(x[:-6] for x in down_with if x.endswith(" alone")) or "none"))
    print("the rerun as it was: started to go over in %s; to the %s" % (
        ", ".join("%s %d" % kv for kv in phases.most_common()), ", ".join("%s %d" % kv for kv in sides.most_common())))
    print("kept up by switching off (of %d): %s" % (len(base), ", ".join(
        "%s %d" % (k, saved[k]) for k in kinds if saved[k]) or "nothing"))
    if a.only:
        print("felled by one kind alone (of %d): %s" % (len(base), ", ".join(
            "%s %d" % (k, felled_alone[k]) for k in kinds if felled_alone[k]) or "none"))
    if a.json:
        with open(a.json, "w") as f:
            json.dump([dict(r, task=dict(r["task"], realism=str(r["task"]["realism"]))) for r in out], f,
                      indent=1, default=float)
    return 0


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/env python3
"""Where the default search's budget ends: each refused goal of a reach_benchmark --json file searched
again, pass by pass and foot by foot (search.PASSES, LATE_PASSES), with the pass's budget of kicks and
whole plans lifted; a goal some pass then plans is one the budget stops: printed with the pass, the
foot, how many kicks that pass's order tried before the planning one (against its budget), the kick
(search.describe), and the first pass that plans it within how many kicks.

  python3 tools/budget_scan.py REACH.json [--max-dir 45] [--min-dir D] [--every N] [--json OUT] [--urdf U --robot-yaml Y]
(the workspace sourced)
"""
import math

from runup_scan import arguments, dump, refused   # tools/, beside this script


def main():
    a = arguments(__doc__.splitlines()[0], max_dir=45.0)
    from dynamic_kick.engine import KickGoal
    from dynamic_kick.search import SEARCHES, FootSearch, describe
    engine, left, right, rows = refused(a)
    mode = SEARCHES["default"]
    variants = list(mode["passes"]) + list(mode["late_passes"])
    out = []
    for r in rows:
        goal = KickGoal(**r["goal"])
        starts = engine.starts(goal, left, right)
        found = None
        for variant in variants:
            budget = variant.get("kick_checks", mode["kick_checks"])
            for foot, start in starts.items():
                fs = FootSearch(engine, goal, foot, start, "default",
                                dict(variant, kick_checks=None, full_checks=None))
                tried = []
                original = fs.try_kick

                def spy(search, base, keep=False, _o=original, _t=tried):
                    _t.append(base)
                    return _o(search, base, keep)
                fs.try_kick = spy
                plan, _ = fs.run()
                if plan is not None:
                    found = dict(variant={k: v for k, v in variant.items()}, foot=foot, kicks=fs.kick_checks,
                                 budget=budget, full=fs.full_checks, kick=describe(tried[-1]) if tried else "")
                    break
            if found:
                break
        out.append(dict(goal=r["goal"], found=found))
        g = goal
        print("%.2f %+.2f %+4.0f %.1f  %s" % (g.ball_x, g.ball_y, math.degrees(g.kick_yaw), g.kick_speed,
              "-" if not found else "%s foot, kick %d of budget %s, %d whole plans, %s; %s" % (
                  found["foot"], found["kicks"], found["budget"], found["full"], found["variant"], found["kick"])),
              flush=True)
    print("budget-limited: %d of %d refused" % (sum(o["found"] is not None for o in out), len(out)))
    return dump(a.json, out)


if __name__ == "__main__":
    raise SystemExit(main())

#!/usr/bin/python3
"""Count the test cases of every JUnit XML file under the given folders; print "N passed, N failed".

A result file that holds no test case but reports an error (a rostest whose launch failed, a gtest that
crashed: catkin writes MISSING-*.xml for those) counts as one failure, so nothing fails silently.
Exits 1 when anything failed or nothing ran.
"""
import sys
import xml.etree.ElementTree as ET
from pathlib import Path


def count(path):
    root = ET.parse(path).getroot()
    suites = [root] if root.tag == "testsuite" else root.findall("testsuite")
    passed = failed = skipped = 0
    failures = []
    for suite in suites:
        cases = suite.findall("testcase")
        for case in cases:
            if case.find("failure") is not None or case.find("error") is not None:
                failed += 1
                failures.append("%s.%s" % (case.get("classname"), case.get("name")))
            elif case.find("skipped") is not None:
                skipped += 1
            else:
                passed += 1
        # A suite may report more failures than its test cases carry (rosunit drops the details of
        # subTest failures; a crashed gtest leaves a suite without cases): trust the larger count.
        reported = int(suite.get("errors", 0)) + int(suite.get("failures", 0))
        counted = sum(1 for c in cases if c.find("failure") is not None or c.find("error") is not None)
        extra = reported - counted
        if extra > 0:
            moved = min(extra, passed)      # those were counted as passed above
            passed -= moved
            failed += extra
            failures.append("%s (%d failures reported by the suite)" % (path, reported))
    return passed, failed, skipped, failures


def main(folders):
    passed = failed = skipped = 0
    failures = []
    for folder in folders:
        for path in sorted(Path(folder).rglob("*.xml")):
            try:
                p, f, s, names = count(path)
            except ET.ParseError:
                p, f, s, names = 0, 1, 0, ["unreadable result file %s" % path]
            passed, failed, skipped = passed + p, failed + f, skipped + s
            failures += names
    for name in failures:
        print("FAILED:", name)
    line = "%d passed, %d failed" % (passed, failed)
    if skipped:
        line += ", %d skipped" % skipped
    print(line)
    return 1 if failed or passed == 0 else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

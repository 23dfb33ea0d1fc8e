#!/usr/bin/env python3
"""Field by field: which values of two sessions differ (frames, events, summary), with counts and the largest
numeric difference. Keys only one side has are listed as new or gone. Exit 1 if anything differs.

    python3 scripts/compare_sessions.py OLD.json NEW.json
"""
import json
import sys


def flat(value, prefix=""):
    if isinstance(value, dict):
        for k, v in value.items():
            yield from flat(v, f"{prefix}.{k}" if prefix else k)
    elif isinstance(value, list) and all(not isinstance(v, (dict, list)) for v in value):
        for i, v in enumerate(value):
            yield f"{prefix}[{i}]", v
    elif isinstance(value, list):
        for i, v in enumerate(value):
            yield from flat(v, f"{prefix}[{i}]")
    else:
        yield prefix, value


def compare(old, new, where, report):
    a, b = dict(flat(old)), dict(flat(new))
    for k in sorted(set(a) | set(b)):
        name = f"{where}.{k.split('[')[0]}" if where else k.split("[")[0]
        if k not in a:
            r = report.setdefault(name, {})  # (the right side of an assignment is evaluated first)
            r["new"] = r.get("new", 0) + 1
        elif k not in b:
            r = report.setdefault(name, {})
            r["gone"] = r.get("gone", 0) + 1
        elif a[k] != b[k]:
            r = report.setdefault(name, {})
            r["differ"] = r.get("differ", 0) + 1
            if isinstance(a[k], (int, float)) and isinstance(b[k], (int, float)):
                r["max_abs"] = max(r.get("max_abs", 0.0), abs(a[k] - b[k]))


def main():
    old, new = (json.load(open(p)) for p in sys.argv[1:3])
    report = {}
    fa, fb = old["frames"], new["frames"]
    if len(fa) != len(fb):
        report["frames (count)"] = {"old": len(fa), "new": len(fb)}
    for x, y in zip(fa, fb):
        compare(x, y, "frames", report)
    ea = [(e["tick"], e["type"], e["detail"]) for e in old["events"]]
    eb = [(e["tick"], e["type"], e["detail"]) for e in new["events"]]
    if ea != eb:
        report["events"] = {"old": len(ea), "new": len(eb), "same types and ticks": [e[:2] for e in ea] == [e[:2] for e in eb]}
    compare(old["summary"], new["summary"], "summary", report)
    for k, v in report.items():
        print(f"  {k}: {v}")
    return 1 if report else 0


if __name__ == "__main__":
    sys.exit(main())

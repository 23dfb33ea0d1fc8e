#!/usr/bin/env python3
"""`pavtrainer report` in headless Chromium (Debian's chromium and chromium-driver, python3-selenium).

Flies sessions, writes their reports, opens each page from disk offline and checks that it loads with no
console message of level warning or above, fetches nothing, and that each chart has the number of series
expected from the session files themselves (read here with json, independently of the report's code).
Missing chromium, chromedriver or selenium is a failure, never a skip.

usage: report_browser_test.py PAVTRAINER SOURCE_DIR WORK_DIR [SCREENSHOT_DIR]
"""
import json
import os
import shutil
import subprocess
import sys

FAILURES = []


def check(cond, what):
    print(("ok   " if cond else "FAIL ") + what)
    if not cond:
        FAILURES.append(what)


def run(*args):
    r = subprocess.run(list(args), capture_output=True, text=True, timeout=600)
    if r.returncode != 0:
        sys.exit("command failed (%d): %s\n%s%s" % (r.returncode, " ".join(args), r.stdout, r.stderr))
    return r.stdout


def driver():
    try:
        from selenium import webdriver
        from selenium.webdriver.chrome.service import Service
    except ImportError as e:
        sys.exit("FAIL: python3-selenium is missing (scripts/common.sh installs it): %s" % e)
    chromium = shutil.which("chromium") or "/usr/bin/chromium"
    chromedriver = shutil.which("chromedriver") or "/usr/bin/chromedriver"
    for exe, pkg in ((chromium, "chromium"), (chromedriver, "chromium-driver")):
        if not os.access(exe, os.X_OK):
            sys.exit("FAIL: %s not found: install Debian's %s (scripts/common.sh)" % (exe, pkg))
    opts = webdriver.ChromeOptions()
    opts.binary_location = chromium
    for a in ("--headless", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
              "--window-size=1100,900", "--no-first-run", "--disable-extensions"):
        opts.add_argument(a)
    opts.set_capability("goog:loggingPrefs", {"browser": "ALL", "performance": "ALL"})
    return webdriver.Chrome(service=Service(chromedriver), options=opts)


def series_counts(d):
    """{chart id: number of elements with data-series} of the loaded page."""
    return d.execute_script(
        "const out = {};"
        "for (const c of document.querySelectorAll('svg.chart'))"
        "  out[c.dataset.chart] = c.querySelectorAll('[data-series]').length;"
        "return out;")


def load(d, page, shot=None):
    d.get("file://" + os.path.abspath(page))
    d.get_log("browser")  # what the previous page logged is not this page's
    d.refresh()
    logs = [l for l in d.get_log("browser") if l.get("level") in ("WARNING", "SEVERE")]
    check(not logs, "%s: no console warnings or errors (%s)" % (page, logs[:3]))
    # Nothing fetched but the page itself: every request of the performance log is the file.
    urls = set()
    for entry in d.get_log("performance"):
        msg = json.loads(entry["message"])["message"]
        if msg.get("method") == "Network.requestWillBeSent":
            urls.add(msg["params"]["request"]["url"])
    others = [u for u in urls if not u.startswith("file://") and not u.startswith("data:")]
    check(not others, "%s: fetches nothing (requests: %s)" % (page, sorted(urls)))
    check(d.execute_script("return document.scripts.length") == 0, page + ": no script")
    # Every chart has a title, axis labels and a legend.
    missing = d.execute_script(
        "const bad = [];"
        "for (const c of document.querySelectorAll('svg.chart'))"
        "  if (!c.querySelector('text.title') || !c.querySelector('text.x-label') ||"
        "      !c.querySelector('text.y-label') || !c.querySelector('g.legend text')) bad.push(c.dataset.chart);"
        "return bad;")
    check(not missing, page + ": every chart has a title, axis labels and a legend (missing: %s)" % missing)
    if shot:
        height = d.execute_script("return document.body.scrollHeight")
        d.set_window_size(1100, min(height + 40, 12000))
        d.save_screenshot(shot)
        d.set_window_size(1100, 900)
    return series_counts(d)


def session_expectations(session_path):
    s = json.load(open(session_path))
    sc = s["header"]["scenario"]
    frames = s["frames"]
    haptic = []
    for f in frames:
        for k in (f.get("extra") or {}):
            if k.startswith("haptics.") and k != "haptics.law" and k not in haptic:
                haptic.append(k)
    types = []
    for e in s["events"]:
        if e["type"] not in types:
            types.append(e["type"])
    impacts = any("impact" in e for e in s["events"])
    top = 2 + (1 if sc.get("obstacles") else 0) + (1 if impacts else 0)  # trajectory, start, obstacles, impacts
    exp = {"flight-force": 3, "flight-attitude": 4, "flight-thrust": 2, "flight-distance": 2,
           "flight-lateral": 2, "flight-forward": 1, "commands-roll": 3, "commands-pitch": 3,
           "commands-thrust": 3, "map-top": top, "map-side": top + 1}  # the side view adds the ground
    # The report's haptic charts: cue_*, stiffness_*, ttc, potential, the rest together; a group that is zero
    # or null in every frame is not drawn.
    groups = {}
    for k in haptic:
        f = k[len("haptics."):]
        g = ("haptics-cue" if f.startswith("cue_") else "haptics-stiffness" if f.startswith("stiffness_")
             else "haptics-ttc" if f == "ttc" else "haptics-potential" if f == "potential"
             else "haptics-intensity")
        nonzero = any((fr.get("extra") or {}).get(k) not in (None, 0, 0.0) for fr in frames)
        n, nz = groups.get(g, (0, False))
        groups[g] = (n + 1, nz or nonzero)
    for g, (n, nz) in groups.items():
        if nz:
            exp[g] = n
    if types:
        exp["events"] = len(types)
    return exp


def main():
    if len(sys.argv) < 4:
        sys.exit(__doc__)
    exe, src, work = sys.argv[1:4]
    shots = sys.argv[4] if len(sys.argv) > 4 else None
    if os.path.isdir(work):
        shutil.rmtree(work)
    os.makedirs(work)
    d = driver()
    try:
        # A session with the assist and the force cue: every chart, the haptic cue, events.
        headon = os.path.join(work, "headon.json")
        run(exe, "fly", "--scenario", os.path.join(src, "assets/scenarios/paper-headon.json"), "--record", headon,
            "--haptics", "force", "--duration", "12")
        run(exe, "report", headon, "--out", os.path.join(work, "r-headon"))
        got = load(d, os.path.join(work, "r-headon", "index.html"),
                   shots and os.path.join(shots, "report-headon.png"))
        exp = session_expectations(headon)
        check(got == exp, "headon session: series per chart %s == expected %s" % (got, exp))

        # Without the assist: it hits the cube, so the maps draw the impacts.
        crash = os.path.join(work, "crash.json")
        run(exe, "fly", "--scenario", os.path.join(src, "assets/scenarios/paper-headon.json"), "--record", crash,
            "--no-assist", "--duration", "10")
        run(exe, "report", crash, "--out", os.path.join(work, "r-crash"))
        got = load(d, os.path.join(work, "r-crash", "index.html"))
        exp = session_expectations(crash)
        check(got == exp and exp["map-top"] == 4, "crash session: series per chart %s == expected %s" % (got, exp))

        # A folder: two conditions, two seeds each, and a small safety suite output.
        batch = os.path.join(work, "batch")
        os.makedirs(batch)
        for cond, extra in (("assist", []), ("no-assist", ["--no-assist"])):
            for seed in (1, 2):
                run(exe, "fly", "--scenario", os.path.join(src, "assets/scenarios/paper-headon.json"),
                    "--record", os.path.join(batch, "%s-%d.json" % (cond, seed)), "--seed", str(seed),
                    "--condition", cond, "--duration", "10", *extra)
        run(exe, "safety", "--count", "9", "--json", os.path.join(batch, "safety.json"))
        run(exe, "report", batch, "--out", os.path.join(work, "r-batch"))
        got = load(d, os.path.join(work, "r-batch", "index.html"),
                   shots and os.path.join(shots, "report-batch.png"))
        safety = json.load(open(os.path.join(batch, "safety.json")))
        metric_charts = {k: v for k, v in got.items() if k.startswith("metric-")}
        check(len(metric_charts) >= 10 and all(v == 1 for v in metric_charts.values()),
              "batch: one series (mean +- 95 %% CI) per metric chart: %s" % metric_charts)
        points = d.execute_script(
            "return document.querySelectorAll('svg[data-chart=\"metric-min_separation\"] .point').length")
        check(points == 2, "batch: min_separation has a point per condition (%d == 2)" % points)
        # A point with an interval (its sessions differ) has a bar and two caps; one without (n < 2, or equal
        # values) has none. The assist's two seeds stop at different distances, so one bar at least.
        bars = d.execute_script(
            "return Array.from(document.querySelectorAll('svg.chart[data-chart^=\"metric-\"] .point'),"
            " p => p.querySelectorAll('line').length)")
        check(set(bars) <= {0, 3} and 3 in bars, "batch: error bars are a bar and two caps (lines per point: %s)" % bars)
        check(got.get("safety-collision-rate-0") == len(safety["conditions"]),
              "batch: the safety chart has a series per condition (%s == %d)"
              % (got.get("safety-collision-rate-0"), len(safety["conditions"])))
        rows = d.execute_script("return document.querySelectorAll('table.safety tr').length")
        check(rows == len(safety["stats"]) + 1, "batch: the safety table has a row per stats entry (%d)" % rows)

        # A real batch folder (pavtrainer batch): 2 conditions x (a scenario and a lesson) x 2 participants.
        exp = os.path.join(work, "exp.json")
        conditions = ["assist-off", "assist-on"]
        lessons = ["first-gates"]
        with open(exp, "w") as f:
            json.dump({"format": "pavtrainer-experiment", "format_version": 1, "name": "report-t",
                       "duration": 4, "order": "fixed",
                       "conditions": [{"name": "assist-off", "assist": False}, {"name": "assist-on"}],
                       "scenarios": ["paper-headon"], "lessons": lessons,
                       "participants": [{"id": "P01", "script": "operators-airway", "model": "typical"},
                                        {"id": "P02", "script": "operators-airway", "model": "novice"}]}, f)
        study = os.path.join(work, "study")
        run(exe, "batch", exp, "--out", study, "--jobs", "2")
        cells = int(run(exe, "batch", exp, "--print-count").strip())
        run(exe, "report", study, "--out", os.path.join(work, "r-study"))
        got = load(d, os.path.join(work, "r-study", "index.html"),
                   shots and os.path.join(shots, "report-study.png"))
        status = d.execute_script("const s = document.getElementById('study-status');"
                                  "return s ? [s.textContent, s.dataset.missing] : null")
        check(status == ["complete", "0"], "study: a finished batch reads complete (%s)" % status)
        metric_charts = {k: v for k, v in got.items() if k.startswith("metric-")}
        check(len(metric_charts) >= 10 and all(v == 1 for v in metric_charts.values()),
              "study: one series per metric chart: %s" % metric_charts)
        points = d.execute_script(
            "return document.querySelectorAll('svg[data-chart=\"metric-min_separation\"] .point').length")
        check(points == len(conditions), "study: a point per condition (%d == %d)" % (points, len(conditions)))
        for chart in ("lesson-pass-rate", "lesson-points"):
            check(got.get(chart) == len(lessons), "study: %s has a series per lesson (%s == %d)"
                  % (chart, got.get(chart), len(lessons)))
        lrows = d.execute_script("return document.querySelectorAll('table.lessons tr').length")
        check(lrows == len(conditions) * len(lessons) + 1,
              "study: the lessons table has a row per condition and lesson (%d)" % lrows)
        # A failed cell (its session lost, the index says failed) and one never started (no row, no file):
        # the page must not look complete.
        import sqlite3
        os.remove(os.path.join(study, "sessions", "cell-000003.json.zst"))
        os.remove(os.path.join(study, "sessions", "cell-000005.json.zst"))
        db = sqlite3.connect(os.path.join(study, "study.sqlite"))
        db.execute("UPDATE cells SET status = 'failed', error = 'test: made to fail' WHERE cell = 3")
        db.execute("DELETE FROM cells WHERE cell = 5")
        db.commit()
        db.close()
        run(exe, "report", study, "--out", os.path.join(work, "r-study2"))
        got = load(d, os.path.join(work, "r-study2", "index.html"))
        status = d.execute_script("const s = document.getElementById('study-status');"
                                  "return s ? [s.textContent, s.dataset.missing] : null")
        check(status == ["INCOMPLETE", "2"], "study: a failed and a missing cell read INCOMPLETE, 2 missing (%s)"
              % status)
        listed = d.execute_script(
            "return Array.from(document.querySelectorAll('table.cells tr'), r => r.cells[1].textContent)")
        check(listed[1:] == ["failed", "never started"], "study: the cells not done are listed (%s)" % listed)
        page = open(os.path.join(work, "r-study2", "index.html")).read()
        check("%d sessions" % (cells - 2) in page, "study: the page counts the sessions there are (%d)" % (cells - 2))

        # The safety suite as a batch (pavtrainer batch --suite safety): its chart and table.
        suite = os.path.join(work, "suite")
        run(exe, "batch", "--suite", "safety", "--count", "3", "--mode", "both", "--out", suite, "--jobs", "2")
        direct = os.path.join(work, "suite-direct.json")
        run(exe, "safety", "--count", "3", "--mode", "both", "--json", direct)
        ref = json.load(open(direct))
        run(exe, "report", suite, "--out", os.path.join(work, "r-suite"))
        got = load(d, os.path.join(work, "r-suite", "index.html"))
        check(got.get("safety-collision-rate-0") == len(ref["conditions"]),
              "suite batch: a series per condition (%s == %d)" % (got.get("safety-collision-rate-0"),
                                                                 len(ref["conditions"])))
        rows = d.execute_script("return document.querySelectorAll('table.safety tr').length")
        check(rows == len(ref["stats"]) + 1, "suite batch: the safety table has a row per stats entry (%d)" % rows)
        status = d.execute_script("const s = document.getElementById('study-status'); return s && s.textContent")
        check(status == "complete", "suite batch: complete (%s)" % status)
    finally:
        d.quit()
    if FAILURES:
        print("%d check(s) failed" % len(FAILURES))
        return 1
    print("all checks passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())

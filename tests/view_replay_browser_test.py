#!/usr/bin/env python3
"""The static replay's situation timeline in a real browser (headless Chromium through Selenium
and chromedriver, as tests/studio_browser_test.py drives the studio): under the arena one strip
per robot in the colour of its situation, a robot added by an event starts its strip there, the
events are marked, and a click on a strip moves the replay's time to the time under the pointer.
Every wait polls for a condition with a generous bound: nothing depends on timing.

  view_replay_browser_test.py --sbs build/sbs --source . --out build
"""
import argparse
import os
import shutil
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from studio_browser_test import browser, check_no_console_error, eventually, fail, js  # noqa: E402

from selenium.webdriver.common.action_chains import ActionChains  # noqa: E402
from selenium.webdriver.common.by import By  # noqa: E402


def clock_s(d):
    text = d.find_element(By.ID, "clock").text
    return float(text.split(" s of ")[0]) if " s of " in text else None


def click_at(d, element, x, y):
    """A real pointer click at page position (x, y) (CSS pixels), inside `element`."""
    r = d.execute_script("const b = arguments[0].getBoundingClientRect(); return [b.left, b.top, b.width, b.height];", element)
    ActionChains(d).move_to_element_with_offset(element, x - (r[0] + r[2] / 2), y - (r[1] + r[3] / 2)).click().perform()


def test_timeline(args, d, work):
    html = os.path.join(work, "timeline-replay.html")
    # S4 -> S2: at 120 s the heavy box goes, two light boxes and robot r2 come.
    subprocess.run([args.sbs, "run", os.path.join(args.source, "rules", "yamada-saito.sbs"), "--scenario",
                    os.path.join(args.source, "sim", "scenarios", "s4-to-s2.toml"), "--seed", "7", "--time", "200",
                    "--html", html], check=False, stdout=subprocess.DEVNULL)
    if not os.path.exists(html):
        fail("sbs run --html wrote no replay")
    d.get("file://" + html)
    eventually("the replay draws", lambda: clock_s(d) is not None)
    check_no_console_error(d, "replay load")
    canvas = d.find_element(By.ID, "timeline")
    names = js(d, "return timeline.robots.map(r => r.name);")
    want = js(d, "return run.robots.filter(r => r.k.length).map(r => r.name);")
    if names != want:
        fail("the timeline's strips are not the robots': %s, want %s" % (names, want))
    if js(d, "return timeline.events.length;") != js(d, "return run.events.length;") or not js(d, "return run.events.length;"):
        fail("the timeline does not mark the scenario's events: " + str(js(d, "return run.events;")))
    # The strip's colour at a time is the robot's situation then (a pixel in the strip's middle).
    probe = """
      const [t, i] = arguments, r = run.robots.find(x => x.name === timeline.robots[i].name);
      let q = -1; for (let j = 0; j < r.k.length && r.k[j] * run.cycle_s <= t; ++j) q = j;
      if (q < 0) return null;
      const sit = r.f[5 * q + 3], c = SbsPlayer.colourOf(sit);
      const cv = document.getElementById('timeline'), g = cv.getContext('2d');
      const x = Math.round(timeline.xOf(t)), y = Math.round(timeline.top + i * (timeline.strip + timeline.gap) + timeline.strip / 2);
      const p = g.getImageData(x, y, 1, 1).data;
      const hex = '#' + [p[0], p[1], p[2]].map(v => v.toString(16).padStart(2, '0')).join('');
      return [hex, c];
    """
    checked = 0
    for t, i in [(30.3, 0), (77.7, 0), (150.1, 1), (190.9, 1), (133.3, 0)]:
        got = d.execute_script(probe, t, i)
        if got is None:
            fail("robot %d has no frame at %.1f s" % (i, t))
        if got[0] != got[1]:
            fail("strip %d at %.1f s is %s, its situation's colour is %s" % (i, t, got[0], got[1]))
        checked += 1
    # Robot r2 comes at 120 s: nothing of its strip before (the canvas is clear there).
    before = js(d, """const cv = document.getElementById('timeline'), g = cv.getContext('2d');
      const y = Math.round(timeline.top + (timeline.strip + timeline.gap) + timeline.strip / 2);
      return g.getImageData(Math.round(timeline.xOf(60)), y, 1, 1).data[3];""")
    if before != 0:
        fail("the added robot's strip is drawn before it was added (alpha %s at 60 s)" % before)
    # A click on a strip moves the time there: 150 s on r2's strip, then 42 s on r1's.
    for t, i in [(150.0, 1), (42.0, 0)]:
        x, y = d.execute_script("return timeline.pagePoint(arguments[0], arguments[1]);", t, i)
        click_at(d, canvas, x, y)
        one_px_s = js(d, "return run.end_s / timeline.w;")
        eventually("the click at %.0f s moves the replay there" % t,
                   lambda: clock_s(d) is not None and abs(clock_s(d) - t) <= one_px_s + 0.1 + 1e-6)
        if abs(int(d.find_element(By.ID, "time").get_attribute("value")) * 0.1 - clock_s(d)) > 0.05 + 1e-6:
            fail("the slider does not follow the timeline's click")
        head = d.execute_script("""const cv = document.getElementById('timeline'), g = cv.getContext('2d');
          const p = g.getImageData(Math.round(timeline.xOf(arguments[0])), 2, 1, 1).data; return [p[0], p[1], p[2], p[3]];""", clock_s(d))
        if not (head[0] > 200 and 100 < head[1] < 180 and head[2] < 80 and head[3] > 0):
            fail("no playhead at the clicked time (pixel %s)" % head)
    check_no_console_error(d, "timeline use")
    d.save_screenshot(os.path.join(args.out, "replay-timeline.png"))
    print("timeline: ok (%d strip colours checked, 2 clicks)" % checked)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--sbs", required=True)
    ap.add_argument("--source", required=True)
    ap.add_argument("--out", required=True)
    args = ap.parse_args()
    args.sbs = os.path.abspath(args.sbs)
    args.source = os.path.abspath(args.source)
    args.out = os.path.abspath(args.out)
    work = tempfile.mkdtemp(prefix="sbs-replay-browser-test-", dir=args.out)
    d = browser(work)
    try:
        test_timeline(args, d, work)
    finally:
        d.quit()
        shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    main()

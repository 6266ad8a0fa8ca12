#!/usr/bin/env python3
"""The static replay in a real browser (headless Chromium through Selenium and chromedriver, as
tests/studio_browser_test.py drives the studio): under the arena one strip per robot in the
colour of its situation, a robot added by an event starts its strip there, the events are
marked, and a click on a strip moves the replay's time to the time under the pointer; the boxes
at the goal, of how many, and when each arrived follow the playhead, playing and seeking. The
page is headed by the rules' file name, seed and scenario, its controls are above the arena in
the window as it opens, and at 1000 and 1500 px its legend and controls wrap between their
items, inside the page; swarm-400's robot list is folded under a summary. The trajectory SVG's texts, as Chromium
lays them out, lie inside its picture.
Every wait polls for a condition with a generous bound: nothing depends on timing.

  view_replay_browser_test.py --sbs build/sbs --source . --out build
"""
import argparse
import os
import re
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
        # The heavy box goes at 120 s and two light ones come: the count is of the boxes then.
        want = "boxes at the goal: 0 of %d" % (2 if t > 120 else 1)
        if progress(d) != want:
            fail("at %.0f s the replay says '%s', want '%s'" % (t, progress(d), want))
    check_no_console_error(d, "timeline use")
    d.save_screenshot(os.path.join(args.out, "replay-timeline.png"))
    print("timeline: ok (%d strip colours checked, 2 clicks)" % checked)


def progress(d):
    return d.find_element(By.ID, "progress").text


def seek(d, cycle):
    js(d, "const s = document.getElementById('time'); s.value = %d; s.dispatchEvent(new Event('input'));" % cycle)


def test_progress(args, d, work):
    """The paper's S2, seed 1: b2 reaches the goal at 15.6 s, b1 at 92.9 s (the task done at 94.7 s)."""
    html = os.path.join(work, "progress-replay.html")
    out = subprocess.run([args.sbs, "run", os.path.join(args.source, "rules", "yamada-saito.sbs"), "--scenario", "s2",
                          "--seed", "1", "--html", html], check=False, stdout=subprocess.PIPE, text=True).stdout
    if not os.path.exists(html):
        fail("sbs run --html wrote no replay")
    # The run's own word on when the task was done (both boxes at the goal at once).
    said = re.search(r"2 of 2 boxes at the goal after ([0-9.]+) s", out)
    if not said:
        fail("sbs run did not say when the task was done: %s" % out[:200])
    done_s = float(said.group(1))
    d.get("file://" + html)
    eventually("the replay draws", lambda: clock_s(d) is not None)
    # When each box first touched the goal, in cycles, from the page's data (the world's own test).
    first = js(d, "return run.boxes.map(b => [b.name, b.goal.length ? b.goal[0][0] : null]);")
    if [n for n, _ in first] != ["b1", "b2"] or any(k is None for _, k in first) or not first[1][1] < first[0][1]:
        fail("the replay's boxes do not say when they reached the goal: %s" % first)
    (b1, k1), (b2, k2) = first
    if abs(k2 * 0.1 - 15.6) > 0.05 or abs(k1 * 0.1 - 92.9) > 0.05:
        fail("b2 and b1 reached the goal at %.1f and %.1f s, the run says 15.6 and 92.9" % (k2 * 0.1, k1 * 0.1))
    # b2 was pushed out at 90.9 s and came back when the task was done: both in at once only then.
    kd = int(round(done_s * 10))
    if not k1 < kd:
        fail("the task was done at %.1f s, before b1 reached the goal at %.1f s" % (done_s, k1 * 0.1))
    if progress(d) != "boxes at the goal: 0 of 2":
        fail("at 0 s the replay says '%s'" % progress(d))
    for cycle, want in [(k2 - 1, "boxes at the goal: 0 of 2"),
                        (k2, "boxes at the goal: 1 of 2 (b2 at %.1f s)" % (k2 * 0.1)),
                        (k1 - 1, "boxes at the goal: 0 of 2 (b2 at %.1f s)" % (k2 * 0.1)),
                        (k1, "boxes at the goal: 1 of 2 (b2 at %.1f s, b1 at %.1f s)" % (k2 * 0.1, k1 * 0.1)),
                        (kd, "boxes at the goal: 2 of 2 (b2 at %.1f s, b1 at %.1f s): task done" % (k2 * 0.1, k1 * 0.1)),
                        (kd - 1, "boxes at the goal: 1 of 2 (b2 at %.1f s, b1 at %.1f s)" % (k2 * 0.1, k1 * 0.1)),
                        (10, "boxes at the goal: 0 of 2")]:
        seek(d, cycle)
        eventually("the playhead at cycle %d" % cycle, lambda: clock_s(d) is not None and abs(clock_s(d) - cycle * 0.1) < 1e-6)
        if progress(d) != want:
            fail("at %.1f s the replay says '%s', want '%s'" % (cycle * 0.1, progress(d), want))
    if js(d, "return document.getElementById('progress').className;") != "":
        fail("the progress is marked done before the task is")
    # Playing over b2's arrival at 1x: the count follows.
    seek(d, k2 - 5)
    js(d, "document.getElementById('speed').value = '1';")
    d.find_element(By.ID, "play").click()
    eventually("the count follows the playing replay", lambda: progress(d).startswith("boxes at the goal: 1 of 2"))
    d.find_element(By.ID, "play").click()
    seek(d, kd)
    eventually("the end", lambda: progress(d).endswith("task done"))
    if js(d, "return document.getElementById('progress').className;") != "done":
        fail("the progress is not marked done at the end")
    check_no_console_error(d, "progress")
    print("progress: ok (b2 at %.1f s, b1 at %.1f s)" % (k2 * 0.1, k1 * 0.1))
    # Run with the rules' absolute path: the page names the file, not the path.
    want = "S2 - yamada-saito.sbs - seed 1"
    if d.find_element(By.TAG_NAME, "h3").text != want or d.title != want:
        fail("the replay is titled '%s' ('%s'), want '%s'" % (d.find_element(By.TAG_NAME, "h3").text, d.title, want))
    for width in (1000, 1500):
        d.execute_cdp_cmd("Emulation.setDeviceMetricsOverride", {"width": width, "height": 900, "deviceScaleFactor": 1, "mobile": False})
        try:
            d.refresh()
            eventually("the replay draws at %d px" % width, lambda: clock_s(d) is not None)
            bad = js(d, """
              const page = document.documentElement.clientWidth, out = [];
              const items = [...document.querySelectorAll('#legend > *, #bar > *')];
              if (items.length < 12) out.push('only ' + items.length + ' legend and control items');
              for (const e of items.concat([...document.querySelectorAll('h3, #progress, #legend, #bar, canvas')])) {
                const r = [...e.getClientRects()];
                if (items.includes(e) && r.length !== 1) out.push(e.textContent + ': broken over ' + r.length + ' lines');
                if (r.some(b => b.right > page)) out.push(e.textContent + ' ' + e.id + ': past the page (' + page + ' px)');
              }
              if (document.documentElement.scrollWidth > page) out.push('the page scrolls sideways');
              return out;""")
            if bad:
                fail("at %d px: %s" % (width, bad))
        finally:
            d.execute_cdp_cmd("Emulation.clearDeviceMetricsOverride", {})
    print("layout: ok (title, legend and controls at 1000 and 1500 px)")


def test_list(args, d, work):
    """At 1400x900 the controls and the progress are above the arena, in the window; two robots'
    list is open, swarm-400's 400 folded under a summary that counts them."""
    html = os.path.join(work, "swarm-replay.html")
    subprocess.run([args.sbs, "run", os.path.join(args.source, "rules", "yamada-saito.sbs"), "--scenario", "swarm-400",
                    "--seed", "1", "--time", "3", "--html", html], check=False, stdout=subprocess.DEVNULL)
    if not os.path.exists(html):
        fail("sbs run --html wrote no replay")
    d.execute_cdp_cmd("Emulation.setDeviceMetricsOverride", {"width": 1400, "height": 900, "deviceScaleFactor": 1, "mobile": False})
    try:
        for page, robots in [(os.path.join(work, "progress-replay.html"), 2), (html, 400)]:
            d.get("file://" + page)
            eventually("the replay draws", lambda: clock_s(d) is not None)
            where = js(d, """const r = id => document.getElementById(id).getBoundingClientRect();
              return [r('bar').bottom, r('progress').bottom, r('view').top, window.innerHeight];""")
            if not (where[0] <= where[2] and where[1] <= where[2] and where[1] <= where[3]):
                fail("%d robots: the controls and progress (bottom %s, %s px) are not above the arena (top %s px) in the %s px window"
                     % (robots, where[0], where[1], where[2], where[3]))
            folded = not js(d, "return document.getElementById('list').open;")
            summary = d.find_element(By.ID, "summary").text
            if folded != (robots > 20) or not summary.startswith("%d robots: " % robots):
                fail("%d robots: the list is %s, its summary '%s'" % (robots, "folded" if folded else "open", summary))
            height = js(d, "return document.documentElement.scrollHeight;")
            if height > 1400:
                fail("%d robots: the page is %d px tall" % (robots, height))
        d.find_element(By.TAG_NAME, "summary").click()
        eventually("the unfolded list lists every robot", lambda: len(d.find_element(By.ID, "info").text.splitlines()) >= 400)
        check_no_console_error(d, "robot list")
    finally:
        d.execute_cdp_cmd("Emulation.clearDeviceMetricsOverride", {})
    print("list: ok (controls above the arena, 400 robots folded, %d px tall)" % height)


def test_svg_text(args, d, work):
    """`sbs run --svg` in a window 1000 px wide: every text inside the viewBox and the window,
    measured by the browser (getBBox, getBoundingClientRect): the paper's S3 over 1800 s,
    S4 -> S2 cut at 121 s (its events' label by the strips' end) and swarm-400's 11 m table."""
    d.execute_cdp_cmd("Emulation.setDeviceMetricsOverride", {"width": 1000, "height": 900, "deviceScaleFactor": 1, "mobile": False})
    try:
        for name, extra in [("s3", ["--seed", "1"]), ("s4-to-s2", ["--seed", "7", "--time", "121"]),
                            ("swarm-400", ["--seed", "1", "--time", "2"])]:
            svg = os.path.join(work, name + ".svg")
            subprocess.run([args.sbs, "run", os.path.join(args.source, "rules", "yamada-saito.sbs"), "--scenario", name,
                            "--svg", svg] + extra, check=False, stdout=subprocess.DEVNULL)
            if not os.path.exists(svg):
                fail("sbs run --svg wrote no picture")
            d.get("file://" + svg)
            out = eventually("the SVG loads", lambda: js(d, """
              const s = document.documentElement; if (!s || s.tagName !== 'svg') return null;
              // the viewBox, or without one the picture's size
              const v = s.viewBox.baseVal && s.viewBox.baseVal.width ? s.viewBox.baseVal
                      : {x: 0, y: 0, width: s.width.baseVal.value, height: s.height.baseVal.value};
              const texts = [...s.querySelectorAll('text')];
              return [v.width, v.height, texts.length, texts.map(t => { const b = t.getBBox(), c = t.getBoundingClientRect();
                return [t.textContent, b.x, b.y, b.x + b.width, b.y + b.height, c.right]; })
                .filter(([_, x0, y0, x1, y1, right]) => x0 < v.x || y0 < v.y || x1 > v.x + v.width || y1 > v.y + v.height ||
                                                        right > window.innerWidth)];"""))
            w, h, n, outside = out
            if outside:
                fail("%s: texts past the %gx%g picture or the 1000 px window: %s" % (name, w, h, outside[:5]))
            if n < 20:
                fail("%s: only %d texts in the picture" % (name, n))
            print("svg %s: ok (%d texts inside %gx%g)" % (name, n, w, h))
    finally:
        d.execute_cdp_cmd("Emulation.clearDeviceMetricsOverride", {})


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
        test_progress(args, d, work)
        test_list(args, d, work)
        test_svg_text(args, d, work)
    finally:
        d.quit()
        shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""The studio page and the static replay in a real browser (headless Chromium through
Selenium and chromedriver), used as a person uses them: the page loads without a console
error, robots are drawn, pause stops the clock, step advances it by one cycle, clicking a
robot shows its explain table, a broken save shows the diagnostic text (and the fix clears
it), the file deleted is said to be gone (and loaded when it is back); the replay plays, its slider and #t= work; a line of robots is marked in both. Screenshots go into the build folder.
Every wait polls for a condition with a generous bound: nothing depends on timing.

  studio_browser_test.py --sbs build/sbs --source . --out build [--screenshot docs/img/studio.png]
  studio_browser_test.py ... --fps SECONDS [--fps-speed X]   (the page's frame rate with swarm-400; prints it)
"""
import argparse
import json
import os
import shutil
import socket
import subprocess
import sys
import tempfile
import time
import urllib.request

from selenium import webdriver
from selenium.webdriver.chrome.service import Service
from selenium.webdriver.common.action_chains import ActionChains
from selenium.webdriver.common.by import By

BOUND_S = 90  # the most any condition may take on a loaded machine


def fail(msg):
    print("FAIL: " + msg, file=sys.stderr)
    sys.exit(1)


def eventually(what, cond, bound=BOUND_S):
    end = time.monotonic() + bound
    while time.monotonic() < end:
        v = cond()
        if v:
            return v
        time.sleep(0.05)
    v = cond()
    if not v:
        fail("timed out waiting for: " + what)
    return v


def browser(out):
    # Selenium polls chromedriver at localhost and chromedriver opens Chromium's DevTools socket
    # at ws://localhost:PORT: without a name for it both only time out, after 30 s.
    try:
        socket.getaddrinfo("localhost", None)
    except OSError as e:
        fail("'localhost' does not resolve (%s): chromedriver needs it; add '127.0.0.1 localhost' "
             "to /etc/hosts (script/bootstrap --test does)" % e)
    o = webdriver.ChromeOptions()
    o.binary_location = shutil.which("chromium") or "/usr/bin/chromium"
    for a in ["--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
              "--window-size=1500,1000", "--user-data-dir=" + tempfile.mkdtemp(prefix="sbs-chromium-", dir=out)]:
        o.add_argument(a)
    o.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    service = Service(shutil.which("chromedriver") or "/usr/bin/chromedriver")
    return webdriver.Chrome(service=service, options=o)


def console_errors(d):
    return [e for e in d.get_log("browser") if e.get("level") == "SEVERE"]


def check_no_console_error(d, where):
    errs = console_errors(d)
    if errs:
        fail(where + ": console errors: " + json.dumps(errs))


def js(d, code):
    return d.execute_script(code)


def robot_pixels_drawn(d):
    """Every robot of the drawn frame has its fill colour at its place on the canvas."""
    return js(d, """
      const s = window.sbsStudio, a = s && s.arena, f = a && a.last;
      if (!f || !f.robots.length) return false;
      const g = a.cv.getContext('2d'), rad = a.world.robot_d / 2 * a.scale;
      const hex = c => [1, 3, 5].map(i => parseInt(c.substr(i, 2), 16));
      return f.robots.every(r => {
        const want = hex(r.live ? SbsPlayer.colourOf(r.sit) : SbsPlayer.offColour);
        // two points half a radius left and right of the centre: one is off the heading line
        return [-0.5, 0.5].some(k => {
          const p = g.getImageData(Math.round(a.X(r.x) + k * rad), Math.round(a.Y(r.y)), 1, 1).data;
          return Math.abs(p[0] - want[0]) < 8 && Math.abs(p[1] - want[1]) < 8 && Math.abs(p[2] - want[2]) < 8;
        });
      });""")


def start_studio(args, rules, scenario, speed, env, cwd=None):
    p = subprocess.Popen([args.sbs, "studio", rules, "--scenario", scenario, "--port", "0", "--speed", str(speed)],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, cwd=cwd or args.source, env=env)
    url = p.stdout.readline().strip()
    if not url.startswith("http://127.0.0.1:"):
        p.kill()
        fail("sbs studio printed no address: " + url + p.stderr.read())
    return p, url


def api(url, path):
    with urllib.request.urlopen(url + path.lstrip("/"), timeout=30) as r:
        return json.loads(r.read())


def test_studio(args, d, work, env):
    rules = os.path.join(work, "rules.sbs")
    rules_arg, cwd = rules, None
    if args.screenshot:  # the README's picture names the file as a user types it, not the scratch folder
        os.makedirs(os.path.join(work, "rules"))
        rules_arg, cwd = os.path.join("rules", "yamada-saito.sbs"), work
        rules = os.path.join(work, rules_arg)
    shutil.copy(os.path.join(args.source, "rules", "yamada-saito.sbs"), rules)
    good = open(rules).read()
    p, url = start_studio(args, rules_arg, "s3", 1, env, cwd)
    try:
        # The run waits at 0 s for its first page: opened late, the page still sees the start.
        eventually("the world is built", lambda: not api(url, "/api/state")["loading"])
        time.sleep(0.5)  # (no assertion needs it: it only gives a run that does not wait the chance to go)
        first = api(url, "/api/state")
        if first["cycle"] != 0 or not first["waiting_for_page"]:
            fail("sbs studio ran before a page opened: cycle %d" % first["cycle"])
        d.get(url)
        eventually("the page draws the first picture", lambda: js(d, "return window.sbsStudio && window.sbsStudio.frames > 0"))
        # Run until every robot has decided at least once (they switch on within a few seconds).
        eventually("every robot decided", lambda: js(d, "const s = window.sbsStudio.state; return s.robots.every(r => r.situation !== null)"))
        if args.screenshot:  # the README's picture: a few minutes in, when the robots have met
            js(d, "fetch('/api/control', {method: 'POST', headers: {'Content-Type': 'application/json'}, body: JSON.stringify({command: 'speed', value: 30})})")
            eventually("three minutes in", lambda: api(url, "/api/state")["time_s"] > 180, bound=300)
        eventually("robots drawn", lambda: robot_pixels_drawn(d))
        check_no_console_error(d, "studio page load")

        # Pause: the clock stops (the state says so, and stays put).
        d.find_element(By.ID, "pause").click()
        eventually("paused", lambda: js(d, "return window.sbsStudio.state.running === false"))
        cycle = js(d, "return window.sbsStudio.state.cycle")
        clock = d.find_element(By.ID, "clock").text
        if "paused" not in clock:
            fail("the clock does not say paused: " + clock)
        time.sleep(0.5)  # (no assertion needs it: it only gives a wrong clock the chance to move)
        if js(d, "return window.sbsStudio.state.cycle") != cycle or api(url, "/api/state")["cycle"] != cycle:
            fail("the clock moved while paused")
        if d.find_element(By.ID, "clock").text != clock:
            fail("the clock text changed while paused")

        # Step: one cycle, and only one.
        d.find_element(By.ID, "step").click()
        eventually("one step", lambda: js(d, "return window.sbsStudio.state.cycle") == cycle + 1)
        eventually("the clock shows the step", lambda: ("cycle %d," % (cycle + 1)) in d.find_element(By.ID, "clock").text)
        if api(url, "/api/state")["cycle"] != cycle + 1:
            fail("step did not advance exactly one cycle")

        # Click a robot whose decision has a ranking: its panel shows the explain table.
        def robot_with_ranking():
            for r in api(url, "/api/state")["robots"]:
                try:
                    e = api(url, "/api/explain?robot=" + r["name"])
                except Exception:
                    continue
                if e["ranking"]:
                    return r["name"], e
            d.find_element(By.ID, "step").click()  # none yet: one more cycle
            return None
        name, expl = eventually("a robot with applicable behaviors", robot_with_ranking)
        eventually("the page has the latest state", lambda: js(d, "return window.sbsStudio.state.cycle") == api(url, "/api/state")["cycle"])
        x, y = js(d, """const a = window.sbsStudio.arena, r = window.sbsStudio.state.robots.find(r => r.name === arguments[0]);
                       const b = a.cv.getBoundingClientRect(), p = a.pagePoint(r.x_mm, r.y_mm);
                       return [p[0] - (b.left + b.width / 2), p[1] - (b.top + b.height / 2)];""".replace("arguments[0]", json.dumps(name)))
        canvas = d.find_element(By.ID, "view")
        ActionChains(d).move_to_element_with_offset(canvas, int(round(x)), int(round(y))).click().perform()
        eventually("the robot is selected", lambda: js(d, "return window.sbsStudio.selected") == name)
        table = eventually("the explain table", lambda: d.find_elements(By.ID, "explain"))
        text = table[0].text
        if expl["ranking"][0]["id"] not in text or "wins" not in text:
            fail("the explain table does not show the winner %s: %s" % (expl["ranking"][0]["id"], text))
        panel = d.find_element(By.ID, "panel").text
        for word in ["situation", "states that hold", "recognizer", "M =", "T ="]:
            if word not in panel:
                fail("the robot panel lacks '%s': %s" % (word, panel))
        bars = d.find_elements(By.CSS_SELECTOR, "#panel .bar")
        if len(bars) != 16:
            fail("the panel shows %d reading bars, not 8 + 8" % len(bars))
        # The body with its sensors around it, and the levels its states compare with on the bars.
        eventually("the robot's body is drawn", lambda: d.find_elements(By.CSS_SELECTOR, "#panel svg#body"))
        rays = js(d, "return [...document.querySelectorAll('#body line title')].map(t => t.textContent)")
        if len(rays) != 8 or not all(("sensor %d" % i) in rays[i] for i in range(8)):
            fail("the body does not show the 8 sensors by number: %s" % rays)
        marks = js(d, "return [...document.querySelectorAll('#panel .bar.prox i.object')].map(e => e.style.bottom)")
        want = 100 * expl["body"]["object_threshold"] / expl["body"]["reading_max"]
        if len(marks) != 8 or any(abs(float(m.rstrip("%")) - want) > 0.06 for m in marks):
            fail("the proximity bars do not mark object-threshold at %s: %s" % (want, marks))
        panel = d.find_element(By.ID, "panel").text
        for word in ["object-threshold %g" % expl["body"]["object_threshold"], "presence-threshold", "taller = brighter",
                     "forward"]:
            if word not in panel:
                fail("the robot panel does not explain '%s': %s" % (word, panel))
        legend = d.find_element(By.ID, "legend").text
        for word in ["lamp", "goal wall", "box", "heading", "switched off"]:
            if word not in legend:
                fail("the legend lacks the %s: %s" % (word, legend))
        prog = d.find_element(By.ID, "progress").text
        if not prog.startswith("boxes at the goal: 0 of 1"):
            fail("the page does not say how many boxes are at the goal: " + prog)
        svg = js(d, "return window.sbsStudio.arenaSvg()")
        if svg.count("<circle") != 1 + len(api(url, "/api/state")["robots"]) or "<rect" not in svg:
            fail("the SVG export does not hold the lamp and every robot: " + svg[:300])
        d.find_element(By.ID, "save-png").click()
        if not d.find_element(By.ID, "save-png").get_attribute("href").startswith("data:image/png;base64,"):
            fail("save PNG does not give the picture")
        d.save_screenshot(os.path.join(args.out, "studio-panel.png"))
        check_no_console_error(d, "after clicking a robot")
        if args.screenshot:
            os.makedirs(os.path.dirname(os.path.abspath(args.screenshot)), exist_ok=True)
            d.save_screenshot(args.screenshot)

        # A broken save: the diagnostic text shows, the old rules keep running (version stays).
        version = api(url, "/api/state")["rules"]["version"]
        where = lambda: js(d, "const b = document.getElementById('view').getBoundingClientRect(); "
                              "return [b.left, b.top, document.getElementById('bar').offsetHeight]")
        before = where()
        with open(rules, "w") as f:
            f.write(good + "\nsbs SBS-9 {\n  B-99: if no-such-state then go-ahead\n}\n")
        diag = eventually("the diagnostic text", lambda: d.find_element(By.ID, "diagnostics").text)
        eventually("the page says the save was refused", lambda: "refused" in d.find_element(By.ID, "rules").text)
        if where() != before:
            fail("a refused save moves the table or the toolbar: %s, before %s" % (where(), before))
        if os.path.basename(rules) + ":" not in diag or "error" not in diag or "no-such-state" not in diag:
            fail("the diagnostics panel does not show the error with its place: " + diag)
        if api(url, "/api/state")["rules"]["version"] != version:
            fail("a broken save changed the rules version")
        d.save_screenshot(os.path.join(args.out, "studio-broken-save.png"))
        with open(rules, "w") as f:
            f.write(good)
        eventually("the fix clears the diagnostics", lambda: d.find_element(By.ID, "diagnostics").text == "")
        if where() != before:
            fail("clearing the diagnostics moves the table or the toolbar: %s, before %s" % (where(), before))
        eventually("the fix is loaded", lambda: api(url, "/api/state")["rules"]["version"] == version + 1)

        # The file deleted: the page says it is gone and the rules in use stay; back, it is loaded.
        os.remove(rules)
        eventually("the page says the file is gone",
                   lambda: "the file is gone" in d.find_element(By.ID, "diagnostics").text and
                   "the file is gone" in d.find_element(By.ID, "rules").text)
        if api(url, "/api/state")["rules"]["version"] != version + 1:
            fail("deleting the file changed the rules version")
        d.save_screenshot(os.path.join(args.out, "studio-file-gone.png"))
        with open(rules, "w") as f:
            f.write(good)
        eventually("the file back is loaded", lambda: api(url, "/api/state")["rules"]["version"] == version + 2)
        eventually("the page no longer says it is gone",
                   lambda: d.find_element(By.ID, "diagnostics").text == "" and
                   "gone" not in d.find_element(By.ID, "rules").text)
        check_no_console_error(d, "after the saves")
        d.save_screenshot(os.path.join(args.out, "studio.png"))
        print("studio page: ok (screenshots in %s)" % args.out)
    finally:
        d.get("about:blank")  # leave before the server goes (a stream cut by its end is logged)
        d.get_log("browser")
        p.terminate()
        try:
            code = p.wait(timeout=30)
        except subprocess.TimeoutExpired:
            p.kill()
            fail("sbs studio did not stop on SIGTERM")
        if code != 0:
            fail("sbs studio exited %d on SIGTERM: %s" % (code, p.stderr.read()))


def test_swarm(args, d, work, env):
    """The scenario menu keeps the person's choice while S3 runs, until restart, and the restart
    runs even from a pause; then 400 robots read: the table fits the window, labels only where
    they fit (and on hover), zoom, a robot list that is folded and filters."""
    rules = os.path.join(work, "rules-swarm.sbs")
    shutil.copy(os.path.join(args.source, "rules", "yamada-saito.sbs"), rules)
    p, url = start_studio(args, rules, "s3", 1, env)
    try:
        d.get(url)
        eventually("the page draws", lambda: js(d, "return window.sbsStudio && window.sbsStudio.frames > 0"))
        eventually("the menu lists swarm-400", lambda: js(d, "return [...document.getElementById('scenario').options].some(o => o.value === 'swarm-400')"))
        js(d, "const m = document.getElementById('scenario'); m.value = 'swarm-400'; m.dispatchEvent(new Event('change'));")
        seq = js(d, "return window.sbsStudio.state.seq")
        eventually("more pictures of the run", lambda: js(d, "return window.sbsStudio.state.seq") > seq + 5)
        if d.find_element(By.ID, "scenario").get_attribute("value") != "swarm-400":
            fail("the scenario menu jumped back while the run went: " + d.find_element(By.ID, "scenario").get_attribute("value"))
        d.find_element(By.ID, "pause").click()
        eventually("paused", lambda: js(d, "return window.sbsStudio.state.running === false"))
        d.find_element(By.ID, "restart").click()
        eventually("swarm-400 runs", lambda: js(d, "const s = window.sbsStudio.state; return s.scenario === 'swarm-400' && "
                                                   "!s.loading && s.robots.length === 400 && s.running && s.cycle > 0"), bound=240)
        eventually("robots decided", lambda: js(d, "return window.sbsStudio.state.robots.filter(r => r.situation !== null).length > 100"), bound=240)
        eventually("drawn", lambda: js(d, "return window.sbsStudio.arena.last.robots.length === 400"))
        view = js(d, "const b = document.getElementById('view').getBoundingClientRect(); return [b.right, b.bottom, window.innerWidth, window.innerHeight]")
        if view[0] > view[2] or view[1] > view[3]:
            fail("the table does not fit the window: canvas to %s, window %s" % (view[:2], view[2:]))
        if not js(d, "return document.getElementById('list').open === false"):
            fail("the list of 400 robots is not folded")
        height = js(d, "return document.documentElement.scrollHeight")
        if height > 2 * view[3]:
            fail("the page is %d px tall with 400 robots" % height)
        summary = d.find_element(By.ID, "summary").text
        if not summary.startswith("400 robots: "):
            fail("the list's summary does not count the robots: " + summary)
        labelled = js(d, "return window.sbsStudio.arena.labelled.length")
        if labelled > 40:
            fail("%d of 400 robots labelled at the fitted scale: the labels bury them" % labelled)
        d.save_screenshot(os.path.join(args.out, "studio-swarm-400.png"))
        # Hover: the robot under the pointer is named, labels or not.
        name = js(d, "return window.sbsStudio.state.robots[200].name")
        x, y = js(d, """const a = window.sbsStudio.arena, r = window.sbsStudio.state.robots[200];
                       const b = a.cv.getBoundingClientRect(), p = a.pagePoint(r.x_mm, r.y_mm);
                       return [p[0] - (b.left + b.width / 2), p[1] - (b.top + b.height / 2)];""")
        js(d, "document.getElementById('pause').click()")
        eventually("paused", lambda: js(d, "return window.sbsStudio.state.running === false"))
        canvas = d.find_element(By.ID, "view")
        ActionChains(d).move_to_element_with_offset(canvas, int(round(x)), int(round(y))).perform()
        eventually("the hovered robot is labelled", lambda: name in js(d, "return window.sbsStudio.arena.labelled"))
        # Zoom: nearer, more robots have room for their labels.
        for _ in range(4):
            d.find_element(By.ID, "zoom-in").click()
        eventually("zoomed", lambda: js(d, "return window.sbsStudio.arena.zoom") > 4)
        eventually("drawn zoomed", lambda: js(d, "return window.sbsStudio.arena.labelled.length") > labelled)
        d.save_screenshot(os.path.join(args.out, "studio-swarm-400-zoomed.png"))
        d.find_element(By.ID, "zoom-fit").click()
        eventually("fitted again", lambda: js(d, "return window.sbsStudio.arena.zoom") == 1)
        # The list: unfolded, filtered by situation, only those robots.
        d.find_element(By.ID, "summary").click()
        sit = js(d, "const s = window.sbsStudio.state; return s.robots.find(r => r.situation).situation")
        js(d, "const m = document.getElementById('filter-situation'); m.value = arguments[0]; m.dispatchEvent(new Event('input'));".replace("arguments[0]", json.dumps(sit)))
        want = js(d, "return window.sbsStudio.state.robots.filter(r => r.situation === arguments[0]).length".replace("arguments[0]", json.dumps(sit)))
        rows = eventually("the filtered list", lambda: [l for l in d.find_element(By.ID, "robots").text.split("\n") if l.startswith("r")])
        if len(rows) != want or not all((": " + sit + " ") in l for l in rows):
            fail("filtered by %s the list shows %d rows, not the %d in it: %s" % (sit, len(rows), want, rows[:5]))
        check_no_console_error(d, "swarm-400")
        js(d, "document.getElementById('list').scrollIntoView()")
        d.save_screenshot(os.path.join(args.out, "studio-swarm-400-list.png"))
        print("swarm: ok")
    finally:
        d.get("about:blank")
        d.get_log("browser")
        p.terminate()
        p.wait(timeout=30)


def test_replay(args, d, work):
    html = os.path.join(args.out, "studio-test-replay.html")
    subprocess.run([args.sbs, "run", os.path.join(args.source, "rules", "yamada-saito.sbs"), "--scenario",
                    os.path.join(args.source, "tests", "scenarios", "s1-fixed.toml"), "--html", html],
                   check=False, cwd=work, stdout=subprocess.DEVNULL)
    if not os.path.exists(html):
        fail("sbs run --html wrote no replay")
    d.get("file://" + html)
    eventually("the replay draws", lambda: js(d, "return document.getElementById('clock').textContent.length > 0"))
    check_no_console_error(d, "replay load")
    # The robot is drawn in its situation's colour at its place.
    drawn = js(d, """
      const a = arena, f = a.last; if (!f || !f.robots.length) return false;
      const g = a.cv.getContext('2d'), rad = a.world.robot_d / 2 * a.scale;
      const hex = c => [1, 3, 5].map(i => parseInt(c.substr(i, 2), 16));
      return f.robots.every(r => { const w = hex(r.live ? SbsPlayer.colourOf(r.sit) : SbsPlayer.offColour);
        return [-0.5, 0.5].some(k => { const p = g.getImageData(Math.round(a.X(r.x) + k * rad), Math.round(a.Y(r.y)), 1, 1).data;
          return Math.abs(p[0] - w[0]) < 8 && Math.abs(p[1] - w[1]) < 8 && Math.abs(p[2] - w[2]) < 8; }); });""")
    if not drawn:
        fail("the replay does not draw its robot")
    start = d.find_element(By.ID, "clock").text
    if not start.startswith("0.0 s of"):
        fail("the replay does not open at 0 s: " + start)
    # A run of seconds plays at 1x by default (the whole run in about 20 s), not in a blink.
    if d.find_element(By.ID, "speed").get_attribute("value") != "1":
        fail("a %s run's replay opens at %sx" % (start.split(" of ")[1], d.find_element(By.ID, "speed").get_attribute("value")))
    js(d, "document.getElementById('speed').value = '1';")  # real time: it cannot reach its end (9 s) first
    d.find_element(By.ID, "play").click()
    eventually("the replay plays", lambda: not d.find_element(By.ID, "clock").text.startswith("0.0 s"))
    d.find_element(By.ID, "play").click()  # pause
    if d.find_element(By.ID, "play").text != "play":
        fail("the play button does not pause")
    js(d, "const s = document.getElementById('time'); s.value = 50; s.dispatchEvent(new Event('input'));")
    eventually("the slider moves the playhead", lambda: d.find_element(By.ID, "clock").text.startswith("5.0 s of"))
    info = d.find_element(By.ID, "info").text
    if not info.startswith("r1: S") or " -> " not in info:
        fail("the replay's robot list does not show r1's situation, behavior and action: " + info)
    d.save_screenshot(os.path.join(args.out, "replay-info.png"))
    d.get("file://" + html + "#t=3")
    d.refresh()
    eventually("#t=3 opens at 3 s", lambda: d.find_element(By.ID, "clock").text.startswith("3.0 s of"))
    check_no_console_error(d, "replay use")
    d.save_screenshot(os.path.join(args.out, "replay.png"))
    print("replay: ok")


LINE_BAND_JS = """
  const a = arguments[0], f = a && a.last;
  if (!f || !f.lines || f.lines.length !== 1) return false;
  // Between the head and the robot behind it, in the gap between their bodies: the band's orange
  // over the table (rgba(255,140,0,0.6) on #fbfaf5).
  const l = f.lines[0], x = (l[0][0] + l[1][0]) / 2, y = (l[0][1] + l[1][1]) / 2;
  const p = a.cv.getContext('2d').getImageData(Math.round(a.X(x)), Math.round(a.Y(y)), 1, 1).data;
  return Math.abs(p[0] - 253) < 12 && Math.abs(p[1] - 184) < 12 && Math.abs(p[2] - 98) < 12;"""


def test_lines(args, d, work, env):
    """A line of robots that stand still (tests/scenarios/line-fixed.toml) is marked in the replay
    once it has held 1 s, and on the studio page."""
    rules = os.path.join(args.source, "tests", "rules", "stand-still.sbs")
    scenario = os.path.join(args.source, "tests", "scenarios", "line-fixed.toml")
    html = os.path.join(args.out, "studio-test-line-replay.html")
    subprocess.run([args.sbs, "run", rules, "--scenario", scenario, "--time", "3", "--html", html],
                   check=False, cwd=work, stdout=subprocess.DEVNULL)
    if not os.path.exists(html):
        fail("sbs run --html wrote no replay of the line")
    d.get("file://" + html + "#t=0.5")
    eventually("the line replay draws", lambda: d.find_element(By.ID, "clock").text.startswith("0.5 s of"))
    if js(d, "return arena.last.lines.length") != 0:
        fail("the replay marks a line before it has held 1 s")
    if "line: robots queued" not in d.find_element(By.ID, "legend").text:
        fail("the replay's legend has no entry for lines: " + d.find_element(By.ID, "legend").text)
    js(d, "const s = document.getElementById('time'); s.value = 20; s.dispatchEvent(new Event('input'));")
    eventually("the slider moves to 2 s", lambda: d.find_element(By.ID, "clock").text.startswith("2.0 s of"))
    if not d.execute_script("return (function() {" + LINE_BAND_JS + "}).apply(null, [arena])"):
        fail("the replay does not draw the line's band at 2 s")
    if "line: r1 < r2 < r3 < r4" not in d.find_element(By.ID, "info").text:
        fail("the replay's list does not name the line: " + d.find_element(By.ID, "info").text)
    check_no_console_error(d, "line replay")
    d.save_screenshot(os.path.join(args.out, "replay-line.png"))

    p, url = start_studio(args, rules, scenario, 10, env)
    try:
        d.get(url)
        eventually("the page shows the line", lambda: js(d, "const s = window.sbsStudio.state; return s && s.lines.length === 1"))
        eventually("the page draws the line's band",
                   lambda: d.execute_script("return (function() {" + LINE_BAND_JS + "}).apply(null, [window.sbsStudio.arena])"))
        if "line: robots queued" not in d.find_element(By.ID, "legend").text:
            fail("the studio's legend has no entry for lines")
        eventually("the robot list names the line", lambda: "line at b1: r1 < r2 < r3 < r4" in d.find_element(By.ID, "robots").text)
        check_no_console_error(d, "studio line")
        d.save_screenshot(os.path.join(args.out, "studio-line.png"))
    finally:
        d.get("about:blank")
        d.get_log("browser")
        p.terminate()
        p.wait(timeout=30)
    print("lines: ok")


def measure_fps(args, d, work, env, seconds):
    rules = os.path.join(work, "rules-fps.sbs")
    shutil.copy(os.path.join(args.source, "rules", "yamada-saito.sbs"), rules)
    p, url = start_studio(args, rules, "swarm-400", args.fps_speed, env)
    try:
        d.get(url)
        eventually("the page draws", lambda: js(d, "return window.sbsStudio && window.sbsStudio.frames > 0"))
        eventually("robots decided", lambda: js(d, "return window.sbsStudio.state.robots.filter(r => r.situation !== null).length > 300"))
        f0, e0, t0 = js(d, "return [window.sbsStudio.frames, window.sbsStudio.events, performance.now()]")
        time.sleep(seconds)
        f1, e1, t1 = js(d, "return [window.sbsStudio.frames, window.sbsStudio.events, performance.now()]")
        draw_ms, parse_ms = js(d, "return [window.sbsStudio.drawMs.slice().sort((a, b) => a - b), window.sbsStudio.parseMs.slice().sort((a, b) => a - b)]")
        st = api(url, "/api/state")
        check_no_console_error(d, "swarm-400")
        dt = (t1 - t0) / 1000
        print("swarm-400 at speed %g (%d robots): %.1f frames/s drawn, %.1f state events/s received, over %.1f s; state JSON %d KB"
              % (args.fps_speed, len(st["robots"]), (f1 - f0) / dt, (e1 - e0) / dt, dt, len(json.dumps(st)) // 1024))
        print("  drawing a frame: median %.1f ms; parsing an event: median %.1f ms (the last 100 of each)"
              % (draw_ms[len(draw_ms) // 2], parse_ms[len(parse_ms) // 2]))
        d.save_screenshot(os.path.join(args.out, "studio-swarm-400.png"))
    finally:
        d.get("about:blank")
        p.terminate()
        p.wait(timeout=30)


# Each robot drawn by its own body: at 0.9 and 1.15 of the Khepera's radius (24.8 and 31.6 mm)
# above its centre, off the heading line; the e-puck (35 mm) covers both, the Khepera the first.
MODEL_BODIES_JS = """
  const a = arguments[0], f = a && a.last;
  if (!f || f.robots.length !== 2) return 'robots: ' + (f ? f.robots.length : 'none');
  const g = a.cv.getContext('2d'), hex = c => [1, 3, 5].map(i => parseInt(c.substr(i, 2), 16));
  const filled = (r, mm) => { const w = hex(r.live ? SbsPlayer.colourOf(r.sit) : SbsPlayer.offColour);
    const p = g.getImageData(Math.round(a.X(r.x)), Math.round(a.Y(r.y + mm)), 1, 1).data;
    return Math.abs(p[0] - w[0]) < 8 && Math.abs(p[1] - w[1]) < 8 && Math.abs(p[2] - w[2]) < 8; };
  const k = f.robots.find(r => r.name === 'khepera'), e = f.robots.find(r => r.name === 'epuck');
  return [filled(k, 24.8), filled(k, 31.6), filled(e, 24.8), filled(e, 31.6)].join(',');"""


def test_models(args, d, work, env):
    """A Khepera and an e-puck (tests/scenarios/two-models.toml) are drawn 55 and 70 mm across,
    in the replay and on the studio page."""
    rules = os.path.join(args.source, "tests", "rules", "stand-still.sbs")
    scenario = os.path.join(args.source, "tests", "scenarios", "two-models.toml")
    html = os.path.join(args.out, "studio-test-models-replay.html")
    subprocess.run([args.sbs, "run", rules, "--scenario", scenario, "--time", "2", "--html", html],
                   check=False, cwd=work, stdout=subprocess.DEVNULL)
    if not os.path.exists(html):
        fail("sbs run --html wrote no replay of the two models")
    d.get("file://" + html + "#t=1")
    eventually("the two-model replay draws", lambda: d.find_element(By.ID, "clock").text.startswith("1.0 s of"))
    got = d.execute_script("return (function() {" + MODEL_BODIES_JS + "}).apply(null, [arena])")
    if got != "true,false,true,true":
        fail("the replay does not draw each robot by its model's body (Khepera 24.8, 31.6 mm; e-puck 24.8, 31.6 mm): " + got)
    check_no_console_error(d, "two-model replay")
    p, url = start_studio(args, rules, scenario, 1, env)
    try:
        d.get(url)
        eventually("the page draws both models' bodies",
                   lambda: d.execute_script("return (function() {" + MODEL_BODIES_JS +
                                            "}).apply(null, [window.sbsStudio.arena])") == "true,false,true,true")
        check_no_console_error(d, "two-model studio")
    finally:
        p.terminate()
        p.wait(timeout=30)
    print("models: ok")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--sbs", required=True)
    ap.add_argument("--source", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--screenshot", help="also save the robot-panel screenshot here (docs/img/studio.png)")
    ap.add_argument("--fps", type=float, help="only measure the page's frame rate with swarm-400 for SECONDS")
    ap.add_argument("--fps-speed", type=float, default=1, help="the run's speed while measuring (0 = as fast as it goes)")
    args = ap.parse_args()
    args.sbs = os.path.abspath(args.sbs)
    args.source = os.path.abspath(args.source)
    args.out = os.path.abspath(args.out)
    env = dict(os.environ, SBS_SCENARIOS=os.path.join(args.source, "sim", "scenarios"))
    work = tempfile.mkdtemp(prefix="sbs-browser-test-", dir=args.out)
    d = browser(work)
    try:
        if args.fps:
            measure_fps(args, d, work, env, args.fps)
        else:
            test_studio(args, d, work, env)
            test_swarm(args, d, work, env)
            test_replay(args, d, work)
            test_lines(args, d, work, env)
            test_models(args, d, work, env)
    finally:
        d.quit()
        shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    main()

// The studio page (docs/studio.md): the run live from /api/events, drawn by the shared player
// (SbsPlayer, view/replay_player.js); controls through POST /api/control; a robot's panel with
// its body and sensors, readings against the levels its states compare them with, its states,
// recognizer and the explain ranking of its present decision.
'use strict';
const $ = id => document.getElementById(id);
const studio = {state: null, frames: 0, events: 0, selected: null, hover: null, explain: null, errors: [], drawMs: []};
window.sbsStudio = studio;  // for tests and benchmarks: frames drawn, events received
let arena = null, arenaKey = '', dirty = false, explainBusy = false, explainKey = '';
// What the person chose and has not restarted into yet: the menus keep it (null = follow the run).
let chosenScenario = null, chosenSeed = null, runSeen = null, trailsTouched = false, listTouched = false;
const trails = new Map();  // robot name -> [[x, y, sit], ...] (the last 20 s)
const boxTrails = new Map();
// The situation timeline (SbsPlayer.Timeline): each robot's situation changes since the run began.
let timeline = null, timelineKey = '';
const situationLog = [], lastSituation = new Map();  // [[name, t, sit]], name -> sit

function post(command, value) {
  return fetch('/api/control', {method: 'POST', headers: {'Content-Type': 'application/json'},
                                body: JSON.stringify(value === undefined ? {command} : {command, value})})
    .then(r => r.json().then(j => { if (!r.ok) throw new Error(j.error || r.status); return j; }))
    .then(s => { accept(s); return s; })
    .catch(e => { studio.errors.push(String(e)); $('rules').textContent = String(e); });
}

function accept(s) {
  if (studio.state && s.seq <= studio.state.seq) return;
  if (studio.state && (s.run !== studio.state.run)) {
    trails.clear(); boxTrails.clear(); situationLog.length = 0; lastSituation.clear(); timelineKey = '';
  }
  if (s.run !== runSeen) {  // a new run: the menus follow it again
    runSeen = s.run; chosenScenario = null; chosenSeed = null;
  }
  studio.state = s;
  // Trails: the last 20 s of simulated time (a picture every cycle at 1x, fewer when faster).
  const keep = p => p[3] >= s.time_s - 20;
  for (const r of s.robots) {
    let t = trails.get(r.name) || [];
    const sit = r.situation === null ? -1 : s.situations.indexOf(r.situation);
    const last = t[t.length - 1];
    if (!last || last[0] !== r.x_mm || last[1] !== r.y_mm) t.push([r.x_mm, r.y_mm, sit, s.time_s]);
    if (!keep(t[0])) t = t.filter(keep);
    trails.set(r.name, t);
    if (lastSituation.get(r.name) !== sit) {
      situationLog.push([r.name, s.time_s, sit]);
      lastSituation.set(r.name, sit);
    }
  }
  for (const b of s.boxes) {
    let t = boxTrails.get(b.name) || [];
    t.push([b.x_mm, b.y_mm, -1, s.time_s]);
    if (!keep(t[0])) t = t.filter(keep);
    boxTrails.set(b.name, t);
  }
  dirty = true;
}

// The room the table may take: the window less the side panel, below the toolbar.
function fitBox(robots) {
  const top = $('view').getBoundingClientRect().top + window.scrollY;
  const under = 40 + SbsPlayer.Timeline.heightFor(robots);  // the legend's line and the timeline
  return {w: Math.max(300, window.innerWidth - $('side').offsetWidth - 48), h: Math.max(240, window.innerHeight - top - under)};
}

function robotLine(r) {
  return r.name + ': ' + (r.status !== 'active' ? (r.status === 'off' ? 'switched off' : r.status) :
      (r.situation || '?') + ' ' + (r.set || '') + ', ' + r.behavior + ' -> ' + r.action);
}

// The list under the table: a summary by situation, then the robots the filters let through.
function robotList(s) {
  const count = new Map(), behaviors = new Set();
  for (const r of s.robots) {
    const k = r.status === 'active' ? r.situation || '?' : r.status === 'off' ? 'switched off' : r.status;
    count.set(k, (count.get(k) || 0) + 1);
    if (r.behavior) behaviors.add(r.behavior);
  }
  $('summary').textContent = s.robots.length + ' robot' + (s.robots.length === 1 ? '' : 's') + ': ' +
      [...count].map(([k, n]) => n + ' ' + (/^switched|broken|removed/.test(k) ? k : 'in ' + k)).join(', ') +
      ((s.lines || []).length ? '; ' + s.lines.length + ' line' + (s.lines.length === 1 ? '' : 's') + ' of robots' : '');
  if (!listTouched) $('list').open = s.robots.length <= 20;
  const fill = (sel, values) => {
    const have = [...sel.options].slice(1).map(o => o.value).join('|');
    if (have === values.join('|')) return;
    const keep = sel.value;
    while (sel.options.length > 1) sel.remove(1);
    for (const v of values) { const o = document.createElement('option'); o.value = v; o.textContent = v; sel.appendChild(o); }
    sel.value = values.includes(keep) ? keep : '';
  };
  fill($('filter-situation'), s.situations.concat(['switched off']));
  fill($('filter-behavior'), [...behaviors].sort((a, b) => a.localeCompare(b, undefined, {numeric: true})));
  if (!$('list').open) return;
  const sit = $('filter-situation').value, beh = $('filter-behavior').value, name = $('filter-name').value.trim();
  const shown = s.robots.filter(r => (!sit || (sit === 'switched off' ? r.status === 'off' : r.situation === sit)) &&
                                     (!beh || r.behavior === beh) && (!name || r.name.includes(name)));
  $('shown').textContent = shown.length === s.robots.length ? '' : shown.length + ' of ' + s.robots.length + ' shown';
  $('robots').textContent = shown.map(robotLine)
      .concat((s.lines || []).map(l => 'line at ' + l.box + ': ' + l.robots.join(' < '))).join('\n');
}

// Boxes at the goal, of how many, and when each arrived (the replay says it the same way).
function progress(s) { SbsPlayer.progress($('progress'), s.loading ? null : s.boxes); }

function frameOf(s) {
  const at = new Map(s.robots.map(r => [r.name, [r.x_mm, r.y_mm]]));
  const withTrails = $('trails').checked;
  return {
    lines: (s.lines || []).map(l => l.robots.filter(n => at.has(n)).map(n => at.get(n))).filter(l => l.length > 1),
    boxes: s.boxes.map(b => ({x: b.x_mm, y: b.y_mm, a: b.angle_deg, w: b.w_mm, h: b.h_mm})),
    robots: s.robots.map(r => ({name: r.name, x: r.x_mm, y: r.y_mm, h: r.heading_deg, d: r.diameter_mm,
                                sit: r.situation === null ? -1 : s.situations.indexOf(r.situation),
                                label: r.status === 'active' ? r.behavior : r.status, live: r.status === 'active'})),
    robotTrails: withTrails ? s.robots.map(r => trails.get(r.name) || []) : [],
    boxTrails: withTrails ? s.boxes.map(b => boxTrails.get(b.name) || []) : [],
    selected: studio.selected, hover: studio.hover};
}

function draw() {
  const s = studio.state;
  if (!s) return;
  const t0 = performance.now();
  const key = JSON.stringify(s.arena) + '|' + window.innerWidth + 'x' + window.innerHeight + '|' +
      Math.min(s.robots.length, SbsPlayer.Timeline.maxStrips + 1);  // the timeline's strips
  if (key !== arenaKey) {
    arena = new SbsPlayer.Arena($('view'), {arena: {w: s.arena.w, h: s.arena.h}, lamp: s.arena.lamp, robot_d: s.arena.robot_d}, fitBox(s.robots.length));
    arenaKey = key;
    studio.arena = arena;
  }
  if (key + s.run !== timelineKey) {  // a new arena or run: the timeline again from its log
    timeline = new SbsPlayer.Timeline($('timeline'), s.situations, null, arena);
    timelineKey = key + s.run;
    studio.timeline = timeline;
    timeline.fed = 0;
  }
  for (; timeline.fed < situationLog.length; ++timeline.fed) timeline.record(...situationLog[timeline.fed]);
  for (const r of s.robots) if (r.status === 'active') timeline.record(r.name, s.time_s, lastSituation.get(r.name));  // up to now
  timeline.draw(s.time_s, s.arena.time_limit_s || s.time_s);
  if (!trailsTouched) $('trails').checked = s.robots.length <= 50;  // a swarm's trails bury it
  SbsPlayer.legend($('legend'), s.situations, true);
  arena.draw(frameOf(s));
  studio.frames++;
  $('clock').textContent = s.loading ? 'loading ' + s.scenario + ' (seed ' + s.seed + ')...' : s.error ? s.error :
      'cycle ' + s.cycle + ', ' + s.time_s.toFixed(1) + ' s of ' + s.arena.time_limit_s + ' s' +
      (s.finished ? ' (time up)' : s.running ? '' : ' (paused)');
  progress(s);
  $('pause').textContent = s.running || s.finished || s.loading ? 'pause' : 'resume';
  const speed = String(s.speed);
  if ($('speed').value !== speed && [...$('speed').options].some(o => o.value === speed)) $('speed').value = speed;
  if (chosenSeed === null && document.activeElement !== $('seed')) $('seed').value = s.seed;
  if (chosenScenario === null && $('scenario').value !== s.scenario && [...$('scenario').options].some(o => o.value === s.scenario))
    $('scenario').value = s.scenario;
  $('rules').textContent = s.rules.file + ', rules version ' + s.rules.version +
      (s.rules.gone ? ' (the file is gone: these rules keep running until it is back)' : s.rules.refused ? ' (last save refused)' : '');
  $('rules').title = $('rules').textContent;
  $('diagnostics').textContent = s.diagnostics.length ? s.diagnostics_text : '';
  robotList(s);
  const lint = s.rules.lint || {};
  $('lint').textContent = 'lint of the rules in use: ' + (lint.coverage || []).map(c =>
      c.set + ' covers ' + (c.feasible - c.uncovered) + ' of ' + c.feasible + ' states').join('; ') +
      ((lint.dead || []).length ? '; dead: ' + lint.dead.map(d => d.subject).join(', ') : '; no dead rules');
  panel();
  studio.drawMs.push(performance.now() - t0);  // the last 100 frames' drawing time, ms
  if (studio.drawMs.length > 100) studio.drawMs.shift();
}

const esc = t => String(t).replace(/[&<>"]/g, c => ({'&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;'}[c]));

// The sensors' names under their bars: the number and the groups of the rules (forward, left...).
function sensorName(body, i) {
  const g = body && body.sensors[i] ? body.sensors[i].groups : [];
  return i + (g.length ? ' ' + g.join('/') : '');
}

// Proximity: taller = nearer, with the object level (red) and the presence level (dashed) the
// states compare with. Light: taller = brighter; a reading of `dark` (500) or more is no light.
function bars(kind, values, body) {
  const max = body ? body.reading_max : 1023, dark = body ? body.light_dark : 500;
  let h = '<small>' + kind + '</small>';
  values.forEach((v, i) => {
    const light = kind === 'light', f = light ? (dark - Math.min(dark, v)) / dark : Math.min(1, v / max);
    const over = !light && body && v >= body.object_threshold;
    let marks = '';
    if (!light && body) {
      marks = '<i class="object" style="bottom:' + (100 * body.object_threshold / max).toFixed(1) + '%"></i>' +
              '<i class="presence" style="bottom:' + (100 * body.presence_threshold / max).toFixed(1) + '%"></i>';
    }
    h += '<div class="bar ' + (light ? 'light' : 'prox') + (over ? ' over' : '') + '" title="sensor ' + esc(sensorName(body, i)) +
         ', ' + kind + ' ' + v + (light ? (v >= dark ? ' (dark: no light)' : '') : body ? (over ? ': an object (at or above ' +
         body.object_threshold + ')' : v >= body.presence_threshold ? ': a robot still there (at or above ' +
         body.presence_threshold + ')' : ': nothing near') : '') + '"><span style="height:' + Math.round(100 * f) + '%"></span>' +
         marks + '</div>';
  });
  h += '<small></small>';
  for (let i = 0; i < values.length; ++i) h += '<small>' + values[i] + (kind === 'light' && values[i] >= dark ? ' dark' : '') + '</small>';
  h += '<small></small>';
  for (let i = 0; i < values.length; ++i) h += '<small class="muted">' + esc(sensorName(body, i)) + '</small>';
  return h;
}

// The robot seen from above, forward up: its body, heading, and each sensor where it sits, a
// ray along its facing as long as its proximity reading, a dot as bright as its light.
function bodySvg(r, body) {
  const W = 240, c = W / 2, k = 70 / (body.diameter_mm / 2);  // px per mm: the body 140 px across
  const P = (x, y) => [c - y * k, c - x * k];  // robot frame (x forward, y left) to the picture
  let g = '<svg id="body" width="' + W + '" height="' + W + '" viewBox="0 0 ' + W + ' ' + W + '">' +
          '<circle cx="' + c + '" cy="' + c + '" r="70" fill="#f4f4f4" stroke="#333"/>' +
          '<line x1="' + c + '" y1="' + c + '" x2="' + c + '" y2="' + (c - 62) + '" stroke="#999" stroke-width="3"/>' +
          '<text x="' + c + '" y="' + (c + 8) + '" text-anchor="middle" font-size="10" fill="#777">forward &#8593;</text>';
  body.sensors.forEach((m, i) => {
    const [x, y] = P(m.x_mm, m.y_mm), a = m.facing_deg * Math.PI / 180;
    const dx = -Math.sin(a), dy = -Math.cos(a);  // the facing, in the picture
    const v = r.proximity[i], len = 6 + 40 * Math.min(1, v / body.reading_max);
    const near = v >= body.object_threshold, bright = (body.light_dark - Math.min(body.light_dark, r.light[i])) / body.light_dark;
    g += '<line x1="' + x.toFixed(1) + '" y1="' + y.toFixed(1) + '" x2="' + (x + dx * len).toFixed(1) + '" y2="' + (y + dy * len).toFixed(1) +
         '" stroke="' + (near ? '#d00' : '#1f77b4') + '" stroke-width="3"><title>sensor ' + esc(sensorName(body, i)) + ': proximity ' + v +
         ', light ' + r.light[i] + '</title></line>';
    g += '<circle cx="' + x.toFixed(1) + '" cy="' + y.toFixed(1) + '" r="6" fill="rgba(224,176,0,' + (0.15 + 0.85 * bright).toFixed(2) +
         ')" stroke="#555"/>';
    const lx = x + dx * (len + 10), ly = y + dy * (len + 10);
    g += '<text x="' + lx.toFixed(1) + '" y="' + (ly + 4).toFixed(1) + '" text-anchor="middle" font-size="11">' + i + '</text>';
  });
  return g + '</svg>';
}

function panel() {
  const s = studio.state, p = $('panel');
  const r = s && studio.selected && s.robots.find(x => x.name === studio.selected);
  if (!r) return;
  let h = '<h4>' + esc(r.name) + ' <span class="muted">' + esc(r.status) + ', at ' + r.x_mm.toFixed(0) + ', ' +
          r.y_mm.toFixed(0) + ' mm, ' + r.heading_deg.toFixed(0) + '&deg;</span></h4>';
  if (r.situation === null) { p.innerHTML = h + '<p>has not run yet</p>'; return; }
  h += '<p>situation <b>' + esc(r.situation) + '</b>, set <b>' + esc(r.set) + '</b>; running <b>' + esc(r.behavior) +
       '</b> -> ' + esc(r.action) + '</p>';
  const e = studio.explain && studio.explain.robot === r.name ? studio.explain : null, body = e && e.body;
  if (body) h += bodySvg(r, body);
  h += '<div class="bars">' + bars('prox', r.proximity, body) + '</div>';
  if (body) {
    h += '<p class="note">proximity: taller = nearer; <span class="key-object">&#9472;</span> object-threshold ' + body.object_threshold +
         ' (at or above: an object), <span class="key-presence">- -</span> presence-threshold ' + body.presence_threshold +
         ' (a robot still there); red outline: an object now</p>';
  }
  h += '<div class="bars">' + bars('light', r.light, body) + '</div>';
  h += '<p class="note">light: taller = brighter (a lower reading is more light; ' + (body ? body.light_dark : 500) +
       ' or more is dark, no light); X-light holds for the group that reads the most light</p>';
  h += '<h4>states that hold</h4><p id="states">' + (r.states.length ? r.states.map(esc).join(', ') : '(none)') + '</p>';
  const q = r.recognizer;
  h += '<h4>recognizer</h4><p id="recognizer">M = ' + r.M + ' (' + (q.since_M_s === null ? 'no robot seen yet' :
       'a robot seen ' + q.since_M_s.toFixed(1) + ' s ago') + (r.M ? '; not-M after ' + q.t_M_s + ' s without one' : '') + ')<br>' +
       'T = ' + r.T + ' (' + (r.T ? q.collisions + ' of ' + q.t_T + ' collisions in a row toward not-T'
                                  : 'pushing ' + q.push_cycles + ' of ' + q.push_cycles_needed + ' cycles, ' +
                                    q.push_travel_mm.toFixed(0) + ' of ' + q.push_travel_needed_mm + ' mm toward T') + ')' +
       (q.pause ? '<br>in its own pause' : '') + '</p>';
  h += '<h4>why this behavior (explain)</h4>';
  if (e) {
    if (!e.ranking.length) h += '<p>no behavior of ' + esc(e.set) + ' applies: the default <b>' + esc(e.action) + '</b> runs</p>';
    else {
      h += '<table id="explain"><tr><th>#</th><th>behavior</th><th>prop.</th><th>action</th><th></th></tr>';
      e.ranking.forEach((b, i) => {
        h += '<tr class="' + (i === 0 ? 'win' : '') + '"><td>' + (i + 1) + '</td><td>' + esc(b.id) + '</td><td>' +
             b.propositions + '</td><td>' + esc(b.action) + '</td><td>' + esc(b.why) + '</td></tr>';
      });
      h += '</table>';
    }
    if (!e.feasible) h += '<p class="muted">this state is infeasible: ' + e.infeasible_because.map(esc).join('; ') + '</p>';
  } else h += '<p class="muted">asking...</p>';
  p.innerHTML = h;
  // The ranking follows the robot's set and states; ask again when they change.
  const key = r.name + '|' + r.set + '|' + r.states.join(',') + '|' + s.rules.version;
  if (key !== explainKey && !explainBusy) {
    explainBusy = true;
    fetch('/api/explain?robot=' + encodeURIComponent(r.name)).then(x => x.ok ? x.json() : null)
      .then(j => { if (j) { studio.explain = j; explainKey = key; dirty = true; } })
      .catch(err => studio.errors.push(String(err)))
      .finally(() => { explainBusy = false; });
  }
}

// The table as drawn now, as SVG: the same picture as the canvas, in mm (1 unit = 1 mm).
function arenaSvg(s) {
  const w = s.arena.w, hh = s.arena.h, f = frameOf(s), Y = y => hh - y;
  let o = '<svg xmlns="http://www.w3.org/2000/svg" viewBox="-20 -20 ' + (Math.max(w, s.arena.lamp.x) + 60) + ' ' + (hh + 40) + '">' +
          '<title>' + esc(s.scenario + ', seed ' + s.seed + ', ' + s.time_s.toFixed(1) + ' s, ' + s.rules.file) + '</title>' +
          '<rect x="0" y="0" width="' + w + '" height="' + hh + '" fill="#fbfaf5" stroke="#333" stroke-width="3"/>' +
          '<line x1="' + w + '" y1="0" x2="' + w + '" y2="' + hh + '" stroke="#c00" stroke-width="6"/>' +
          '<circle cx="' + s.arena.lamp.x + '" cy="' + Y(s.arena.lamp.y) + '" r="12" fill="#ffd700" stroke="#b8860b"/>';
  for (const b of f.boxes)
    o += '<rect x="' + (-b.w / 2) + '" y="' + (-b.h / 2) + '" width="' + b.w + '" height="' + b.h + '" transform="translate(' + b.x + ' ' +
         Y(b.y) + ') rotate(' + (-b.a) + ')" fill="rgb(222,184,135)" stroke="#8b5a2b"/>';
  for (const r of f.robots) {
    const a = r.h * Math.PI / 180, rad = r.d / 2;
    o += '<g><title>' + esc(r.name + ' ' + (r.label || '')) + '</title><circle cx="' + r.x + '" cy="' + Y(r.y) + '" r="' + rad + '" fill="' +
         (r.live ? SbsPlayer.colourOf(r.sit) : SbsPlayer.offColour) + '" stroke="#000"/><line x1="' + r.x + '" y1="' + Y(r.y) + '" x2="' +
         (r.x + Math.cos(a) * rad).toFixed(1) + '" y2="' + (Y(r.y) - Math.sin(a) * rad).toFixed(1) + '" stroke="#fff" stroke-width="3"/></g>';
  }
  return o + '</svg>\n';
}

function frame() {
  if (dirty) { dirty = false; draw(); }
  requestAnimationFrame(frame);
}

// The table: a click selects the robot under the pointer, hovering names it, the wheel zooms,
// a drag pans (and is not a click), a double-click fits the whole table again.
let drag = null;
$('view').addEventListener('mousedown', ev => { drag = {x: ev.clientX, y: ev.clientY, moved: false}; });
window.addEventListener('mouseup', () => { setTimeout(() => { drag = null; }, 0); });
$('view').addEventListener('mousemove', ev => {
  if (!arena) return;
  if (drag && (ev.buttons & 1)) {
    const dx = ev.clientX - drag.x, dy = ev.clientY - drag.y;
    if (drag.moved || Math.hypot(dx, dy) > 3) { drag.moved = true; arena.panBy(dx, dy); drag.x = ev.clientX; drag.y = ev.clientY; dirty = true; }
    return;
  }
  const name = arena.robotAt(ev.clientX, ev.clientY);
  if (name !== studio.hover) { studio.hover = name; $('view').title = name || ''; dirty = true; }
});
$('view').addEventListener('mouseleave', () => { if (studio.hover) { studio.hover = null; dirty = true; } });
$('view').addEventListener('wheel', ev => {
  if (!arena) return;
  ev.preventDefault();
  arena.zoomAt(ev.clientX, ev.clientY, ev.deltaY < 0 ? 1.25 : 0.8);
  dirty = true;
}, {passive: false});
$('view').addEventListener('dblclick', () => { if (arena) { arena.resetView(); dirty = true; } });
$('view').addEventListener('click', ev => {
  if (!arena || (drag && drag.moved)) return;
  const name = arena.robotAt(ev.clientX, ev.clientY);
  if (name) { studio.selected = name; studio.explain = null; explainKey = ''; dirty = true; }
});
const zoomCentre = f => () => {
  if (!arena) return;
  const b = $('view').getBoundingClientRect();
  arena.zoomAt(b.left + b.width / 2, b.top + b.height / 2, f); dirty = true;
};
$('zoom-in').onclick = zoomCentre(1.5);
$('zoom-out').onclick = zoomCentre(1 / 1.5);
$('zoom-fit').onclick = () => { if (arena) { arena.resetView(); dirty = true; } };
$('trails').onchange = () => { trailsTouched = true; dirty = true; };
// A click on the summary is the person's choice at once: the toggle event comes later, after a
// state update may already have folded the list again.
$('summary').addEventListener('click', () => { listTouched = true; });
$('list').addEventListener('toggle', () => { if (studio.state && $('list').open !== (studio.state.robots.length <= 20)) listTouched = true; dirty = true; });
for (const id of ['filter-situation', 'filter-behavior', 'filter-name']) $(id).addEventListener('input', () => { dirty = true; });
window.addEventListener('resize', () => { dirty = true; });
const stamp = () => studio.state ? studio.state.scenario.replace(/[^A-Za-z0-9_-]+/g, '_') + '-seed' + studio.state.seed + '-' +
                                   studio.state.time_s.toFixed(1) + 's' : 'arena';
$('save-png').onclick = () => { $('save-png').download = 'sbs-' + stamp() + '.png'; $('save-png').href = $('view').toDataURL('image/png'); };
$('save-svg').onclick = () => {
  if (!studio.state) return;
  $('save-svg').download = 'sbs-' + stamp() + '.svg';
  $('save-svg').href = 'data:image/svg+xml;charset=utf-8,' + encodeURIComponent(arenaSvg(studio.state));
};
studio.arenaSvg = () => studio.state && arenaSvg(studio.state);

$('pause').onclick = () => post(studio.state && !studio.state.running && !studio.state.finished && !studio.state.loading ? 'resume' : 'pause');
$('step').onclick = () => post('step');
$('speed').onchange = () => post('speed', Number($('speed').value));
$('scenario').onchange = () => { chosenScenario = $('scenario').value; };
$('seed').addEventListener('input', () => { chosenSeed = $('seed').value; });
$('restart').onclick = () => post('restart', {seed: Number($('seed').value), scenario: $('scenario').value});

fetch('/api/scenarios').then(r => r.json()).then(names => {
  for (const n of names) { const o = document.createElement('option'); o.value = o.textContent = n; $('scenario').appendChild(o); }
  if (studio.state && chosenScenario === null) $('scenario').value = studio.state.scenario;
});
fetch('/api/state').then(r => r.json()).then(accept);
const events = new EventSource('/api/events');
studio.parseMs = [];
events.addEventListener('state', ev => {
  const t0 = performance.now(), s = JSON.parse(ev.data);
  studio.parseMs.push(performance.now() - t0);  // the last 100 events' parsing time, ms
  if (studio.parseMs.length > 100) studio.parseMs.shift();
  studio.events++;
  accept(s);
});
events.addEventListener('rules', ev => { studio.rules = JSON.parse(ev.data); dirty = true; });
requestAnimationFrame(frame);

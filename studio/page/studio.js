// The studio page (docs/studio.md): the run live from /api/events, drawn by the shared player
// (SbsPlayer, view/replay_player.js); controls through POST /api/control; a robot's panel with
// its readings, states, recognizer and the explain ranking of its present decision.
'use strict';
const $ = id => document.getElementById(id);
const studio = {state: null, frames: 0, events: 0, selected: null, explain: null, errors: [], drawMs: []};
window.sbsStudio = studio;  // for tests and benchmarks: frames drawn, events received
let arena = null, arenaKey = '', dirty = false, explainBusy = false, explainKey = '';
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

function draw() {
  const s = studio.state;
  if (!s) return;
  const t0 = performance.now();
  const key = JSON.stringify(s.arena);
  if (key !== arenaKey) {
    arena = new SbsPlayer.Arena($('view'), {arena: {w: s.arena.w, h: s.arena.h}, lamp: s.arena.lamp, robot_d: s.arena.robot_d});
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
  SbsPlayer.legend($('legend'), s.situations, true);
  const at = new Map(s.robots.map(r => [r.name, [r.x_mm, r.y_mm]]));
  arena.draw({
    lines: (s.lines || []).map(l => l.robots.filter(n => at.has(n)).map(n => at.get(n))).filter(l => l.length > 1),
    boxes: s.boxes.map(b => ({x: b.x_mm, y: b.y_mm, a: b.angle_deg, w: b.w_mm, h: b.h_mm})),
    robots: s.robots.map(r => ({name: r.name, x: r.x_mm, y: r.y_mm, h: r.heading_deg, d: r.diameter_mm,
                                sit: r.situation === null ? -1 : s.situations.indexOf(r.situation),
                                label: r.status === 'active' ? r.behavior : r.status, live: r.status === 'active'})),
    robotTrails: s.robots.map(r => trails.get(r.name) || []),
    boxTrails: s.boxes.map(b => boxTrails.get(b.name) || []),
    selected: studio.selected});
  studio.frames++;
  $('clock').textContent = s.loading ? 'loading ' + s.scenario + ' (seed ' + s.seed + ')...' : s.error ? s.error :
      'cycle ' + s.cycle + ', ' + s.time_s.toFixed(1) + ' s of ' + s.arena.time_limit_s + ' s' +
      (s.finished ? ' (time up)' : s.running ? '' : ' (paused)');
  $('pause').textContent = s.running || s.finished || s.loading ? 'pause' : 'resume';
  const speed = String(s.speed);
  if ($('speed').value !== speed && [...$('speed').options].some(o => o.value === speed)) $('speed').value = speed;
  if (document.activeElement !== $('seed')) $('seed').value = s.seed;
  if ($('scenario').value !== s.scenario && [...$('scenario').options].some(o => o.value === s.scenario)) $('scenario').value = s.scenario;
  $('rules').textContent = s.rules.file + ', rules version ' + s.rules.version +
      (s.rules.gone ? ' (the file is gone: these rules keep running until it is back)' : s.rules.refused ? ' (last save refused)' : '');
  $('diagnostics').textContent = s.diagnostics.length ? s.diagnostics_text : '';
  $('robots').textContent = s.robots.map(r => r.name + ': ' + (r.status !== 'active' ? r.status :
      (r.situation || '?') + ' ' + (r.set || '') + ', ' + r.behavior + ' -> ' + r.action))
      .concat((s.lines || []).map(l => 'line at ' + l.box + ': ' + l.robots.join(' < '))).join('\n');
  const lint = s.rules.lint || {};
  $('lint').textContent = 'lint of the rules in use: ' + (lint.coverage || []).map(c =>
      c.set + ' covers ' + (c.feasible - c.uncovered) + ' of ' + c.feasible + ' states').join('; ') +
      ((lint.dead || []).length ? '; dead: ' + lint.dead.map(d => d.subject).join(', ') : '; no dead rules');
  panel();
  studio.drawMs.push(performance.now() - t0);  // the last 100 frames' drawing time, ms
  if (studio.drawMs.length > 100) studio.drawMs.shift();
}

function bars(kind, values, max) {
  let h = '<small>' + kind + '</small>';
  values.forEach((v, i) => {
    const f = kind === 'light' ? (500 - Math.min(500, v)) / 500 : Math.min(1, v / max);  // light: lower = brighter
    h += '<div class="bar ' + (kind === 'light' ? 'light' : 'prox') + '" title="' + kind + ' ' + i + ': ' + v +
         '"><span style="height:' + Math.round(100 * f) + '%"></span></div>';
  });
  h += '<small></small>';
  for (let i = 0; i < values.length; ++i) h += '<small>' + values[i] + '</small>';
  return h;
}

const esc = t => String(t).replace(/[&<>"]/g, c => ({'&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;'}[c]));

function panel() {
  const s = studio.state, p = $('panel');
  const r = s && studio.selected && s.robots.find(x => x.name === studio.selected);
  if (!r) return;
  let h = '<h4>' + esc(r.name) + ' <span class="muted">' + esc(r.status) + ', at ' + r.x_mm.toFixed(0) + ', ' +
          r.y_mm.toFixed(0) + ' mm, ' + r.heading_deg.toFixed(0) + '&deg;</span></h4>';
  if (r.situation === null) { p.innerHTML = h + '<p>has not run yet</p>'; return; }
  h += '<p>situation <b>' + esc(r.situation) + '</b>, set <b>' + esc(r.set) + '</b>; running <b>' + esc(r.behavior) +
       '</b> -> ' + esc(r.action) + '</p>';
  h += '<div class="bars">' + bars('prox', r.proximity, 1023) + '</div><div class="bars">' + bars('light', r.light, 500) + '</div>';
  h += '<h4>states that hold</h4><p id="states">' + (r.states.length ? r.states.map(esc).join(', ') : '(none)') + '</p>';
  const q = r.recognizer;
  h += '<h4>recognizer</h4><p id="recognizer">M = ' + r.M + ' (' + (q.since_M_s === null ? 'no robot seen yet' :
       'a robot seen ' + q.since_M_s.toFixed(1) + ' s ago') + (r.M ? '; not-M after ' + q.t_M_s + ' s without one' : '') + ')<br>' +
       'T = ' + r.T + ' (' + (r.T ? q.collisions + ' of ' + q.t_T + ' collisions in a row toward not-T'
                                  : 'pushing ' + q.push_cycles + ' of ' + q.push_cycles_needed + ' cycles, ' +
                                    q.push_travel_mm.toFixed(0) + ' of ' + q.push_travel_needed_mm + ' mm toward T') + ')' +
       (q.pause ? '<br>in its own pause' : '') + '</p>';
  h += '<h4>why this behavior (explain)</h4>';
  const e = studio.explain;
  if (e && e.robot === r.name) {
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

function frame() {
  if (dirty) { dirty = false; draw(); }
  requestAnimationFrame(frame);
}

$('view').addEventListener('click', ev => {
  if (!arena) return;
  const name = arena.robotAt(ev.clientX, ev.clientY);
  if (name) { studio.selected = name; studio.explain = null; explainKey = ''; dirty = true; }
});
$('pause').onclick = () => post(studio.state && !studio.state.running && !studio.state.finished && !studio.state.loading ? 'resume' : 'pause');
$('step').onclick = () => post('step');
$('speed').onchange = () => post('speed', Number($('speed').value));
$('restart').onclick = () => post('restart', {seed: Number($('seed').value), scenario: $('scenario').value});

fetch('/api/scenarios').then(r => r.json()).then(names => {
  for (const n of names) { const o = document.createElement('option'); o.value = o.textContent = n; $('scenario').appendChild(o); }
  if (studio.state) $('scenario').value = studio.state.scenario;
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

// The static replay's playback (view/replay_html.cpp): reads the JSON block #run, turns the
// cycle under the playhead into a frame, and has the shared player (replay_player.js) draw it
// and the situation timeline under it.
const run = JSON.parse(document.getElementById('run').textContent);
const arena = new SbsPlayer.Arena(document.getElementById('view'), run);
const slider = document.getElementById('time'), label = document.getElementById('clock');
const play = document.getElementById('play'), speed = document.getElementById('speed');
const trails = document.getElementById('trails'), info = document.getElementById('info');
const progress = document.getElementById('progress'), list = document.getElementById('list');
const summary = document.getElementById('summary');
list.open = run.robots.length <= 20;  // 400 lines bury the page
const endK = Math.round(run.end_s / run.cycle_s);
const trailCycles = Math.round(20 / run.cycle_s);
slider.max = endK;
let pos = 0, k = 0, playing = false, last = null;  // pos: the playhead in cycles; k = floor(pos)
// The situation timeline under the arena: a click on it moves the playhead there.
const timeline = new SbsPlayer.Timeline(document.getElementById('timeline'), run.situations,
                                        t => { pos = Math.min(endK, Math.round(t / run.cycle_s)); show(); },
                                        arena);
for (const r of run.robots) for (let i = 0; i < r.k.length; ++i) timeline.record(r.name, r.k[i] * run.cycle_s, r.f[5 * i + 3]);
for (const e of run.events || []) timeline.mark(e.t, e.label);

// The index of the body's last frame at or before cycle kk, or -1.
function frameAt(body, kk) {
  let lo = 0, hi = body.k.length - 1, best = -1;
  while (lo <= hi) {
    const mid = (lo + hi) >> 1;
    if (body.k[mid] <= kk) { best = mid; lo = mid + 1; } else hi = mid - 1;
  }
  return best;
}
function behaviorName(b) {
  return b === -2 ? 'pause' : b < 0 ? 'default' : (run.behaviors[b] || '?');
}
function trail(body, i, stride) {
  const points = [];
  for (let q = Math.max(0, i - trailCycles); q <= i; ++q)
    points.push([body.f[stride * q], body.f[stride * q + 1], stride === 5 ? body.f[stride * q + 3] : -1]);
  return points;
}
function robotAt(r, i, live) {
  return {name: r.name, x: r.f[5 * i], y: r.f[5 * i + 1], h: r.f[5 * i + 2], sit: r.f[5 * i + 3],
          label: live ? behaviorName(r.f[5 * i + 4]) : '', live: live, d: r.d};
}
// The lines that hold at cycle kk: each a list of robot indices, the head first.
function linesAt(kk) {
  const all = run.lines || [];
  let lo = 0, hi = all.length - 1;
  while (lo <= hi) {
    const mid = (lo + hi) >> 1;
    if (all[mid].k === kk) return all[mid].c;
    if (all[mid].k < kk) lo = mid + 1; else hi = mid - 1;
  }
  return [];
}
// Box b on the table at cycle kk (frame i): at the goal now, and since when it first was (s).
function goalAt(b, kk) {
  const spans = (b.goal || []).filter(g => g[0] <= kk);
  return {name: b.name, at_goal: spans.some(g => kk <= g[1]), at_goal_s: spans.length ? spans[0][0] * run.cycle_s : null};
}
function draw() {
  const frame = {boxes: [], robots: [], boxTrails: [], robotTrails: [], lines: []}, rows = [], goal = [];
  const count = new Map(), tally = k => count.set(k, (count.get(k) || 0) + 1);  // robots by situation or state
  for (const b of run.boxes) {
    const i = frameAt(b, k);
    if (i < 0 || (i === b.k.length - 1 && k > b.k[i] + 1 && !b.on_table_at_end)) continue;
    if (trails.checked) frame.boxTrails.push(trail(b, i, 3));
    frame.boxes.push({x: b.f[3 * i], y: b.f[3 * i + 1], a: b.f[3 * i + 2], w: b.w, h: b.h});
    goal.push(goalAt(b, k));
  }
  for (const r of run.robots) {
    const i = frameAt(r, k);
    if (i < 0) {
      // On the table but not switched on yet (placement.start_spread_s): where it will start.
      if (r.k.length && k * run.cycle_s >= r.added_s - 1e-9) {
        frame.robots.push(robotAt(r, 0, false)); rows.push(r.name + ': switched off'); tally('switched off');
      }
      continue;
    }
    const live = k <= r.k[i] + 1;
    if (!live && !r.on_table_at_end) { rows.push(r.name + ': removed'); tally('removed'); continue; }
    if (trails.checked && live) frame.robotTrails.push(trail(r, i, 5));
    frame.robots.push(robotAt(r, i, live));
    const sit = r.f[5 * i + 3];
    const b = r.f[5 * i + 4], act = b >= 0 && run.actions && run.actions[b] ? ' -> ' + run.actions[b] : '';
    rows.push(r.name + ': ' + (live ? (sit >= 0 ? run.situations[sit] : '?') + ', ' + behaviorName(b) + act : 'stopped'));
    tally(live ? 'in ' + (sit >= 0 ? run.situations[sit] : '?') : 'stopped');
  }
  let lines = 0;
  for (const line of linesAt(k)) {
    const points = [];
    for (const q of line) {
      const r = run.robots[q], i = r ? frameAt(r, k) : -1;
      if (i >= 0) points.push([r.f[5 * i], r.f[5 * i + 1]]);
    }
    if (points.length > 1) frame.lines.push(points);
    rows.push('line: ' + line.map(q => run.robots[q] ? run.robots[q].name : '?').join(' < '));
    ++lines;
  }
  frame.hover = hover;
  arena.draw(frame);
  const t = k * run.cycle_s;
  label.textContent = t.toFixed(1) + ' s of ' + run.end_s.toFixed(1) + ' s';
  SbsPlayer.progress(progress, goal);
  const robots = [...count.values()].reduce((a, n) => a + n, 0);
  summary.textContent = robots + ' robot' + (robots === 1 ? '' : 's') + ': ' + [...count].map(([k, n]) => n + ' ' + k).join(', ') +
      (lines ? '; ' + lines + ' line' + (lines === 1 ? '' : 's') + ' of robots' : '');
  if (list.open) info.textContent = rows.join('\n');
  slider.value = k;
  timeline.draw(t, run.end_s);
}
function show() { k = Math.floor(pos); draw(); }
function tick(now) {
  if (!playing) return;
  if (last !== null) pos = Math.min(endK, pos + (now - last) / 1000 * Number(speed.value) / run.cycle_s);
  last = now;
  show();
  if (pos >= endK) { playing = false; play.textContent = 'play'; return; }
  requestAnimationFrame(tick);
}
play.onclick = () => {
  playing = !playing; play.textContent = playing ? 'pause' : 'play'; last = null;
  if (playing) { if (pos >= endK) pos = 0; requestAnimationFrame(tick); }
};
slider.oninput = () => { pos = Number(slider.value); show(); };
// The speed that plays the whole run in about 20 s (at least 1x): a short run is watchable.
speed.value = [...speed.options].map(o => Number(o.value)).filter(v => v <= Math.max(1, run.end_s / 20)).pop() || 1;
trails.onchange = show;
list.addEventListener('toggle', show);
let hover = null;  // the robot under the pointer: its label shows even where labels do not fit
arena.cv.addEventListener('mousemove', ev => { const h = arena.robotAt(ev.clientX, ev.clientY); if (h !== hover) { hover = h; show(); } });
SbsPlayer.legend(document.getElementById('legend'), run.situations, run.lines_watched);
// replay.html#t=150 opens at 150 s.
const at = typeof location !== 'undefined' && /t=([0-9.]+)/.exec(location.hash);
if (at) pos = Math.min(endK, Number(at[1]) / run.cycle_s);
show();

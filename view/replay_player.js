// The sbs player: draws one moment of a run on a canvas. One file, embedded in the static
// replay (view/replay_html.cpp) and in the studio page (studio/page/), so both draw the same
// way. Plain ES2015, no library. Coordinates: mm from the table's bottom-left corner, y up.
//
//   const arena = new SbsPlayer.Arena(canvas, {arena: {w, h}, lamp: {x, y}, robot_d}, fit);
//     fit (optional) {w, h}: the CSS pixels the canvas may take (else 900 px wide, at most 1 px/mm)
//   arena.draw({boxes: [{x, y, a, w, h}], robots: [{name, x, y, h, sit, label, live, d}],
//               boxTrails: [[[x, y], ...]], robotTrails: [[[x, y, sit], ...]], selected: NAME,
//               lines: [[[x, y], ...]]});   // lines of robots: the head's centre first
//   SbsPlayer.legend(element, situations, withLines)
//   SbsPlayer.progress(element, [{name, at_goal, at_goal_s}])  // the boxes on the table now
//   arena.robotAt(clientX, clientY) -> the robot's name under the pointer, or null
//   const tl = new SbsPlayer.Timeline(canvas, situations, t => seek(t), arena);  // under the arena
//   tl.record(name, t, sit); tl.mark(t, label); tl.draw(now, endS)   // s; a click seeks there
//   arena.zoomAt(clientX, clientY, factor), arena.panBy(dx, dy), arena.resetView(): zoom and pan
//   Labels: a robot's name and label are drawn only where they fit (a body 12 px or more
//   across, clear of other robots and labels, inside the table); frame.hover and
//   frame.selected always have theirs.
const SbsPlayer = (() => {
  const colours = ['#1f77b4', '#2ca02c', '#d62728', '#7f7f7f', '#9467bd', '#8c564b'];
  const colourOf = sit => (sit >= 0 ? colours[sit % colours.length] : '#000');
  const lineColour = 'rgba(255,140,0,0.6)', lineLabel = '#c05a00';
  const offColour = '#ffffff';  // a robot not switched on (or stopped): hollow, dashed outline

  class Arena {
    constructor(canvas, world, fit) {
      this.cv = canvas;
      this.g = canvas.getContext('2d');
      this.world = world;
      this.margin = 20;
      const extra = Math.max(0, world.lamp.x - world.arena.w) + 30;
      this.base = fit ? Math.max(0.05, Math.min((fit.w - 2 * this.margin) / (world.arena.w + extra),
                                                (fit.h - 2 * this.margin) / world.arena.h))
                      : Math.min(1.0, 900 / (world.arena.w + extra));
      canvas.width = (world.arena.w + extra) * this.base + 2 * this.margin;
      canvas.height = world.arena.h * this.base + 2 * this.margin;
      this.zoom = 1; this.ox = 0; this.oy = 0;  // the view: zoom factor, pan in canvas pixels
      this.last = null;  // the frame drawn last, for robotAt()
    }
    get scale() { return this.base * this.zoom; }  // canvas pixels per mm
    X(x) { return this.margin + this.ox + x * this.scale; }
    Y(y) { return this.margin + this.oy + (this.world.arena.h - y) * this.scale; }
    canvasPoint(clientX, clientY) {
      const box = this.cv.getBoundingClientRect();
      return [(clientX - box.left) * this.cv.width / box.width, (clientY - box.top) * this.cv.height / box.height];
    }
    // Zoom by `factor` keeping the table point under the pointer where it is (1x to 40x).
    zoomAt(clientX, clientY, factor) {
      const [px, py] = this.canvasPoint(clientX, clientY), z = Math.min(40, Math.max(1, this.zoom * factor));
      const x = (px - this.margin - this.ox) / this.scale, y = (py - this.margin - this.oy) / this.scale;
      this.zoom = z;
      if (z === 1) { this.ox = this.oy = 0; return; }
      this.ox = px - this.margin - x * this.scale; this.oy = py - this.margin - y * this.scale;
    }
    panBy(dx, dy) { if (this.zoom > 1) { this.ox += dx * this.cv.width / this.cv.getBoundingClientRect().width; this.oy += dy * this.cv.height / this.cv.getBoundingClientRect().height; } }
    resetView() { this.zoom = 1; this.ox = this.oy = 0; }

    drawTable() {
      const g = this.g, w = this.world.arena.w, h = this.world.arena.h, s = this.scale;
      g.clearRect(0, 0, this.cv.width, this.cv.height);
      g.fillStyle = '#fbfaf5'; g.fillRect(this.X(0), this.Y(h), w * s, h * s);
      g.strokeStyle = '#333'; g.lineWidth = 3; g.strokeRect(this.X(0), this.Y(h), w * s, h * s);
      g.strokeStyle = '#c00'; g.lineWidth = 6;  // the goal: the wall nearest the lamp
      g.beginPath(); g.moveTo(this.X(w), this.Y(0)); g.lineTo(this.X(w), this.Y(h)); g.stroke();
      g.beginPath(); g.arc(this.X(this.world.lamp.x), this.Y(this.world.lamp.y), 9, 0, 2 * Math.PI);
      g.fillStyle = '#ffd700'; g.fill(); g.strokeStyle = '#b8860b'; g.lineWidth = 1; g.stroke();
    }
    // A scale bar of a round length about 120 px long, under the table's bottom-left corner.
    drawScale() {
      const g = this.g, want = 120 / this.scale, step = [1, 2, 5].map(k => k * Math.pow(10, Math.floor(Math.log10(want))));
      const mm = step.filter(v => v <= want).pop() || step[0], y = this.cv.height - 6;
      g.fillStyle = 'rgba(255,255,255,0.8)'; g.fillRect(2, y - 12, mm * this.scale + 70, 14);  // clear of the table's edge
      g.strokeStyle = '#000'; g.lineWidth = 2;
      g.beginPath(); g.moveTo(6, y - 4); g.lineTo(6, y); g.lineTo(6 + mm * this.scale, y); g.lineTo(6 + mm * this.scale, y - 4); g.stroke();
      g.fillStyle = '#000'; g.font = '11px sans-serif';
      g.fillText(mm + ' mm', 10 + mm * this.scale, y);
    }
    // One path per run of a colour: a trail is hundreds of points, a swarm hundreds of trails.
    drawTrail(points, colour) {
      const g = this.g;
      g.lineWidth = Math.max(0.5, Math.min(2, this.world.robot_d * this.scale / 12));  // thin when robots are small
      for (let q = 1; q < points.length;) {
        const c = colour(points[q]);
        g.beginPath();
        g.moveTo(this.X(points[q - 1][0]), this.Y(points[q - 1][1]));
        for (; q < points.length && colour(points[q]) === c; ++q) g.lineTo(this.X(points[q][0]), this.Y(points[q][1]));
        g.strokeStyle = c; g.stroke();
      }
    }
    drawBox(b) {
      const g = this.g, w = b.w * this.scale, h = b.h * this.scale;
      g.save();
      g.translate(this.X(b.x), this.Y(b.y));
      g.rotate(-b.a * Math.PI / 180);
      g.fillStyle = 'rgba(222,184,135,0.8)'; g.strokeStyle = '#8b5a2b'; g.lineWidth = 1.5;
      g.fillRect(-w / 2, -h / 2, w, h); g.strokeRect(-w / 2, -h / 2, w, h);
      g.restore();
    }
    drawRobot(r, selected) {
      const g = this.g, x = this.X(r.x), y = this.Y(r.y), a = r.h * Math.PI / 180;
      const rad = (r.d || this.world.robot_d) / 2 * this.scale;  // its own body (robot model), mm
      g.beginPath(); g.arc(x, y, rad, 0, 2 * Math.PI);
      g.fillStyle = r.live ? colourOf(r.sit) : offColour;
      if (!r.live && !selected) g.setLineDash([3, 2]);
      // a body a few px across: a thin outline, or the black would hide its situation's colour
      g.fill(); g.strokeStyle = selected ? '#ff8c00' : r.live ? '#000' : '#555'; g.lineWidth = selected ? 3 : rad < 4 ? 0.4 : 1; g.stroke();
      g.setLineDash([]);
      g.beginPath(); g.moveTo(x, y); g.lineTo(x + Math.cos(a) * rad, y - Math.sin(a) * rad);
      g.strokeStyle = r.live ? '#fff' : '#555'; g.lineWidth = Math.min(2, Math.max(1, rad / 4)); g.stroke();
    }
    // Names and labels where they fit: inside the table, clear of every robot's body but its
    // own and of the labels placed before; the selected and hovered robots' first, always.
    drawLabels(frame) {
      const g = this.g, s = this.scale, cell = 24, grid = new Map();
      const key = (i, j) => i * 100003 + j;
      const add = (b, what) => {
        for (let i = Math.floor(b[0] / cell); i <= Math.floor(b[2] / cell); ++i)
          for (let j = Math.floor(b[1] / cell); j <= Math.floor(b[3] / cell); ++j) {
            const k = key(i, j); if (!grid.has(k)) grid.set(k, []); grid.get(k).push([b, what]);
          }
      };
      const hits = (b, own) => {
        for (let i = Math.floor(b[0] / cell); i <= Math.floor(b[2] / cell); ++i)
          for (let j = Math.floor(b[1] / cell); j <= Math.floor(b[3] / cell); ++j)
            for (const [o, what] of grid.get(key(i, j)) || [])
              if (what !== own && o[0] < b[2] && b[0] < o[2] && o[1] < b[3] && b[1] < o[3]) return true;
        return false;
      };
      for (const r of frame.robots) {
        const rad = (r.d || this.world.robot_d) / 2 * s, x = this.X(r.x), y = this.Y(r.y);
        add([x - rad, y - rad, x + rad, y + rad], r);
      }
      for (const b of frame.boxes) {
        const h = Math.hypot(b.w, b.h) / 2 * s;
        add([this.X(b.x) - h, this.Y(b.y) - h, this.X(b.x) + h, this.Y(b.y) + h], b);
      }
      // the table's part that is in view (zoomed, the rest is off the canvas)
      const x0 = Math.max(0, this.X(0)), x1 = Math.min(this.cv.width, this.X(this.world.arena.w));
      const y0 = Math.max(0, this.Y(this.world.arena.h)), y1 = Math.min(this.cv.height - 20, this.Y(0));
      const first = frame.robots.filter(r => r.name === frame.selected || r.name === frame.hover);
      const rest = frame.robots.filter(r => r.name !== frame.selected && r.name !== frame.hover);
      g.font = '12px sans-serif';
      this.labelled = [];
      for (const r of first.concat(rest)) {
        const always = first.includes(r), text = r.label ? r.name + ' ' + r.label : r.name;
        const rad = (r.d || this.world.robot_d) / 2 * s, x = this.X(r.x), y = this.Y(r.y);
        if (!always && rad < 6) continue;  // a body under 12 px: its label would outweigh it
        const w = g.measureText(text).width;
        // above right of the body, else above left, below right, below left: the first inside
        // the table and clear of the rest; one that must show takes the first inside
        const places = [[x + rad + 2, y - rad - 12], [x - rad - 4 - w, y - rad - 12], [x + rad + 2, y + rad - 2],
                        [x - rad - 4 - w, y + rad - 2]].map(p => [p[0], p[1], p[0] + w + 2, p[1] + 14]);
        const inside = places.filter(b => b[0] >= x0 && b[2] <= x1 && b[1] >= y0 && b[3] <= y1);
        const b = inside.find(b => !hits(b, r)) || (always ? inside[0] || places[0] : null);
        if (!b) continue;
        if (always) { g.fillStyle = 'rgba(255,255,255,0.85)'; g.fillRect(b[0] - 1, b[1], b[2] - b[0] + 2, b[3] - b[1]); }
        g.fillStyle = '#000'; g.fillText(text, b[0] + 1, b[3] - 3);
        add(b, null);
        this.labelled.push(r.name);
      }
    }
    // A line of robots: a broad band through their centres under the robots, "line" at its tail.
    drawLine(points) {
      const g = this.g;
      g.beginPath();
      g.moveTo(this.X(points[0][0]), this.Y(points[0][1]));
      for (const p of points.slice(1)) g.lineTo(this.X(p[0]), this.Y(p[1]));
      g.strokeStyle = lineColour; g.lineWidth = Math.max(6, this.world.robot_d * 0.7 * this.scale);
      g.lineCap = 'round'; g.lineJoin = 'round'; g.stroke(); g.lineCap = 'butt'; g.lineJoin = 'miter';
      const tail = points[points.length - 1];
      g.fillStyle = lineLabel; g.font = 'bold 13px sans-serif';
      g.fillText('line', this.X(tail[0]) - 12, this.Y(tail[1]) + this.world.robot_d / 2 * this.scale + 14);
    }
    draw(frame) {
      this.drawTable();
      (frame.boxTrails || []).forEach(t => this.drawTrail(t, () => 'rgba(139,90,43,0.6)'));
      (frame.robotTrails || []).forEach(t => this.drawTrail(t, p => colourOf(Math.max(0, p[2]))));
      (frame.lines || []).forEach(l => this.drawLine(l));
      frame.boxes.forEach(b => this.drawBox(b));
      frame.robots.forEach(r => this.drawRobot(r, r.name === frame.selected));
      this.drawLabels(frame);
      this.drawScale();
      this.last = frame;
    }
    robotAt(clientX, clientY) {
      if (!this.last) return null;
      const [px, py] = this.canvasPoint(clientX, clientY);
      const reach = Math.max(8, this.world.robot_d / 2 * this.scale + 3);
      let best = null, bestD = reach;
      for (const r of this.last.robots) {
        const d = Math.hypot(this.X(r.x) - px, this.Y(r.y) - py);
        if (d <= bestD) { best = r.name; bestD = d; }
      }
      return best;
    }
    // The canvas position (CSS pixels from the page's top-left) of a point of the table.
    pagePoint(x, y) {
      const box = this.cv.getBoundingClientRect();
      return [box.left + this.X(x) * box.width / this.cv.width, box.top + this.Y(y) * box.height / this.cv.height];
    }
  }

  // The situation timeline: one strip per robot, coloured by its situation over time, a
  // black mark at each change, events (a robot or box added, removed) across every strip, a
  // time axis in s and the playhead. A click on it calls onSeek with the time under it.
  class Timeline {
    constructor(canvas, situations, onSeek, arena) {
      this.cv = canvas;
      this.g = canvas.getContext('2d');
      this.situations = situations;
      this.robots = [];   // [{name, runs: [[t0, t1, sit], ...]}], in the order first recorded
      this.byName = {};
      this.events = [];   // [{t, label}]
      this.more = new Set();  // robots past maxStrips: counted, not drawn
      Object.assign(this, Timeline.layout);
      this.endS = 1;
      // Lined up with the arena's table: 0 s at its left wall, the end at the goal wall.
      this.width = arena.cv.width;
      this.left = arena.X(0);
      this.span = arena.world.arena.w * arena.scale;
      canvas.style.cursor = 'pointer';
      canvas.addEventListener('click', e => { if (onSeek) onSeek(this.timeAt(e.clientX)); });
    }
    // Robot `name` was in situation `sit` from time t (s) on; times come in order.
    record(name, t, sit) {
      let r = this.byName[name];
      if (!r) {
        if (this.robots.length >= Timeline.maxStrips) { this.more.add(name); return; }
        r = this.byName[name] = {name, runs: []}; this.robots.push(r);
      }
      const last = r.runs[r.runs.length - 1];
      if (last && last[2] === sit) last[1] = t; else { if (last) last[1] = t; r.runs.push([t, t, sit]); }
    }
    mark(t, label) { this.events.push({t, label}); }
    // The drawing's horizontal extent: 0 s at x0, endS at x0 + w (canvas pixels).
    get x0() { return this.left; }
    get w() { return Math.max(1, this.span); }
    xOf(t) { return this.x0 + Math.min(1, Math.max(0, t / this.endS)) * this.w; }
    // The time under a pointer at clientX (CSS pixels), clamped to the run.
    timeAt(clientX) {
      const box = this.cv.getBoundingClientRect();
      const px = (clientX - box.left) * this.cv.width / box.width;
      return Math.min(this.endS, Math.max(0, (px - this.x0) / this.w * this.endS));
    }
    // The page position (CSS pixels) of time t on robot i's strip, for tests and tooltips.
    pagePoint(t, i) {
      const box = this.cv.getBoundingClientRect();
      const y = this.top + i * (this.strip + this.gap) + this.strip / 2;
      return [box.left + this.xOf(t) * box.width / this.cv.width, box.top + y * box.height / this.cv.height];
    }
    draw(now, endS) {
      this.endS = Math.max(endS || 0, 1e-3);
      const g = this.g, n = this.robots.length;
      const height = this.top + n * (this.strip + this.gap) + this.axis + (this.more.size ? 14 : 0);
      if (this.cv.width !== this.width) this.cv.width = this.width;
      if (this.cv.height !== height) this.cv.height = height;
      g.clearRect(0, 0, this.cv.width, this.cv.height);
      g.font = '10px sans-serif'; g.textBaseline = 'middle';
      this.robots.forEach((r, i) => {
        const y = this.top + i * (this.strip + this.gap);
        g.fillStyle = '#000'; g.textAlign = 'right'; g.fillText(r.name, this.x0 - 4, y + this.strip / 2);
        r.runs.forEach((run, q) => {
          const a = this.xOf(run[0]), b = this.xOf(q + 1 < r.runs.length ? r.runs[q + 1][0] : run[1]);
          g.fillStyle = run[2] >= 0 ? colourOf(run[2]) : '#ddd';
          g.fillRect(a, y, Math.max(b - a, 0.5), this.strip);
        });
        g.fillStyle = '#000';
        for (let q = 1; q < r.runs.length; ++q) g.fillRect(Math.round(this.xOf(r.runs[q][0])) - 0.5, y - 2, 1, this.strip + 4);
      });
      const bottom = this.top + n * (this.strip + this.gap);
      g.strokeStyle = '#333'; g.lineWidth = 1; g.textAlign = 'center';
      g.beginPath(); g.moveTo(this.x0, bottom + 2); g.lineTo(this.x0 + this.w, bottom + 2); g.stroke();
      const raw = this.endS / 8, mag = Math.pow(10, Math.floor(Math.log10(raw)));
      const step = [1, 2, 5, 10].map(m => m * mag).find(v => v >= raw);
      for (let t = 0; t <= this.endS + 1e-9; t += step) {
        g.beginPath(); g.moveTo(this.xOf(t), bottom + 2); g.lineTo(this.xOf(t), bottom + 6); g.stroke();
        g.fillStyle = '#000'; g.fillText(Number(t.toPrecision(6)) + ' s', this.xOf(t), bottom + 14);
      }
      g.textAlign = 'left'; g.setLineDash([3, 2]);
      for (const e of this.events) {
        if (e.t > this.endS + 1e-9) continue;
        g.beginPath(); g.moveTo(this.xOf(e.t), 2); g.lineTo(this.xOf(e.t), bottom + 2); g.stroke();
        g.fillStyle = '#000'; g.fillText(e.label, this.xOf(e.t) + 2, 7);
      }
      g.setLineDash([]);
      if (this.more.size) g.fillText('and ' + this.more.size + ' more robots (the first ' + n + ' shown)', this.x0, bottom + 28);
      // the playhead
      g.strokeStyle = '#ff8c00'; g.lineWidth = 2;
      g.beginPath(); g.moveTo(this.xOf(now), 0); g.lineTo(this.xOf(now), bottom + 2); g.stroke();
    }
  }

  Timeline.maxStrips = 16;  // robots given a strip (as the SVG's timeline)
  Timeline.layout = {strip: 12, gap: 4, top: 16, axis: 24};  // px
  // The timeline's height for `robots` robots, px: what a page keeps free under the table.
  Timeline.heightFor = robots => {
    const L = Timeline.layout, n = Math.min(robots, Timeline.maxStrips);
    return L.top + n * (L.strip + L.gap) + L.axis + (robots > n ? 14 : 0);
  };

  // A legend: one coloured dot per situation, what else the table shows (lamp, goal wall, box,
  // heading tick, switched-off robot); with `withLines` the band that marks a line. Each item
  // is one unbroken box: a narrow page wraps the legend between items, never inside one.
  function legend(element, situations, withLines) {
    element.textContent = '';
    const item = (text, style) => {
      const e = document.createElement('span');
      e.textContent = text;
      Object.assign(e.style, {display: 'inline-block', whiteSpace: 'nowrap', marginRight: '1em'}, style || {});
      element.appendChild(e);
      return e;
    };
    situations.forEach((s, i) => item('\u25cf robot in ' + s, {color: colourOf(i)}));
    item('\u25cb switched off or stopped', {color: '#555'});
    item('\u25d4 white tick: heading', {color: '#444'});
    item('\u25a0 box', {color: '#b8864b'});
    item('\u2503 goal wall', {color: '#c00', fontWeight: 'bold'});
    item('\u25cf lamp', {color: '#d4a800'});
    if (withLines) item('\u2501 line: robots queued behind one pushing a box', {color: lineLabel}).className = 'legend-line';
  }

  // "boxes at the goal: k of n (b1 at 80.5 s, ...)" for the boxes on the table now: k at the
  // goal, and when each that has arrived first did (at_goal_s, s; null not yet), in that order;
  // ": task done" and the class "done" once every one is there. `boxes` null: blank.
  function progress(element, boxes) {
    if (!boxes) { element.textContent = ''; element.className = ''; return; }
    const arrived = boxes.filter(b => b.at_goal_s !== null && b.at_goal_s !== undefined)
                         .sort((a, b) => a.at_goal_s - b.at_goal_s);
    const done = boxes.length > 0 && boxes.every(b => b.at_goal);
    element.className = done ? 'done' : '';
    element.textContent = 'boxes at the goal: ' + boxes.filter(b => b.at_goal).length + ' of ' + boxes.length +
        (arrived.length ? ' (' + arrived.map(b => b.name + ' at ' + b.at_goal_s.toFixed(1) + ' s').join(', ') + ')' : '') +
        (done ? ': task done' : '');
  }

  return {Arena, Timeline, colours, colourOf, legend, progress, lineColour, offColour};
})();

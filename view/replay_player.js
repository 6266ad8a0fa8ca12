// The sbs player: draws one moment of a run on a canvas. One file, embedded in the static
// replay (view/replay_html.cpp) and in the studio page (studio/page/), so both draw the same
// way. Plain ES2015, no library. Coordinates: mm from the table's bottom-left corner, y up.
//
//   const arena = new SbsPlayer.Arena(canvas, {arena: {w, h}, lamp: {x, y}, robot_d});
//   arena.draw({boxes: [{x, y, a, w, h}], robots: [{name, x, y, h, sit, label, live, d}],
//               boxTrails: [[[x, y], ...]], robotTrails: [[[x, y, sit], ...]], selected: NAME,
//               lines: [[[x, y], ...]]});   // lines of robots: the head's centre first
//   SbsPlayer.legend(element, situations, withLines)
//   arena.robotAt(clientX, clientY) -> the robot's name under the pointer, or null
//   const tl = new SbsPlayer.Timeline(canvas, situations, t => seek(t), arena);  // under the arena
//   tl.record(name, t, sit); tl.mark(t, label); tl.draw(now, endS)   // s; a click seeks there
const SbsPlayer = (() => {
  const colours = ['#1f77b4', '#2ca02c', '#d62728', '#7f7f7f', '#9467bd', '#8c564b'];
  const colourOf = sit => (sit >= 0 ? colours[sit % colours.length] : '#000');
  const lineColour = 'rgba(255,140,0,0.6)', lineLabel = '#c05a00';

  class Arena {
    constructor(canvas, world) {
      this.cv = canvas;
      this.g = canvas.getContext('2d');
      this.world = world;
      this.margin = 20;
      const extra = Math.max(0, world.lamp.x - world.arena.w) + 30;
      this.scale = Math.min(1.0, 900 / (world.arena.w + extra));
      canvas.width = (world.arena.w + extra) * this.scale + 2 * this.margin;
      canvas.height = world.arena.h * this.scale + 2 * this.margin;
      this.last = null;  // the frame drawn last, for robotAt()
    }
    X(x) { return this.margin + x * this.scale; }
    Y(y) { return this.margin + (this.world.arena.h - y) * this.scale; }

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
    // One path per run of a colour: a trail is hundreds of points, a swarm hundreds of trails.
    drawTrail(points, colour) {
      const g = this.g;
      g.lineWidth = 2;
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
      g.fillStyle = r.live ? colourOf(r.sit) : '#bbb';
      g.fill(); g.strokeStyle = selected ? '#ff8c00' : '#000'; g.lineWidth = selected ? 3 : 1; g.stroke();
      g.beginPath(); g.moveTo(x, y); g.lineTo(x + Math.cos(a) * rad, y - Math.sin(a) * rad);
      g.strokeStyle = '#fff'; g.lineWidth = 2; g.stroke();
      g.fillStyle = '#000'; g.font = '12px sans-serif';
      g.fillText(r.label ? r.name + ' ' + r.label : r.name, x + rad + 2, y - rad);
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
      this.last = frame;
    }
    robotAt(clientX, clientY) {
      if (!this.last) return null;
      const box = this.cv.getBoundingClientRect();
      const px = (clientX - box.left) * this.cv.width / box.width;
      const py = (clientY - box.top) * this.cv.height / box.height;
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
      this.strip = 12; this.gap = 4; this.top = 16; this.axis = 24;  // px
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

  // A legend: one coloured dot per situation; with `withLines` the band that marks a line.
  function legend(element, situations, withLines) {
    element.textContent = '';
    situations.forEach((s, i) => {
      const e = document.createElement('span');
      e.textContent = '\u25cf robot in ' + s + '  '; e.style.color = colourOf(i);
      element.appendChild(e);
    });
    if (withLines) {
      const e = document.createElement('span');
      e.className = 'legend-line';
      e.textContent = '\u2501 line: robots queued behind one pushing a box'; e.style.color = lineLabel;
      element.appendChild(e);
    }
  }

  return {Arena, Timeline, colours, colourOf, legend, lineColour};
})();

// frenet view: the 3D replay of runs (docs/view.md). The project's own code, Canvas 2D, no
// library. The arm's pose at each frame is computed here from q and the model's joint
// placements (fk below); the traced path is the recorded p, the desired path the recorded r and
// the curve r(s).
"use strict";
(function () {
  const statusEl = document.getElementById("status");
  const probeEl = document.getElementById("probe");
  const errors = [];
  let ready = false;
  let info = [];
  let readyMs = null;
  function report() {
    statusEl.textContent = JSON.stringify({ ok: ready && errors.length === 0, errors: errors, runs: info, ready_ms: readyMs });
    document.body.dataset.state = errors.length ? "error" : (ready ? "ready" : "loading");
  }
  window.addEventListener("error", function (e) { errors.push(String(e.message)); report(); });
  const consoleError = console.error.bind(console);
  console.error = function () { errors.push(Array.from(arguments).join(" ")); report(); consoleError.apply(null, arguments); };

  let DATA;
  try {
    DATA = JSON.parse(document.getElementById("frenet-data").textContent);
    if (DATA.format !== "frenet-view 1") throw new Error("unknown data format " + DATA.format);
  } catch (e) {
    errors.push("data: " + e.message);
    report();
    return;
  }
  const runs = DATA.runs;

  // ---- 3-vectors and row-major 3×3 matrices
  function mm(a, b) {
    const r = new Array(9);
    for (let i = 0; i < 3; i++) for (let j = 0; j < 3; j++)
      r[3 * i + j] = a[3 * i] * b[j] + a[3 * i + 1] * b[3 + j] + a[3 * i + 2] * b[6 + j];
    return r;
  }
  function mv(a, v) {
    return [a[0] * v[0] + a[1] * v[1] + a[2] * v[2], a[3] * v[0] + a[4] * v[1] + a[5] * v[2], a[6] * v[0] + a[7] * v[1] + a[8] * v[2]];
  }
  const add = (a, b) => [a[0] + b[0], a[1] + b[1], a[2] + b[2]];
  const sub = (a, b) => [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
  const scl = (a, s) => [a[0] * s, a[1] * s, a[2] * s];
  const dot = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
  const cross = (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
  const norm = (a) => Math.hypot(a[0], a[1], a[2]);
  const unit = (a) => scl(a, 1 / (norm(a) || 1));
  const I3 = [1, 0, 0, 0, 1, 0, 0, 0, 1];

  // ---- forward kinematics: base_from_body of every body at q (row k of the run), then frames.
  // Body i: W_i = W_{i-1} · rot_i · Rz(q_i), o_i = o_{i-1} + W_{i-1} · trans_i (revolute);
  // W_i = W_{i-1} · rot_i, o_i = o_{i-1} + W_{i-1} · (trans_i + rot_i e_z q_i) (prismatic).
  function fk(model, q, off) {
    const rot = [], pos = [];
    let W = I3, o = [0, 0, 0];
    for (let i = 0; i < model.bodies.length; i++) {
      const b = model.bodies[i], qi = q[off + i];
      let t = b.trans;
      let R = b.rot;
      if (b.prismatic) {
        t = add(t, [R[2] * qi, R[5] * qi, R[8] * qi]);
      } else {
        const c = Math.cos(qi), s = Math.sin(qi);
        R = mm(R, [c, -s, 0, s, c, 0, 0, 0, 1]);
      }
      o = add(o, mv(W, t));
      W = mm(W, R);
      rot.push(W);
      pos.push(o);
    }
    return { rot: rot, pos: pos };
  }
  function framePose(model, bodies, fi) {
    const f = model.frames[fi];
    if (f.body < 0) return { R: f.rot, o: f.trans };
    const W = bodies.rot[f.body];
    return { R: mm(W, f.rot), o: add(bodies.pos[f.body], mv(W, f.trans)) };
  }

  // ---- time
  const nFrames = (r) => r.t.length;
  let t0 = Infinity, t1 = -Infinity, step = Infinity;
  for (const r of runs) {
    t0 = Math.min(t0, r.t[0]);
    t1 = Math.max(t1, r.t[nFrames(r) - 1]);
    step = Math.min(step, r.frame_step);
  }
  let T = t0;
  // The frame shown at time T: the last one at or before T (no interpolation: what is drawn is
  // a recorded row).
  function frameAt(r, time) {
    let lo = 0, hi = nFrames(r) - 1;
    if (time <= r.t[0]) return 0;
    if (time >= r.t[hi]) return hi;
    while (hi - lo > 1) {
      const mid = (lo + hi) >> 1;
      if (r.t[mid] <= time + 1e-12) lo = mid; else hi = mid;
    }
    return lo;
  }
  function signal(r, name) {
    for (const s of r.signals) if (s.name === name) return s.values;
    return null;
  }
  function band(r, column) {
    for (const b of r.bands) if (b.column === column) return b.bound;
    return null;
  }
  function pose(r, k) {
    const bodies = fk(r.model, r.q, k * r.n);
    return { bodies: bodies, frame: (fi) => framePose(r.model, bodies, fi) };
  }

  // ---- scene extent and camera
  let lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
  function grow(p) { for (let i = 0; i < 3; i++) { lo[i] = Math.min(lo[i], p[i]); hi[i] = Math.max(hi[i], p[i]); } }
  for (const r of runs) {
    const ps = pose(r, 0);
    for (const fi of r.model.chain) grow(ps.frame(fi).o);
    for (let k = 0; k < nFrames(r); k += 10) grow([r.p[3 * k], r.p[3 * k + 1], r.p[3 * k + 2]]);
    if (r.curve) for (let j = 0; j < r.curve.length; j += 30) grow([r.curve[j], r.curve[j + 1], r.curve[j + 2]]);
  }
  grow([0, 0, 0]);
  const center = scl(add(lo, hi), 0.5);
  const size = Math.max(norm(sub(hi, lo)), 0.1);
  const home = { target: center, yaw: -2.2, pitch: 0.42, dist: 1.25 * size };
  const cam = Object.assign({}, home);
  const FOV = 40 * Math.PI / 180;

  const scene = document.getElementById("scene");
  const ctx = scene.getContext("2d");
  let W = 0, H = 0, basis = null;
  function resizeCanvas(c) {
    const dpr = window.devicePixelRatio || 1;
    const rect = c.getBoundingClientRect();
    const w = Math.max(1, Math.round(rect.width)), h = Math.max(1, Math.round(rect.height));
    if (c.width !== Math.round(w * dpr) || c.height !== Math.round(h * dpr)) {
      c.width = Math.round(w * dpr);
      c.height = Math.round(h * dpr);
    }
    const g = c.getContext("2d");
    g.setTransform(dpr, 0, 0, dpr, 0, 0);
    return [w, h];
  }
  function setBasis() {
    const cp = Math.cos(cam.pitch), sp = Math.sin(cam.pitch);
    const eye = add(cam.target, scl([cp * Math.cos(cam.yaw), cp * Math.sin(cam.yaw), sp], cam.dist));
    const fwd = unit(sub(cam.target, eye));
    const right = unit(cross(fwd, [0, 0, 1]));
    const up = cross(right, fwd);
    basis = { eye: eye, fwd: fwd, right: right, up: up, f: 0.5 * H / Math.tan(FOV / 2) };
  }
  function project(p) {
    const v = sub(p, basis.eye);
    const z = dot(v, basis.fwd);
    if (z < 1e-3) return null;
    return [W / 2 + basis.f * dot(v, basis.right) / z, H / 2 - basis.f * dot(v, basis.up) / z, z];
  }

  // ---- drawing the scene: primitives sorted far to near (painter's algorithm)
  const LIGHT = unit([0.4, -0.5, 0.8]);
  function shade(rgb, k) {
    return "rgb(" + rgb.map((c) => Math.round(Math.min(255, c * k))).join(",") + ")";
  }
  function hexRgb(h) { return [1, 3, 5].map((i) => parseInt(h.substr(i, 2), 16)); }
  function mix(a, b, t) { return a.map((x, i) => x * (1 - t) + b[i] * t); }
  const shown = runs.map(() => true);

  function drawScene() {
    [W, H] = resizeCanvas(scene);
    setBasis();
    ctx.clearRect(0, 0, W, H);
    drawGround();
    const prims = [];
    runs.forEach((r, ri) => { if (shown[ri]) addRun(prims, r, ri); });
    prims.sort((a, b) => b.z - a.z);
    for (const p of prims) p.draw();
    runs.forEach((r, ri) => { if (shown[ri]) drawOverlay(r, ri); });
  }

  function drawGround() {
    // A grid in the plane z = 0 around the scene, 0.1 m cells, and the base axes.
    const ext = Math.ceil(Math.max(hi[0] - lo[0], hi[1] - lo[1], 0.5) * 0.7 * 10) / 10 + 0.2;
    const cx = Math.round(center[0] * 10) / 10, cy = Math.round(center[1] * 10) / 10;
    ctx.lineWidth = 1;
    for (let i = -ext * 10; i <= ext * 10; i++) {
      const v = i / 10;
      ctx.strokeStyle = Math.abs((Math.round((cx + v) * 10)) % 5) === 0 ? "rgba(120,130,150,0.35)" : "rgba(120,130,150,0.15)";
      line3([cx + v, cy - ext, 0], [cx + v, cy + ext, 0]);
      ctx.strokeStyle = Math.abs((Math.round((cy + v) * 10)) % 5) === 0 ? "rgba(120,130,150,0.35)" : "rgba(120,130,150,0.15)";
      line3([cx - ext, cy + v, 0], [cx + ext, cy + v, 0]);
    }
    const L = 0.15;
    [["x", [L, 0, 0], "#c0392b"], ["y", [0, L, 0], "#27ae60"], ["z", [0, 0, L], "#2c6fbb"]].forEach(function (a) {
      ctx.strokeStyle = a[2];
      ctx.lineWidth = 2;
      line3([0, 0, 0], a[1]);
      label3(scl(a[1], 1.15), a[0], a[2]);
    });
  }
  function line3(a, b) {
    const pa = project(a), pb = project(b);
    if (!pa || !pb) return;
    ctx.beginPath();
    ctx.moveTo(pa[0], pa[1]);
    ctx.lineTo(pb[0], pb[1]);
    ctx.stroke();
  }
  function label3(p, text, color) {
    const s = project(p);
    if (!s) return;
    ctx.fillStyle = color;
    ctx.font = "bold 12px system-ui, sans-serif";
    ctx.textAlign = "center";
    ctx.textBaseline = "middle";
    ctx.fillText(text, s[0], s[1]);
  }

  // A polyline of 3-vectors (flat array), cut into depth-sorted pieces.
  function addPolyline(prims, flat, from, to, style) {
    const CHUNK = 16;
    for (let a = from; a < to - 1; a += CHUNK) {
      const b = Math.min(a + CHUNK, to - 1);
      const pts = [];
      let z = 0, m = 0;
      for (let k = a; k <= b; k++) {
        const s = project([flat[3 * k], flat[3 * k + 1], flat[3 * k + 2]]);
        pts.push(s);
        if (s) { z += s[2]; m++; }
      }
      if (!m) continue;
      prims.push({
        z: z / m,
        draw: function () {
          ctx.save();
          ctx.strokeStyle = style.color;
          ctx.globalAlpha = style.alpha;
          ctx.lineWidth = style.width;
          ctx.setLineDash(style.dash || []);
          ctx.lineJoin = "round";
          ctx.beginPath();
          let pen = false;
          for (const s of pts) {
            if (!s) { pen = false; continue; }
            if (pen) ctx.lineTo(s[0], s[1]); else ctx.moveTo(s[0], s[1]);
            pen = true;
          }
          ctx.stroke();
          ctx.restore();
        },
      });
    }
  }

  function addCapsule(prims, a, b, radius, rgb, alpha) {
    const pa = project(a), pb = project(b);
    if (!pa || !pb) return;
    const z = (pa[2] + pb[2]) / 2;
    const w = 2 * radius * basis.f / z;
    // Lighter where the capsule faces the light.
    const axis = unit(sub(b, a));
    const lit = 0.75 + 0.25 * Math.sqrt(Math.max(0, 1 - dot(axis, LIGHT) ** 2));
    prims.push({
      z: z,
      draw: function () {
        ctx.save();
        ctx.globalAlpha = alpha;
        ctx.lineCap = "round";
        ctx.strokeStyle = shade(rgb, 0.55);
        ctx.lineWidth = w + 2;
        seg(pa, pb);
        ctx.strokeStyle = shade(rgb, lit);
        ctx.lineWidth = w;
        seg(pa, pb);
        ctx.strokeStyle = shade(mix(rgb, [255, 255, 255], 0.55), 1);
        ctx.lineWidth = w * 0.28;
        const o = w * 0.2;
        seg([pa[0] - o * 0.6, pa[1] - o], [pb[0] - o * 0.6, pb[1] - o]);
        ctx.restore();
      },
    });
  }
  function seg(a, b) {
    ctx.beginPath();
    ctx.moveTo(a[0], a[1]);
    ctx.lineTo(b[0], b[1]);
    ctx.stroke();
  }
  function addBall(prims, c, radius, rgb, alpha) {
    const s = project(c);
    if (!s) return;
    const rr = radius * basis.f / s[2];
    prims.push({
      z: s[2] - radius * 0.5,
      draw: function () {
        ctx.save();
        ctx.globalAlpha = alpha;
        const g = ctx.createRadialGradient(s[0] - rr * 0.35, s[1] - rr * 0.35, rr * 0.1, s[0], s[1], rr);
        g.addColorStop(0, shade(mix(rgb, [255, 255, 255], 0.5), 1));
        g.addColorStop(1, shade(rgb, 0.6));
        ctx.fillStyle = g;
        ctx.beginPath();
        ctx.arc(s[0], s[1], rr, 0, 2 * Math.PI);
        ctx.fill();
        ctx.restore();
      },
    });
  }
  // A convex polygon face (world points), culled when it faces away, shaded by the light.
  function addFace(prims, pts, rgb, alpha) {
    const n = unit(cross(sub(pts[1], pts[0]), sub(pts[2], pts[0])));
    const c = scl(pts.reduce((s, p) => add(s, p), [0, 0, 0]), 1 / pts.length);
    if (dot(n, sub(basis.eye, c)) <= 0) return;
    const ps = pts.map(project);
    if (ps.some((p) => !p)) return;
    const k = 0.55 + 0.45 * Math.max(0, dot(n, LIGHT));
    prims.push({
      z: ps.reduce((s, p) => s + p[2], 0) / ps.length,
      draw: function () {
        ctx.save();
        ctx.globalAlpha = alpha;
        ctx.fillStyle = shade(rgb, k);
        ctx.strokeStyle = shade(rgb, k * 0.8);
        ctx.beginPath();
        ps.forEach((p, i) => (i ? ctx.lineTo(p[0], p[1]) : ctx.moveTo(p[0], p[1])));
        ctx.closePath();
        ctx.fill();
        ctx.stroke();
        ctx.restore();
      },
    });
  }
  function addVisual(prims, v, fp, rgb, alpha) {
    const R = mm(fp.R, v.rot), o = add(fp.o, mv(fp.R, v.trans));
    const at = (x, y, z) => add(o, mv(R, [x, y, z]));
    if (v.shape === "box") {
      const [a, b, c] = v.size.map((x) => x / 2);
      const P = [];
      for (const sx of [-1, 1]) for (const sy of [-1, 1]) for (const sz of [-1, 1]) P.push(at(sx * a, sy * b, sz * c));
      // Corners 0..7 as (sx, sy, sz) bits (4, 2, 1); faces counter-clockwise seen from outside.
      [[0, 1, 3, 2], [4, 6, 7, 5], [0, 4, 5, 1], [2, 3, 7, 6], [0, 2, 6, 4], [1, 5, 7, 3]].forEach((f) =>
        addFace(prims, f.map((i) => P[i]), rgb, alpha));
    } else if (v.shape === "cylinder") {
      const [rad, len] = v.size, m = 18;
      const ring = (z) => Array.from({ length: m }, (_, i) => at(rad * Math.cos(2 * Math.PI * i / m), rad * Math.sin(2 * Math.PI * i / m), z));
      const A = ring(-len / 2), B = ring(len / 2);
      for (let i = 0; i < m; i++) addFace(prims, [A[i], A[(i + 1) % m], B[(i + 1) % m], B[i]], rgb, alpha);
      addFace(prims, B, rgb, alpha);
      addFace(prims, A.slice().reverse(), rgb, alpha);
    } else if (v.shape === "capsule") {
      addCapsule(prims, at(0, 0, -v.size[1] / 2), at(0, 0, v.size[1] / 2), v.size[0], rgb, alpha);
    } else if (v.shape === "sphere") {
      addBall(prims, o, v.size[0], rgb, alpha);
    }
  }

  const ARM = [200, 205, 214];
  function addRun(prims, r, ri) {
    const k = frameAt(r, T);
    const ps = pose(r, k);
    const rgb = hexRgb(r.color);
    const alpha = ri === 0 ? 1 : 0.6;
    const armRgb = ri === 0 ? ARM : mix(ARM, rgb, 0.45);
    const m = r.model;
    const pts = m.chain.map((fi) => ps.frame(fi).o);
    // The URDF's visuals where it has them, over a thin skeleton (links without a visual stay
    // visible); else capsules along the chain with joint housings.
    for (const v of m.visuals) addVisual(prims, v, ps.frame(v.frame), v.rgba ? v.rgba.slice(0, 3).map((c) => c * 255) : armRgb, alpha * (v.rgba ? v.rgba[3] : 1));
    const rad = m.visuals.length ? 0.3 * m.radius : m.radius;
    for (let i = 0; i + 1 < pts.length; i++) {
      if (norm(sub(pts[i + 1], pts[i])) > 1e-6) addCapsule(prims, pts[i], pts[i + 1], rad, armRgb, alpha);
    }
    for (let i = 0; i + 1 < pts.length; i++) addBall(prims, pts[i], rad * 1.25, mix(armRgb, rgb, 0.5), alpha);
    // The base plate.
    addBall(prims, pts[0], m.radius * 1.6, [90, 96, 110], alpha);
    // Desired path (the whole curve, else the recorded r), the traced path so far.
    const desired = r.curve || r.r;
    if (desired && ri === 0) addPolyline(prims, desired, 0, desired.length / 3, { color: "#2b2b2b", alpha: 0.8, width: 1.6, dash: [7, 5] });
    if (document.getElementById("show-trail").checked) {
      addPolyline(prims, r.p, 0, nFrames(r), { color: r.color, alpha: 0.18, width: 2 });
      addPolyline(prims, r.p, 0, k + 1, { color: r.color, alpha: 1, width: 2.6 });
    }
  }

  // Drawn over the arm: start and end marks, the tip, the Serret–Frenet frame at s(t).
  function drawOverlay(r, ri) {
    const k = frameAt(r, T);
    const n = nFrames(r);
    const mark = (p, shape, color) => {
      const s = project(p);
      if (!s) return;
      ctx.save();
      ctx.fillStyle = color;
      ctx.strokeStyle = "#fff";
      ctx.lineWidth = 1.5;
      ctx.beginPath();
      if (shape === "start") ctx.rect(s[0] - 5, s[1] - 5, 10, 10);
      else if (shape === "end") { ctx.moveTo(s[0], s[1] - 7); ctx.lineTo(s[0] + 6, s[1] + 5); ctx.lineTo(s[0] - 6, s[1] + 5); ctx.closePath(); }
      else ctx.arc(s[0], s[1], 5, 0, 2 * Math.PI);
      ctx.fill();
      ctx.stroke();
      ctx.restore();
    };
    const P = (k2) => [r.p[3 * k2], r.p[3 * k2 + 1], r.p[3 * k2 + 2]];
    if (ri === 0) { mark(P(0), "start", "#333"); mark(P(n - 1), "end", "#333"); }
    const tip = pose(r, k).frame(r.model.tip).o;
    mark(tip, "tip", r.color);
    if (r.sf && document.getElementById("show-frame").checked && r.r) {
      const o = [r.r[3 * k], r.r[3 * k + 1], r.r[3 * k + 2]];
      const L = 0.09 * size;
      [["T", 0, "#d62728"], ["N", 3, "#2ca02c"], ["B", 6, "#1f77b4"]].forEach(function (a) {
        const d = r.sf.slice(9 * k + a[1], 9 * k + a[1] + 3);
        arrow(o, add(o, scl(d, L)), a[2], a[0]);
      });
      mark(o, "tip", "#111");
    }
  }
  function arrow(a, b, color, text) {
    const pa = project(a), pb = project(b);
    if (!pa || !pb) return;
    ctx.save();
    ctx.strokeStyle = color;
    ctx.fillStyle = color;
    ctx.lineWidth = 2.5;
    seg(pa, pb);
    const ang = Math.atan2(pb[1] - pa[1], pb[0] - pa[0]);
    ctx.beginPath();
    ctx.moveTo(pb[0], pb[1]);
    ctx.lineTo(pb[0] - 10 * Math.cos(ang - 0.4), pb[1] - 10 * Math.sin(ang - 0.4));
    ctx.lineTo(pb[0] - 10 * Math.cos(ang + 0.4), pb[1] - 10 * Math.sin(ang + 0.4));
    ctx.closePath();
    ctx.fill();
    ctx.font = "bold 13px system-ui, sans-serif";
    ctx.textAlign = "center";
    ctx.textBaseline = "middle";
    ctx.fillText(text, pb[0] + 12 * Math.cos(ang), pb[1] + 12 * Math.sin(ang));
    ctx.restore();
  }

  // ---- plots with a cursor at T
  const JOINT_COLORS = ["#0072b2", "#d55e00", "#009e73", "#cc79a7", "#e69f00", "#56b4e9", "#000000", "#8c564b", "#7f7f7f", "#bcbd22"];
  function niceTicks(a, b, count) {
    const span = b - a || 1;
    const raw = span / count;
    const mag = Math.pow(10, Math.floor(Math.log10(raw)));
    const stepT = [1, 2, 2.5, 5, 10].map((m) => m * mag).find((s) => s >= raw) || 10 * mag;
    const out = [];
    for (let v = Math.ceil(a / stepT) * stepT; v <= b + stepT * 1e-9; v += stepT) out.push(Math.abs(v) < stepT * 1e-9 ? 0 : v);
    return out;
  }
  function fmt(v) {
    const a = Math.abs(v);
    if (a === 0) return "0";
    if (a >= 1e4 || a < 1e-3) return v.toExponential(1);
    return String(parseFloat(v.toPrecision(4)));
  }
  // series: [{t, v, color, width, dash}]; opts: {title, log, ylo, yhi, bands: [values]}
  function plot(canvas, series, opts) {
    const [w, h] = resizeCanvas(canvas);
    const g = canvas.getContext("2d");
    g.clearRect(0, 0, w, h);
    const L = 58, R = 10, Tp = 20, B = 24;
    const pw = w - L - R, ph = h - Tp - B;
    canvas.plotArea = { L: L, pw: pw };
    g.fillStyle = "#222";
    g.font = "12px system-ui, sans-serif";
    g.textAlign = "left";
    g.textBaseline = "top";
    g.fillText(opts.title, L, 3);
    // Keys after the title (the joints' colours).
    let kx = L + g.measureText(opts.title).width + 10;
    for (const k of opts.keys || []) {
      g.fillStyle = k.color;
      g.fillText(k.text, kx, 3);
      kx += g.measureText(k.text).width + 5;
    }
    if (pw < 10 || ph < 10) return;
    let ylo = opts.ylo, yhi = opts.yhi;
    const tr = opts.log ? (v) => Math.log10(Math.max(v, 1e-300)) : (v) => v;
    const X = (t) => L + (t - t0) / ((t1 - t0) || 1) * pw;
    const Y = (v) => Tp + ph - (tr(v) - tr(ylo)) / ((tr(yhi) - tr(ylo)) || 1) * ph;
    g.strokeStyle = "#c8ccd4";
    g.lineWidth = 1;
    g.strokeRect(L + 0.5, Tp + 0.5, pw, ph);
    g.fillStyle = "#444";
    g.textAlign = "right";
    g.textBaseline = "middle";
    const yt = opts.log ? (function () {
      const out = [];
      for (let e = Math.floor(tr(ylo)); e <= Math.ceil(tr(yhi)); e++) out.push(Math.pow(10, e));
      return out.filter((v) => v >= ylo * 0.999 && v <= yhi * 1.001);
    })() : niceTicks(ylo, yhi, Math.max(2, Math.floor(ph / 28)));
    for (const v of yt) {
      const y = Y(v);
      g.strokeStyle = "#eceef2";
      g.beginPath(); g.moveTo(L, y); g.lineTo(L + pw, y); g.stroke();
      g.fillText(opts.log ? fmt(v) : fmt(v), L - 4, y);
    }
    g.textAlign = "center";
    g.textBaseline = "top";
    // Time ticks, none under the axis name at the right end.
    const xt = niceTicks(t0, t1, Math.max(2, Math.floor(pw / 55)));
    for (const v of xt) if (X(v) < L + pw - 40) g.fillText(fmt(v), X(v), Tp + ph + 4);
    g.textAlign = "right";
    g.fillText("t [s]", L + pw, Tp + ph + 4);
    g.save();
    g.beginPath();
    g.rect(L, Tp, pw, ph);
    g.clip();
    for (const b of opts.bands || []) {
      g.strokeStyle = "#555";
      g.setLineDash([5, 4]);
      for (const v of b.values) { g.beginPath(); g.moveTo(L, Y(v)); g.lineTo(L + pw, Y(v)); g.stroke(); }
      g.setLineDash([]);
    }
    for (const s of series) {
      g.strokeStyle = s.color;
      g.globalAlpha = s.alpha || 1;
      g.lineWidth = s.width || 1.3;
      g.setLineDash(s.dash || []);
      g.beginPath();
      for (let i = 0; i < s.t.length; i++) {
        const x = X(s.t[i]), y = Y(s.v[i]);
        if (i) g.lineTo(x, y); else g.moveTo(x, y);
      }
      g.stroke();
    }
    g.restore();
    // The cursor and the values under it.
    const xc = X(T);
    g.strokeStyle = "#e03131";
    g.lineWidth = 1.2;
    g.setLineDash([]);
    g.beginPath(); g.moveTo(xc, Tp); g.lineTo(xc, Tp + ph); g.stroke();
    if (opts.cursorText) {
      g.fillStyle = "#b02020";
      g.textAlign = "right";
      g.textBaseline = "top";
      g.fillText(opts.cursorText, L + pw - 2, 3);
    }
    if (opts.bands && opts.bands.length) {
      g.fillStyle = "#555";
      g.textAlign = "left";
      g.textBaseline = "top";
      g.fillText("- - " + opts.bands[0].label, L + 4, Tp + 3);
    }
  }
  // The range of the values after the initial transient (t ≥ t_zoom), so that the band the law
  // claims is not a thin strip under the start-up spike.
  const tZoom = t0 + Math.min(1, 0.1 * (t1 - t0));
  function range(list, from) {
    let a = Infinity, b = -Infinity;
    for (const s of list) for (let i = 0; i < s.t.length; i++) if (s.t[i] >= from) { a = Math.min(a, s.v[i]); b = Math.max(b, s.v[i]); }
    if (!isFinite(a)) { a = 0; b = 1; }
    if (a === b) { a -= 1; b += 1; }
    return [a, b];
  }
  const visibleRuns = () => runs.filter((r, i) => shown[i]);
  function drawPlots() {
    // ‖e_d‖ [mm], log scale: from the initial deviation down to the steady ripple.
    const ed = [];
    for (const r of visibleRuns()) {
      const v = signal(r, "e_d_norm");
      if (v) ed.push({ t: r.t, v: v.map((x) => Math.max(x * 1e3, 1e-6)), color: r.color, width: 1.5, run: r });
    }
    if (ed.length) {
      let [a, b] = range(ed, t0);
      a = Math.max(a, b * 1e-5);
      const cur = ed.map((s) => fmt(s.v[frameAt(s.run, T)]) + " mm").join(" / ");
      plot(document.getElementById("plot-ed"), ed, { title: "‖e_d‖ [mm] (log)", log: true, ylo: Math.pow(10, Math.floor(Math.log10(a))), yhi: Math.pow(10, Math.ceil(Math.log10(b))), cursorText: cur });
    } else plot(document.getElementById("plot-ed"), [], { title: "‖e_d‖: not recorded", ylo: 0, yhi: 1 });
    // ė_q per joint; the band ±2λ/K_d of the law when it claims one.
    const eq = [], bandVals = [];
    const several = visibleRuns().length > 1;
    for (const r of visibleRuns()) {
      for (let i = 1; i <= r.n; i++) {
        const v = signal(r, "e_q_dot" + i);
        if (v) eq.push({ t: r.t, v: v, color: several ? r.color : JOINT_COLORS[(i - 1) % JOINT_COLORS.length], width: 1.1, alpha: several ? 0.7 : 1 });
        const bd = band(r, "e_q_dot" + i);
        if (bd !== null) { bandVals.push(bd, -bd); }
      }
    }
    if (eq.length) {
      let [a, b] = range(eq, tZoom);
      const m = Math.max(Math.abs(a), Math.abs(b), ...bandVals.map(Math.abs)) * 1.15;
      const uniq = Array.from(new Set(bandVals));
      const keys = several ? [] : Array.from({ length: visibleRuns()[0].n }, (_, i) => ({ text: String(i + 1), color: JOINT_COLORS[i % JOINT_COLORS.length] }));
      plot(document.getElementById("plot-eq"), eq, { title: "ė_q [rad/s] after " + fmt(tZoom - t0) + " s, joints", keys: keys, ylo: -m, yhi: m, bands: uniq.length ? [{ values: uniq, label: "±2λ/K_d" }] : [] });
    } else plot(document.getElementById("plot-eq"), [], { title: "ė_q: not recorded", ylo: 0, yhi: 1 });
    // The selected signal.
    const name = sigSelect.value;
    const ss = [];
    const bs = [];
    for (const r of visibleRuns()) {
      const v = signal(r, name);
      if (v) ss.push({ t: r.t, v: v, color: r.color, width: 1.5, run: r });
      const bd = band(r, name);
      if (bd !== null) bs.push(bd);
    }
    if (ss.length) {
      let [a, b] = range(ss, t0);
      for (const x of bs) { a = Math.min(a, x); b = Math.max(b, x); }
      const pad = 0.06 * (b - a);
      const cur = ss.map((s) => fmt(s.v[frameAt(s.run, T)])).join(" / ");
      plot(document.getElementById("plot-sig"), ss, { title: name, ylo: a - pad, yhi: b + pad, cursorText: cur, bands: bs.length ? [{ values: bs, label: "bound" }] : [] });
    } else plot(document.getElementById("plot-sig"), [], { title: name + ": not recorded", ylo: 0, yhi: 1 });
  }

  // ---- controls
  const slider = document.getElementById("slider");
  const timeEl = document.getElementById("time");
  const playBtn = document.getElementById("play");
  const speedSel = document.getElementById("speed");
  const sigSelect = document.getElementById("signal");
  slider.min = t0;
  slider.max = t1;
  slider.step = step;
  const names = [];
  for (const r of runs) for (const s of r.signals) if (!names.includes(s.name)) names.push(s.name);
  for (const n of names) {
    const o = document.createElement("option");
    o.value = n;
    o.textContent = n;
    sigSelect.appendChild(o);
  }
  sigSelect.value = names.includes("K") ? "K" : (names.includes("u1") ? "u1" : names[0] || "");
  const legend = document.getElementById("legend");
  runs.forEach(function (r, i) {
    const row = document.createElement("label");
    row.className = "run";
    const cb = document.createElement("input");
    cb.type = "checkbox";
    cb.checked = true;
    cb.addEventListener("change", () => { shown[i] = cb.checked; draw(); });
    const sw = document.createElement("span");
    sw.className = "sw";
    sw.style.background = r.color;
    const tx = document.createElement("span");
    tx.textContent = r.label + " (" + r.model.name + ")";
    row.append(cb, sw, tx);
    legend.appendChild(row);
  });
  const key = document.createElement("div");
  key.className = "key";
  key.textContent = "dashed: desired path · solid: traced p · ■ start ▲ end";
  legend.appendChild(key);

  function draw() {
    drawScene();
    drawPlots();
    const ks = runs.map((r) => frameAt(r, T));
    timeEl.textContent = "t = " + runs[0].t[ks[0]].toFixed(3) + " s / " + t1.toFixed(2) + " s";
  }
  function setTime(time) {
    T = Math.min(Math.max(time, t0), t1);
    slider.value = T;
    draw();
  }
  slider.addEventListener("input", () => { playing = false; playBtn.innerHTML = "&#9654;"; setTime(parseFloat(slider.value)); });
  let playing = false, last = 0;
  function tick(now) {
    if (!playing) return;
    const dt = last ? (now - last) / 1000 : 0;
    last = now;
    let next = T + dt * parseFloat(speedSel.value);
    if (next >= t1) { next = t1; playing = false; playBtn.innerHTML = "&#9654;"; }
    setTime(next);
    if (playing) requestAnimationFrame(tick);
  }
  function togglePlay() {
    playing = !playing;
    playBtn.innerHTML = playing ? "&#10074;&#10074;" : "&#9654;";
    if (playing) {
      if (T >= t1) T = t0;
      last = 0;
      requestAnimationFrame(tick);
    }
  }
  playBtn.addEventListener("click", togglePlay);
  sigSelect.addEventListener("change", draw);
  document.getElementById("show-frame").addEventListener("change", draw);
  document.getElementById("show-trail").addEventListener("change", draw);
  window.addEventListener("keydown", function (e) {
    if (e.target.tagName === "SELECT") return;
    if (e.key === " ") { e.preventDefault(); togglePlay(); }
    else if (e.key === "ArrowRight") setTime(T + step);
    else if (e.key === "ArrowLeft") setTime(T - step);
  });
  // Camera: drag to orbit, shift- or right-drag to pan, wheel to zoom.
  let drag = null;
  scene.addEventListener("contextmenu", (e) => e.preventDefault());
  scene.addEventListener("pointerdown", function (e) {
    drag = { x: e.clientX, y: e.clientY, pan: e.shiftKey || e.button === 2 };
    scene.setPointerCapture(e.pointerId);
  });
  scene.addEventListener("pointermove", function (e) {
    if (!drag) return;
    const dx = e.clientX - drag.x, dy = e.clientY - drag.y;
    drag.x = e.clientX;
    drag.y = e.clientY;
    if (drag.pan) {
      const k = cam.dist / basis.f;
      cam.target = add(cam.target, add(scl(basis.right, -dx * k), scl(basis.up, dy * k)));
    } else {
      cam.yaw -= dx * 0.008;
      cam.pitch = Math.min(1.5, Math.max(-1.5, cam.pitch + dy * 0.008));
    }
    drawScene();
  });
  scene.addEventListener("pointerup", () => { drag = null; });
  scene.addEventListener("wheel", function (e) {
    e.preventDefault();
    cam.dist *= Math.exp(e.deltaY * 0.001);
    drawScene();
  }, { passive: false });
  scene.addEventListener("dblclick", () => { Object.assign(cam, home); drawScene(); });
  // Click or drag on a plot: move the time there.
  for (const id of ["plot-ed", "plot-eq", "plot-sig"]) {
    const c = document.getElementById(id);
    const go = function (e) {
      const a = c.plotArea;
      if (!a) return;
      const x = e.clientX - c.getBoundingClientRect().left;
      setTime(t0 + (x - a.L) / a.pw * (t1 - t0));
    };
    c.addEventListener("pointerdown", function (e) { c.setPointerCapture(e.pointerId); go(e); c.onpointermove = go; });
    c.addEventListener("pointerup", function () { c.onpointermove = null; });
  }
  window.addEventListener("resize", draw);

  // ---- start, and the test hook: #probe=t1,t2,… writes, per time and run, the frame shown and
  // the tip the page computed from q (docs/view.md); #t=, #yaw=, #pitch=, #dist=, #signal= set
  // the view (the README screenshot).
  const params = new URLSearchParams(location.hash.slice(1));
  if (params.has("yaw")) cam.yaw = parseFloat(params.get("yaw"));
  if (params.has("pitch")) cam.pitch = parseFloat(params.get("pitch"));
  if (params.has("dist")) cam.dist = parseFloat(params.get("dist")) * size;
  if (params.has("signal") && names.includes(params.get("signal"))) sigSelect.value = params.get("signal");
  info = runs.map((r) => ({ label: r.label, frames: nFrames(r), joints: r.n }));
  if (params.has("probe")) {
    const out = [];
    for (const s of params.get("probe").split(",")) {
      setTime(parseFloat(s));
      runs.forEach(function (r, ri) {
        const k = frameAt(r, T);
        out.push({ run: ri, time: parseFloat(s), t: r.t[k], row: r.rows[k], tip: pose(r, k).frame(r.model.tip).o });
      });
    }
    probeEl.textContent = JSON.stringify(out);
  }
  setTime(params.has("t") ? parseFloat(params.get("t")) : t0);
  ready = true;
  // From the start of navigation to the first picture drawn (and the probes done).
  readyMs = Math.round(performance.now());
  report();
})();

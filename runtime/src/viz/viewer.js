// pydy-rs trajectory viewer: plays the 3D scene stored in #pydy-data on the #scene canvas,
// orthographically projected; drag to rotate, wheel to zoom, double click to reset.
(function () {
  "use strict";
  const data = JSON.parse(document.getElementById("pydy-data").textContent);
  const canvas = document.getElementById("scene");
  const ctx = canvas.getContext("2d");
  // Draw at the device's pixel density; all drawing below is in CSS pixels.
  const cssWidth = canvas.width;
  const cssHeight = canvas.height;
  const dpr = window.devicePixelRatio || 1;
  canvas.style.width = cssWidth + "px";
  canvas.width = Math.round(cssWidth * dpr);
  canvas.height = Math.round(cssHeight * dpr);
  ctx.scale(canvas.width / cssWidth, canvas.height / cssHeight);
  const playButton = document.getElementById("play");
  const slider = document.getElementById("slider");
  const speed = document.getElementById("speed");
  const timeLabel = document.getElementById("time");
  const times = data.t;
  const n = times.length;
  const t0 = times[0];
  const t1 = times[n - 1];
  let time = t0;
  let playing = false;
  let last = null;

  // The camera: orthonormal picture axes (right, up) and the direction towards the viewer.
  const initial = data.camera;
  let cam = { right: initial.right.slice(), up: initial.up.slice(), toward: initial.toward.slice() };
  let rotated = false;
  let zoom = 1;
  let trianglesDrawn = 0;
  const shapes = data.shapes || [];
  const dot = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
  // Rodrigues: v rotated by angle a about the unit axis k.
  function rotate(v, k, a) {
    const c = Math.cos(a);
    const s = Math.sin(a);
    const kv = dot(k, v);
    const x = [k[1] * v[2] - k[2] * v[1], k[2] * v[0] - k[0] * v[2], k[0] * v[1] - k[1] * v[0]];
    return [0, 1, 2].map((i) => v[i] * c + x[i] * s + k[i] * kv * (1 - c));
  }
  function normalize(v) {
    const n = Math.hypot(v[0], v[1], v[2]) || 1;
    return v.map((c) => c / n);
  }
  // Centre and radius of every drawn point over the motion: the rotated views' fit.
  const sphere = (() => {
    const lo = [Infinity, Infinity, Infinity];
    const hi = [-Infinity, -Infinity, -Infinity];
    for (const f of data.points) {
      for (let i = 0; i < f.length; i += 3) {
        for (let c = 0; c < 3; c++) {
          lo[c] = Math.min(lo[c], f[i + c]);
          hi[c] = Math.max(hi[c], f[i + c]);
        }
      }
    }
    const centre = [0, 1, 2].map((c) => (lo[c] + hi[c]) / 2);
    const r = Math.hypot(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]) / 2;
    const shapeR = shapes.reduce((m, s) => Math.max(m, s.radius), 0);
    const total = r + Math.max(2 * data.style.bob_radius, shapeR);
    return { centre, r: total > 0 ? total : 1 };
  })();

  // The points at time t, linear between stored frames: a flat [x, y, z, ...] array.
  function pointsAt(t) {
    // Binary search for the first stored time ≥ t (hi), clamped to [1, n - 1].
    let lo = 0;
    let hi = n - 1;
    while (hi - lo > 1) {
      const mid = (lo + hi) >> 1;
      if (times[mid] < t) lo = mid;
      else hi = mid;
    }
    const span = times[hi] - times[lo];
    const s = span > 0 ? Math.min(Math.max((t - times[lo]) / span, 0), 1) : 0;
    return data.points[lo].map((v, i) => v + s * (data.points[hi][i] - v));
  }

  // The orientations (row-major 3 × 3 per drawn frame) at time t, linear between frames:
  // drawing only, so the small departure from a rotation between samples is harmless.
  function orientationsAt(t) {
    const all = data.orientations;
    if (!all || all.length === 0 || all[0].length === 0) return [];
    let lo = 0;
    let hi = n - 1;
    while (hi - lo > 1) {
      const mid = (lo + hi) >> 1;
      if (times[mid] < t) lo = mid;
      else hi = mid;
    }
    const span = times[hi] - times[lo];
    const s = span > 0 ? Math.min(Math.max((t - times[lo]) / span, 0), 1) : 0;
    return all[lo].map((v, i) => v + s * (all[hi][i] - v));
  }

  // The light, in camera axes (right, up, toward), and the ambient share: as the GIF.
  const LIGHT = [-0.3, 0.5, 0.81];
  const AMBIENT = 0.4;
  // Visible shape triangles at the current time: [depth, "tri", [[x, y] × 3], css colour].
  function shapeTriangles(pts, rots, screenOf) {
    const out = [];
    let light = [0, 1, 2].map((i) => LIGHT[0] * cam.right[i] + LIGHT[1] * cam.up[i] + LIGHT[2] * cam.toward[i]);
    light = normalize(light);
    for (const s of shapes) {
      const o = [pts[3 * s.point], pts[3 * s.point + 1], pts[3 * s.point + 2]];
      const R = s.frame === null ? [1, 0, 0, 0, 1, 0, 0, 0, 1] : rots.slice(9 * s.frame, 9 * s.frame + 9);
      const v = s.vertices;
      const world = [];
      for (let k = 0; k < v.length; k += 3) {
        const a = v[k];
        const b = v[k + 1];
        const c = v[k + 2];
        world.push([
          o[0] + R[0] * a + R[1] * b + R[2] * c,
          o[1] + R[3] * a + R[4] * b + R[5] * c,
          o[2] + R[6] * a + R[7] * b + R[8] * c,
        ]);
      }
      const tr = s.triangles;
      for (let k = 0; k < tr.length; k += 3) {
        const A = world[tr[k]];
        const B = world[tr[k + 1]];
        const C = world[tr[k + 2]];
        const u = [B[0] - A[0], B[1] - A[1], B[2] - A[2]];
        const w = [C[0] - A[0], C[1] - A[1], C[2] - A[2]];
        let nrm = [u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]];
        const len = Math.hypot(nrm[0], nrm[1], nrm[2]);
        if (len === 0) continue;
        nrm = nrm.map((x) => x / len);
        if (dot(nrm, cam.toward) < 0) {
          if (s.closed) continue;
          nrm = nrm.map((x) => -x);
        }
        const k2 = AMBIENT + (1 - AMBIENT) * Math.min(Math.max(dot(nrm, light), 0), 1);
        const col = "rgb(" + s.color.map((x) => Math.round(x * k2)).join(",") + ")";
        const centroid = [0, 1, 2].map((i) => (A[i] + B[i] + C[i]) / 3);
        // A plane (a ground) is painted first, as the GIF does.
        const depth = s.closed ? dot(cam.toward, centroid) : -Infinity;
        out.push([depth, "tri", [screenOf(A), screenOf(B), screenOf(C)], col]);
      }
    }
    return out;
  }

  // A round grid step giving about `count` lines over `range`.
  function niceStep(range, count) {
    const raw = range / count;
    const p = Math.pow(10, Math.floor(Math.log10(raw)));
    const m = raw / p;
    return p * (m < 1.5 ? 1 : m < 3.5 ? 2 : m < 7.5 ? 5 : 10);
  }

  function draw() {
    const w = cssWidth;
    const h = cssHeight;
    // Picture window [x_min, x_max] × [y_min, y_max]: the stored bounds in the initial view,
    // else a square around the motion's bounding sphere.
    let b = data.bounds;
    if (rotated) {
      const cu = dot(cam.right, sphere.centre);
      const cv = dot(cam.up, sphere.centre);
      const r = sphere.r * 1.06;
      b = { x_min: cu - r, x_max: cu + r, y_min: cv - r, y_max: cv + r };
    }
    const scale = zoom * Math.min(w / (b.x_max - b.x_min), h / (b.y_max - b.y_min));
    const ox = (w - scale * (b.x_max - b.x_min)) / 2;
    const oy = (h - scale * (b.y_max - b.y_min)) / 2;
    const X = (x) => ox + (x - b.x_min) * scale;
    const Y = (y) => h - oy - (y - b.y_min) * scale;
    const plane = data.view !== null && !rotated;
    ctx.fillStyle = "#fff";
    ctx.fillRect(0, 0, w, h);
    if (plane) {
      const xLo = b.x_min - ox / scale;
      const xHi = b.x_max + ox / scale;
      ctx.strokeStyle = "#e6e6e6";
      ctx.lineWidth = 1;
      const step = niceStep(Math.max(xHi - xLo, b.y_max - b.y_min), 8);
      ctx.beginPath();
      for (let x = Math.ceil(xLo / step) * step; x <= xHi; x += step) {
        ctx.moveTo(X(x), 0);
        ctx.lineTo(X(x), h);
      }
      for (let y = Math.ceil((b.y_min - oy / scale) / step) * step; y <= b.y_max + oy / scale; y += step) {
        ctx.moveTo(0, Y(y));
        ctx.lineTo(w, Y(y));
      }
      ctx.stroke();
      if (data.ground_y !== null) {
        ctx.strokeStyle = "#787878";
        ctx.lineWidth = 2;
        ctx.beginPath();
        ctx.moveTo(0, Y(data.ground_y));
        ctx.lineTo(w, Y(data.ground_y));
        ctx.stroke();
      }
    } else {
      drawTriad(h);
    }
    const pts = pointsAt(time);
    const P = (i) => [pts[3 * i], pts[3 * i + 1], pts[3 * i + 2]];
    const screen = (i) => [X(dot(cam.right, P(i))), Y(dot(cam.up, P(i)))];
    const depth = (i) => dot(cam.toward, P(i));
    // Far to near; ties in the order shape triangles, boxes, segments, pivots, bobs (as the
    // GIF).
    const screenOf = (p) => [X(dot(cam.right, p)), Y(dot(cam.up, p))];
    const items = shapeTriangles(pts, orientationsAt(time), screenOf);
    trianglesDrawn = items.length;
    for (const i of data.boxes) items.push([depth(i), "box", i]);
    for (const c of data.chains) {
      for (let k = 1; k < c.length; k++) items.push([Math.min(depth(c[k - 1]), depth(c[k])), "seg", c[k - 1], c[k]]);
    }
    for (const c of data.chains) items.push([depth(c[0]), "pivot", c[0]]);
    for (const c of data.chains) {
      for (const i of c.slice(1)) if (!data.boxes.includes(i)) items.push([depth(i), "bob", i]);
    }
    items.forEach((it, k) => it.push(k));
    items.sort((a, b) => a[0] - b[0] || a[a.length - 1] - b[b.length - 1]);
    const st = data.style;
    for (const it of items) {
      if (it[1] === "tri") {
        const [A, B, C] = it[2];
        ctx.fillStyle = it[3];
        ctx.strokeStyle = it[3];
        ctx.lineWidth = 0.6;
        ctx.beginPath();
        ctx.moveTo(A[0], A[1]);
        ctx.lineTo(B[0], B[1]);
        ctx.lineTo(C[0], C[1]);
        ctx.closePath();
        ctx.fill();
        ctx.stroke();
        continue;
      }
      const [px, py] = screen(it[2]);
      if (it[1] === "box") {
        const hw = (st.box_width / 2) * scale;
        const hh = (st.box_height / 2) * scale;
        if (plane && data.ground_y !== null) {
          ctx.fillStyle = "#282828";
          for (const wx of [px - 0.6 * hw, px + 0.6 * hw]) {
            ctx.beginPath();
            ctx.arc(wx, py + hh, 0.3 * st.box_height * scale, 0, 2 * Math.PI);
            ctx.fill();
          }
        }
        ctx.fillStyle = "#4682b4";
        ctx.strokeStyle = "#1e3c5a";
        ctx.lineWidth = 2;
        ctx.fillRect(px - hw, py - hh, 2 * hw, 2 * hh);
        ctx.strokeRect(px - hw, py - hh, 2 * hw, 2 * hh);
      } else if (it[1] === "seg") {
        const [qx, qy] = screen(it[3]);
        ctx.strokeStyle = "#323232";
        ctx.lineWidth = 3;
        ctx.lineCap = "round";
        ctx.beginPath();
        ctx.moveTo(px, py);
        ctx.lineTo(qx, qy);
        ctx.stroke();
      } else if (it[1] === "pivot") {
        ctx.fillStyle = "#323232";
        ctx.beginPath();
        ctx.arc(px, py, 3, 0, 2 * Math.PI);
        ctx.fill();
      } else {
        ctx.fillStyle = "#d62728";
        ctx.strokeStyle = "#6e1414";
        ctx.lineWidth = 1;
        ctx.beginPath();
        ctx.arc(px, py, Math.max(st.bob_radius * scale, 3), 0, 2 * Math.PI);
        ctx.fill();
        ctx.stroke();
      }
    }
    ctx.fillStyle = "#000";
    ctx.font = "15px sans-serif";
    ctx.fillText("t = " + time.toFixed(2) + " s", 10, 22);
    timeLabel.textContent = "t = " + time.toFixed(2) + " s";
    slider.value = String(t1 > t0 ? Math.round((Number(slider.max) * (time - t0)) / (t1 - t0)) : 0);
    moveCursors();
  }

  // The inertial axes, small, in the bottom-left corner.
  function drawTriad(h) {
    const o = [40, h - 40];
    const colours = ["#bf3f3f", "#3f7f3f", "#3f3fbf"];
    ctx.lineWidth = 2;
    ctx.font = "13px sans-serif";
    ["x", "y", "z"].forEach((name, a) => {
      const e = [0, 0, 0];
      e[a] = 1;
      const u = dot(cam.right, e);
      const v = dot(cam.up, e);
      ctx.strokeStyle = colours[a];
      ctx.fillStyle = colours[a];
      ctx.beginPath();
      ctx.moveTo(o[0], o[1]);
      ctx.lineTo(o[0] + 26 * u, o[1] - 26 * v);
      ctx.stroke();
      ctx.fillText(name, o[0] + 35 * u - 4, o[1] - 35 * v + 4);
    });
  }

  // Dragging rotates the camera; a double click restores the initial view.
  let drag = null;
  canvas.addEventListener("mousedown", (e) => {
    drag = [e.clientX, e.clientY];
    e.preventDefault();
  });
  window.addEventListener("mouseup", () => (drag = null));
  window.addEventListener("mousemove", (e) => {
    if (drag === null) return;
    const dx = e.clientX - drag[0];
    const dy = e.clientY - drag[1];
    drag = [e.clientX, e.clientY];
    if (dx === 0 && dy === 0) return;
    const a = -dx * 0.01;
    cam.right = normalize(rotate(cam.right, cam.up, a));
    cam.toward = normalize(rotate(cam.toward, cam.up, a));
    const bAngle = -dy * 0.01;
    cam.up = normalize(rotate(cam.up, cam.right, bAngle));
    cam.toward = normalize(rotate(cam.toward, cam.right, bAngle));
    rotated = true;
    draw();
  });
  canvas.addEventListener("dblclick", () => {
    cam = { right: initial.right.slice(), up: initial.up.slice(), toward: initial.toward.slice() };
    rotated = false;
    zoom = 1;
    draw();
  });
  // The wheel zooms about the picture's centre.
  function setZoom(f) {
    zoom = Math.min(Math.max(zoom * Number(f), 0.1), 50);
    draw();
  }
  canvas.addEventListener("wheel", (e) => {
    e.preventDefault();
    setZoom(Math.exp(-e.deltaY * 0.0015));
  }, { passive: false });

  // Vertical time cursors over the inline SVG state plot, one per panel.
  const svg = document.querySelector("#plots svg");
  const cursors = [];
  if (svg && data.plot) {
    for (const p of data.plot.panels) {
      const line = document.createElementNS("http://www.w3.org/2000/svg", "line");
      line.setAttribute("y1", p[2]);
      line.setAttribute("y2", p[3]);
      line.setAttribute("stroke", "#000");
      line.setAttribute("stroke-opacity", "0.45");
      line.setAttribute("stroke-width", "1.5");
      svg.appendChild(line);
      cursors.push({ line, p });
    }
  }
  function moveCursors() {
    const [a, b] = data.plot ? data.plot.t_range : [0, 1];
    for (const { line, p } of cursors) {
      const x = p[0] + ((p[1] - p[0]) * (time - a)) / (b - a);
      line.setAttribute("x1", x);
      line.setAttribute("x2", x);
    }
  }

  function tick(now) {
    if (!playing) return;
    if (last !== null) time += ((now - last) / 1000) * Number(speed.value);
    last = now;
    if (time >= t1) {
      time = t1;
      pause();
    }
    draw();
    if (playing) requestAnimationFrame(tick);
  }
  function play() {
    if (playing) return;
    if (time >= t1) time = t0;
    playing = true;
    last = null;
    playButton.textContent = "Pause";
    requestAnimationFrame(tick);
  }
  function pause() {
    playing = false;
    playButton.textContent = "Play";
  }
  function seek(t) {
    time = Math.min(Math.max(Number(t), t0), t1);
    draw();
  }

  playButton.addEventListener("click", () => (playing ? pause() : play()));
  slider.addEventListener("input", () => seek(t0 + ((t1 - t0) * Number(slider.value)) / Number(slider.max)));
  document.addEventListener("keydown", (e) => {
    if (e.key === " " && e.target === document.body) {
      e.preventDefault();
      if (playing) pause();
      else play();
    }
  });
  window.pydyViewer = {
    play,
    pause,
    seek,
    currentTime: () => time,
    camera: () => cam,
    zoom: setZoom,
    zoomLevel: () => zoom,
    shapeCount: () => shapes.length,
    trianglesDrawn: () => trianglesDrawn,
  };
  draw();
})();

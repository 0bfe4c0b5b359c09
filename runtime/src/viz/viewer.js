// pydy-rs trajectory viewer: plays the scene stored in #pydy-data on the #scene canvas.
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

  // The frame at time t: cart position and chain points, linear between stored frames.
  function frameAt(t) {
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
    const mix = (a, b) => a + s * (b - a);
    const pts = data.points[lo].map((v, i) => mix(v, data.points[hi][i]));
    const cart = data.cart ? mix(data.cart[lo], data.cart[hi]) : null;
    return { cart, pts };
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
    const b = data.bounds;
    const scale = Math.min(w / (b.x_max - b.x_min), h / (b.y_max - b.y_min));
    const ox = (w - scale * (b.x_max - b.x_min)) / 2;
    const oy = (h - scale * (b.y_max - b.y_min)) / 2;
    const X = (x) => ox + (x - b.x_min) * scale;
    const Y = (y) => h - oy - (y - b.y_min) * scale;
    const xLo = b.x_min - ox / scale;
    const xHi = b.x_max + ox / scale;
    ctx.fillStyle = "#fff";
    ctx.fillRect(0, 0, w, h);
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
    const f = frameAt(time);
    const st = data.style;
    if (f.cart !== null) {
      ctx.strokeStyle = "#787878";
      ctx.lineWidth = 2;
      ctx.beginPath();
      ctx.moveTo(0, Y(data.ground_y));
      ctx.lineTo(w, Y(data.ground_y));
      ctx.stroke();
      const hw = st.cart_width / 2;
      const hh = st.cart_height / 2;
      ctx.fillStyle = "#282828";
      for (const wx of [f.cart - 0.6 * hw, f.cart + 0.6 * hw]) {
        ctx.beginPath();
        ctx.arc(X(wx), Y(-hh), 0.3 * st.cart_height * scale, 0, 2 * Math.PI);
        ctx.fill();
      }
      ctx.fillStyle = "#4682b4";
      ctx.strokeStyle = "#1e3c5a";
      ctx.fillRect(X(f.cart - hw), Y(hh), 2 * hw * scale, 2 * hh * scale);
      ctx.strokeRect(X(f.cart - hw), Y(hh), 2 * hw * scale, 2 * hh * scale);
    }
    ctx.strokeStyle = "#323232";
    ctx.lineWidth = 3;
    ctx.lineJoin = "round";
    ctx.beginPath();
    for (let i = 0; i < f.pts.length; i += 2) {
      if (i === 0) ctx.moveTo(X(f.pts[0]), Y(f.pts[1]));
      else ctx.lineTo(X(f.pts[i]), Y(f.pts[i + 1]));
    }
    ctx.stroke();
    ctx.fillStyle = "#323232";
    ctx.beginPath();
    ctx.arc(X(f.pts[0]), Y(f.pts[1]), 3, 0, 2 * Math.PI);
    ctx.fill();
    ctx.fillStyle = "#d62728";
    ctx.strokeStyle = "#6e1414";
    ctx.lineWidth = 1;
    for (let i = 2; i < f.pts.length; i += 2) {
      ctx.beginPath();
      ctx.arc(X(f.pts[i]), Y(f.pts[i + 1]), Math.max(st.bob_radius * scale, 3), 0, 2 * Math.PI);
      ctx.fill();
      ctx.stroke();
    }
    ctx.fillStyle = "#000";
    ctx.font = "15px sans-serif";
    ctx.fillText("t = " + time.toFixed(2) + " s", 10, 22);
    timeLabel.textContent = "t = " + time.toFixed(2) + " s";
    slider.value = String(t1 > t0 ? Math.round((Number(slider.max) * (time - t0)) / (t1 - t0)) : 0);
    moveCursors();
  }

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
  window.pydyViewer = { play, pause, seek, currentTime: () => time };
  draw();
})();

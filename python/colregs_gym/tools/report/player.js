
"use strict";
(function () {
  const DATA = JSON.parse(document.getElementById("data").textContent);
  const EPS = DATA.episodes;
  // Series are stored as integer steps: a running sum, then the unit.
  function decode(xs, unit) { const out = new Array(xs.length); let acc = 0; for (let i = 0; i < xs.length; i++) { acc += xs[i]; out[i] = acc * unit; } return out; }
  for (const e of EPS) {
    e.t = decode(e.t, 0.01);
    for (const s of [e.own].concat(e.targets)) {
      s.n = decode(s.n, 0.1); s.e = decode(s.e, 0.1); s.psi = decode(s.psi, 0.1); s.sog = decode(s.sog, 0.01);
    }
  }
  const OWN = "#1955c8";  // the renderer's own-ship blue
  const TGT = ["#c82323", "#e67d00", "#8732aa", "#00876e", "#7d5028", "#cd288c"];
  const $ = (id) => document.getElementById(id);
  const canvas = $("canvas"), ctx = canvas.getContext("2d"), tip = $("tip");
  const state = { ep: 0, t: 0, playing: false, last: null, view: null, mouse: null };

  function fill(sel, values) {
    sel.innerHTML = "";
    for (const v of values) { const o = document.createElement("option"); o.value = v; o.textContent = v; sel.appendChild(o); }
  }
  const uniq = (xs) => Array.from(new Set(xs));
  function syncSelectors() {
    const e = EPS[state.ep];
    fill($("suite"), uniq(EPS.map((x) => x.suite))); $("suite").value = e.suite;
    fill($("scenario"), uniq(EPS.filter((x) => x.suite === e.suite).map((x) => x.scenario))); $("scenario").value = e.scenario;
    fill($("method"), uniq(EPS.filter((x) => x.suite === e.suite && x.scenario === e.scenario).map((x) => x.method)));
    $("method").value = e.method;
  }
  function pick(suite, scenario, method) {
    let i = EPS.findIndex((x) => x.suite === suite && x.scenario === scenario && x.method === method);
    if (i < 0) i = EPS.findIndex((x) => x.suite === suite && x.scenario === scenario);
    if (i < 0) i = EPS.findIndex((x) => x.suite === suite);
    select(Math.max(0, i), state.t);
  }

  // Linear interpolation of a ship's recorded samples at time t.
  function at(e, s, t) {
    const ts = e.t; let hi = 1;
    if (t <= ts[0]) return { n: s.n[0], e: s.e[0], psi: s.psi[0], sog: s.sog[0] };
    const last = ts.length - 1;
    if (t >= ts[last]) return { n: s.n[last], e: s.e[last], psi: s.psi[last], sog: s.sog[last] };
    let lo = 0; hi = last;
    while (hi - lo > 1) { const m = (lo + hi) >> 1; if (ts[m] <= t) lo = m; else hi = m; }
    const w = (t - ts[lo]) / (ts[hi] - ts[lo]);
    let dpsi = s.psi[hi] - s.psi[lo]; dpsi -= 360 * Math.round(dpsi / 360);
    return { n: s.n[lo] + w * (s.n[hi] - s.n[lo]), e: s.e[lo] + w * (s.e[hi] - s.e[lo]),
             psi: s.psi[lo] + w * dpsi, sog: s.sog[lo] + w * (s.sog[hi] - s.sog[lo]) };
  }
  function ships(e) { return [e.own].concat(e.targets); }
  function others(e) { return EPS.filter((o) => o !== e && o.suite === e.suite && o.scenario === e.scenario); }

  function bounds(e, mode, t) {
    if (mode === "follow") { const p = at(e, e.own, t); return { n: p.n, e: p.e, h: 250 }; }
    let pts = [];
    if (mode === "encounter") {
      for (const p of e.pairs) if (p.cpa) pts.push([p.cpa[0], p.cpa[1]], [p.cpa[2], p.cpa[3]]);
      if (e.contact) { const c = at(e, e.own, e.contact.t); pts.push([c.n, c.e]); }
    }
    if (!pts.length) {
      for (const s of ships(e)) for (let i = 0; i < s.n.length; i++) pts.push([s.n[i], s.e[i]]);
      for (const w of e.path) pts.push(w);
    }
    let n0 = Infinity, n1 = -Infinity, e0 = Infinity, e1 = -Infinity;
    for (const [n, ee] of pts) { n0 = Math.min(n0, n); n1 = Math.max(n1, n); e0 = Math.min(e0, ee); e1 = Math.max(e1, ee); }
    const pad = mode === "encounter" ? 120 : 0;
    const h = Math.max(150, Math.max(n1 - n0, e1 - e0) / 2 * (mode === "encounter" ? 1 : 1.08) + pad);
    return { n: (n0 + n1) / 2, e: (e0 + e1) / 2, h: h };
  }
  function toPx(v, n, e) {
    const s = canvas.width / (2 * v.h);
    return [canvas.width / 2 + (e - v.e) * s, canvas.height / 2 - (n - v.n) * s];
  }

  function hull(v, p, L, B, colour, alpha) {
    const s = canvas.width / (2 * v.h);
    const k = Math.max(1, 14 / (L * s));  // at least 14 px long
    const l = L * k, b = B * k;
    const body = [[l / 2, 0], [l / 6, b / 2], [-l / 2, b / 2], [-l / 2, -b / 2], [l / 6, -b / 2]];
    const c = Math.cos(p.psi * Math.PI / 180), sn = Math.sin(p.psi * Math.PI / 180);
    ctx.beginPath();
    body.forEach(([x, y], i) => {
      const [px, py] = toPx(v, p.n + c * x - sn * y, p.e + sn * x + c * y);
      if (i === 0) ctx.moveTo(px, py); else ctx.lineTo(px, py);
    });
    ctx.closePath(); ctx.globalAlpha = alpha; ctx.fillStyle = colour; ctx.fill();
    ctx.globalAlpha = 1; ctx.strokeStyle = "#111"; ctx.lineWidth = 0.8; ctx.stroke();
  }
  function line(v, s, upto, colour, width, alpha, dash) {
    ctx.beginPath(); ctx.strokeStyle = colour; ctx.lineWidth = width; ctx.globalAlpha = alpha; ctx.setLineDash(dash || []);
    for (let i = 0; i < upto; i++) { const [x, y] = toPx(v, s.n[i], s.e[i]); if (i === 0) ctx.moveTo(x, y); else ctx.lineTo(x, y); }
    ctx.stroke(); ctx.globalAlpha = 1; ctx.setLineDash([]);
  }
  function activePair(e, k, t) {
    for (const p of e.pairs) if (p.target === k && (p.t_detect === null || t >= p.t_detect) && (p.t_clear === null || t <= p.t_clear)) return p;
    return null;
  }
  function tag(e, k, t) {
    const p = activePair(e, k, t);
    return "T" + (k + 1) + (p ? " " + p.situation : "");
  }

  function draw() {
    const e = EPS[state.ep], t = state.t;
    const v = bounds(e, $("zoom").value, t); state.view = v;
    ctx.clearRect(0, 0, canvas.width, canvas.height);
    ctx.fillStyle = "#d6e8f4"; ctx.fillRect(0, 0, canvas.width, canvas.height);
    // nominal path
    ctx.beginPath(); ctx.strokeStyle = "#696969"; ctx.lineWidth = 1; ctx.setLineDash([5, 4]);
    e.path.forEach(([n, ee], i) => { const [x, y] = toPx(v, n, ee); if (i === 0) ctx.moveTo(x, y); else ctx.lineTo(x, y); });
    ctx.stroke(); ctx.setLineDash([]);
    let upto = 0; while (upto < e.t.length && e.t[upto] <= t) upto++;
    const all = ships(e);
    all.forEach((s, k) => {
      const col = k === 0 ? OWN : TGT[(k - 1) % TGT.length];
      line(v, s, s.n.length, col, 1, 0.25);
      line(v, s, upto, col, 1.6, 1);
    });
    // the other methods' own ships on the same scenario, in the figures' colours
    if ($("others").checked) {
      for (const o of others(e)) {
        const col = DATA.colours[o.method] || "#444";
        let k = 0; while (k < o.t.length && o.t[k] <= t) k++;
        line(v, o.own, k, col, 1.4, 0.8, [4, 3]);
        const p = at(o, o.own, t);
        hull(v, p, o.length, o.beam, col, 0.55);
        const [x, y] = toPx(v, p.n, p.e);
        ctx.fillStyle = col; ctx.font = "11px sans-serif"; ctx.fillText(o.method, x + 10, y + 12);
      }
    }
    // the report's CPAs
    for (const p of e.pairs) {
      if (!p.cpa) continue;
      const [x0, y0] = toPx(v, p.cpa[0], p.cpa[1]), [x1, y1] = toPx(v, p.cpa[2], p.cpa[3]);
      ctx.beginPath(); ctx.moveTo(x0, y0); ctx.lineTo(x1, y1); ctx.strokeStyle = "#222"; ctx.lineWidth = 1; ctx.stroke();
      for (const [x, y, c] of [[x0, y0, OWN], [x1, y1, TGT[p.target % TGT.length]]]) {
        ctx.beginPath(); ctx.arc(x, y, 3.5, 0, 2 * Math.PI); ctx.fillStyle = c; ctx.fill();
      }
      ctx.fillStyle = "#222"; ctx.font = "11px sans-serif";
      ctx.fillText("CPA " + p.r_cpa.toFixed(0) + " m", (x0 + x1) / 2 + 6, (y0 + y1) / 2);
    }
    if (e.contact) {
      const c = at(e, e.own, e.contact.t), [x, y] = toPx(v, c.n, c.e);
      ctx.strokeStyle = "red"; ctx.lineWidth = 3;
      ctx.beginPath(); ctx.moveTo(x - 7, y - 7); ctx.lineTo(x + 7, y + 7); ctx.moveTo(x + 7, y - 7); ctx.lineTo(x - 7, y + 7); ctx.stroke();
    }
    all.forEach((s, k) => {
      const p = at(e, s, t), col = k === 0 ? OWN : TGT[(k - 1) % TGT.length];
      hull(v, p, e.length, e.beam, col, 0.9);
      const [x, y] = toPx(v, p.n, p.e);
      ctx.fillStyle = col; ctx.font = "bold 12px sans-serif";
      ctx.fillText(k === 0 ? "own" : tag(e, k - 1, t), x + 10, y - 8);
    });
    // time and scale bar
    ctx.fillStyle = "#14141e"; ctx.font = "14px monospace"; ctx.fillText("t = " + t.toFixed(1) + " s", 8, 18);
    const mpp = 2 * v.h / canvas.width, nice = [10, 20, 50, 100, 200, 500, 1000, 2000];
    const bar = nice.find((m) => m / mpp >= 80) || 5000;
    ctx.fillRect(10, canvas.height - 14, bar / mpp, 2); ctx.fillText(bar + " m", 10, canvas.height - 20);
    $("tlabel").textContent = "t = " + t.toFixed(1) + " s";
    if (state.mouse) hover(state.mouse[0], state.mouse[1]);
    document.body.dataset.t = t.toFixed(1);
  }

  // Under the slider: the report's events of the episode, at their times.
  function timeline() {
    const e = EPS[state.ep], c = $("events"), g = c.getContext("2d"), end = e.t[e.t.length - 1] || 1;
    const x = (t) => 7 + (c.width - 14) * t / end;  // the slider's thumb travels 7 px short of each end
    g.clearRect(0, 0, c.width, c.height);
    const tick = (t, colour, top) => { g.fillStyle = colour; g.fillRect(Math.round(x(t)) - 1, top, 2, 6); };
    for (const p of e.pairs) {
      if (p.t_cpa !== null) tick(p.t_cpa, TGT[p.target % TGT.length], 6);
      if (p.t_maneuver !== null) tick(p.t_maneuver, "#111", 0);
    }
    if (e.contact) tick(e.contact.t, "red", 0);
  }

  function info() {
    const e = EPS[state.ep];
    let h = "<b>" + esc(e.scenario) + "</b> · " + esc(e.method) + " · " + esc(e.outcome) + " after " +
      e.t[e.t.length - 1].toFixed(1) + " s · COLREGs overall " + (e.overall === null ? "—" : e.overall.toFixed(3));
    h += "<table><thead><tr><th>target</th><th>situation</th><th>role</th><th>t detect [s]</th><th>manoeuvre [s]</th>" +
      "<th>t CPA [s]</th><th>r CPA [m]</th><th>clear [s]</th></tr></thead><tbody>";
    const f = (x, d) => (x === null || x === undefined ? "—" : x.toFixed(d));
    for (const p of e.pairs) {
      h += "<tr><td>T" + (p.target + 1) + "</td><td>" + esc(p.situation) + "</td><td>" + esc(p.role || "—") + "</td><td>" +
        f(p.t_detect, 1) + "</td><td>" + f(p.t_maneuver, 1) + "</td><td>" + f(p.t_cpa, 1) + "</td><td>" + f(p.r_cpa, 1) +
        "</td><td>" + f(p.t_clear, 1) + "</td></tr>";
    }
    h += "</tbody></table>";
    if (e.contact) h += "<p style='color:#b00'>contact with T" + (e.contact.target + 1) + " at t = " + e.contact.t.toFixed(1) + " s</p>";
    $("info").innerHTML = h;
  }
  function esc(s) { return String(s).replace(/[&<>"]/g, (c) => ({ "&": "&amp;", "<": "&lt;", ">": "&gt;", '"': "&quot;" })[c]); }

  function hover(mx, my) {
    const e = EPS[state.ep], v = state.view;
    let best = null, bd = 14;
    ships(e).forEach((s, k) => {
      const p = at(e, s, state.t), [x, y] = toPx(v, p.n, p.e), d = Math.hypot(x - mx, y - my);
      if (d < bd) { bd = d; best = { k: k, p: p }; }
    });
    if (!best) { tip.style.display = "none"; return; }
    const p = best.p;
    let text;
    if (best.k === 0) {
      text = "own ship (" + e.method + ")";
      e.targets.forEach((_, j) => { const q = activePair(e, j, state.t); if (q) text += "\n vs T" + (j + 1) + ": " + q.situation + ", " + (q.role || "no role"); });
    } else {
      const j = best.k - 1, q = activePair(e, j, state.t), o = at(e, e.own, state.t);
      text = "T" + (j + 1) + (q ? ": " + q.situation + ", own ship " + (q.role || "no role") : ": no encounter now") +
        "\n range " + Math.hypot(p.n - o.n, p.e - o.e).toFixed(0) + " m";
    }
    text += "\n t " + state.t.toFixed(1) + " s\n N " + p.n.toFixed(0) + " m, E " + p.e.toFixed(0) + " m\n heading " +
      (((p.psi % 360) + 360) % 360).toFixed(0) + "°, speed " + p.sog.toFixed(2) + " m/s";
    tip.textContent = text; tip.style.display = "block";
    tip.style.left = (mx + 14) + "px"; tip.style.top = (my + 10) + "px";
    tip.dataset.ship = String(best.k);
  }

  function select(i, t) {
    state.ep = Math.min(Math.max(0, i | 0), EPS.length - 1);
    const e = EPS[state.ep];
    const slider = $("time");
    slider.max = e.t[e.t.length - 1]; state.t = Math.min(Math.max(0, t || 0), +slider.max); slider.value = state.t;
    syncSelectors(); info(); timeline(); draw();
  }
  // "#ep=3&t=120&view=route" selects an episode, a time and a view; other hashes are the page's anchors.
  function fromHash() {
    const q = new URLSearchParams(location.hash.slice(1));
    if (!(q.has("ep") || q.has("t") || q.has("view"))) return false;
    if (q.has("view")) $("zoom").value = q.get("view");
    select(q.has("ep") ? +q.get("ep") : state.ep, q.has("t") ? +q.get("t") : 0);
    return true;
  }

  $("suite").addEventListener("change", () => pick($("suite").value, null, null));
  $("scenario").addEventListener("change", () => pick($("suite").value, $("scenario").value, $("method").value));
  $("method").addEventListener("change", () => pick($("suite").value, $("scenario").value, $("method").value));
  $("zoom").addEventListener("change", draw);
  $("others").addEventListener("change", draw);
  $("time").addEventListener("input", () => { state.t = +$("time").value; draw(); });
  $("play").addEventListener("click", () => {
    state.playing = !state.playing; state.last = null; $("play").textContent = state.playing ? "pause" : "play";
    if (state.playing) requestAnimationFrame(tick);
  });
  function tick(now) {
    if (!state.playing) return;
    if (state.last !== null) {
      const e = EPS[state.ep], end = e.t[e.t.length - 1];
      state.t = Math.min(end, state.t + (now - state.last) / 1000 * +$("rate").value);
      $("time").value = state.t; draw();
      if (state.t >= end) { state.playing = false; $("play").textContent = "play"; return; }
    }
    state.last = now; requestAnimationFrame(tick);
  }
  canvas.addEventListener("mousemove", (ev) => {
    const r = canvas.getBoundingClientRect();
    state.mouse = [ev.clientX - r.left, ev.clientY - r.top]; hover(state.mouse[0], state.mouse[1]);
  });
  canvas.addEventListener("mouseleave", () => { state.mouse = null; tip.style.display = "none"; });
  window.addEventListener("hashchange", fromHash);
  // For scripts and tests: the current episode's ship positions on the canvas.
  window.colregsPlayer = {
    episodes: EPS.length,
    select: select,
    screenPos: (k) => { const e = EPS[state.ep], p = at(e, ships(e)[k], state.t); return toPx(state.view, p.n, p.e); },
    state: () => ({ ep: state.ep, t: state.t }),
  };
  if (!EPS.length) $("info").textContent = "no episodes";
  else if (!fromHash()) select(0, 0);
  document.body.dataset.ready = "1";
})();

// djir dashboard: talks to `djir serve` over /api/ (REST) and /api/ws (telemetry + speed).
// No framework, no build step. The token (if the server wants one) comes from ?token= once,
// is kept in sessionStorage and removed from the address bar.
"use strict";

(() => {
  const $ = (id) => document.getElementById(id);
  const SEND_MS = 50;            // speed refresh while driving: 20 Hz, well inside the 250 ms deadman
  const TELEMETRY_HZ = 25;

  // -- token ------------------------------------------------------------------------------------
  const params = new URLSearchParams(location.search);
  if (params.has("token")) {
    sessionStorage.setItem("djir-token", params.get("token"));
    params.delete("token");
    const q = params.toString();
    history.replaceState(null, "", location.pathname + (q ? "?" + q : "") + location.hash);
  }
  const token = sessionStorage.getItem("djir-token");
  const clientId = "dashboard-" + Math.random().toString(16).slice(2, 8);

  // -- REST -------------------------------------------------------------------------------------
  async function api(method, path, body) {
    const headers = { "X-Djir-Client": clientId };
    if (token) headers["Authorization"] = "Bearer " + token;
    if (body !== undefined) headers["Content-Type"] = "application/json";
    let res;
    try {
      res = await fetch("/api/" + path, { method, headers, body: body === undefined ? undefined : JSON.stringify(body) });
    } catch (e) {
      showBanner("The server is not reachable (" + e.message + ").", "bad");
      throw e;
    }
    const data = await res.json().catch(() => ({}));
    if (!res.ok) {
      flash((data && data.error) || res.status + " " + res.statusText);
      throw new Error(data.error || res.statusText);
    }
    return data;
  }

  // -- banner and indicators ---------------------------------------------------------------------
  const banner = $("banner");
  let flashTimer = null;
  let bannerState = "";
  function showBanner(text, level) {
    if (!text) { banner.hidden = true; bannerState = ""; return; }
    banner.textContent = text;
    banner.className = "banner" + (level === "warn" ? " warn" : "");
    banner.hidden = false;
    bannerState = text;
  }
  function flash(text) {
    const keep = bannerState;
    showBanner(text, "warn");
    clearTimeout(flashTimer);
    flashTimer = setTimeout(() => { if (banner.textContent === text) showBanner(keep === text ? "" : keep, "bad"); }, 4000);
  }
  function setPill(el, text, cls) { el.textContent = text; el.className = "pill " + cls; }

  // -- instruments ------------------------------------------------------------------------------
  const SVG = "http://www.w3.org/2000/svg";
  const PX_PER_DEG = 2.2;
  (function buildLadder() {
    const g = $("pitch-ladder");
    for (let p = -90; p <= 90; p += 10) {
      if (p === 0) continue;
      const y = -p * PX_PER_DEG, w = p % 20 === 0 ? 24 : 12;
      const l = document.createElementNS(SVG, "line");
      l.setAttribute("x1", -w); l.setAttribute("x2", w); l.setAttribute("y1", y); l.setAttribute("y2", y);
      g.appendChild(l);
      if (p % 20 === 0) {
        for (const x of [-w - 10, w + 10]) {
          const t = document.createElementNS(SVG, "text");
          t.setAttribute("x", x); t.setAttribute("y", y + 3); t.setAttribute("text-anchor", "middle");
          t.textContent = Math.abs(p);
          g.appendChild(t);
        }
      }
    }
  })();
  (function buildCompass() {
    const g = $("compass-ticks");
    for (let a = 0; a < 360; a += 10) {
      const major = a % 30 === 0, r1 = major ? 78 : 84, r2 = 92;
      const rad = (a * Math.PI) / 180, s = Math.sin(rad), c = -Math.cos(rad);
      const l = document.createElementNS(SVG, "line");
      l.setAttribute("x1", s * r1); l.setAttribute("y1", c * r1); l.setAttribute("x2", s * r2); l.setAttribute("y2", c * r2);
      if (major) l.setAttribute("class", "major");
      g.appendChild(l);
      if (a % 90 === 0) {
        const t = document.createElementNS(SVG, "text");
        t.setAttribute("x", s * 64); t.setAttribute("y", c * 64);
        t.textContent = a > 180 ? a - 360 : a;
        g.appendChild(t);
      }
    }
  })();

  const fmt = (v) => (v === null || v === undefined ? "–" : (Math.round(v * 10) / 10).toFixed(1));
  let me = null;
  function render(t) {
    const a = t.attitude, j = t.joint;
    $("yaw-value").textContent = fmt(a && a.yaw);
    $("pitch-value").textContent = fmt(a && a.pitch);
    $("roll-value").textContent = fmt(a && a.roll);
    $("joint-values").textContent = j ? `yaw ${fmt(j.yaw)}° · pitch ${fmt(j.pitch)}° · roll ${fmt(j.roll)}°` : "–";
    if (a) {
      $("horizon-world").setAttribute("transform", `rotate(${-a.roll}) translate(0 ${a.pitch * PX_PER_DEG})`);
      $("roll-pointer").setAttribute("transform", `rotate(${-a.roll})`);
      $("yaw-needle").setAttribute("transform", `rotate(${a.yaw})`);
    }
    const mode = t.mode || {};
    const seq = t.sequence;
    $("mode").textContent = mode.control === "speed" && mode.speed
      ? `speed ${fmt(mode.speed.yaw)} / ${fmt(mode.speed.pitch)} / ${fmt(mode.speed.roll)} °/s`
      : mode.control === "sequence" && seq ? `sequence ${fmt(seq.t)} / ${fmt(seq.duration)} s` : mode.control || "idle";
    if (t.connected) {
      setPill($("conn"), "gimbal connected", "pill-ok");
      if (bannerState.startsWith("Gimbal")) showBanner("");
    } else {
      setPill($("conn"), "gimbal not answering", "pill-bad");
      showBanner("Gimbal not answering: " + (t.error || "no reply") + ". Check power and the CAN cable.", "bad");
    }
    const o = t.owner;
    if (!o) setPill($("owner"), "nobody", "pill-idle");
    else if (me && o.name === me) setPill($("owner"), "you", "pill-me");
    else setPill($("owner"), o.name, "pill-other");
    const rec = t.camera && t.camera.recording;
    $("record").classList.toggle("on", !!rec);
    $("record-label").textContent = rec ? "Stop recording" : "Record";
    if (t.focus && !focusDragging) { $("focus").value = t.focus.position; $("focus-out").textContent = t.focus.position; }
  }

  // -- WebSocket --------------------------------------------------------------------------------
  let ws = null, wsOpen = false, backoff = 500, lastMsg = 0, count = 0, countT = performance.now();
  function connect() {
    const proto = location.protocol === "https:" ? "wss:" : "ws:";
    const q = new URLSearchParams({ rate: String(TELEMETRY_HZ), client: clientId });
    if (token) q.set("token", token);
    ws = new WebSocket(`${proto}//${location.host}/api/ws?${q}`);
    ws.onopen = () => { wsOpen = true; backoff = 500; if (bannerState.startsWith("Server")) showBanner(""); };
    ws.onmessage = (ev) => {
      lastMsg = performance.now();
      const m = JSON.parse(ev.data);
      if (m.type === "telemetry") { render(m); count++; }
      else if (m.type === "hello") me = m.surface;
      else if (m.type === "error") flash(m.error);
    };
    ws.onclose = () => {
      wsOpen = false;
      stopDriving(false);
      setPill($("conn"), "server unreachable", "pill-bad");
      showBanner("Server connection lost — reconnecting… (is djir serve running?)", "bad");
      setTimeout(connect, backoff);
      backoff = Math.min(backoff * 2, 5000);
    };
  }
  function wsSend(obj) { if (wsOpen) ws.send(JSON.stringify(obj)); }
  setInterval(() => {
    const now = performance.now();
    $("rate").textContent = `${Math.round((count * 1000) / (now - countT))} Hz telemetry`;
    count = 0; countT = now;
    if (wsOpen && now - lastMsg > 3000) { showBanner("No telemetry from the server for 3 s.", "warn"); }
  }, 1000);

  // -- driving: joystick and keys ---------------------------------------------------------------
  let target = { yaw: 0, pitch: 0, roll: 0 }, driving = false, sendTimer = null;
  const maxSpeed = () => Number($("max-speed").value);
  $("max-speed").addEventListener("input", () => { $("max-speed-out").textContent = $("max-speed").value; });
  function sendTarget() { wsSend({ type: "speed", yaw: target.yaw, pitch: target.pitch, roll: target.roll }); }
  function startDriving() {
    if (!driving) { driving = true; sendTarget(); sendTimer = setInterval(sendTarget, SEND_MS); }
  }
  function stopDriving(tell = true) {
    const was = driving;
    if (driving) { driving = false; clearInterval(sendTimer); sendTimer = null; }
    target = { yaw: 0, pitch: 0, roll: 0 };
    if (tell && was) wsSend({ type: "stop" });  // only a drive in progress is stopped (no ownership grab)
  }

  const joy = $("joystick"), knob = $("knob");
  let joyPointer = null;
  function joyMove(ev) {
    const r = joy.getBoundingClientRect();
    const radius = r.width / 2;
    let dx = (ev.clientX - (r.left + radius)) / radius, dy = (ev.clientY - (r.top + radius)) / radius;
    const n = Math.hypot(dx, dy);
    if (n > 1) { dx /= n; dy /= n; }
    knob.style.transform = `translate(calc(-50% + ${dx * radius * 0.7}px), calc(-50% + ${dy * radius * 0.7}px))`;
    const dead = (v) => (Math.abs(v) < 0.06 ? 0 : v);
    const m = maxSpeed();
    target = { yaw: Math.round(dead(dx) * m * 10) / 10, pitch: Math.round(-dead(dy) * m * 10) / 10, roll: 0 };
  }
  function joyEnd(ev) {
    if (joyPointer === null || (ev && ev.pointerId !== joyPointer)) return;
    joyPointer = null;
    joy.classList.remove("active");
    knob.style.transform = "translate(-50%, -50%)";
    stopDriving(true);
  }
  joy.addEventListener("pointerdown", (ev) => {
    if (joyPointer !== null) return;
    joyPointer = ev.pointerId;
    joy.setPointerCapture(ev.pointerId);
    joy.classList.add("active");
    joyMove(ev);
    startDriving();
    ev.preventDefault();
  });
  joy.addEventListener("pointermove", (ev) => { if (ev.pointerId === joyPointer) joyMove(ev); });
  joy.addEventListener("pointerup", joyEnd);
  joy.addEventListener("pointercancel", joyEnd);
  joy.addEventListener("lostpointercapture", joyEnd);

  const KEYS = { ArrowLeft: ["yaw", -1], ArrowRight: ["yaw", 1], ArrowUp: ["pitch", 1], ArrowDown: ["pitch", -1],
                 a: ["yaw", -1], d: ["yaw", 1], w: ["pitch", 1], s: ["pitch", -1], q: ["roll", -1], e: ["roll", 1] };
  const held = new Set();
  function keyTarget() {
    const t = { yaw: 0, pitch: 0, roll: 0 }, m = maxSpeed();
    for (const k of held) { const [axis, sign] = KEYS[k]; t[axis] += sign * m; }
    return t;
  }
  document.addEventListener("keydown", (ev) => {
    if (ev.target instanceof HTMLInputElement && ev.target.type !== "range") return;
    const k = ev.key.length === 1 ? ev.key.toLowerCase() : ev.key;
    if (k === " ") { held.clear(); stopDriving(true); ev.preventDefault(); return; }
    if (k === "r" && !ev.repeat) { recenter(); return; }
    if (!(k in KEYS)) return;
    ev.preventDefault();
    held.add(k);
    target = keyTarget();
    startDriving();
  });
  document.addEventListener("keyup", (ev) => {
    const k = ev.key.length === 1 ? ev.key.toLowerCase() : ev.key;
    if (!held.delete(k)) return;
    if (held.size === 0 && joyPointer === null) stopDriving(true); else target = keyTarget();
  });
  window.addEventListener("blur", () => { held.clear(); if (joyPointer === null) stopDriving(true); });
  document.addEventListener("visibilitychange", () => { if (document.hidden) { held.clear(); stopDriving(true); } });

  // -- buttons ----------------------------------------------------------------------------------
  function recenter() { api("POST", "recenter", {}).catch(() => {}); }
  $("recenter").addEventListener("click", recenter);
  $("stop").addEventListener("click", () => { stopDriving(false); api("POST", "stop", {}).catch(() => {}); });
  $("shutter").addEventListener("click", () => api("POST", "camera", { action: "shutter" }).catch(() => {}));
  $("record").addEventListener("click", () => {
    const on = $("record").classList.contains("on");
    api("POST", "camera", { action: on ? "record_stop" : "record_start" }).catch(() => {});
  });
  let focusDragging = false, focusTimer = null;
  $("focus").addEventListener("input", () => {
    focusDragging = true;
    $("focus-out").textContent = $("focus").value;
    clearTimeout(focusTimer);
    focusTimer = setTimeout(() => api("POST", "focus", { position: Number($("focus").value) }).catch(() => {}), 40);
  });
  $("focus").addEventListener("change", () => { setTimeout(() => { focusDragging = false; }, 1500); });

  // -- presets ----------------------------------------------------------------------------------
  async function loadPresets() {
    let list;
    try { list = await api("GET", "presets"); } catch (e) { return; }
    const box = $("preset-list");
    box.textContent = "";
    const names = Object.keys(list);
    if (!names.length) { const s = document.createElement("span"); s.className = "muted"; s.textContent = "none saved"; box.appendChild(s); }
    for (const name of names) {
      const wrap = document.createElement("span"); wrap.className = "preset";
      const go = document.createElement("button"); go.textContent = name; go.dataset.preset = name;
      const p = list[name]; go.title = `yaw ${fmt(p.yaw)}°, pitch ${fmt(p.pitch)}°, roll ${fmt(p.roll)}°`;
      go.addEventListener("click", () => api("POST", `presets/${encodeURIComponent(name)}/goto`, { time: 2.0 }).catch(() => {}));
      const del = document.createElement("button"); del.className = "del"; del.textContent = "×"; del.title = "delete " + name;
      del.setAttribute("aria-label", "delete preset " + name);
      del.addEventListener("click", () => api("DELETE", `presets/${encodeURIComponent(name)}`).then(loadPresets, () => {}));
      wrap.append(go, del); box.appendChild(wrap);
    }
  }
  $("preset-form").addEventListener("submit", (ev) => {
    ev.preventDefault();
    const name = $("preset-name").value.trim();
    if (!name) return;
    api("POST", "presets", { name }).then(() => { $("preset-name").value = ""; loadPresets(); }, () => {});
  });

  connect();
  loadPresets();
  setInterval(loadPresets, 10000);
})();

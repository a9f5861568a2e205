/* asppomdp run viewer: steps through one mission's trace (data inlined by bt/record/viewer.py).
 *
 * The tree and blackboard text at a tick is what `asppomdp replay --tick N` prints: Python
 * replays the trace and hands over, per tick, the statuses and the blackboard lines that
 * changed; this script only folds those lines (the latest per key) and draws. Errors are
 * written into #errors (and counted in body[data-errors]) so a headless browser can read them.
 */
"use strict";

(function () {
  const errorsBox = document.getElementById("errors");
  let errorCount = 0;
  function reportError(text) {
    errorCount += 1;
    errorsBox.hidden = false;
    errorsBox.textContent += text + "\n";
    document.body.dataset.errors = String(errorCount);
  }
  window.addEventListener("error", (e) => {
    reportError("script error: " + e.message + " (line " + e.lineno + ")");
  });
  window.addEventListener("unhandledrejection", (e) => {
    reportError("unhandled rejection: " + e.reason);
  });
  document.body.dataset.errors = "0";

  const D = JSON.parse(document.getElementById("viewer-data").textContent);
  const T = D.ticks;
  const N = T.length;
  const W = D.world;
  const V = D.viewer;
  const $ = (id) => document.getElementById(id);

  function esc(s) {
    return String(s).replace(/[&<>"]/g, (c) => ({ "&": "&amp;", "<": "&lt;", ">": "&gt;", '"': "&quot;" })[c]);
  }
  function fmt(v, digits) {
    return v === null || v === undefined ? "-" : Number(v).toFixed(digits);
  }
  function cellText(c) {
    return c ? "(" + c[0] + ", " + c[1] + ")" : "-";
  }

  // ------------------------------------------------------------------ folds, once
  const boards = new Array(N);
  {
    let cur = {};
    for (let i = 0; i < N; i++) {
      cur = Object.assign({}, cur, D.board[i]);
      boards[i] = cur;
    }
  }

  const poses = [];
  const scenes = [];
  const log = [];
  const snaps = new Array(N);
  {
    let belief = null, beliefs = null, action = null, actionI = -1, claim = null, scene = null, roomPlan = null;
    for (let i = 0; i < N; i++) {
      const r = V[i] || {};
      if (r.pose) poses.push({ i: i, x: r.pose[0], y: r.pose[1], yaw: r.pose[2] });
      if (r.belief) belief = r.belief;
      if (r.beliefs) beliefs = r.beliefs;
      if ("action" in r) { action = r.action; actionI = i; }
      if (r.scene) {
        scene = { n: r.scene.n, i: i, rec: r.scene, ops: [], sp: [] };
        scenes.push(scene);
      }
      if (r.operators && scene) for (const o of r.operators) scene.ops.push(Object.assign({ i: i }, o));
      if (r.sp && scene) scene.sp.push(Object.assign({ i: i }, r.sp));
      if (r.seen) for (const s of r.seen) {
        log.push({ i: i, kind: "seen", text: "recognised " + s.name + " (" + s.cls + ") at " + cellText(s.cell) + ", confidence " + fmt(s.confidence, 2) });
      }
      if (r.told) for (const f of r.told) log.push({ i: i, kind: "told", text: factText(f) });
      if (r.retracted) for (const f of r.retracted) log.push({ i: i, kind: "retracted", text: factText(f) });
      if (r.conflicts) for (const c of r.conflicts) log.push({ i: i, kind: "conflict", text: c.reason });
      if (r.events) for (const ev of r.events) {
        log.push(eventEntry(i, ev));
        if (ev.event === "plan") roomPlan = ev;
      }
      if (r.claim) claim = r.claim;
      snaps[i] = {
        poses: poses.length, belief: belief, beliefs: beliefs, action: action, actionI: actionI, scene: scene,
        ops: scene ? scene.ops.length : 0, sp: scene ? scene.sp.length : 0, claim: claim, log: log.length,
        plan: roomPlan,
      };
    }
  }

  // the room plan (--planner asp): each planned room numbered in order, the current one outlined
  function drawRoomPlan(g, cs, plan, caption) {
    const letterOf = {};
    for (const letter of Object.keys(W.plan.legend)) letterOf[W.plan.legend[letter]] = letter;
    g.font = "bold " + Math.max(10, Math.round(cs * 0.7)) + "px system-ui, sans-serif";
    g.textAlign = "center";
    g.textBaseline = "middle";
    plan.rooms.forEach((room, k) => {
      const b = map.rooms[letterOf[room]];
      if (!b) return;
      const x = (b.c0 + b.c1 + 1) / 2 * cs, y = (b.r0 + b.r1 + 1) / 2 * cs;
      if (room === plan.current) {
        g.lineWidth = 3; g.strokeStyle = "rgba(240,140,20,0.95)";
        g.strokeRect(b.c0 * cs + 1.5, b.r0 * cs + 1.5, (b.c1 - b.c0 + 1) * cs - 3, (b.r1 - b.r0 + 1) * cs - 3);
      }
      g.lineWidth = 3; g.strokeStyle = "rgba(0,0,0,0.6)"; g.strokeText(String(k + 1), x, y);
      g.fillStyle = room === plan.current ? "#f8a531" : "#fff"; g.fillText(String(k + 1), x, y);
    });
    caption.push("room plan: " + plan.rooms.join(" > ") + " (searching " + plan.current + ")");
  }

  function factText(f) {
    return f.atom + " (" + f.source + ", confidence " + fmt(f.confidence, 2) + ")";
  }
  function eventEntry(i, ev) {
    const target = ev.target || (W ? W.target : "the target");
    if (ev.event === "question") {
      let text;
      if (ev.kind === "where") {
        text = "asked where " + target + " is: " + (ev.unknown ? "\"don't know\"" : (ev.answer_room === null ? "\"not here\"" : ev.answer_room));
      } else {
        text = "asked whether " + ev.room + " is accessible: " + (ev.unknown ? "\"don't know\"" : (ev.accessible ? "yes" : "no"));
      }
      if (ev.correct === true) text += " (right)";
      if (ev.correct === false) text += " (wrong)";
      return { i: i, kind: "question", text: text, target: ev.target };
    }
    if (ev.event === "decided") {
      return { i: i, kind: "event", text: ev.target + " decided: " + ev.outcome + (ev.cell ? " at " + cellText(ev.cell) : "") };
    }
    const texts = {
      "door-closed": () => "found the door of " + ev.room + " closed",
      "rooms": () => "rooms believed inaccessible: " + (ev.inaccessible.length ? ev.inaccessible.join(", ") : "none"),
      "no-action": () => "no reachable viewpoint left",
      "plan": () => "planned the rooms (" + ev.reason + "): " + ev.rooms.join(" > ") + ", expected time to decide " + fmt(ev.expected_cost, 1) + " units",
      "knowledge-added": () => "learned the rooms of " + ev.count + " objects from elsewhere",
      "stuck": () => "stuck at " + cellText(ev.at),
      "unreachable": () => "viewpoint unreachable from " + cellText(ev.at),
    };
    const make = texts[ev.event];
    return { i: i, kind: "event", text: make ? make() : JSON.stringify(ev) };
  }

  // ------------------------------------------------------------------ header
  {
    const o = D.outcome || {};
    const w = W || {};
    const name = o.scenario || w.scenario || D.trace;
    $("title").textContent = "asppomdp viewer: " + name + (w.target || o.target ? ", " + (w.target || o.target) : "");
    const parts = [];
    if (w.sim || o.sim) parts.push((w.sim || o.sim) + " backend, seed " + (w.seed !== undefined ? w.seed : o.seed));
    if (w.target_class) parts.push("target " + w.target + " (" + w.target_class + ")");
    if (o.outcome) parts.push("outcome " + o.outcome + (o.claimed_cell ? " at " + cellText(o.claimed_cell) : "") + " in " + fmt(o.time_units, 2) + " units");
    if (o.true_cell !== undefined) parts.push("truth " + (o.true_cell ? cellText(o.true_cell) : "absent"));
    parts.push(N + " ticks (" + T[0] + ".." + T[N - 1] + ") of " + D.trace);
    $("summary").textContent = parts.join("; ");
    const notes = [];
    if (!W) notes.push("This trace was written before the viewer's fields: the tree, blackboard and curves are shown, not the map, scenes or KB.");
    for (const w2 of D.warnings || []) notes.push(w2);
    for (const text of notes) notify(text);
  }
  function notify(text) {
    const box = $("notice");
    box.hidden = false;
    box.textContent += (box.textContent ? " " : "") + text;
  }

  // ------------------------------------------------------------------ tree and blackboard
  function renderReplay(i) {
    $("replay-head").textContent = "tick " + T[i];
    const codes = D.statuses[i];
    const lines = [];
    for (let j = 0; j < D.nodes.length; j++) {
      const n = D.nodes[j];
      let line = esc("    ".repeat(n.depth) + n.name);
      const c = codes.charAt(j);
      if (c !== ".") {
        const st = D.status_names[c.charCodeAt(0) - 65];
        line += "<span class=\"st-" + esc(st) + "\">" + esc(" [" + D.marks[st] + " " + st + "]") + "</span>";
      }
      lines.push(line);
    }
    $("tree").innerHTML = lines.join("\n");
    const b = boards[i];
    const changed = D.board[i];
    const keys = Object.keys(b).sort();
    $("blackboard").innerHTML = keys.map((k) => (k in changed && i > 0 ? "<span class=\"changed\">" + esc(b[k]) + "</span>" : esc(b[k]))).join("\n");
    const tu = b.time_units;
    $("time-units").textContent = tu === undefined ? "-" : tu.slice(tu.indexOf(":") + 2);
  }

  // ------------------------------------------------------------------ map
  const map = { ok: false };
  if (W && W.plan) {
    const rows = W.plan.rows;
    map.ok = true;
    map.rows = rows.length;
    map.cols = rows[0].length;
    map.s = W.plan.cell_size_m;
    map.letters = Object.keys(W.plan.legend);
    map.cs = Math.max(12, Math.floor(Math.min(600 / map.cols, 520 / map.rows)));
    const cv = $("map");
    cv.width = map.cols * map.cs;
    cv.height = map.rows * map.cs;
    map.base = document.createElement("canvas");
    map.base.width = cv.width;
    map.base.height = cv.height;
    const g = map.base.getContext("2d");
    const cs = map.cs;
    map.rooms = {};
    for (let r = 0; r < map.rows; r++) {
      for (let c = 0; c < map.cols; c++) {
        const ch = rows[r].charAt(c);
        let colour = "#e4e0d8";
        if (ch === "#") colour = "#44413c";
        else if (ch === "+") colour = "#6cc28a";
        else if (ch === "=") colour = "#d2574f";
        else if (ch !== ".") {
          colour = "#cfd6e4";
          const box = map.rooms[ch] || (map.rooms[ch] = { r0: r, r1: r, c0: c, c1: c });
          box.r0 = Math.min(box.r0, r); box.r1 = Math.max(box.r1, r);
          box.c0 = Math.min(box.c0, c); box.c1 = Math.max(box.c1, c);
        }
        g.fillStyle = colour;
        g.fillRect(c * cs, r * cs, cs, cs);
      }
    }
    g.strokeStyle = "rgba(0,0,0,0.08)";
    for (let r = 0; r <= map.rows; r++) { g.beginPath(); g.moveTo(0, r * cs + 0.5); g.lineTo(cv.width, r * cs + 0.5); g.stroke(); }
    for (let c = 0; c <= map.cols; c++) { g.beginPath(); g.moveTo(c * cs + 0.5, 0); g.lineTo(c * cs + 0.5, cv.height); g.stroke(); }
    $("map-legend").innerHTML =
      "<span><i style=\"background:#44413c\"></i>wall</span><span><i style=\"background:#6cc28a\"></i>open door</span>" +
      "<span><i style=\"background:#d2574f\"></i>closed door</span><span><i style=\"background:linear-gradient(90deg,#440154,#21918c,#fde725)\"></i>belief (0..max)</span>" +
      "<span style=\"color:#e8890c\">&#9650; robot, path</span><span style=\"color:#0aa5d8\">&#9711; viewpoint, &#9633; look-at, view</span>" +
      "<span>&#10006; claim</span><span style=\"color:#d00\">&#9733; true target</span>";
  } else {
    $("map").hidden = true;
    $("map-caption").textContent = "No floor plan in this trace.";
  }

  const VIRIDIS = [[68, 1, 84], [59, 82, 139], [33, 145, 140], [94, 201, 98], [253, 231, 37]];
  function viridis(t) {
    const x = Math.min(1, Math.max(0, t)) * (VIRIDIS.length - 1);
    const k = Math.min(VIRIDIS.length - 2, Math.floor(x));
    const f = x - k;
    const a = VIRIDIS[k], b = VIRIDIS[k + 1];
    return "rgb(" + Math.round(a[0] + f * (b[0] - a[0])) + "," + Math.round(a[1] + f * (b[1] - a[1])) + "," + Math.round(a[2] + f * (b[2] - a[2])) + ")";
  }
  function beliefBytes(rec) {
    if (!rec._bytes) {
      const bin = atob(rec.q);
      const out = new Uint8Array(bin.length);
      for (let k = 0; k < bin.length; k++) out[k] = bin.charCodeAt(k);
      rec._bytes = out;
    }
    return rec._bytes;
  }
  function toCanvas(x, y) {
    return [x / map.s * map.cs, (map.rows - y / map.s) * map.cs];
  }
  function cellCentre(cell) {
    return [(cell[1] + 0.5) * map.cs, (cell[0] + 0.5) * map.cs];
  }

  // several targets: a selector of whose belief the map draws ("#target=NAME" picks one)
  const targets = (W && W.targets) || [];
  if (targets.length > 1) {
    const sel = $("target-select");
    for (const t of targets) {
      const o = document.createElement("option");
      o.value = t.name; o.textContent = t.name + " (" + t.cls + ")";
      sel.appendChild(o);
    }
    const m = /target=([^&]+)/.exec(location.hash);
    const wanted = m ? decodeURIComponent(m[1]) : null;
    if (wanted !== null) {
      if (targets.some((t) => t.name === wanted)) sel.value = wanted;
      else notify("target " + wanted + " is not one of this mission's; showing " + sel.value + ".");
    }
    $("target-pick").hidden = false;
    sel.addEventListener("change", () => renderMap(current));
  }
  function shownTarget() {
    return targets.length > 1 ? $("target-select").value : null;
  }

  function renderMap(i) {
    if (!map.ok) return;
    const sn = snaps[i];
    const cv = $("map");
    const g = cv.getContext("2d");
    const cs = map.cs;
    g.drawImage(map.base, 0, 0);
    const caption = [];
    const who = shownTarget();
    const shown = who !== null && sn.beliefs ? sn.beliefs[who] : sn.belief;
    if (who !== null) caption.push("belief of " + who);
    if (shown) {
      const q = beliefBytes(shown);
      let best = -1, bestK = -1;
      g.globalAlpha = 0.85;
      for (let k = 0; k < q.length; k++) {
        if (q[k] > best) { best = q[k]; bestK = k; }
        const r = Math.floor(k / map.cols), c = k % map.cols;
        const ch = W.plan.rows[r].charAt(c);
        if (q[k] === 0 && (ch === "#" || ch === "." || ch === "+" || ch === "=")) continue;
        g.fillStyle = viridis(q[k] / 255);
        g.fillRect(c * cs, r * cs, cs, cs);
      }
      g.globalAlpha = 1;
      caption.push("belief max " + fmt(shown.max, 3) + " at cell (" + Math.floor(bestK / map.cols) + ", " + (bestK % map.cols) + ")");
    } else {
      caption.push("no belief recorded yet");
    }
    g.font = "bold " + Math.max(9, Math.round(cs * 0.45)) + "px system-ui, sans-serif";
    g.textAlign = "center";
    g.textBaseline = "top";
    for (const letter of Object.keys(map.rooms)) {
      const b = map.rooms[letter];
      const x = (b.c0 + b.c1 + 1) / 2 * cs, y = b.r0 * cs + 2;
      g.lineWidth = 3; g.strokeStyle = "rgba(0,0,0,0.6)"; g.strokeText(W.plan.legend[letter], x, y);
      g.fillStyle = "#fff"; g.fillText(W.plan.legend[letter], x, y);
    }
    if (sn.plan && sn.plan.rooms.length) drawRoomPlan(g, cs, sn.plan, caption);
    const a = sn.action;
    const sc = sn.scene;
    const sceneNow = sc && sc.i >= sn.actionI && sc.rec.cells;
    if (a) {
      g.fillStyle = "rgba(10,165,216,0.18)";
      g.strokeStyle = "rgba(10,165,216,0.9)";
      g.lineWidth = 1;
      for (const c of a.visible) {
        g.fillRect(c[1] * cs, c[0] * cs, cs, cs);
        g.strokeRect(c[1] * cs + 1.5, c[0] * cs + 1.5, cs - 3, cs - 3);
      }
      const [vx, vy] = cellCentre(a.viewpoint);
      const [lx, ly] = cellCentre(a.look_at);
      g.setLineDash([4, 3]);
      g.beginPath(); g.moveTo(vx, vy); g.lineTo(lx, ly); g.stroke();
      g.setLineDash([]);
      g.lineWidth = 3;
      g.strokeRect(a.look_at[1] * cs + 1.5, a.look_at[0] * cs + 1.5, cs - 3, cs - 3);
      g.beginPath(); g.arc(vx, vy, cs * 0.32, 0, 2 * Math.PI); g.stroke();
      caption.push("VS action: look at " + cellText(a.look_at) + " from " + cellText(a.viewpoint) + ", " + a.visible.length + " cells in view");
    } else {
      caption.push("no VS action");
    }
    if (sceneNow && $("show-regions").checked) {
      g.font = Math.max(8, Math.round(cs * 0.36)) + "px system-ui, sans-serif";
      g.textAlign = "center";
      g.textBaseline = "middle";
      g.fillStyle = "#fff";
      for (const c of sc.rec.cells) g.fillText(String(c[2]), (c[1] + 0.5) * cs, (c[0] + 0.5) * cs);
      caption.push("scene " + sc.n + " sees " + sc.rec.cells.length + " cells (numbers: SP regions)");
    }
    if (sn.poses > 0) {
      g.strokeStyle = "#e8890c";
      g.lineWidth = 2.5;
      g.beginPath();
      for (let k = 0; k < sn.poses; k++) {
        const [x, y] = toCanvas(poses[k].x, poses[k].y);
        if (k === 0) g.moveTo(x, y); else g.lineTo(x, y);
      }
      g.stroke();
      const p = poses[sn.poses - 1];
      const [x, y] = toCanvas(p.x, p.y);
      const dx = Math.cos(p.yaw), dy = -Math.sin(p.yaw);
      const L = cs * 0.5;
      g.fillStyle = "#e8890c";
      g.strokeStyle = "#000";
      g.lineWidth = 1;
      g.beginPath();
      g.moveTo(x + dx * L, y + dy * L);
      g.lineTo(x - dx * L * 0.6 - dy * L * 0.5, y - dy * L * 0.6 + dx * L * 0.5);
      g.lineTo(x - dx * L * 0.6 + dy * L * 0.5, y - dy * L * 0.6 - dx * L * 0.5);
      g.closePath(); g.fill(); g.stroke();
      caption.unshift("robot at (" + fmt(p.x, 2) + ", " + fmt(p.y, 2) + ") m, heading " + fmt(p.yaw * 180 / Math.PI, 0) + "°, " + sn.poses + " poses so far");
    }
    if (sn.claim) {
      if (sn.claim.cell) {
        const [x, y] = cellCentre(sn.claim.cell);
        const L = cs * 0.36;
        for (const [w, col] of [[5, "#000"], [2.5, "#fff"]]) {
          g.lineWidth = w; g.strokeStyle = col;
          g.beginPath(); g.moveTo(x - L, y - L); g.lineTo(x + L, y + L); g.moveTo(x + L, y - L); g.lineTo(x - L, y + L); g.stroke();
        }
      }
      caption.push("claim: " + sn.claim.outcome + (sn.claim.cell ? " at " + cellText(sn.claim.cell) : ""));
    }
    if ($("show-truth").checked) {
      const truths = targets.length > 1 ? targets.filter((t) => t.name === who).map((t) => t.true_cell) : [W.true_cell];
      for (const cell of truths) {
        if (!cell) continue;
        const [x, y] = cellCentre(cell);
        star(g, x, y, cs * 0.42);
      }
    }
    $("map-caption").textContent = caption.join("; ") + ".";
  }
  function star(g, x, y, R) {
    g.beginPath();
    for (let k = 0; k < 10; k++) {
      const rad = k % 2 ? R * 0.45 : R;
      const ang = -Math.PI / 2 + k * Math.PI / 5;
      const px = x + rad * Math.cos(ang), py = y + rad * Math.sin(ang);
      if (k === 0) g.moveTo(px, py); else g.lineTo(px, py);
    }
    g.closePath();
    g.fillStyle = "#d00"; g.strokeStyle = "#fff"; g.lineWidth = 1.2;
    g.fill(); g.stroke();
  }

  // ------------------------------------------------------------------ camera
  const images = {};
  function frameImage(name) {
    if (!name || !D.frames[name]) return null;
    if (!images[name]) {
      const img = new Image();
      img.onload = () => { if (current >= 0) renderCamera(current); };
      img.src = D.frames[name];
      images[name] = img;
    }
    return images[name];
  }
  function regionBoxes(w, h, shape) {
    const edges = (n, k) => Array.from({ length: k + 1 }, (_, j) => Math.round(n * j / k));
    const rr = edges(h, shape[0]), cc = edges(w, shape[1]);
    const out = [];
    for (let a = 0; a < shape[0]; a++) for (let b = 0; b < shape[1]; b++) out.push([rr[a], rr[a + 1], cc[b], cc[b + 1]]);
    return out;
  }
  function renderCamera(i) {
    const sn = snaps[i];
    const cv = $("camera");
    const g = cv.getContext("2d");
    const sc = sn.scene;
    const opsList = $("operators");
    if (!sc) {
      g.fillStyle = "#e7e5df"; g.fillRect(0, 0, cv.width, cv.height);
      g.fillStyle = "#6b7078"; g.font = "14px system-ui, sans-serif"; g.textAlign = "center"; g.textBaseline = "middle";
      g.fillText(W ? "no scene yet" : "no scenes in this trace", cv.width / 2, cv.height / 2);
      $("camera-caption").textContent = W ? "No scene taken by tick " + T[i] + "." : "This trace records no scenes.";
      opsList.innerHTML = "";
      markScene(null);
      return;
    }
    const size = sc.rec.size || [320, 240];
    const zoom = 2;  // drawn at twice the image's size, so the labels stay sharp
    if (cv.width !== size[0] * zoom || cv.height !== size[1] * zoom) { cv.width = size[0] * zoom; cv.height = size[1] * zoom; }
    const img = frameImage(sc.rec.frame);
    if (img && img.complete && img.naturalWidth) {
      g.drawImage(img, 0, 0, cv.width, cv.height);
    } else {
      g.fillStyle = "#e7e5df"; g.fillRect(0, 0, cv.width, cv.height);
      g.fillStyle = "#6b7078"; g.font = "13px system-ui, sans-serif"; g.textAlign = "center"; g.textBaseline = "middle";
      const why = sc.rec.frame ? (D.frames[sc.rec.frame] ? "loading frame" : "frame file missing") : (W && W.sim === "grid" ? "grid backend: no camera image" : "no frame saved");
      g.fillText(why, cv.width / 2, cv.height - 14);
    }
    const ops = sc.ops.slice(0, sn.ops);
    const sp = sn.sp > 0 ? sc.sp[sn.sp - 1] : null;
    const boxes = regionBoxes(cv.width, cv.height, sc.rec.regions_shape);
    const declared = sp && "declared" in sp ? sp.declared : undefined;
    g.textAlign = "left"; g.textBaseline = "top";
    boxes.forEach((b, k) => {
      const [r0, r1, c0, c1] = b;
      g.lineWidth = declared === k ? 4 : 1;
      g.strokeStyle = declared === k ? "#2fd05a" : "rgba(255,255,255,0.85)";
      g.setLineDash(declared === k ? [] : [5, 3]);
      g.strokeRect(c0 + 0.5, r0 + 0.5, c1 - c0 - 1, r1 - r0 - 1);
      g.setLineDash([]);
      let y = r0 + 4;
      const label = "r" + k + (sp ? " p=" + fmt(sp.belief[k], 2) : "");
      outlined(g, label, c0 + 6, y, "#fff", "18px");
      for (const o of ops) {
        if (o.region !== k) continue;
        y += 21;
        outlined(g, o.operator + (o.detected ? " +" : " -") + fmt(o.score, 2), c0 + 6, y, o.detected ? "#7dff9b" : "#ff8a80", "18px");
      }
    });
    const cap = ["scene " + sc.n + " taken at tick " + T[sc.i] + (sn.actionI > sc.i ? " (the previous step's)" : "")];
    cap.push(sc.rec.frame ? "frame " + sc.rec.frame : (W && W.sim === "grid" ? "grid backend (operators sampled from the calibrated model)" : "no frame"));
    cap.push(ops.length + " operator" + (ops.length === 1 ? "" : "s") + " run");
    if (sp) {
      const notHere = sp.belief[sp.belief.length - 1];
      cap.push("SP belief not-here " + fmt(notHere, 2));
      if (declared !== undefined) cap.push(declared === null ? "declared not here (" + fmt(sp.confidence, 2) + ")" : "declared region " + declared + " (" + fmt(sp.confidence, 2) + ")");
    }
    $("camera-caption").textContent = cap.join("; ") + ".";
    opsList.innerHTML = ops.map((o) => "<li" + (o.i === i ? " class=\"now\"" : "") + ">tick " + T[o.i] + ": " + esc(o.operator) + " on region " + o.region +
      " <span class=\"" + (o.detected ? "pos\">+" : "neg\">&minus;") + "</span> (score " + fmt(o.score, 2) + ")</li>").join("");
    markScene(sc);
  }
  function outlined(g, text, x, y, colour, size) {
    g.font = size + " ui-monospace, monospace";
    g.lineWidth = 3; g.strokeStyle = "rgba(0,0,0,0.75)"; g.strokeText(text, x, y);
    g.fillStyle = colour; g.fillText(text, x, y);
  }
  const sceneButtons = [];
  {
    const box = $("scenes");
    for (const sc of scenes) {
      const b = document.createElement("button");
      b.type = "button";
      b.title = "scene " + sc.n + " at tick " + T[sc.i];
      const src = sc.rec.frame ? D.frames[sc.rec.frame] : "";
      b.innerHTML = (src ? "<img alt=\"scene " + sc.n + "\" src=\"" + src + "\">" : "<span class=\"nofr\">" + sc.n + "</span>") + "t" + T[sc.i];
      b.addEventListener("click", () => setIndex(sc.i));
      box.appendChild(b);
      sceneButtons.push(b);
    }
  }
  function markScene(sc) {
    scenes.forEach((s, k) => sceneButtons[k].classList.toggle("current", s === sc));
  }

  // ------------------------------------------------------------------ curves
  const curves = { h: 64, gap: 8, left: 52, right: 10 };
  const series = [
    { key: "entropy", label: "entropy (nats)", colour: "#8250df" },
    { key: "p_absent", label: "p(absent)", colour: "#cf222e", max: 1 },
    { key: "time_units", label: "time (units)", colour: "#0969da" },
  ];
  {
    const cv = $("curves");
    cv.height = series.length * (curves.h + curves.gap) + 14;
    curves.base = document.createElement("canvas");
    curves.base.width = cv.width;
    curves.base.height = cv.height;
    const g = curves.base.getContext("2d");
    g.fillStyle = "#fff"; g.fillRect(0, 0, cv.width, cv.height);
    series.forEach((s, k) => {
      const vals = D.curves[s.key];
      const finite = vals.filter((v) => v !== null);
      s.top = s.max || Math.max(1e-9, ...finite, 0) * 1.05;
      const y0 = k * (curves.h + curves.gap) + 4;
      g.strokeStyle = "#d9d6cf"; g.lineWidth = 1;
      g.strokeRect(curves.left + 0.5, y0 + 0.5, cv.width - curves.left - curves.right, curves.h);
      g.fillStyle = "#6b7078"; g.font = "11px system-ui, sans-serif"; g.textAlign = "right"; g.textBaseline = "middle";
      g.fillText(fmt(s.top, s.top < 10 ? 2 : 0), curves.left - 4, y0 + 6);
      g.fillText("0", curves.left - 4, y0 + curves.h - 4);
      g.textAlign = "left"; g.textBaseline = "top"; g.fillStyle = s.colour;
      g.fillText(s.label, curves.left + 4, y0 + 3);
      g.strokeStyle = s.colour; g.lineWidth = 1.6;
      g.beginPath();
      let started = false;
      vals.forEach((v, i) => {
        if (v === null) { started = false; return; }
        const x = xOf(i), y = yOf(s, k, v);
        if (!started) { g.moveTo(x, y); started = true; } else g.lineTo(x, y);
      });
      g.stroke();
    });
    g.fillStyle = "#6b7078"; g.textAlign = "left"; g.textBaseline = "bottom";
    g.fillText("tick " + T[0], curves.left, cv.height);
    g.textAlign = "right";
    g.fillText("tick " + T[N - 1], cv.width - curves.right, cv.height);
    const pick = (e) => {
      const rect = cv.getBoundingClientRect();
      const x = (e.clientX - rect.left) * cv.width / rect.width;
      const frac = (x - curves.left) / (cv.width - curves.left - curves.right);
      setIndex(Math.round(Math.min(1, Math.max(0, frac)) * (N - 1)));
    };
    cv.addEventListener("mousedown", (e) => { pick(e); const move = (e2) => pick(e2); window.addEventListener("mousemove", move); window.addEventListener("mouseup", () => window.removeEventListener("mousemove", move), { once: true }); });
  }
  function xOf(i) {
    const w = $("curves").width - curves.left - curves.right;
    return curves.left + (N > 1 ? i / (N - 1) : 0.5) * w;
  }
  function yOf(s, k, v) {
    const y0 = k * (curves.h + curves.gap) + 4;
    return y0 + curves.h - (v / s.top) * (curves.h - 4);
  }
  function renderCurves(i) {
    const cv = $("curves");
    const g = cv.getContext("2d");
    g.drawImage(curves.base, 0, 0);
    const x = xOf(i);
    g.strokeStyle = "#1f2328"; g.lineWidth = 1; g.setLineDash([3, 3]);
    g.beginPath(); g.moveTo(x, 2); g.lineTo(x, cv.height - 14); g.stroke();
    g.setLineDash([]);
    const cap = [];
    series.forEach((s, k) => {
      const v = D.curves[s.key][i];
      cap.push(s.label + " " + (v === null ? "-" : fmt(v, 3)));
      if (v === null) return;
      g.fillStyle = s.colour;
      g.beginPath(); g.arc(x, yOf(s, k, v), 3.5, 0, 2 * Math.PI); g.fill();
    });
    $("curves-caption").textContent = "At tick " + T[i] + ": " + cap.join(", ") + ".";
  }

  // ------------------------------------------------------------------ KB log
  const logItems = [];
  {
    const ol = $("kb-log");
    if (W && W.kb_facts) {
      const li = document.createElement("li");
      li.innerHTML = "<span class=\"t\">start</span><span class=\"k k-told\">initial</span><details><summary>" + W.kb_facts.length +
        " facts the KB starts from</summary>" + W.kb_facts.map((f) => esc(factText(f))).join("<br>") + "</details>";
      ol.appendChild(li);
    }
    for (const e of log) {
      const li = document.createElement("li");
      li.innerHTML = "<span class=\"t\">tick " + T[e.i] + "</span><span class=\"k k-" + e.kind + "\">" + e.kind + "</span>" + esc(e.text);
      ol.appendChild(li);
      logItems.push([e, li]);
    }
  }
  function renderKB(i) {
    const sn = snaps[i];
    let told = 0, questions = 0, now = 0;
    for (const [e, li] of logItems) {
      const seen = e.i <= i;
      li.classList.toggle("future", !seen);
      li.classList.toggle("now", e.i === i);
      if (seen && e.kind === "told") told++;
      if (seen && e.kind === "question") questions++;
      if (e.i === i) now++;
    }
    const b = boards[i];
    const val = (k) => (b[k] === undefined ? "-" : b[k].slice(b[k].indexOf(":") + 2));
    $("kb-caption").textContent = W
      ? "kb_step " + val("kb_step") + ", kb_revisions " + val("kb_revisions") + "; by tick " + T[i] + ": " + told + " facts told, " + questions +
        " questions, " + sn.log + " entries (" + now + " on this tick)."
      : "kb_step " + val("kb_step") + ", kb_revisions " + val("kb_revisions") + " (this trace records no KB entries).";
  }

  // ------------------------------------------------------------------ explanations
  // From explain.json beside the trace (`asppomdp explain RUN_DIR --viewer` writes it): the
  // sentence of each tick's action or question, and the prior's reasons of each room.
  const X = D.explain || null;
  const explainTicks = X ? Object.keys(X.sentences).map(Number).sort((a, b) => a - b) : [];
  if (X && X.rooms.length) {
    const sel = $("kb-room");
    for (const r of X.rooms) {
      const opt = document.createElement("option");
      opt.value = r.room;
      opt.textContent = r.room;
      sel.appendChild(opt);
    }
    const best = X.rooms.reduce((a, b) => (b.weight > a.weight ? b : a));
    sel.value = best.room;
    $("prior-reasons").hidden = false;
    const showRoom = () => {
      const r = X.rooms.find((x) => x.room === sel.value);
      $("room-weight").textContent = "p(E|B) " + fmt(r.weight, 3) + ", alpha " + fmt(r.alpha, 3) + ", beta " + fmt(r.beta, 3) +
        " (prior of tick " + X.prior_tick + "): " + (r.reasons.length ? r.reasons.length + " necessary reason(s)" : "no told fact changes it");
      $("room-reasons").innerHTML = r.reasons.map((t) => "<li>" + esc(t) + "</li>").join("");
    };
    sel.addEventListener("change", showRoom);
    showRoom();
  }
  function renderExplain(i) {
    if (!X) return;
    let at = null;
    for (const t of explainTicks) if (t <= T[i]) at = t;
    const line = $("explain-line");
    line.hidden = at === null;
    if (at !== null) line.textContent = (at === T[i] ? "" : "(since tick " + at + ") ") + X.sentences[String(at)];
  }

  // ------------------------------------------------------------------ ticks, hash, playback
  let current = -1;
  let timer = null;
  const slider = $("tick-slider");
  slider.max = String(N - 1);

  function indexOfTick(t) {
    let lo = 0;
    while (lo < N - 1 && T[lo] < t) lo++;
    return lo;
  }
  function setIndex(i, fromHash) {
    i = Math.max(0, Math.min(N - 1, i));
    current = i;
    slider.value = String(i);
    $("tick-label").textContent = String(T[i]);
    document.body.dataset.tick = String(T[i]);
    renderReplay(i);
    renderMap(i);
    renderCamera(i);
    renderCurves(i);
    renderKB(i);
    renderExplain(i);
    if (/digest=1/.test(location.hash)) digestCanvases();
    if (!fromHash) scheduleHash();
  }
  // The address follows the tick once it settles: browsers throttle (and complain about)
  // hundreds of history updates in a few seconds, which playback would make.
  let hashTimer = null;
  function scheduleHash() {
    if (hashTimer !== null) clearTimeout(hashTimer);
    hashTimer = setTimeout(() => {
      hashTimer = null;
      const keep = /digest=1/.test(location.hash) ? "&digest=1" : "";
      try { history.replaceState(null, "", "#tick=" + T[current] + keep); } catch (err) { /* file pages may refuse */ }
    }, timer === null ? 150 : 1000);
  }
  // With "#tick=N&digest=1", each canvas carries a hash of its pixels (data-digest), so a
  // headless browser's DOM tells whether two ticks drew differently.
  function digestCanvases() {
    for (const id of ["map", "camera", "curves"]) {
      const cv = $(id);
      if (cv.hidden || !cv.width || !cv.height) continue;
      const px = cv.getContext("2d").getImageData(0, 0, cv.width, cv.height).data;
      let h = 0x811c9dc5;
      for (let k = 0; k < px.length; k++) { h ^= px[k]; h = Math.imul(h, 0x01000193); }
      cv.dataset.digest = (h >>> 0).toString(16);
    }
  }
  function fromHash() {
    const m = /tick=(-?\d+)/.exec(location.hash);
    if (!m) return null;
    const t = parseInt(m[1], 10);
    const i = indexOfTick(t);
    if (T[i] !== t) notify("tick " + t + " is not in this trace (" + T[0] + ".." + T[N - 1] + "); showing tick " + T[i] + ".");
    return i;
  }
  function stop() {
    if (timer !== null) { clearInterval(timer); timer = null; }
    $("play").textContent = "play";
  }
  function play() {
    if (current >= N - 1) setIndex(0);
    const rate = parseFloat($("speed").value);
    timer = setInterval(() => {
      if (current >= N - 1) { stop(); return; }
      setIndex(current + 1);
    }, 1000 / rate);
    $("play").textContent = "pause";
  }
  $("play").addEventListener("click", () => (timer === null ? play() : stop()));
  $("speed").addEventListener("change", () => { if (timer !== null) { stop(); play(); } });
  $("first").addEventListener("click", () => { stop(); setIndex(0); });
  $("last").addEventListener("click", () => { stop(); setIndex(N - 1); });
  $("prev").addEventListener("click", () => { stop(); setIndex(current - 1); });
  $("next").addEventListener("click", () => { stop(); setIndex(current + 1); });
  slider.addEventListener("input", () => { stop(); setIndex(parseInt(slider.value, 10)); });
  $("show-truth").addEventListener("change", () => renderMap(current));
  $("show-regions").addEventListener("change", () => renderMap(current));
  window.addEventListener("hashchange", () => { const i = fromHash(); if (i !== null && i !== current) setIndex(i, true); });
  document.addEventListener("keydown", (e) => {
    if (e.target && e.target.tagName === "SELECT") return;
    if (e.key === "ArrowRight") { stop(); setIndex(current + 1); e.preventDefault(); }
    else if (e.key === "ArrowLeft") { stop(); setIndex(current - 1); e.preventDefault(); }
    else if (e.key === "Home") { stop(); setIndex(0); e.preventDefault(); }
    else if (e.key === "End") { stop(); setIndex(N - 1); e.preventDefault(); }
    else if (e.key === " ") { timer === null ? play() : stop(); e.preventDefault(); }
  });

  const start = fromHash();
  setIndex(start === null ? 0 : start, start !== null);
  document.body.dataset.ready = "1";
})();

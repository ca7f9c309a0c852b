// youbot-agent episode viewer: draws the state the server computes (GET /api/state) for the
// step on the slider, follows a live episode over server-sent events (GET /api/live), and
// for a bench folder shows the results and plays two traces side by side by sim time.
// Plain JavaScript, no libraries; every text from the trace goes through textContent.
"use strict";

const SVG = "http://www.w3.org/2000/svg";
const COLOURS = { move_base_safe: "#4c72b0", perceive_location: "#55a868", pick: "#c44e52",
  stage: "#8172b2", unstage: "#937860", place: "#da8bc3", insert: "#8c8c8c", align_base: "#64b5cd" };
const view = { site: null, trace: 0, state: null, live: null, liveUpdates: 0, playing: null,
  pending: null, follow: true };

function el(tag, attrs, ...kids) {
  const node = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs || {})) {
    if (v === null || v === undefined || v === false) continue;
    if (k === "class") node.className = v; else node.setAttribute(k, v);
  }
  for (const kid of kids.flat()) {
    if (kid === null || kid === undefined) continue;
    node.appendChild(typeof kid === "string" || typeof kid === "number"
      ? document.createTextNode(String(kid)) : kid);
  }
  return node;
}
function svg(tag, attrs, text) {
  const node = document.createElementNS(SVG, tag);
  for (const [k, v] of Object.entries(attrs || {})) node.setAttribute(k, v);
  if (text !== undefined) node.textContent = text;
  return node;
}
function role(root, name) { return root.querySelector(`[data-role="${name}"]`); }
function fill(node, ...kids) { if (node) { node.replaceChildren(...kids.flat().filter(Boolean)); } }
function row(cells, cls) { return el("tr", { class: cls }, cells.map((c) => el("td", {}, c))); }
function head(cells) { return el("tr", {}, cells.map((c) => el("th", {}, c))); }
function factNumber(id) { return Number(id.slice(id.lastIndexOf("-") + 1)) || 0; }
function fmt(x, d = 1) { return x === null || x === undefined ? "" : Number(x).toFixed(d); }
function fileUrl(trace, rel) {
  const folder = view.site.traces[trace].folder;
  return "/files/" + (folder ? folder + "/" : "") + rel;
}

async function getJSON(url) {
  const r = await fetch(url);
  if (!r.ok) throw new Error(`${url}: ${r.status}`);
  return r.json();
}

// ---- panels ---------------------------------------------------------------------------
function drawGoals(root, s) {
  const ep = s.episode || {};
  fill(role(root, "task"), el("p", {}, el("b", {}, "task: "), ep.task || "?",
    el("br"), `strategy ${ep.strategy || "?"}, faults ${ep.faults || "?"}, seed ${ep.seed ?? "?"}`,
    el("br"), "state: ", el("b", { class: "state-" + ((s.task || {}).state || "") },
      (s.task || {}).state || "not started"), s.end ? ` (episode ${s.end.status})` : ""));
  fill(role(root, "task-goals"), head(["#", "object", "to", "assigned", "state"]),
    (s.task_goals || []).map((g) => row([String(g.id), g.object_type, g.place, g.assigned,
      el("span", { class: "state-" + g.state }, g.state + (g.reason ? ` (${g.reason})` : ""))])));
  fill(role(root, "goals"), head(["goal", "mode", "outcome", "replans", "message"]),
    (s.goals || []).map((g) => row([String(g.id), el("span", { class: "mode-" + g.mode }, g.mode),
      g.outcome, g.replans === null ? "" : String(g.replans), g.message || ""])));
  const score = role(root, "score");
  if (score) {
    fill(score, s.score ? el("p", {}, el("b", {}, "referee score: "),
      JSON.stringify(Object.fromEntries(Object.entries(s.score)
        .filter(([k]) => !["seq", "kind", "sim_time_s"].includes(k))))) : null);
  }
}

function actionItem(a, withPre) {
  const item = el("li", { class: "state-" + a.state }, `${a.action} `,
    el("b", {}, a.state), a.reason ? ` ${a.reason}` : "");
  if (withPre && a.preconditions && a.preconditions.length) {
    item.appendChild(el("div", { class: "pre" }, a.preconditions.map((p) =>
      el("div", { class: p.held ? "held" : "not-held" }, (p.held ? "\u2713 " : "\u2717 ") + p.text))));
  }
  return item;
}

function drawPlan(root, s) {
  const plan = (s.plans || []).find((p) => p.goal === s.current_goal);
  if (!plan) { fill(role(root, "plan"), el("p", {}, "no plan yet")); return; }
  const next = plan.actions.find((a) => !["FINAL", "FAILED"].includes(a.state));
  fill(role(root, "plan"), el("p", {}, `goal ${plan.goal} (${plan.mode || "?"})` +
    (plan.replans !== null ? `, a replan of goal ${plan.replans}` : "") +
    ": preconditions shown for the next action and any that failed (\u2713 holds, \u2717 does not)"),
    el("ol", {}, plan.actions.map((a) => actionItem(a, a === next || a.state === "FAILED"))));
}

function drawReplans(root, s) {
  const plans = s.plans || [];
  if (!s.replans || !s.replans.length) {
    fill(role(root, "replans"), el("p", {}, plans.length ? "no replan so far" : "no plan yet"));
    return;
  }
  const byGoal = Object.fromEntries(plans.map((p) => [p.goal, p]));
  fill(role(root, "replans"), s.replans.map((r) => {
    const before = byGoal[r.replans] || { actions: [] };
    const after = byGoal[r.goal] || { actions: [] };
    const why = r.failed ? `${r.failed.action} failed: ${r.failed.reason || "?"} ${r.failed.message || ""}` : "";
    return el("div", { class: "replan" }, el("b", {}, `goal ${r.replans} \u2192 goal ${r.goal}`),
      el("div", {}, why),
      el("div", { class: "plan-cols" },
        el("div", {}, el("i", {}, "before"), el("ol", {}, before.actions.map((a) => actionItem(a, false)))),
        el("div", {}, el("i", {}, "after"), el("ol", {}, after.actions.map((a) => actionItem(a, false))))));
  }));
}

function drawObjects(root, s) {
  fill(role(root, "objects"), head(["object", "type", "believed", "true", ""]),
    (s.objects || []).map((o) => row([o.name, o.type || "", o.believed || "(unknown)",
      o.true || "(gone)", o.match === false ? el("b", { class: "bad" }, "MISMATCH") :
        (o.match ? el("span", { class: "ok" }, "ok") : "")], o.match === false ? "mismatch" : null)));
}

function drawCamera(root, s, trace) {
  const img = role(root, "camera");
  if (!img) return;
  if (s.frame) {
    const url = fileUrl(trace, s.frame);
    if (img.getAttribute("src") !== url) img.setAttribute("src", url);
  } else img.removeAttribute("src");
  fill(role(root, "camera-caption"), s.frame ? `last perception at ${s.frame_location}` : "no perception yet");
}

function drawMap(root, s) {
  const box = role(root, "map");
  const arena = s.map && s.map.arena;
  if (!box) return;
  if (!arena) { fill(box, el("p", {}, "this trace has no arena event (recorded before the viewer existed)")); return; }
  const [x0, y0, x1, y1] = arena.bounds;
  const k = 110;
  const X = (x) => ((x - x0) * k).toFixed(1);
  const Y = (y) => ((y1 - y) * k).toFixed(1);
  const pts = (cs) => cs.map(([x, y]) => `${X(x)},${Y(y)}`).join(" ");
  const g = svg("svg", { viewBox: `0 0 ${((x1 - x0) * k).toFixed(0)} ${((y1 - y0) * k).toFixed(0)}` });
  for (const w of arena.obstacles || []) g.appendChild(svg("polygon", { points: pts(w), fill: "#555" }));
  for (const p of arena.places) {
    if (p.table) g.appendChild(svg("polygon", { points: pts(p.table), fill: "#e8dcc4", stroke: "#a08a60" }));
    g.appendChild(svg("circle", { cx: X(p.x), cy: Y(p.y), r: 3, fill: "#999" }));
    g.appendChild(svg("text", { x: X(p.x), y: Number(Y(p.y)) - 6, "font-size": 13, "text-anchor": "middle",
      "font-weight": "bold", fill: "#333" }, p.name));
  }
  const path = s.map.path || [];
  if (path.length > 1) {
    g.appendChild(svg("polyline", { points: path.map((q) => `${X(q[1])},${Y(q[2])}`).join(" "),
      fill: "none", stroke: "#1e88e5", "stroke-width": 2, "stroke-opacity": 0.7 }));
  }
  const labelled = [];
  for (const o of s.objects || []) {
    if (o.true_xy && o.believed_xy && o.match === false) {
      g.appendChild(svg("line", { x1: X(o.true_xy[0]), y1: Y(o.true_xy[1]), x2: X(o.believed_xy[0]),
        y2: Y(o.believed_xy[1]), stroke: "#c62828", "stroke-dasharray": "4 3" }));
    }
    if (o.believed_xy) {
      g.appendChild(svg("circle", { cx: X(o.believed_xy[0]), cy: Y(o.believed_xy[1]), r: 7,
        fill: "none", stroke: o.match === false ? "#c62828" : "#2e7d32", "stroke-width": 2 }));
    }
    if (o.true_xy && Math.abs(o.true_xy[0]) < 40) {
      const cx = Number(X(o.true_xy[0])), cy = Number(Y(o.true_xy[1]));
      g.appendChild(svg("rect", { x: cx - 4, y: cy - 4, width: 8, height: 8, fill: "#2e4057" }));
      // Objects close together share an anchor; their labels stack under it, one line each.
      let anchor = labelled.find((a) => Math.hypot(a.x - cx, a.y - cy) < 45);
      if (!anchor) { anchor = { x: cx, y: cy, n: 0 }; labelled.push(anchor); }
      const ly = anchor.y + 18 + 13 * anchor.n;
      anchor.n += 1;
      g.appendChild(svg("line", { x1: cx, y1: cy, x2: anchor.x + 14, y2: ly - 4, stroke: "#2e4057", "stroke-width": 0.6 }));
      g.appendChild(svg("text", { x: anchor.x + 16, y: ly, "font-size": 12, fill: "#2e4057" }, o.name));
    }
  }
  // Failures near one spot share one marker; their lines stack above it (latest 6 shown).
  const spots = [];
  (s.map.failures || []).forEach((f, i) => {
    if (!f.xy) return;
    const cx = Number(X(f.xy[0])), cy = Number(Y(f.xy[1]));
    let spot = spots.find((p) => Math.hypot(p.x - cx, p.y - cy) < 35);
    if (!spot) { spot = { x: cx, y: cy, lines: [] }; spots.push(spot); }
    spot.lines.push(`${i + 1}. ${f.what}: ${f.why}`);
  });
  for (const spot of spots) {
    g.appendChild(svg("text", { x: spot.x + 10, y: spot.y - 8, "font-size": 16, fill: "#c62828",
      "text-anchor": "middle" }, "\u2716"));
    const shown = spot.lines.slice(-6);
    if (spot.lines.length > shown.length) shown.unshift(`(${spot.lines.length - shown.length} earlier)`);
    shown.forEach((line, j) => g.appendChild(svg("text", { x: spot.x + 20, y: spot.y - 12 - 13 * (shown.length - 1 - j),
      "font-size": 11, fill: "#c62828", stroke: "#fff", "stroke-width": 3, "paint-order": "stroke" }, line)));
  }
  const last = path.length ? path[path.length - 1] : null;
  if (last) {
    const [t, x, y, th] = last;
    const tri = [[0.22, 0], [-0.15, 0.13], [-0.15, -0.13]].map(([a, b]) =>
      [x + a * Math.cos(th) - b * Math.sin(th), y + a * Math.sin(th) + b * Math.cos(th)]);
    g.appendChild(svg("polygon", { points: pts(tri), fill: "#ff7043", stroke: "#000" }));
    g.appendChild(svg("title", {}, `robot at t=${fmt(t)} s`));
  }
  fill(box, g);
}

function drawTimeline(root, s) {
  const box = role(root, "timeline");
  if (!box) return;
  const tl = s.timeline || { skills: [], plans: [] };
  const skills = tl.skills.slice();
  if (tl.running) skills.push({ ...tl.running, end_s: s.sim_time_s, outcome: "RUNNING" });
  const rows = [...new Set(skills.map((k) => k.action))];
  const tEnd = Math.max(s.sim_time_s || 0, ...skills.map((k) => k.end_s || 0), 1);
  const left = 120, width = 900, rh = 22, top = 18;
  const faults = (s.map && s.map.failures || []).filter((f) => f.kind === "fault");
  const hgt = top + rh * (rows.length + (faults.length ? 1 : 0)) + 24;
  const T = (t) => left + (t / tEnd) * (width - left - 10);
  const g = svg("svg", { viewBox: `0 0 ${width} ${hgt}` });
  rows.forEach((name, i) => g.appendChild(svg("text", { x: left - 6, y: top + i * rh + 15,
    "text-anchor": "end", "font-size": 12 }, name)));
  if (faults.length) g.appendChild(svg("text", { x: left - 6, y: top + rows.length * rh + 15,
    "text-anchor": "end", "font-size": 12, fill: "#c62828" }, "faults"));
  for (const p of tl.plans) {
    const x = T(p.t || 0);
    g.appendChild(svg("line", { x1: x, x2: x, y1: 4, y2: hgt - 20, stroke: "#000", "stroke-dasharray": "3 3" }));
    g.appendChild(svg("text", { x: x + 2, y: 12, "font-size": 10 }, `plan for goal ${p.goal} (${p.length ?? "?"} actions)`));
  }
  for (const k of skills) {
    const i = rows.indexOf(k.action);
    const x = T(k.start_s || 0), w = Math.max(2, T(k.end_s || 0) - x);
    const failed = k.outcome !== "SUCCEEDED" && k.outcome !== "RUNNING";
    const rect = svg("rect", { x, y: top + i * rh + 2, width: w, height: rh - 6,
      fill: failed ? "#c62828" : (COLOURS[k.action] || "#777"), opacity: k.outcome === "RUNNING" ? 0.5 : 1 });
    rect.appendChild(svg("title", {}, `${k.action} ${(k.args || []).join(" ")}: ${k.outcome} ${k.reason || ""}`));
    g.appendChild(rect);
    const args = k.args || [];
    const obj = k.action === "move_base_safe" ? "\u2192 " + (args[1] || "") : (args[0] || "");
    if (w > 28) g.appendChild(svg("text", { x: x + 2, y: top + i * rh + 14, "font-size": 9, fill: "#fff" }, obj));
  }
  faults.forEach((f) => {
    const x = T(f.t);
    g.appendChild(svg("text", { x, y: top + rows.length * rh + 15, "font-size": 13, fill: "#c62828",
      "text-anchor": "middle" }, "\u2716")).appendChild(svg("title", {}, `${f.what}: ${f.why}`));
  });
  const now = T(s.sim_time_s || 0);
  g.appendChild(svg("line", { x1: now, x2: now, y1: 0, y2: hgt - 18, stroke: "#ff7043", "stroke-width": 2 }));
  for (let i = 0; i <= 5; i++) {
    const t = (tEnd * i) / 5;
    g.appendChild(svg("text", { x: T(t), y: hgt - 4, "font-size": 10, "text-anchor": "middle" }, `${fmt(t, 0)} s`));
  }
  fill(box, g);
}

function drawFacts(s) {
  const filter = document.getElementById("fact-filter").value.trim().toLowerCase();
  const hide = document.getElementById("hide-static").checked;
  const changed = new Set((s.changes || []).filter((c) => c[0] === "+").map((c) => c[1]));
  const items = [];
  for (const [id, text] of s.facts || []) {
    if (hide && /^\((domain-|path-length)/.test(text)) continue;
    if (filter && !text.toLowerCase().includes(filter) && id !== filter) continue;
    items.push(el("li", { "data-id": id, class: changed.has(id) ? "changed" : null },
      el("span", { class: "fid" }, id), " ", text));
  }
  fill(document.getElementById("facts"), items);
  fill(document.getElementById("facts-count"), `(${items.length} shown of ${s.facts_total})`);
  fill(document.getElementById("changes"), (s.changes || []).map(([sign, id, text]) =>
    el("li", { class: sign === "+" ? "plus" : "minus" }, `${sign} `, el("span", { class: "fid" }, id), " ", text)));
}

function drawLog(root, s) {
  fill(role(root, "log"), (s.log || []).slice().reverse().map((e) => {
    const rest = Object.entries(e).filter(([k]) => !["seq", "kind", "sim_time_s"].includes(k))
      .map(([k, v]) => `${k}=${typeof v === "object" ? JSON.stringify(v) : v}`).join(" ");
    return el("li", {}, `#${e.seq} ${fmt(e.sim_time_s)} s `, el("b", {}, e.kind), " ", rest.slice(0, 240));
  }));
}

function drawAll(root, s, trace) {
  drawGoals(root, s); drawPlan(root, s); drawReplans(root, s); drawObjects(root, s);
  drawCamera(root, s, trace); drawMap(root, s); drawTimeline(root, s);
  if (root === document) { drawFacts(s); drawLog(root, s); }
}

// ---- the player -----------------------------------------------------------------------
function show(s) {
  view.state = s;
  const slider = document.getElementById("slider");
  slider.max = String(Math.max(0, s.last_step));
  if (document.activeElement !== slider) slider.value = String(Math.max(0, s.step));
  fill(document.getElementById("step-label"),
    `step ${s.step} / ${s.last_step}, sim ${fmt(s.sim_time_s)} s` + (s.finished ? "" : " (running)"));
  const ep = s.episode || {};
  fill(document.getElementById("episode-line"), s.end ? `${s.end.status}: ${s.end.goals_achieved}/${s.end.goals_total} goals` : (ep.task ? "episode running" : ""));
  drawAll(document, s, view.trace);
  document.body.dataset.step = String(s.step);
}

async function loadStep(step) {
  view.pending = step;
  const s = await getJSON(`/api/state?trace=${view.trace}&step=${step}`);
  if (view.pending === step) show(s);
  return s;
}

function startLive() {
  if (view.live) view.live.close();
  const badge = document.getElementById("live-badge");
  const source = new EventSource(`/api/live?trace=${view.trace}`);
  view.live = source;
  source.addEventListener("state", (msg) => {
    const s = JSON.parse(msg.data);
    view.liveUpdates += 1;
    fill(document.getElementById("live-updates"), String(view.liveUpdates));
    document.body.dataset.liveUpdates = String(view.liveUpdates);
    if (!s.finished || view.liveUpdates > 1) badge.hidden = s.finished;
    const follow = document.getElementById("follow").checked && view.playing === null;
    if (s.too_large) { view.liveFacts = null; if (follow) loadStep(s.step); return; }
    // The first message has the whole fact list, later ones what changed.
    if (s.facts) view.liveFacts = new Map(s.facts);
    else if (s.facts_delta && view.liveFacts) {
      for (const [id, text] of s.facts_delta.set) view.liveFacts.set(id, text);
      for (const id of s.facts_delta.del) view.liveFacts.delete(id);
    }
    if (view.liveFacts) {
      s.facts = [...view.liveFacts.entries()].sort((a, b) => factNumber(a[0]) - factNumber(b[0]));
    }
    if (!follow) { document.getElementById("slider").max = String(s.last_step); return; }
    // Draw at most every 500 ms while live (the newest state wins), so a watching page
    // costs the machine, and so the episode, little.
    view.latest = s;
    if (view.drawTimer === null || view.drawTimer === undefined) {
      const wait = Math.max(0, 500 - (Date.now() - (view.drawnAt || 0)));
      view.drawTimer = setTimeout(() => {
        view.drawTimer = null; view.drawnAt = Date.now(); show(view.latest);
      }, s.finished ? 0 : wait);
    }
  });
  source.addEventListener("finished", () => { source.close(); badge.hidden = true; document.body.dataset.finished = "1"; });
  source.onerror = () => { source.close(); };
}

function togglePlay() {
  const button = document.getElementById("play");
  if (view.playing !== null) {
    clearInterval(view.playing); view.playing = null; button.textContent = "\u25B6 play"; return;
  }
  const slider = document.getElementById("slider");
  if (Number(slider.value) >= Number(slider.max)) slider.value = "0";
  button.textContent = "\u23F8 pause";
  const stride = Math.max(1, Math.round(Number(slider.max) / 300));
  view.playing = setInterval(async () => {
    const next = Math.min(Number(slider.max), Number(slider.value) + stride);
    slider.value = String(next);
    await loadStep(next);
    if (next >= Number(slider.max)) togglePlay();
  }, 120);
}

// ---- bench and side by side -----------------------------------------------------------
function drawBench(site) {
  const bench = site.bench;
  document.getElementById("bench").hidden = false;
  fill(document.getElementById("bench-plots"), bench.plots.map((p) =>
    el("a", { href: "/files/" + p, target: "_blank" }, el("img", { src: "/files/" + p, alt: p }))));
  const cols = ["task_index", "strategy", "faults", "seed", "status", "goals_achieved", "goals_total",
    "sim_time_s", "failed_actions", "replans", "message"];
  fill(document.getElementById("bench-table"), head(cols),
    bench.rows.map((r) => row(cols.map((c) => String(r[c] ?? "")), r.status === "COMPLETED" ? null : "mismatch")));
  const opts = () => site.traces.map((t) => el("option", { value: String(t.id) }, t.label));
  fill(document.getElementById("cmp-a"), opts()); fill(document.getElementById("cmp-b"), opts());
  if (site.traces.length > 1) {
    const a = site.traces[0];
    const b = site.traces.find((t) => t.id !== a.id && t.task_index === a.task_index && t.seed === a.seed && t.faults === a.faults);
    document.getElementById("cmp-b").value = String((b || site.traces[1]).id);
  }
}

const compare = { a: 0, b: 1, timer: null };
function compareColumn(col, title) {
  fill(col, el("h2", {}, title),
    el("div", { "data-role": "task" }), el("div", { class: "map", "data-role": "map" }),
    el("table", { "data-role": "task-goals" }), el("h3", {}, "Current plan"), el("div", { "data-role": "plan" }),
    el("h3", {}, "Timeline"), el("div", { "data-role": "timeline" }),
    el("h3", {}, "Beliefs vs ground truth"), el("table", { "data-role": "objects" }));
}
async function compareAt(t) {
  const [sa, sb] = await Promise.all([compare.a, compare.b].map((i) => getJSON(`/api/state?trace=${i}&time=${t}`)));
  for (const [col, s, i] of [["cmp-col-a", sa, compare.a], ["cmp-col-b", sb, compare.b]]) {
    const root = document.getElementById(col);
    drawGoals(root, s); drawMap(root, s); drawPlan(root, s); drawTimeline(root, s); drawObjects(root, s);
    root.dataset.step = String(s.step); root.dataset.trace = String(i);
  }
  fill(document.getElementById("cmp-label"), `t = ${fmt(t)} s`);
}
async function openCompare(a, b) {
  compare.a = a; compare.b = b;
  const [ea, eb] = await Promise.all([a, b].map((i) => getJSON(`/api/state?trace=${i}`)));
  const slider = document.getElementById("cmp-slider");
  slider.max = String(Math.ceil(Math.max(ea.sim_time_s, eb.sim_time_s)));
  slider.value = "0";
  compareColumn(document.getElementById("cmp-col-a"), view.site.traces[a].label);
  compareColumn(document.getElementById("cmp-col-b"), view.site.traces[b].label);
  document.getElementById("compare").hidden = false;
  await compareAt(0);
}

// ---- start ----------------------------------------------------------------------------
async function selectTrace(i) {
  view.trace = i;
  view.liveUpdates = 0;
  const s = await getJSON(`/api/state?trace=${i}`);
  show(s);
  if (!s.finished) { document.getElementById("live-badge").hidden = false; startLive(); }
}

async function main() {
  const site = await getJSON("/api/site");
  view.site = site;
  fill(document.getElementById("site-kind"), `view: ${site.kind} ${site.root}`);
  fill(document.getElementById("trace-select"), site.traces.map((t) => el("option", { value: String(t.id) }, t.label)));
  document.getElementById("trace-select").onchange = (e) => selectTrace(Number(e.target.value));
  const slider = document.getElementById("slider");
  slider.addEventListener("input", () => { document.getElementById("follow").checked = false; loadStep(Number(slider.value)); });
  document.getElementById("play").onclick = togglePlay;
  document.getElementById("fact-filter").oninput = () => view.state && drawFacts(view.state);
  document.getElementById("hide-static").onchange = () => view.state && drawFacts(view.state);
  document.getElementById("follow").onchange = (e) => { if (e.target.checked && view.state) loadStep(Number(slider.max)); };
  if (site.kind === "bench") {
    drawBench(site);
    document.getElementById("cmp-go").onclick = () => openCompare(Number(document.getElementById("cmp-a").value),
      Number(document.getElementById("cmp-b").value));
    const cs = document.getElementById("cmp-slider");
    cs.addEventListener("input", () => compareAt(Number(cs.value)));
    document.getElementById("cmp-close").onclick = () => { document.getElementById("compare").hidden = true; };
    document.getElementById("cmp-play").onclick = () => {
      if (compare.timer) { clearInterval(compare.timer); compare.timer = null; return; }
      compare.timer = setInterval(async () => {
        const t = Math.min(Number(cs.max), Number(cs.value) + Number(cs.max) / 150);
        cs.value = String(t); await compareAt(t);
        if (t >= Number(cs.max)) { clearInterval(compare.timer); compare.timer = null; }
      }, 150);
    };
  }
  const params = new URLSearchParams(location.search);
  if (site.traces.length) await selectTrace(Number(params.get("trace") || 0));
  else fill(document.getElementById("step-label"), "no traces in this folder");
  document.body.dataset.ready = "1";
}

main().catch((err) => { document.body.appendChild(el("pre", { class: "bad" }, String(err))); });

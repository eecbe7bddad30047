// The learning dashboard: polls the server's own API (relative URLs only) and draws the
// charts as inline SVG. Read-only, except the practice button, which needs the write token
// when the server has one.
"use strict";

const POLL_MS = 2000;
const MOVING_AVERAGE = 20;
const state = { learnerId: null, learner: null, token: null, lastOk: null, lastRender: null };

const $ = (id) => document.getElementById(id);
const SVG = "http://www.w3.org/2000/svg";

function el(tag, attrs, text) {
  const node = document.createElementNS(SVG, tag);
  for (const [k, v] of Object.entries(attrs || {})) node.setAttribute(k, v);
  if (text !== undefined) node.textContent = text;
  return node;
}

async function getJson(path) {
  const response = await fetch(path, { headers: { accept: "application/json" } });
  if (!response.ok) throw new Error(`${path}: ${response.status}`);
  return response.json();
}

function setConnection(ok, detail) {
  const c = $("connection");
  c.className = "connection " + (ok ? "ok" : "down");
  c.textContent = ok ? "live · updated " + new Date().toLocaleTimeString() : "cannot reach the server — retrying (" + detail + ")";
}

// "1 round", "5 rounds".
const counted = (n, noun) => `${n} ${noun}${n === 1 ? "" : "s"}`;

// Round tick steps: 1, 2 or 5 times a power of ten.
function ticks(min, max, count) {
  if (!(max > min)) { max = min + 1; }
  const raw = (max - min) / count;
  const mag = Math.pow(10, Math.floor(Math.log10(raw)));
  const step = [1, 2, 5, 10].map((m) => m * mag).find((s) => s >= raw);
  const out = [];
  for (let t = Math.ceil(min / step) * step; t <= max + 1e-9; t += step) out.push(+t.toFixed(10));
  return out;
}

// A chart with axes: `series` is [{points: [[x, y]], kind: "dots"|"line", cls}].
function chart(container, { series, xLabel, yLabel, height = 220, empty }) {
  container.textContent = "";
  // Drawn at the container's own width, so the labels keep their size on a phone.
  const W = Math.max(300, Math.round(container.clientWidth || 640)), H = height, L = 52, R = 12, T = 10, B = 38;
  const svg = el("svg", { viewBox: `0 0 ${W} ${H}`, role: "img", "aria-label": `${yLabel} by ${xLabel}` });
  const all = series.flatMap((s) => s.points);
  if (all.length === 0) {
    svg.appendChild(el("text", { x: W / 2, y: H / 2, "text-anchor": "middle", class: "none" }, empty || "no data yet"));
    container.appendChild(svg);
    return;
  }
  let [x0, x1] = [Math.min(...all.map((p) => p[0])), Math.max(...all.map((p) => p[0]))];
  let [y0, y1] = [Math.min(0, ...all.map((p) => p[1])), Math.max(...all.map((p) => p[1]))];
  if (x1 === x0) x1 = x0 + 1;
  if (y1 === y0) y1 = y0 + 1;
  const sx = (x) => L + ((x - x0) / (x1 - x0)) * (W - L - R);
  const sy = (y) => T + (1 - (y - y0) / (y1 - y0)) * (H - T - B);
  for (const t of ticks(y0, y1, 5)) {
    svg.appendChild(el("line", { x1: L, x2: W - R, y1: sy(t), y2: sy(t), class: "grid-line" }));
    svg.appendChild(el("text", { x: L - 6, y: sy(t) + 4, "text-anchor": "end" }, String(t)));
  }
  for (const t of ticks(x0, x1, 8)) {
    if (t < x0 || t > x1) continue;
    svg.appendChild(el("line", { x1: sx(t), x2: sx(t), y1: H - B, y2: H - B + 4, class: "axis" }));
    svg.appendChild(el("text", { x: sx(t), y: H - B + 16, "text-anchor": "middle" }, String(t)));
  }
  svg.appendChild(el("line", { x1: L, x2: W - R, y1: H - B, y2: H - B, class: "axis" }));
  svg.appendChild(el("line", { x1: L, x2: L, y1: T, y2: H - B, class: "axis" }));
  svg.appendChild(el("text", { x: (L + W - R) / 2, y: H - 4, "text-anchor": "middle", class: "label" }, xLabel));
  svg.appendChild(el("text", { x: 12, y: (T + H - B) / 2, "text-anchor": "middle", class: "label",
    transform: `rotate(-90 12 ${(T + H - B) / 2})` }, yLabel));
  for (const s of series) {
    if (s.kind === "line" && s.points.length > 0) {
      const d = s.points.map((p, i) => `${i ? "L" : "M"}${sx(p[0]).toFixed(1)},${sy(p[1]).toFixed(1)}`).join("");
      svg.appendChild(el("path", { d, class: s.cls }));
    } else {
      for (const p of s.points) svg.appendChild(el("circle", { cx: sx(p[0]), cy: sy(p[1]), r: 2.6, class: s.cls + " point" }));
    }
  }
  container.appendChild(svg);
}

function barChart(container, tasks) {
  container.textContent = "";
  const W = Math.max(300, Math.round(container.clientWidth || 640)), rowH = 22, L = 150, R = 50, T = 6, B = 30;
  const H = T + B + Math.max(1, tasks.length) * rowH;
  const svg = el("svg", { viewBox: `0 0 ${W} ${H}`, role: "img", "aria-label": "expected reward per task" });
  if (tasks.length === 0) {
    svg.appendChild(el("text", { x: W / 2, y: H / 2 + 4, "text-anchor": "middle", class: "none" }, "no task practised yet"));
    container.appendChild(svg);
    return;
  }
  const values = tasks.flatMap((t) => [t.expected_reward ?? 0, t.best_reward ?? 0]);
  const lo = Math.min(0, ...values), hi = Math.max(1, ...values);
  const sx = (v) => L + ((v - lo) / (hi - lo)) * (W - L - R);
  for (const t of ticks(lo, hi, 6)) {
    svg.appendChild(el("line", { x1: sx(t), x2: sx(t), y1: T, y2: H - B, class: "grid-line" }));
    svg.appendChild(el("text", { x: sx(t), y: H - B + 14, "text-anchor": "middle" }, String(t)));
  }
  svg.appendChild(el("text", { x: (L + W - R) / 2, y: H - 3, "text-anchor": "middle", class: "label" }, "reward"));
  tasks.forEach((t, i) => {
    const y = T + i * rowH;
    svg.appendChild(el("text", { x: L - 6, y: y + 15, "text-anchor": "end" }, `${t.name} (#${t.task_id})`));
    const v = t.expected_reward;
    if (v !== null && v !== undefined) {
      const [a, b] = [sx(Math.min(0, v)), sx(Math.max(0, v))];
      svg.appendChild(el("rect", { x: a, y: y + 4, width: Math.max(1, b - a), height: rowH - 8, class: "bar" }));
      svg.appendChild(el("text", { x: b + 4, y: y + 15 }, String(+v.toFixed(2))));
    } else {
      svg.appendChild(el("text", { x: sx(0) + 4, y: y + 15 }, "not yet rewarded"));
    }
    if (t.best_reward !== null && t.best_reward !== undefined) {
      const x = sx(t.best_reward);
      svg.appendChild(el("line", { x1: x, x2: x, y1: y + 2, y2: y + rowH - 2, class: "best" }));
    }
  });
  container.appendChild(svg);
}

function movingAverage(points, n) {
  const out = [];
  let sum = 0;
  points.forEach((p, i) => {
    sum += p[1];
    if (i >= n) sum -= points[i - n][1];
    out.push([p[0], sum / Math.min(i + 1, n)]);
  });
  return out;
}

function renderLearners(learners) {
  const list = $("learner-list");
  $("no-learners").hidden = learners.length > 0;
  list.textContent = "";
  for (const l of learners) {
    const li = document.createElement("li");
    const b = document.createElement("button");
    b.type = "button";
    // The household is every learner's domain unless it says otherwise: name only the others.
    const domain = l.domain_id ? ` · ${l.domain_name}` : "";
    b.textContent = `${l.name} (#${l.id})${domain} · v${l.network_version}`;
    b.setAttribute("aria-current", String(l.id === state.learnerId));
    b.addEventListener("click", () => select(l.id));
    li.appendChild(b);
    list.appendChild(li);
  }
  if (state.learnerId === null && learners.length > 0) select(learners[0].id);
}

function renderProgress(p, learner, jobs) {
  $("learner").hidden = false;
  $("learner-name").textContent = `${learner.name} (#${learner.id})`;
  $("domain").textContent = `${learner.domain_name} (#${learner.domain_id})`;
  state.learner = learner;
  $("version").textContent = p.network_version;
  $("sigma").textContent = p.sigma.toFixed(2);
  $("p").textContent = p.practical_experiences;
  $("d").textContent = p.counters.max_derivations;
  $("u").textContent = p.counters.max_updates;
  document.querySelectorAll(".lid").forEach((n) => { n.textContent = learner.id; });
  $("empty").hidden = p.episodes > 0;

  const history = p.reward_history;
  const offset = Math.max(0, p.practical_experiences - history.length);
  // Tasks' rewards differ in scale (4 against 58), so each reward is shown relative to the
  // most its task allows (or, where that is unknown, to its best learned reward); the raw
  // reward stays one click away.
  const raw = $("raw-rewards").checked;
  const scale = new Map(p.tasks.map((t) => [t.task_id, t.best_possible ?? t.best_reward]));
  const shown = (h) => {
    if (raw) return h.reward;
    const best = scale.get(h.task_id);
    // Clipped to the report's axis, as its figures are: a small best (4) would otherwise
    // stretch the chart to −3 for one bad episode.
    return best > 0 ? Math.min(1.2, Math.max(-0.2, h.reward / best)) : null;
  };
  const pts = history
    .map((h, i) => ({ x: offset + i + 1, y: shown(h), mode: h.mode, sigma: h.sigma }))
    .filter((q) => q.y !== null);
  const byMode = (m) => pts.filter((q) => q.mode === m).map((q) => [q.x, q.y]);
  chart($("chart-rewards"), {
    series: [
      { points: byMode("exploit"), kind: "dots", cls: "exploit" },
      { points: byMode("explore"), kind: "dots", cls: "explore" },
      { points: movingAverage(pts.map((q) => [q.x, q.y]), MOVING_AVERAGE), kind: "line", cls: "avg" },
    ],
    xLabel: "rewarded episode (practical experience)", yLabel: raw ? "reward" : "reward / task's best", height: 260,
    empty: "no rewarded episode yet",
  });
  if (!$("chart-rewards").nextElementSibling) {
    const legend = document.createElement("div");
    legend.className = "legend";
    legend.innerHTML = '<span class="l-exploit">exploit</span><span class="l-explore">explore</span><span class="l-avg">moving average</span>';
    $("chart-rewards").after(legend);
  }
  const explored = history.map((h, i) => ({ x: offset + i + 1, mode: h.mode, sigma: h.sigma }));
  chart($("chart-sigma"), {
    series: [{ points: explored.filter((q) => q.mode === "explore").map((q) => [q.x, q.sigma]), kind: "line", cls: "sigma" }],
    xLabel: "rewarded episode", yLabel: "σ", empty: "no exploratory episode yet",
  });
  barChart($("chart-tasks"), p.tasks);

  const timeline = $("timeline");
  timeline.textContent = "";
  const items = [];
  for (const v of p.versions) {
    const s = v.stats || {};
    const detail = v.version === 0 ? "initial network" :
      `retrained on task #${s.task_id}: ${counted(s.derivation_rounds, "derivation round")}, ${counted(s.epochs, "epoch")}, ${counted(s.new_targets, "new target")}`;
    items.push({ at: v.created_at, cls: "version", text: `version ${v.version} — ${detail}` });
  }
  for (const e of p.events) {
    const r = e.data.result || {};
    if (e.kind === "derivation") {
      items.push({ at: e.at, cls: "", text: `derivation for task #${e.data.task_id} (reward ${e.data.reward}): ${r.outcome}` });
    } else if (e.kind === "retraining" && r.outcome !== "verified") {
      items.push({ at: e.at, cls: "failed", text: `retraining for task #${e.data.task_id}: ${r.outcome} after ${counted(r.derivation_rounds ?? 0, "round")}` });
    }
  }
  items.sort((a, b) => b.at - a.at);
  for (const it of items.slice(0, 60)) {
    const li = document.createElement("li");
    li.className = it.cls;
    const t = document.createElement("time");
    t.textContent = new Date(it.at).toLocaleTimeString();
    li.appendChild(t);
    li.appendChild(document.createTextNode(it.text));
    timeline.appendChild(li);
  }

  const c = p.jobs;
  $("job-counts").textContent = `queued ${c.queued} · running ${c.running} · succeeded ${c.succeeded} · failed ${c.failed}`;
  const tbody = $("jobs");
  tbody.textContent = "";
  for (const j of jobs) {
    const tr = document.createElement("tr");
    tr.className = j.status;
    const detail = j.error ? j.error : j.progress ? `${j.progress.done}/${j.progress.total} episodes` : j.result ? JSON.stringify(j.result) : "";
    // A takeover (its worker died) is no failed attempt: shown beside the attempts.
    const attempts = j.takeovers ? `${j.attempts} (+${j.takeovers} taken over)` : j.attempts;
    for (const v of [j.id, j.kind, j.status, attempts, detail]) {
      const td = document.createElement("td");
      td.textContent = String(v);
      tr.appendChild(td);
    }
    tr.lastChild.className = "detail";
    tbody.appendChild(tr);
  }
  if (jobs.length === 0) {
    const tr = document.createElement("tr");
    const td = document.createElement("td");
    td.colSpan = 5;
    td.textContent = "no queued, running or failed job";
    tr.appendChild(td);
    tbody.appendChild(tr);
  }
}

function select(id) {
  state.learnerId = id;
  history.replaceState(null, "", `#learner=${id}`);
  refresh();
}

async function refresh() {
  try {
    const learners = await getJson("/v1/learners?limit=1000");
    renderLearners(learners);
    const learner = learners.find((l) => l.id === state.learnerId);
    if (learner) {
      const [p, queued, running, failed] = await Promise.all([
        getJson(`/v1/learners/${learner.id}/progress`),
        getJson(`/v1/jobs?learner_id=${learner.id}&status=queued`),
        getJson(`/v1/jobs?learner_id=${learner.id}&status=running`),
        getJson(`/v1/jobs?learner_id=${learner.id}&status=failed`),
      ]);
      state.lastRender = [p, learner, [...running, ...queued.slice(0, 10), ...failed.slice(-10)]];
      renderProgress(...state.lastRender);
    }
    setConnection(true);
  } catch (error) {
    setConnection(false, error.message);
  }
}

// The ids of the stored tasks of a domain, page after page (a practice job takes 1000).
async function domainTasks(domainId) {
  const ids = [];
  for (let after = 0; ids.length < 1000;) {
    const response = await fetch(`/v1/tasks?after=${after}&limit=1000`);
    if (!response.ok) throw new Error(`listing tasks answered ${response.status}`);
    const page = await response.json();
    for (const t of page) if (t.domain_id === domainId && ids.length < 1000) ids.push(t.id);
    if (page.length < 1000) break;
    after = page[page.length - 1].id;
  }
  return ids;
}

async function startPractice(event) {
  event.preventDefault();
  const message = $("practice-message");
  if ($("practice-token").value) state.token = $("practice-token").value;
  const episodes = Number($("practice-episodes").value);
  const headers = { "content-type": "application/json" };
  if (state.token) headers.authorization = `Bearer ${state.token}`;
  message.className = "message";
  message.textContent = "starting…";
  try {
    const request = { episodes };
    const learner = state.learner;
    if (learner && learner.id === state.learnerId && learner.domain_id) {
      // The built-in catalog is the household's: a learner of another domain practises the
      // stored tasks of its domain.
      request.task_ids = await domainTasks(learner.domain_id);
      if (request.task_ids.length === 0) {
        message.className = "message error";
        message.textContent = `no task of domain ${learner.domain_name} (#${learner.domain_id}) is stored: POST /v1/tasks with "domain": ${learner.domain_id}`;
        return;
      }
    }
    const response = await fetch(`/v1/learners/${state.learnerId}/practice`, {
      method: "POST", headers, body: JSON.stringify(request),
    });
    const body = await response.json().catch(() => ({}));
    if (response.status === 401) {
      $("practice-token-row").hidden = false;
      message.className = "message error";
      message.textContent = "this server needs its write token: enter it and press Start practice again";
      state.token = null;
      return;
    }
    if (!response.ok) {
      message.className = "message error";
      message.textContent = body.error ? body.error.message : `failed: ${response.status}`;
      return;
    }
    message.textContent = `practice job #${body.id} queued (${episodes} episodes)`;
    refresh();
  } catch (error) {
    message.className = "message error";
    message.textContent = `cannot reach the server: ${error.message}`;
  }
}

function start() {
  document.querySelectorAll(".origin").forEach((n) => { n.textContent = location.origin; });
  const m = /learner=(\d+)/.exec(location.hash);
  if (m) state.learnerId = Number(m[1]);
  $("practice").addEventListener("submit", startPractice);
  $("raw-rewards").addEventListener("change", () => { if (state.lastRender) renderProgress(...state.lastRender); });
  refresh();
  setInterval(refresh, POLL_MS);
}

start();

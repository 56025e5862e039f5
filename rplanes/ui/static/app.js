// The rplanes ui page: menus from the model, goals, Plan, progress, Stop, the result.
// Plain JavaScript, no build step. Every text from the server goes in as text
// (textContent); the SVG pictures go in as parsed SVG with scripts and handlers removed.
"use strict";

const $ = (id) => document.getElementById(id);
const state = { model: null, goals: [], job: null, timer: null };

async function api(method, path, body) {
  const init = { method, headers: {} };
  if (body !== undefined) {
    init.headers["Content-Type"] = "application/json";
    init.body = JSON.stringify(body);
  }
  const response = await fetch(path, init);
  let data;
  try {
    data = await response.json();
  } catch (e) {
    data = { error: `the server answered ${response.status} without JSON` };
  }
  return { status: response.status, data };
}

function element(tag, text, cls) {
  const node = document.createElement(tag);
  if (text !== undefined && text !== null) node.textContent = text;
  if (cls) node.className = cls;
  return node;
}

function option(value, text, disabled) {
  const node = element("option", text);
  node.value = value;
  node.disabled = !!disabled;
  return node;
}

function showProblems(box, title, lines) {
  box.replaceChildren(element("h3", title));
  if (lines.length) {
    const list = element("ul");
    for (const line of lines) list.append(element("li", line));
    box.append(list);
  }
  box.hidden = false;
}

function status(text) {
  $("status").textContent = text;
}

// ---------------------------------------------------------------- models

async function loadModels(select) {
  const { data } = await api("GET", "/api/models");
  const menu = $("model");
  menu.replaceChildren();
  for (const m of data.models) {
    const where = m.source === "bundled" ? "" : ` (${m.source})`;
    const label = `${m.object || m.label}${where}${m.ok ? "" : " - does not load"}`;
    menu.append(option(m.id, label));
  }
  if (select) menu.value = select;
  await pickModel(menu.value);
}

async function pickModel(id) {
  state.model = null;
  state.goals = [];
  renderGoals();
  $("model-problems").hidden = true;
  for (const sel of ["unit", "action", "spare"]) $(sel).replaceChildren();
  if (!id) return;
  const { status: code, data } = await api("GET", `/api/models/${encodeURIComponent(id)}`);
  if (code !== 200) {
    const lines = (data.problems || []).map((p) => p.text);
    showProblems($("model-problems"), data.error || `${data.label} does not load`, lines);
    $("model-listing").textContent = "";
    $("model-structure").replaceChildren();
    return;
  }
  state.model = data;
  $("model-listing").textContent = data.listing;
  insertSvg($("model-structure"), data.structure_svg, "(no structure graph)");
  const units = $("unit");
  for (const u of data.units) units.append(option(u.name, `${u.name} (${u.family})`));
  fillActions();
}

async function upload(file) {
  const text = await file.text();
  const { status: code, data } = await api("POST", "/api/models", { name: file.name, text });
  if (code === 201) {
    await loadModels(data.id);
    status(`uploaded ${file.name}`);
    return;
  }
  const lines = (data.problems || []).map((p) => p.text);
  showProblems($("model-problems"), data.error || `${file.name} was not accepted`, lines);
}

// ---------------------------------------------------------------- menus

function currentUnit() {
  if (!state.model) return null;
  return state.model.units.find((u) => u.name === $("unit").value) || null;
}

function currentVerdict() {
  const unit = currentUnit();
  return unit ? unit.scripts.find((s) => s.script === $("action").value) || null : null;
}

function fillActions() {
  const unit = currentUnit();
  const menu = $("action");
  const before = menu.value;
  menu.replaceChildren();
  if (!unit) return;
  const ok = unit.scripts.filter((s) => s.ok);
  for (const s of ok) menu.append(option(s.script, s.script));
  if (ok.some((s) => s.script === before)) menu.value = before;
  const no = unit.scripts.filter((s) => !s.ok);
  const info = [`family ${unit.family}, tool ${unit.tool}, arms ${unit.arms.join(", ")}`];
  const set = unit.dismantle_set;
  info.push(`dismantle set (${set.length}): ${set.length ? set.join(", ") : "-"}`);
  for (const s of no) info.push(`${s.script}: no (${s.problems.join("; ")})`);
  $("unit-info").textContent = info.join(". ");
  fillSpares();
}

function fillSpares() {
  const verdict = currentVerdict();
  const menu = $("spare");
  menu.replaceChildren();
  const needs = !!verdict && state.model.scripts.some((s) => s.name === verdict.script && s.needs_spare);
  $("spare-label").hidden = !needs;
  if (!needs) return;
  for (const name of verdict.spares) menu.append(option(name, name));
  if (verdict.default_spare) menu.value = verdict.default_spare;
}

function selectedGoal() {
  const verdict = currentVerdict();
  if (!verdict) return null;
  const goal = { script: verdict.script, target: $("unit").value, replacement: null };
  if (!$("spare-label").hidden && $("spare").value) goal.replacement = $("spare").value;
  return goal;
}

function goalText(g) {
  return [g.script, g.target, g.replacement].filter(Boolean).join(" ");
}

function renderGoals() {
  const list = $("goals");
  list.replaceChildren();
  state.goals.forEach((g, i) => {
    const item = element("li", goalText(g));
    const drop = element("button", "remove");
    drop.type = "button";
    drop.title = "remove this goal";
    drop.addEventListener("click", () => {
      state.goals.splice(i, 1);
      renderGoals();
    });
    item.append(drop);
    list.append(item);
  });
}

function addGoal() {
  const goal = selectedGoal();
  if (!goal) {
    status("this unit has no action to pick");
    return;
  }
  state.goals.push(goal);
  renderGoals();
}

// ---------------------------------------------------------------- planning

async function plan() {
  if (!state.model) return;
  if (!state.goals.length) addGoal();
  if (!state.goals.length) return;
  const limit = $("time-limit").value.trim();
  const body = {
    model: state.model.id,
    goals: state.goals,
    serial: $("serial").checked,
    first_choice: $("first-choice").checked,
    time_limit: limit === "" ? null : Number(limit),
  };
  $("result").hidden = true;
  $("progress").textContent = "";
  const { status: code, data } = await api("POST", "/api/plan", body);
  if (code !== 202) {
    $("result").hidden = false;
    $("plan-result").hidden = true;
    showProblems($("conflicts"), data.error || `the server answered ${code}`,
      (data.problems || []).map((p) => p.text));
    return;
  }
  follow(data);
}

function follow(job) {
  state.job = job.id;
  show(job);
  if (job.state === "running") {
    $("plan").disabled = true;
    $("stop").disabled = false;
    state.timer = setTimeout(poll, 250);
  }
}

async function poll() {
  state.timer = null;
  if (!state.job) return;
  const { status: code, data } = await api("GET", `/api/jobs/${state.job}`);
  if (code !== 200) {
    status(data.error || `the server answered ${code}`);
    running(false);
    return;
  }
  show(data);
  if (data.state === "running") state.timer = setTimeout(poll, 400);
}

function running(on) {
  $("plan").disabled = on;
  $("stop").disabled = !on;
}

async function stop() {
  if (!state.job) return;
  $("stop").disabled = true;
  status("stopping: keeping the best plan so far");
  await api("POST", `/api/jobs/${state.job}/stop`);
}

function show(job) {
  const progress = $("progress");
  progress.hidden = job.progress.length === 0;
  progress.textContent = job.progress.join("\n");
  if (job.state === "running") {
    status(job.stop_requested ? "stopping..." : `solving... ${job.seconds.toFixed(1)} s`);
    return;
  }
  running(false);
  $("result").hidden = false;
  // the outcomes of docs/reference.md: a plan (optimal, feasible, stopped; or one that
  // broke a rule, internal-error), none (infeasible, no-plan), or bad input
  if (job.makespan !== undefined) showPlan(job);
  else if (job.outcome === "infeasible" || job.outcome === "no-plan") showNoPlan(job);
  else if (job.problems) {
    $("plan-result").hidden = true;
    showProblems($("conflicts"), "The goals conflict with the model",
      job.problems.map((p) => p.text));
    status("bad input: the goals conflict with the model");
  } else {
    $("plan-result").hidden = true;
    showProblems($("conflicts"), "The solve failed", [job.error || "unknown error"]);
    status(job.outcome === "internal-error" ? "failed: internal error" : "failed: bad input");
  }
}

function showNoPlan(job) {
  $("plan-result").hidden = true;
  const lines = [];
  const how = job.outcome === "infeasible" ? "proven impossible"
    : job.stopped ? "stopped before a plan was found" : "none found (not proven impossible)";
  lines.push(`no plan: ${how}: ${job.reason}`);
  if (job.conflicts && job.conflicts.length) {
    lines.push("these statements of the model cannot all hold (a minimal conflict):");
    for (const c of job.conflicts) lines.push(`${c.kind}: ${c.text}`);
  } else if (job.conflicts_error) {
    lines.push(`(explain found no conflict: ${job.conflicts_error})`);
  }
  showProblems($("conflicts"), "No plan", lines);
  status(job.outcome === "infeasible" ? "no plan: infeasible" : "no plan within the limit");
}

function insertSvg(box, svgText, missing) {
  box.replaceChildren();
  if (!svgText) {
    box.append(element("p", missing, "missing"));
    return;
  }
  const doc = new DOMParser().parseFromString(svgText, "image/svg+xml");
  const svg = doc.documentElement;
  if (svg.nodeName !== "svg") {
    box.append(element("p", "(the picture could not be read)", "missing"));
    return;
  }
  for (const bad of svg.querySelectorAll("script, foreignObject")) bad.remove();
  for (const node of [svg, ...svg.querySelectorAll("*")]) {
    for (const attr of [...node.attributes]) {
      const value = attr.value.trim().toLowerCase();
      if (attr.name.startsWith("on") || value.startsWith("javascript:")) node.removeAttribute(attr.name);
    }
  }
  box.append(document.importNode(svg, true));
}

function showPlan(job) {
  $("conflicts").hidden = true;
  $("plan-result").hidden = false;
  let line = job.makespan_line;
  if (job.stopped) line += " - stopped early, the best plan so far";
  $("makespan").textContent = line;
  if (job.reason) $("makespan").textContent += ` (${job.reason})`;
  $("figure-makespan").textContent = `${job.makespan}${job.optimal ? " (proven optimal)" : ""}`;
  $("figure-lower-bound").textContent = `${job.lower_bound}`;
  $("figure-ratio").textContent = job.ratio.toFixed(2);
  const download = $("download");
  download.href = `/api/jobs/${job.id}/plan.json`;
  download.setAttribute("download", `${state.model ? state.model.object : "plan"}-plan.json`);
  if (job.violations.length) {
    showProblems($("violations"), "The checker found violations (a bug: please report it)", job.violations);
  } else {
    $("violations").hidden = true;
  }
  insertSvg($("gantt"), job.gantt_svg, "(no Gantt chart)");
  showReplan(job);
  insertSvg($("structure"), job.structure_svg, "(no structure graph)");
  const sets = Object.entries(job.dismantle).map(
    ([target, set]) => `${target}: ${set.length ? set.join(", ") : "nothing to dismantle"}`);
  $("dismantle").textContent = `Dismantle set - ${sets.join("; ")}`;
  const why = $("why");
  why.replaceChildren();
  why.hidden = !job.why;
  if (job.why) {
    why.append(element("h3", "Why each part is in the plan (its comes-before chain to the target)"));
    const list = element("ul");
    for (const [part, chain] of Object.entries(job.why)) list.append(element("li", `${part}: ${chain.join(" \u2192 ")}`));
    why.append(list);
  }
  const arms = $("arms");
  arms.replaceChildren();
  for (const arm of job.arms) {
    const table = element("table");
    table.dataset.arm = arm.arm;
    const head = element("tr");
    head.append(element("th", "tick"), element("th", `${arm.arm} (${arm.steps.length})`));
    table.append(head);
    for (const s of arm.steps) {
      const row = element("tr");
      const tick = element("td", s.end - s.start > 1 ? `${s.start}-${s.end}` : `${s.start}`, "tick");
      row.append(tick, element("td", s.text));
      table.append(row);
    }
    arms.append(table);
  }
  if (job.outcome === "stopped") status("stopped: best plan so far");
  else status(`${job.outcome}: done in ${job.seconds.toFixed(1)} s`);
}

// ---------------------------------------------------------------- replanning

function showReplan(job) {
  const note = $("replan-note");
  note.hidden = job.replanned_at === null || job.replanned_at === undefined;
  if (!note.hidden) note.textContent = `Replanned at tick ${job.replanned_at}: the greyed steps were done before it.`;
  const dropped = $("replan-dropped");
  dropped.replaceChildren();
  dropped.hidden = !job.dropped || !job.dropped.length;
  for (const d of job.dropped || []) dropped.append(element("li", d.reason));
  $("replan-at").max = String(job.makespan);
}

function pickTick(event) {
  // the box under the pointer, through the label drawn over it
  const hit = document.elementsFromPoint(event.clientX, event.clientY)
    .map((el) => el.closest(".box")).find(Boolean);
  if (hit) $("replan-at").value = hit.dataset.start;
}

function fillFaultNames() {
  const kind = $("fault").value;
  const select = $("fault-name");
  select.replaceChildren();
  select.hidden = kind === "none" || !state.model;
  if (select.hidden) return;
  const names = kind === "lost" ? state.model.arms : state.model.units.map((u) => u.name);
  for (const name of names) select.append(option(name, name));
}

async function replanJob() {
  if (!state.job) return;
  const body = { at: Number($("replan-at").value) };
  const kind = $("fault").value;
  if (kind === "lost") body.lost_arm = $("fault-name").value;
  if (kind === "stuck") body.stuck = $("fault-name").value;
  $("progress").textContent = "";
  const { status: code, data } = await api("POST", `/api/jobs/${state.job}/replan`, body);
  if (code !== 202) {
    status(data.error || `the server answered ${code}`);
    return;
  }
  follow(data);
}

// ---------------------------------------------------------------- wiring

document.addEventListener("DOMContentLoaded", () => {
  $("model").addEventListener("change", (e) => pickModel(e.target.value));
  $("upload").addEventListener("change", (e) => {
    if (e.target.files.length) upload(e.target.files[0]);
    e.target.value = "";
  });
  $("unit").addEventListener("change", fillActions);
  $("action").addEventListener("change", fillSpares);
  $("add-goal").addEventListener("click", addGoal);
  $("plan").addEventListener("click", plan);
  $("stop").addEventListener("click", stop);
  $("fault").addEventListener("change", fillFaultNames);
  $("replan").addEventListener("click", replanJob);
  $("gantt").addEventListener("click", pickTick);
  loadModels().catch((e) => status(`cannot reach the server: ${e}`));
});

// clearnav workbench: plain JS and one canvas, no framework, nothing loaded from elsewhere.
// World coordinates are metres in the map frame (x right, y up); the map image's row 0 is its top
// (the highest y), so the image is drawn upright and only toPx/toWorld know about the flip.
"use strict";

(() => {
  // Okabe-Ito: distinguishable with the common colour-vision deficiencies; yellow last (pale on white).
  const PALETTE = ["#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9", "#000000", "#F0E442"];
  const DEBOUNCE_MS = 150;
  const SHOW_PLANNING_AFTER_MS = 200;
  const SIM_SPEEDUP = 8; // simulated seconds per second of animation
  // The card shows these first, in this order; the rest of the schema's planning parameters go under
  // "More parameters". Which parameters exist, their ranges, defaults and help come from /api/schema.
  const PRIMARY = ["planner", "lambda", "robot_radius", "d_min", "penalty", "clearance", "smooth"];
  // Schema groups that belong to the simulator, not to a plan.
  const SIM_GROUP = /controller|simulat|sim\b|follow/i;

  const $ = (id) => document.getElementById(id);
  const canvas = $("map");
  const ctx = canvas.getContext("2d");

  const state = {
    schema: null,
    planParams: [], // specs sent with /api/plan, in schema order
    simParams: [],
    planners: {}, // name -> {name, penalty, heuristic, ...}
    controllers: {}, // name -> its parameter specs
    maps: [],
    map: null, // the chosen entry of /api/maps
    image: null,
    clearance: null,
    clearanceKey: "",
    zones: null, // the zones file's JSON, sent with each request
    view: { cx: 0, cy: 0, scale: 20 }, // centre (m) and pixels per metre
    start: null, // {x, y, yaw}
    goal: null,
    cards: [],
    nextCard: 1,
    sim: null, // {trajectory, radius, card, t0, frame}
  };

  // ---------- small helpers ----------

  function fmt(value, digits) {
    if (value === null || value === undefined) return "–";
    if (typeof value !== "number") return String(value);
    if (!Number.isFinite(value)) return value > 0 ? "∞" : value < 0 ? "−∞" : "–";
    return digits === 0 ? String(Math.round(value)) : value.toFixed(digits);
  }

  function round3(v) {
    return Math.round(v * 1000) / 1000;
  }

  async function api(path, options = {}) {
    let response;
    try {
      response = await fetch(path, options);
    } catch (err) {
      if (err.name === "AbortError") throw err;
      throw new Error("the server cannot be reached (is clearnav serve still running?)");
    }
    const type = response.headers.get("content-type") || "";
    const body = type.includes("json") ? await response.json() : await response.text();
    if (!response.ok) {
      let reason = body;
      if (body && typeof body === "object") {
        reason = body.error || body.detail || JSON.stringify(body);
        if (Array.isArray(reason)) reason = reason.map((d) => d.msg || JSON.stringify(d)).join("; ");
      }
      throw new Error(String(reason || response.statusText));
    }
    return body;
  }

  function setStatus(text) {
    $("status").textContent = text;
  }

  function showError(text) {
    const box = $("error");
    box.textContent = text || "";
    box.hidden = !text;
  }

  // Errors of the cards and of the last action; the box shows all current ones.
  const errors = new Map();
  function setError(key, text) {
    if (text) errors.set(key, text);
    else errors.delete(key);
    showError([...errors.values()].join("\n"));
  }

  // ---------- view: world <-> canvas ----------

  // +1 when y grows down the screen: maps whose image row 0 is cell row 0 (MovingAI, row0_at_top)
  // are shown as their files draw them; every other map has y up, like RViz.
  function ySign() {
    return state.map && state.map.row0_at_top ? 1 : -1;
  }

  function toPx(x, y) {
    const v = state.view;
    return [(x - v.cx) * v.scale + canvas.width / 2, canvas.height / 2 + ySign() * (y - v.cy) * v.scale];
  }

  function toWorld(px, py) {
    const v = state.view;
    return [(px - canvas.width / 2) / v.scale + v.cx, ySign() * (py - canvas.height / 2) / v.scale + v.cy];
  }

  // A heading (radians, counter-clockwise from +x in the map frame) as a screen direction.
  function screenDir(yaw) {
    return [Math.cos(yaw), ySign() * Math.sin(yaw)];
  }

  function mapExtent() {
    const m = state.map;
    const w = m.width * m.resolution_m;
    const h = m.height * m.resolution_m;
    return { x0: m.origin_m[0], y0: m.origin_m[1], w, h };
  }

  function fit() {
    if (!state.map) return;
    const e = mapExtent();
    state.view.cx = e.x0 + e.w / 2;
    state.view.cy = e.y0 + e.h / 2;
    state.view.scale = Math.min((canvas.width - 20) / e.w, (canvas.height - 20) / e.h);
    draw();
  }

  function zoomAt(px, py, factor) {
    const [wx, wy] = toWorld(px, py);
    state.view.scale = Math.min(Math.max(state.view.scale * factor, 0.5), 5000);
    // keep the world point under the cursor where it was
    const [nx, ny] = toPx(wx, wy);
    state.view.cx += (nx - px) / state.view.scale;
    state.view.cy += (ySign() * (ny - py)) / state.view.scale;
    draw();
  }

  function resize() {
    const box = $("canvas-box");
    const w = Math.max(200, Math.floor(box.clientWidth));
    const h = Math.max(200, Math.floor(box.clientHeight));
    if (canvas.width !== w || canvas.height !== h) {
      const had = canvas.width > 0 && state.map;
      canvas.width = w;
      canvas.height = h;
      if (had) draw();
      else fit();
    }
  }

  // ---------- drawing ----------

  function niceStep(metresPerTarget) {
    const p = Math.pow(10, Math.floor(Math.log10(metresPerTarget)));
    for (const k of [1, 2, 5, 10]) if (k * p >= metresPerTarget) return k * p;
    return 10 * p;
  }

  function drawGrid(e) {
    const step = niceStep(90 / state.view.scale);
    const [wx0, wy1] = toWorld(0, 0);
    const [wx1, wy0] = toWorld(canvas.width, canvas.height);
    ctx.save();
    ctx.strokeStyle = "rgba(0, 0, 0, 0.08)";
    ctx.fillStyle = "#555";
    ctx.font = "11px 'DejaVu Sans', sans-serif";
    ctx.lineWidth = 1;
    for (let x = Math.ceil(wx0 / step) * step; x <= wx1; x += step) {
      const [px] = toPx(x, 0);
      ctx.beginPath();
      ctx.moveTo(Math.round(px) + 0.5, 0);
      ctx.lineTo(Math.round(px) + 0.5, canvas.height);
      ctx.stroke();
      ctx.fillText(`${+x.toFixed(6)} m`, px + 3, canvas.height - 4);
    }
    const ya = Math.min(wy0, wy1);
    const yb = Math.max(wy0, wy1);
    for (let y = Math.ceil(ya / step) * step; y <= yb; y += step) {
      const [, py] = toPx(0, y);
      ctx.beginPath();
      ctx.moveTo(0, Math.round(py) + 0.5);
      ctx.lineTo(canvas.width, Math.round(py) + 0.5);
      ctx.stroke();
      ctx.fillText(`${+y.toFixed(6)} m`, 3, py - 3);
    }
    ctx.restore();
    void e;
  }

  function drawScaleBar() {
    const step = niceStep(100 / state.view.scale);
    const len = step * state.view.scale;
    const x = canvas.width - len - 16;
    const y = canvas.height - 18;
    ctx.save();
    ctx.fillStyle = "rgba(255, 255, 255, 0.85)";
    ctx.fillRect(x - 6, y - 18, len + 12, 26);
    ctx.strokeStyle = "#111";
    ctx.lineWidth = 2;
    ctx.beginPath();
    ctx.moveTo(x, y - 4);
    ctx.lineTo(x, y);
    ctx.lineTo(x + len, y);
    ctx.lineTo(x + len, y - 4);
    ctx.stroke();
    ctx.fillStyle = "#111";
    ctx.font = "12px 'DejaVu Sans', sans-serif";
    ctx.textAlign = "center";
    ctx.fillText(`${+step.toFixed(6)} m`, x + len / 2, y - 6);
    ctx.restore();
  }

  function drawPose(pose, label) {
    const [px, py] = toPx(pose.x, pose.y);
    ctx.save();
    ctx.lineWidth = 2;
    ctx.strokeStyle = "#111";
    ctx.fillStyle = label === "S" ? "#fff" : "#111";
    ctx.beginPath();
    ctx.arc(px, py, 8, 0, 2 * Math.PI);
    ctx.fill();
    ctx.stroke();
    if (pose.yaw !== null && pose.yaw !== undefined) {
      ctx.beginPath();
      ctx.moveTo(px, py);
      const [dx, dy] = screenDir(pose.yaw);
      ctx.lineTo(px + 18 * dx, py + 18 * dy);
      ctx.stroke();
    }
    ctx.fillStyle = label === "S" ? "#111" : "#fff";
    ctx.font = "bold 10px 'DejaVu Sans', sans-serif";
    ctx.textAlign = "center";
    ctx.textBaseline = "middle";
    ctx.fillText(label, px, py + 0.5);
    ctx.restore();
  }

  function drawPath(points, colour, width) {
    if (!points || points.length === 0) return;
    ctx.save();
    ctx.strokeStyle = colour;
    ctx.lineWidth = width;
    ctx.lineJoin = "round";
    ctx.lineCap = "round";
    ctx.beginPath();
    points.forEach(([x, y], i) => {
      const [px, py] = toPx(x, y);
      if (i === 0) ctx.moveTo(px, py);
      else ctx.lineTo(px, py);
    });
    ctx.stroke();
    ctx.restore();
  }

  // A start or goal the planner moved out of the robot's clearance floor: a dashed line from where
  // it was asked for (under the S or G marker) to where the path starts or ends (a dot in the card's
  // colour, drawn over the markers so that a short move still shows).
  function drawEscapes(escape, colour) {
    for (const e of Object.values(escape || {})) {
      const [ax, ay] = toPx(e.original_world[0], e.original_world[1]);
      const [bx, by] = toPx(e.world[0], e.world[1]);
      ctx.save();
      ctx.strokeStyle = colour;
      ctx.lineWidth = 2;
      ctx.setLineDash([4, 3]);
      ctx.beginPath();
      ctx.moveTo(ax, ay);
      ctx.lineTo(bx, by);
      ctx.stroke();
      ctx.setLineDash([]);
      ctx.fillStyle = colour;
      ctx.strokeStyle = "#fff";
      ctx.lineWidth = 1.5;
      ctx.beginPath();
      ctx.arc(bx, by, 4.5, 0, 2 * Math.PI);
      ctx.fill();
      ctx.stroke();
      ctx.restore();
    }
  }

  // The narrow passages a path goes through: each narrowest point circled, "N: width m" beside it,
  // blue where the robot fits and vermillion where it does not (the figures' colours).
  function drawBottlenecks(report) {
    if (!report) return;
    for (const c of report.crossings || []) {
      const [px, py] = toPx(c.world[0], c.world[1]);
      const colour = c.fits ? "#0072B2" : "#D55E00";
      ctx.save();
      ctx.strokeStyle = colour;
      ctx.lineWidth = 2;
      ctx.beginPath();
      ctx.arc(px, py, 7, 0, 2 * Math.PI);
      ctx.stroke();
      ctx.font = "bold 11px 'DejaVu Sans', sans-serif";
      ctx.textAlign = "left";
      ctx.textBaseline = "bottom";
      ctx.lineWidth = 3;
      ctx.strokeStyle = "#fff";
      const text = `${c.number}: ${c.width_m.toFixed(2)} m`;
      ctx.strokeText(text, px + 8, py - 4);
      ctx.fillStyle = colour;
      ctx.fillText(text, px + 8, py - 4);
      ctx.restore();
    }
  }

  // Keep-out zones outlined in red and hatched, speed zones tinted orange with their cap
  // (the answer's polygons; masks have no outline to draw).
  function zonePath(z) {
    ctx.beginPath();
    for (const ring of [z.polygon, ...(z.holes || [])]) {
      ring.forEach(([x, y], k) => {
        const [px, py] = toPx(x, y);
        if (k === 0) ctx.moveTo(px, py);
        else ctx.lineTo(px, py);
      });
      ctx.closePath();
    }
  }

  function hatch(colour) {
    const tile = document.createElement("canvas");
    tile.width = tile.height = 8;
    const t = tile.getContext("2d");
    t.strokeStyle = colour;
    t.lineWidth = 1.5;
    t.beginPath();
    t.moveTo(0, 8);
    t.lineTo(8, 0);
    t.stroke();
    return ctx.createPattern(tile, "repeat");
  }

  function drawZones(zones) {
    for (const z of zones || []) {
      if (!z.polygon) continue;
      ctx.save();
      zonePath(z);
      const keep = z.kind === "keepout";
      ctx.fillStyle = keep ? hatch("#d00000") : "rgba(240, 160, 0, 0.3)";
      ctx.fill("evenodd");
      ctx.strokeStyle = keep ? "#d00000" : "#f0a000";
      ctx.lineWidth = keep ? 2 : 1.5;
      if (!keep) ctx.setLineDash([6, 4]);
      ctx.stroke();
      const xs = z.polygon.map((p) => p[0]);
      const ys = z.polygon.map((p) => p[1]);
      const caps = [z.max_speed_m_s != null ? `${z.max_speed_m_s} m/s` : "",
        z.speed_percent != null ? `${z.speed_percent} %` : ""].filter(Boolean).join(" / ");
      const text = keep ? z.name : `${z.name ? z.name + ": " : ""}≤ ${caps}`;
      if (text) {
        const [px, py] = toPx((Math.min(...xs) + Math.max(...xs)) / 2, (Math.min(...ys) + Math.max(...ys)) / 2);
        ctx.font = "bold 11px 'DejaVu Sans', sans-serif";
        ctx.textAlign = "center";
        ctx.lineWidth = 3;
        ctx.setLineDash([]);
        ctx.strokeStyle = "#fff";
        ctx.strokeText(text, px, py);
        ctx.fillStyle = keep ? "#d00000" : "#202020";
        ctx.fillText(text, px, py);
      }
      ctx.restore();
    }
  }

  function drawRobot() {
    const sim = state.sim;
    if (!sim) return;
    const tr = sim.trajectory;
    const i = Math.min(sim.frame, tr.t_s.length - 1);
    const trace = [];
    for (let k = 0; k <= i; k++) trace.push([tr.x_m[k], tr.y_m[k]]);
    drawPath(trace, "rgba(0, 0, 0, 0.55)", 1.5);
    const [px, py] = toPx(tr.x_m[i], tr.y_m[i]);
    const r = Math.max(sim.radius * state.view.scale, 3);
    const yaw = tr.yaw_rad ? tr.yaw_rad[i] : 0;
    ctx.save();
    ctx.fillStyle = sim.colour;
    ctx.globalAlpha = 0.5;
    ctx.beginPath();
    ctx.arc(px, py, r, 0, 2 * Math.PI);
    ctx.fill();
    ctx.globalAlpha = 1;
    ctx.strokeStyle = "#111";
    ctx.lineWidth = 2;
    ctx.beginPath();
    ctx.arc(px, py, r, 0, 2 * Math.PI);
    ctx.stroke();
    ctx.beginPath();
    ctx.moveTo(px, py);
    const [dx, dy] = screenDir(yaw);
    ctx.lineTo(px + r * dx, py + r * dy);
    ctx.stroke();
    ctx.restore();
  }

  function draw() {
    ctx.setTransform(1, 0, 0, 1, 0, 0);
    ctx.fillStyle = "#e8e8e8";
    ctx.fillRect(0, 0, canvas.width, canvas.height);
    if (!state.map) return;
    const e = mapExtent();
    const [x0, y0] = toPx(e.x0, ySign() > 0 ? e.y0 : e.y0 + e.h); // the image's top-left corner
    const w = e.w * state.view.scale;
    const h = e.h * state.view.scale;
    ctx.imageSmoothingEnabled = false;
    if (state.image) ctx.drawImage(state.image, x0, y0, w, h);
    if ($("heatmap").checked && state.clearance) {
      ctx.globalAlpha = 0.75;
      ctx.drawImage(state.clearance, x0, y0, w, h);
      ctx.globalAlpha = 1;
    }
    ctx.strokeStyle = "#777";
    ctx.lineWidth = 1;
    ctx.strokeRect(x0, y0, w, h);
    drawGrid(e);
    const answered = state.cards.find((c) => c.result && c.result.zones);
    if (answered) drawZones(answered.result.zones);
    for (const card of state.cards) {
      if (!card.result) continue;
      if (card.result.smoothed) {
        // The grid path thin and faint underneath, the smoothed one (what a robot follows) on top.
        ctx.globalAlpha = 0.45;
        drawPath(card.result.path_world, card.colour, 2);
        ctx.globalAlpha = 1;
        drawPath(card.result.smoothed.path_world, card.colour, 3);
      } else if (card.result.path_world) {
        drawPath(card.result.path_world, card.colour, 3);
      }
      drawBottlenecks(card.result.bottlenecks);
    }
    drawRobot();
    if (state.start) drawPose(state.start, "S");
    if (state.goal) drawPose(state.goal, "G");
    for (const card of state.cards) if (card.result) drawEscapes(card.result.escape, card.colour);
    drawScaleBar();
  }

  // ---------- the schema and the cards ----------

  function groupsOf(schema) {
    if (Array.isArray(schema.groups)) return schema.groups;
    if (schema.groups && typeof schema.groups === "object") {
      return Object.entries(schema.groups).map(([name, params]) =>
        Array.isArray(params) ? { name, params } : { name, ...params },
      );
    }
    return [];
  }

  function loadSchema(schema) {
    state.schema = schema;
    state.planners = {};
    for (const p of schema.planners || []) state.planners[p.name] = p;
    const seen = new Set();
    for (const g of groupsOf(schema)) {
      const gname = g.name || g.title || "";
      for (const spec of g.params || g.parameters || []) {
        if (seen.has(spec.name)) continue;
        seen.add(spec.name);
        // the robot's radius shapes the plan; its speed and acceleration limits only the simulation
        const sim = SIM_GROUP.test(gname) || (/robot/i.test(gname) && spec.name !== "robot_radius");
        (sim ? state.simParams : state.planParams).push({ ...spec, group: gname });
      }
    }
    // "planner" may live in a group or only in the planners list
    if (!state.planParams.some((s) => s.name === "planner") && schema.planners) {
      state.planParams.unshift({
        name: "planner", kind: "str", default: schema.planners[0].name, unit: "",
        help: "search strategy", choices: schema.planners.map((p) => p.name),
      });
    }
    const controllerSelect = $("sim-controller");
    controllerSelect.textContent = "";
    const names = (schema.controllers || []).map((c) => (typeof c === "string" ? c : c.name));
    const spec = state.simParams.find((s) => s.name === "controller");
    for (const name of names) {
      const o = document.createElement("option");
      o.value = name;
      o.textContent = name;
      controllerSelect.append(o);
    }
    if (spec && spec.default) controllerSelect.value = spec.default;
    state.controllers = {};
    for (const c of schema.controllers || []) if (typeof c === "object") state.controllers[c.name] = c.params || [];
    buildSimParams();
  }

  // The simulation panel's parameters: the robot's limits and the simulation's from the schema's
  // groups, then the chosen controller's own (rebuilt when the controller changes).
  const simOwner = { key: "sim", values: {}, controls: {} };
  function buildSimParams() {
    const box = $("sim-params");
    box.textContent = "";
    simOwner.controls = {};
    const controller = $("sim-controller").value;
    const specs = [...state.simParams.filter((s) => s.name !== "controller"), ...(state.controllers[controller] || [])];
    simOwner.specs = specs;
    for (const spec of specs) {
      if (!(spec.name in simOwner.values)) simOwner.values[spec.name] = spec.default;
      box.append(makeControl(simOwner, spec, () => {}));
    }
  }

  function simParamsOf() {
    const params = {};
    for (const spec of simOwner.specs || []) {
      const v = simOwner.values[spec.name];
      if (v !== null && v !== undefined && v !== spec.default) params[spec.name] = v;
    }
    return params;
  }

  function plannerLabel(name) {
    return { "clearance-astar": "Clearance A*", astar: "A*", dijkstra: "Dijkstra", bfs: "BFS", gbfs: "Greedy best-first" }[name] || name;
  }

  function specHelp(spec) {
    let text = spec.help || "";
    if (spec.unit) text += ` [${spec.unit}]`;
    if (spec.min !== null && spec.min !== undefined) text += `, min ${spec.min}`;
    if (spec.max !== null && spec.max !== undefined && Math.abs(spec.max) < 1e9) text += `, max ${spec.max}`;
    if (spec.default !== null && spec.default !== undefined) text += `; default ${spec.default}`;
    else if (spec.nullable) text += "; empty = automatic";
    return text;
  }

  function labelText(spec) {
    const names = { lambda: "λ (clearance weight)", robot_radius: "robot radius", d_min: "d_min (clearance floor)",
      penalty: "penalty", clearance: "clearance metric", planner: "planner", smooth: "smoothing" };
    const base = names[spec.name] || spec.name.replace(/_/g, " ");
    return spec.unit ? `${base} (${spec.unit})` : base;
  }

  // One control per schema parameter: choices -> select, bool -> checkbox, λ -> slider + number,
  // other numbers -> number input (empty = the schema's "automatic" when nullable).
  // owner: {key (the test-id prefix), values, controls}; onChange(name) after each edit.
  function makeControl(owner, spec, onChange) {
    const id = `${owner.key}-${spec.name}`;
    const wrap = document.createElement("div");
    wrap.className = "field";
    wrap.dataset.param = spec.name;
    const label = document.createElement("label");
    label.htmlFor = id;
    label.textContent = labelText(spec);
    label.title = specHelp(spec);
    let input;
    const initial = owner.values[spec.name];
    if (spec.name === "planner" || (spec.choices && spec.choices.length)) {
      input = document.createElement("select");
      const choices = [...(spec.name === "planner" && Object.keys(state.planners).length
        ? Object.keys(state.planners) : spec.choices)];
      if (spec.nullable) choices.unshift(null);
      for (const c of choices) {
        const o = document.createElement("option");
        o.value = c === null ? "" : String(c);
        o.textContent = c === null ? "automatic" : spec.name === "planner" ? plannerLabel(c) : String(c);
        input.append(o);
      }
      input.value = initial === null || initial === undefined ? "" : String(initial);
    } else if (spec.kind === "bool") {
      input = document.createElement("input");
      input.type = "checkbox";
      input.checked = !!initial;
      wrap.append(input, label);
      wrap.classList.add("check");
    } else {
      input = document.createElement("input");
      input.type = "number";
      input.step = spec.kind === "int" ? "1" : "any";
      if (spec.min !== null && spec.min !== undefined) input.min = String(spec.min);
      if (spec.max !== null && spec.max !== undefined && Math.abs(spec.max) < 1e9) input.max = String(spec.max);
      input.value = initial === null || initial === undefined ? "" : String(initial);
      if (spec.nullable) input.placeholder = "automatic";
    }
    input.id = id;
    input.title = specHelp(spec);
    input.setAttribute("data-testid", id);
    if (spec.kind !== "bool") wrap.append(label, input);
    const read = () => {
      if (spec.kind === "bool") return input.checked;
      if (input.value === "") return spec.nullable ? null : spec.default;
      if (input.tagName === "SELECT") {
        const c = (spec.choices || []).find((v) => String(v) === input.value);
        return c === undefined ? input.value : c;
      }
      const n = Number(input.value);
      return spec.kind === "int" ? Math.round(n) : n;
    };
    input.addEventListener(input.tagName === "SELECT" || spec.kind === "bool" ? "change" : "input", () => {
      owner.values[spec.name] = read();
      if (slider) slider.value = input.value;
      onChange(spec.name);
    });
    let slider = null;
    if (spec.name === "lambda") {
      slider = document.createElement("input");
      slider.type = "range";
      slider.min = String(Math.max(spec.min ?? 0, 0));
      const hi = Math.min(spec.max ?? 64, Math.max(32, 4 * (spec.default || 0)));
      slider.max = String(hi);
      slider.step = "0.5";
      slider.value = input.value;
      slider.id = `${id}-slider`;
      slider.setAttribute("aria-label", `${labelText(spec)}, slider`);
      slider.setAttribute("data-testid", `${id}-slider`);
      slider.addEventListener("input", () => {
        input.value = slider.value;
        owner.values.lambda = Number(slider.value);
        onChange("lambda");
      });
      wrap.append(slider);
      wrap.classList.add("slider");
    }
    owner.controls[spec.name] = { input, slider, wrap, spec };
    return wrap;
  }

  function defaults() {
    const values = {};
    for (const spec of state.planParams) values[spec.name] = spec.default;
    if (state.map && state.map.robot_radius_m !== null && state.map.robot_radius_m !== undefined
        && "robot_radius" in values) {
      values.robot_radius = state.map.robot_radius_m;
    }
    return values;
  }

  function addCard(overrides = {}) {
    const id = state.nextCard++;
    const colour = PALETTE[(id - 1) % PALETTE.length];
    const card = { id, key: `card-${id}`, colour, values: { ...defaults(), ...overrides }, controls: {}, result: null,
      error: null, timer: null, abort: null, seq: 0, planningTimer: null };
    const node = $("card-template").content.firstElementChild.cloneNode(true);
    node.setAttribute("data-testid", `card-${id}`);
    node.dataset.state = "idle";
    node.style.setProperty("--card-colour", colour);
    node.querySelector(".swatch").style.background = colour;
    const fields = node.querySelector(".card-fields");
    const more = node.querySelector(".more-fields");
    const ordered = [...PRIMARY.map((n) => state.planParams.find((s) => s.name === n)).filter(Boolean),
      ...state.planParams.filter((s) => !PRIMARY.includes(s.name))];
    for (const spec of ordered) {
      (PRIMARY.includes(spec.name) ? fields : more).append(makeControl(card, spec, (n) => cardChanged(card, n)));
    }
    const remove = node.querySelector(".remove");
    remove.setAttribute("data-testid", `card-${id}-remove`);
    remove.addEventListener("click", () => removeCard(card));
    card.node = node;
    state.cards.push(card);
    $("cards").append(node);
    refreshCard(card);
    renderMetrics();
    renderSimCards();
    schedule(card, 0);
    return card;
  }

  function removeCard(card) {
    if (card.abort) card.abort.abort();
    clearTimeout(card.timer);
    card.scheduled = false;
    state.cards = state.cards.filter((c) => c !== card);
    card.node.remove();
    setError(`card-${card.id}`, null);
    renderMetrics();
    renderSimCards();
    draw();
  }

  // Parameters a planner does not take are disabled (and not sent): the registry says which.
  function takes(card, name) {
    const info = state.planners[card.values.planner];
    if (!info) return true;
    if (["lambda", "penalty"].includes(name)) return info.penalty !== false;
    if (name === "heuristic") return info.heuristic !== false;
    return true;
  }

  function refreshCard(card) {
    card.node.querySelector(".card-title").textContent = `${card.id}: ${plannerLabel(card.values.planner)}`;
    for (const [name, c] of Object.entries(card.controls)) {
      const on = takes(card, name);
      c.input.disabled = !on;
      if (c.slider) c.slider.disabled = !on;
      c.wrap.classList.toggle("off", !on);
    }
  }

  function cardChanged(card, name) {
    if (name === "planner") {
      refreshCard(card);
      renderSimCards();
    }
    if (["robot_radius", "clearance", "d_min"].includes(name) && card === state.cards[0]) loadClearance();
    schedule(card, DEBOUNCE_MS);
  }

  // The parameters of a card's request: the planner, and every other value that differs from the
  // schema's default and is taken by that planner (so a request reads like the command line would).
  function paramsOf(card) {
    const params = { planner: card.values.planner };
    for (const spec of state.planParams) {
      const name = spec.name;
      if (name === "planner" || !takes(card, name)) continue;
      const v = card.values[name];
      if (v === null || v === undefined) continue;
      if (v === spec.default && name !== "lambda") continue;
      params[name] = v;
    }
    return params;
  }

  function planRequest(card) {
    const request = {
      map: state.map.id,
      start: [state.start.x, state.start.y],
      goal: [state.goal.x, state.goal.y],
      params: paramsOf(card),
    };
    if (state.zones) request.zones = state.zones;
    return request;
  }

  // A zones file read in the page and sent with every request (the server keeps nothing).
  async function loadZones(event) {
    const file = event.target.files[0];
    if (!file) return;
    try {
      state.zones = JSON.parse(await file.text());
      setError("zones", null);
    } catch (err) {
      state.zones = null;
      setError("zones", `Zones file ${file.name}: not JSON (${err.message})`);
    }
    replanAll();
  }

  function schedule(card, delay) {
    clearTimeout(card.timer);
    card.scheduled = true;
    card.timer = setTimeout(() => {
      card.scheduled = false;
      replan(card);
    }, delay);
  }

  function replanAll(delay = 0) {
    for (const card of state.cards) schedule(card, delay);
  }

  function setCardState(card, st, text) {
    card.node.dataset.state = st;
    card.node.querySelector(".card-state").textContent = text;
  }

  function anyPlanning() {
    const busy = state.cards.filter((c) => c.node.dataset.state === "planning").length;
    setStatus(busy ? `planning… (${busy} of ${state.cards.length})` : "");
  }

  async function replan(card) {
    if (!state.map || !state.start || !state.goal) {
      setCardState(card, "idle", state.map ? "Click the map to place the start and the goal." : "");
      return;
    }
    if (card.abort) card.abort.abort();
    const abort = new AbortController();
    card.abort = abort;
    const seq = ++card.seq;
    const request = planRequest(card);
    card.request = request;
    card.node.dataset.state = "pending";
    clearTimeout(card.planningTimer);
    card.planningTimer = setTimeout(() => {
      if (card.seq === seq) {
        setCardState(card, "planning", "planning…");
        anyPlanning();
      }
    }, SHOW_PLANNING_AFTER_MS);
    try {
      const result = await api("api/plan", {
        method: "POST",
        headers: { "Content-Type": "application/json" },
        body: JSON.stringify(request),
        signal: abort.signal,
      });
      if (seq !== card.seq) return;
      card.result = result;
      card.error = null;
      const found = result.status === "found";
      const notes = [...escapeNotes(result), ...(found ? bottleneckNotes(result) : [])];
      setCardState(card, "done", [found ? "" : `No path: ${result.status.replace(/_/g, " ")}.`, ...notes]
        .filter(Boolean).join(" "));
      setError(`card-${card.id}`, null);
    } catch (err) {
      if (err.name === "AbortError" || seq !== card.seq) return;
      card.result = null;
      card.error = err.message;
      setCardState(card, "error", err.message);
      setError(`card-${card.id}`, `Planner ${card.id} (${plannerLabel(card.values.planner)}): ${err.message}`);
    } finally {
      if (seq === card.seq) {
        clearTimeout(card.planningTimer);
        anyPlanning();
      }
    }
    renderMetrics();
    draw();
  }

  // The card's own lines: where an endpoint was moved and why, and the passages on the path.
  function escapeNotes(result) {
    return Object.entries(result.escape || {}).map(([name, e]) => {
      const at = (p) => `(${p[0].toFixed(2)}, ${p[1].toFixed(2)})`;
      const what = name.charAt(0).toUpperCase() + name.slice(1);
      return `${what} moved ${e.moved_m.toFixed(2)} m from ${at(e.original_world)} to ${at(e.world)}: ${e.reason}.`;
    });
  }

  function bottleneckNotes(result) {
    const b = result.bottlenecks;
    if (!b) return [];
    const passages = (b.crossings || []).map((c) =>
      `${c.number}: ${c.width_m.toFixed(2)} m wide${c.fits ? "" : " (the robot does not fit)"}, the path keeps ${c.path_clearance_m.toFixed(3)} m`);
    const head = passages.length
      ? `Narrow passages on the path: ${passages.join("; ")}.`
      : `No passage narrower than ${b.max_width_m.toFixed(2)} m on the path.`;
    return [`${head} Tightest point: ${b.tightest.clearance_m.toFixed(3)} m to obstacle edges.`];
  }

  // ---------- results ----------

  const COLUMNS = [
    ["length_m", 3], ["min_clearance_m", 3], ["mean_clearance_m", 3], ["safe_pct", 1], ["expansions", 0], ["time_ms", 2],
  ];

  function renderMetrics() {
    const body = $("metrics-body");
    body.textContent = "";
    for (const card of state.cards) {
      const tr = document.createElement("tr");
      tr.setAttribute("data-testid", `metrics-${card.id}`);
      const th = document.createElement("th");
      th.scope = "row";
      const sw = document.createElement("span");
      sw.className = "swatch";
      sw.style.background = card.colour;
      sw.setAttribute("aria-hidden", "true");
      th.append(sw, `${card.id}: ${plannerLabel(card.values.planner)}`);
      tr.append(th);
      const status = document.createElement("td");
      status.dataset.key = "status";
      status.textContent = card.error ? "error" : card.result ? card.result.status.replace(/_/g, " ") : "–";
      tr.append(status);
      for (const [key, digits] of COLUMNS) {
        const td = document.createElement("td");
        td.dataset.key = key;
        const v = card.result && !card.error ? card.result[key] : null;
        if (v !== null && v !== undefined) td.dataset.value = String(v);
        td.textContent = fmt(v, digits);
        td.className = "num";
        tr.append(td);
      }
      body.append(tr);
    }
  }

  function renderSimCards() {
    const select = $("sim-card");
    const old = select.value;
    select.textContent = "";
    for (const card of state.cards) {
      const o = document.createElement("option");
      o.value = String(card.id);
      o.textContent = `${card.id}: ${plannerLabel(card.values.planner)}`;
      select.append(o);
    }
    if ([...select.options].some((o) => o.value === old)) select.value = old;
  }

  // ---------- simulation ----------

  async function simulateNow() {
    const card = state.cards.find((c) => String(c.id) === $("sim-card").value);
    const out = $("outcome");
    if (!card) {
      out.textContent = "Add a planner first.";
      return;
    }
    if (!state.start || !state.goal) {
      out.textContent = "Place the start and the goal first.";
      return;
    }
    const params = { ...paramsOf(card), ...simParamsOf(), controller: $("sim-controller").value };
    const start = [state.start.x, state.start.y];
    if (state.start.yaw !== null && state.start.yaw !== undefined) start.push(state.start.yaw);
    const request = { map: state.map.id, start, goal: [state.goal.x, state.goal.y], params };
    if (state.zones) request.zones = state.zones;
    out.textContent = "simulating…";
    out.dataset.state = "running";
    $("simulate").disabled = true;
    try {
      const r = await api("api/simulate", {
        method: "POST",
        headers: { "Content-Type": "application/json" },
        body: JSON.stringify(request),
      });
      setError("sim", null);
      const parts = [`${r.outcome}`];
      if (r.time_s !== undefined) parts.push(`after ${fmt(r.time_s, 1)} s`);
      if (r.length_m !== undefined) parts.push(`${fmt(r.length_m, 2)} m driven`);
      if (r.contacts !== undefined) parts.push(`${r.contacts} contact${r.contacts === 1 ? "" : "s"}`);
      if (r.min_clearance_m !== undefined) parts.push(`min clearance ${fmt(r.min_clearance_m, 3)} m`);
      out.textContent = `Outcome: ${parts.join(", ")} (${r.controller || params.controller}, planner ${card.id}).`;
      out.dataset.state = "done";
      out.dataset.outcome = r.outcome;
      if (r.trajectory && r.trajectory.t_s && r.trajectory.t_s.length) {
        const radius = r.robot_radius_m ?? card.values.robot_radius ?? 0.2;
        state.sim = { trajectory: r.trajectory, radius, colour: card.colour, frame: 0 };
        $("replay").disabled = false;
        animate();
      }
    } catch (err) {
      out.textContent = `Simulation failed: ${err.message}`;
      out.dataset.state = "error";
      setError("sim", `Simulation: ${err.message}`);
    } finally {
      $("simulate").disabled = false;
    }
  }

  function animate() {
    const sim = state.sim;
    if (!sim) return;
    const t = sim.trajectory.t_s;
    const begin = performance.now();
    const token = {};
    sim.token = token;
    const step = (now) => {
      if (state.sim !== sim || sim.token !== token) return;
      const simTime = t[0] + ((now - begin) / 1000) * SIM_SPEEDUP;
      while (sim.frame < t.length - 1 && t[sim.frame + 1] <= simTime) sim.frame++;
      draw();
      if (sim.frame < t.length - 1) requestAnimationFrame(step);
    };
    sim.frame = 0;
    requestAnimationFrame(step);
  }

  // ---------- maps ----------

  function loadImage(url) {
    return new Promise((resolve, reject) => {
      const img = new Image();
      img.onload = () => resolve(img);
      img.onerror = () => reject(new Error(`the image ${url} did not load`));
      img.src = url;
    });
  }

  function mapUrl(entry, what) {
    return `api/maps/${encodeURIComponent(entry.id)}/${what}`;
  }

  async function loadClearance() {
    if (!state.map || !$("heatmap").checked) return;
    const card = state.cards[0];
    const q = new URLSearchParams();
    if (card) {
      if (card.values.robot_radius !== undefined && card.values.robot_radius !== null) q.set("robot_radius", card.values.robot_radius);
      if (card.values.clearance) q.set("clearance", card.values.clearance);
    }
    const key = `${state.map.id}?${q}`;
    if (key === state.clearanceKey && state.clearance) {
      draw();
      return;
    }
    try {
      const img = await loadImage(`${mapUrl(state.map, "clearance.png")}?${q}`);
      state.clearance = img;
      state.clearanceKey = key;
      setError("heatmap", null);
    } catch (err) {
      setError("heatmap", `Clearance heat map: ${err.message}`);
    }
    draw();
  }

  function setPoseInputs() {
    const put = (id, v) => { $(id).value = v === null || v === undefined ? "" : String(v); };
    put("start-x", state.start && state.start.x);
    put("start-y", state.start && state.start.y);
    put("start-yaw", state.start && state.start.yaw !== null && state.start.yaw !== undefined
      ? Math.round((state.start.yaw * 180) / Math.PI) : null);
    put("goal-x", state.goal && state.goal.x);
    put("goal-y", state.goal && state.goal.y);
  }

  function useSuggested() {
    const s = state.map && state.map.suggested;
    if (!s) return false;
    const yaw = s.start.length > 2 ? s.start[2] : null;
    state.start = { x: s.start[0], y: s.start[1], yaw };
    state.goal = { x: s.goal[0], y: s.goal[1], yaw: null };
    setPoseInputs();
    $("place-start").checked = true;
    replanAll();
    draw();
    return true;
  }

  async function selectMap(id) {
    const entry = state.maps.find((m) => String(m.id) === String(id));
    if (!entry) return;
    state.map = entry;
    state.image = null;
    state.clearance = null;
    state.clearanceKey = "";
    state.sim = null;
    state.start = null;
    state.goal = null;
    for (const card of state.cards) {
      card.result = null;
      card.error = null;
      setError(`card-${card.id}`, null);
      if (entry.robot_radius_m !== null && entry.robot_radius_m !== undefined && card.controls.robot_radius) {
        card.values.robot_radius = entry.robot_radius_m;
        card.controls.robot_radius.input.value = String(entry.robot_radius_m);
      }
    }
    setPoseInputs();
    $("map-select").value = String(entry.id);
    $("outcome").textContent = "";
    $("suggested").disabled = !entry.suggested;
    setStatus(`loading ${entry.name}…`);
    try {
      state.image = await loadImage(mapUrl(entry, "image.png"));
      setError("map", null);
    } catch (err) {
      setError("map", `Map ${entry.name}: ${err.message}`);
    }
    setStatus(`${entry.name}: ${entry.width} × ${entry.height} cells, ${entry.resolution_m} m per cell`);
    canvas.dataset.map = String(entry.id);
    fit();
    if (!useSuggested()) replanAll();
    renderMetrics();
    loadClearance();
  }

  function fillMapSelect() {
    const select = $("map-select");
    select.textContent = "";
    for (const m of state.maps) {
      const o = document.createElement("option");
      o.value = String(m.id);
      o.textContent = m.source && m.source !== "built-in" && !String(m.source).startsWith("built") ? `${m.name} (${m.source})` : m.name;
      select.append(o);
    }
  }

  async function upload(event) {
    event.preventDefault();
    const files = $("upload-files").files;
    if (!files.length) {
      setError("upload", "Upload: choose the map's files first.");
      return;
    }
    const form = new FormData();
    for (const f of files) form.append("files", f, f.name);
    const res = $("upload-resolution").value;
    if (res !== "") form.append("resolution_m", res);
    setStatus("uploading…");
    try {
      const entry = await api("api/maps", { method: "POST", body: form });
      setError("upload", null);
      $("upload-form").closest("details").open = false;
      state.maps = state.maps.filter((m) => m.id !== entry.id).concat([entry]);
      fillMapSelect();
      await selectMap(entry.id);
      setStatus(`uploaded ${entry.name}: ${entry.width} × ${entry.height} cells, ${entry.resolution_m} m per cell`);
    } catch (err) {
      setStatus("");
      setError("upload", `Upload refused: ${err.message}`);
    }
  }

  // ---------- pointer and keyboard ----------

  function eventPx(e) {
    const r = canvas.getBoundingClientRect();
    return [((e.clientX - r.left) * canvas.width) / r.width, ((e.clientY - r.top) * canvas.height) / r.height];
  }

  function placing() {
    return $("place-goal").checked ? "goal" : "start";
  }

  function place(which, x, y, yaw) {
    const pose = { x: round3(x), y: round3(y), yaw: yaw === null ? null : round3(yaw) };
    if (which === "start") {
      state.start = pose;
      $("place-goal").checked = true;
    } else {
      pose.yaw = null; // the planner and the simulator take a goal position only
      state.goal = pose;
    }
    setPoseInputs();
    state.sim = null;
    replanAll();
    draw();
  }

  let drag = null;
  canvas.addEventListener("mousedown", (e) => {
    const [px, py] = eventPx(e);
    const pan = e.button === 1 || (e.button === 0 && (e.shiftKey || e.ctrlKey || e.altKey || e.metaKey));
    if (e.button !== 0 && !pan) return;
    e.preventDefault();
    canvas.focus();
    drag = { pan, px, py, cx: state.view.cx, cy: state.view.cy, moved: false };
  });
  window.addEventListener("mousemove", (e) => {
    const [px, py] = eventPx(e);
    if (state.map) {
      const [x, y] = toWorld(px, py);
      $("cursor").textContent = `x ${x.toFixed(2)} m, y ${y.toFixed(2)} m`;
    }
    if (!drag) return;
    if (Math.hypot(px - drag.px, py - drag.py) > 5) drag.moved = true;
    if (drag.pan) {
      state.view.cx = drag.cx - (px - drag.px) / state.view.scale;
      state.view.cy = drag.cy + (ySign() * -(py - drag.py)) / state.view.scale;
      draw();
    }
  });
  window.addEventListener("mouseup", (e) => {
    if (!drag) return;
    const d = drag;
    drag = null;
    if (d.pan || !state.map) return;
    const [px, py] = eventPx(e);
    const [x, y] = toWorld(d.px, d.py);
    const yaw = d.moved ? Math.atan2(ySign() * (py - d.py), px - d.px) : null;
    place(placing(), x, y, yaw);
  });
  canvas.addEventListener("auxclick", (e) => e.preventDefault());
  canvas.addEventListener("wheel", (e) => {
    e.preventDefault();
    const [px, py] = eventPx(e);
    zoomAt(px, py, Math.exp(-e.deltaY * 0.0015));
  }, { passive: false });
  canvas.addEventListener("keydown", (e) => {
    const step = 60 / state.view.scale;
    const keys = {
      ArrowLeft: () => { state.view.cx -= step; },
      ArrowRight: () => { state.view.cx += step; },
      ArrowUp: () => { state.view.cy -= ySign() * step; },
      ArrowDown: () => { state.view.cy += ySign() * step; },
      "+": () => zoomAt(canvas.width / 2, canvas.height / 2, 1.25),
      "=": () => zoomAt(canvas.width / 2, canvas.height / 2, 1.25),
      "-": () => zoomAt(canvas.width / 2, canvas.height / 2, 0.8),
      0: () => fit(),
    };
    const f = keys[e.key];
    if (f) {
      e.preventDefault();
      f();
      draw();
    }
  });

  function poseFromInputs() {
    const num = (id) => ($(id).value === "" ? null : Number($(id).value));
    const sx = num("start-x"), sy = num("start-y"), yawDeg = num("start-yaw");
    const gx = num("goal-x"), gy = num("goal-y");
    state.start = sx === null || sy === null ? null : { x: sx, y: sy, yaw: yawDeg === null ? null : (yawDeg * Math.PI) / 180 };
    state.goal = gx === null || gy === null ? null : { x: gx, y: gy, yaw: null };
    state.sim = null;
    replanAll(DEBOUNCE_MS);
    draw();
  }

  // ---------- start-up ----------

  async function init() {
    for (const id of ["start-x", "start-y", "start-yaw", "goal-x", "goal-y"]) $(id).addEventListener("input", poseFromInputs);
    $("map-select").addEventListener("change", (e) => selectMap(e.target.value));
    $("heatmap").addEventListener("change", () => ($("heatmap").checked ? loadClearance() : draw()));
    $("zones-file").addEventListener("change", loadZones);
    $("zones-clear").addEventListener("click", () => {
      state.zones = null;
      $("zones-file").value = "";
      replanAll();
    });
    $("upload-form").addEventListener("submit", upload);
    $("add-card").addEventListener("click", () => addCard());
    $("simulate").addEventListener("click", simulateNow);
    $("sim-controller").addEventListener("change", buildSimParams);
    $("replay").addEventListener("click", animate);
    $("suggested").addEventListener("click", useSuggested);
    $("fit").addEventListener("click", fit);
    new ResizeObserver(resize).observe($("canvas-box"));
    resize();
    setStatus("loading…");
    try {
      const [schema, maps] = await Promise.all([api("api/schema"), api("api/maps")]);
      loadSchema(schema);
      state.maps = maps;
      fillMapSelect();
      const params = new URLSearchParams(location.search);
      const first = maps.find((m) => String(m.id) === params.get("map")) || maps[0];
      addCard();
      if (first) await selectMap(first.id);
      document.body.dataset.ready = "true";
    } catch (err) {
      setStatus("");
      setError("init", `The workbench could not start: ${err.message}`);
    }
  }

  // For tests and the console: where a world point is on the canvas bitmap, the cards' last requests.
  window.clearnav = {
    state,
    worldToCanvas: (x, y) => toPx(x, y),
    request: (id) => {
      const card = state.cards.find((c) => c.id === id);
      return card ? card.request : null;
    },
    addCard,
    selectMap,
    // true when no card waits for its debounce or for the server
    settled: () => state.cards.every((c) => !c.scheduled && !["pending", "planning"].includes(c.node.dataset.state)),
  };

  init();
})();

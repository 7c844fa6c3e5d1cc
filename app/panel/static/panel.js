// The operator panel: the cell's state and events from /api/stream (server-sent events), the
// commands posted to /api/cmd/<verb>, the camera's newest frame from /api/camera/<device>.jpg.
"use strict";

const $ = (id) => document.getElementById(id);
const text = (el, s) => { el.textContent = s; };

function orderLine(line) {
  if ("item" in line) {
    return `${line.placed}/${line.count} ${line.item} → ${line.target}` +
      (line.not_done ? ` (${line.not_done} not done)` : "");
  }
  let how = line.outcome || "to do";
  if (line.failed_in) how += ` in ${line.failed_in}: ${line.reason}`;
  return `${line.object} on the ${line.plane}: ${how}`;
}

function showState(s) {
  text($("cell-id"), s.cell_id || "");
  const badge = $("cell-state");
  text(badge, s.state);
  badge.className = "badge " + String(s.state).split("_")[0];
  text($("task-state"), s.task_state ? `task: ${s.task_state}` : "");
  $("pause-requested").hidden = !s.pause_requested;
  $("fault-box").hidden = !s.fault;
  text($("fault"), s.fault || "");
  text($("run-id"), s.run_id ? `run ${s.run_id}` : "no order");
  const order = $("order");
  order.replaceChildren(...(s.order || []).map((line) => {
    const li = document.createElement("li");
    text(li, orderLine(line));
    return li;
  }));
  const last = s.last_summary;
  const stock = Object.entries(s.stock || {}).map(([name, f]) => `${name} ${f.count} ${f.item}`);
  text($("stock"), stock.length ? `stock: ${stock.join(", ")}` : "");
  text($("last-summary"), last ? `last order ${last.run_id}: ${last.success ? "DONE" : "NOT DONE"} (${last.final_state})` : "");
  const rows = Object.entries(s.devices || {}).map(([name, d]) => {
    const tr = document.createElement("tr");
    const health = !d.present ? "not present" : (d.error || "ok");
    tr.innerHTML = "<td></td><td></td>";
    text(tr.children[0], name);
    text(tr.children[1], health);
    tr.children[1].className = d.present && !d.error ? "good" : "bad";
    tr.id = `device-${name}`;
    return tr;
  });
  $("devices").tBodies[0].replaceChildren(...rows);
  showGate(s.waiting);
}

function showGate(w) {
  $("gate").hidden = !w;
  if (!w) return;
  text($("gate-question"), `${w.state}: take "${w.outcome}"?`);
  const confirm = document.createElement("button");
  text(confirm, `Confirm ${w.outcome}`);
  confirm.onclick = () => command("confirm", {});
  const others = (w.allowed || []).filter((o) => o !== w.outcome).map((o) => {
    const b = document.createElement("button");
    text(b, `Override: ${o}`);
    b.onclick = () => command("confirm", { override: o });
    return b;
  });
  $("gate-buttons").replaceChildren(confirm, ...others);
}

function showEvent(e) {
  const li = document.createElement("li");
  const t = typeof e.sim_time_s === "number" ? `[${e.sim_time_s.toFixed(2)} s] ` : "";
  const skip = new Set(["seq", "wall_time", "kind", "sim_time_s"]);
  const fields = Object.entries(e).filter(([k]) => !skip.has(k)).map(([k, v]) => `${k}=${JSON.stringify(v)}`);
  text(li, `${t}${e.kind} ${fields.join(" ")}`);
  const list = $("events");
  list.prepend(li);
  while (list.children.length > 300) list.lastChild.remove();
}

async function command(verb, body) {
  const reply = $("reply");
  text(reply, `${verb}…`);
  reply.className = "reply";
  try {
    const res = await fetch(`/api/cmd/${verb}`, {
      method: "POST", headers: { "Content-Type": "application/json" }, body: JSON.stringify(body || {}),
    });
    const r = await res.json();
    if (r.ok) {
      text(reply, `ok: ${verb}` + (r.run_id ? ` (run ${r.run_id})` : ""));
      reply.className = "reply ok";
    } else {
      text(reply, `refused: ${r.error}`);
      reply.className = "reply refused";
    }
    if (r.state) showState(r.state);
  } catch (err) {
    text(reply, `refused: the panel did not answer (${err})`);
    reply.className = "reply refused";
  }
}

function connect() {
  const source = new EventSource("/api/stream");
  source.addEventListener("open", () => { text($("link"), "live"); $("link").className = "link up"; });
  source.addEventListener("error", () => { text($("link"), "no stream (retrying)"); $("link").className = "link down"; });
  source.addEventListener("state", (m) => showState(JSON.parse(m.data)));
  source.addEventListener("event", (m) => showEvent(JSON.parse(m.data)));
}

async function refreshCameras() {
  try {
    const names = await (await fetch("/api/cameras")).json();
    const box = $("cameras");
    if (!names.length) return;
    for (const name of names) {
      let img = document.getElementById(`camera-${name}`);
      if (!img) {
        if (!box.querySelector("img")) box.replaceChildren();
        img = document.createElement("img");
        img.id = `camera-${name}`;
        img.alt = name;
        box.append(img);
      }
      img.src = `/api/camera/${name}.jpg?t=${Date.now()}`;
    }
  } catch (err) { /* the next refresh tries again */ }
}

document.querySelectorAll("button[data-verb]").forEach((b) => { b.onclick = () => command(b.dataset.verb, {}); });
$("estop").onclick = () => command("estop", {});
$("btn-start").onclick = () => command("start", { order_yaml: $("order-text").value });
$("btn-start-resume").onclick = () => command("start", { resume: $("resume-run").value });
$("order-file").onchange = async (ev) => {
  const f = ev.target.files[0];
  if (f) $("order-text").value = await f.text();
};
connect();
setInterval(refreshCameras, 500);

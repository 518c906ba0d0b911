// The page of qaview-serve: submit questions, follow the robot through Server-Sent Events,
// refresh the map, show the answer: the verdict, the answer image and the evidence strip. Plain
// JavaScript, no build step, no CDN.
"use strict";

const $ = (id) => document.getElementById(id);
let stream = null;  // the EventSource of the question being followed

function setMessage(text, isError) {
  $("message").textContent = text;
  $("message").className = isError ? "error" : "";
}

function headers() {
  const h = { "Content-Type": "application/json" };
  const token = $("token").value.trim();
  if (token) h["Authorization"] = "Bearer " + token;
  return h;
}

function refreshMap() {
  $("map").src = "/api/map.png?t=" + Date.now();
}

function clock(unixSeconds) {
  return new Date(unixSeconds * 1000).toLocaleTimeString();
}

// The verdict line (yes / no / cannot tell, or why it was not checked), P(present) and the
// reason, and the evidence strip: every image taken while looking, boxes drawn, the decisive one
// framed. Returns the URL of the picture to show as the answer (the decisive one), if any.
function showVerdict(q) {
  const line = $("answer-line"), detail = $("answer-detail"), strip = $("evidence-strip");
  strip.textContent = "";
  const v = q.verdict;
  line.hidden = detail.hidden = !v;
  $("evidence").hidden = !v || !q.evidence.length;
  if (!v) return null;
  line.textContent = q.answer;
  line.className = "verdict " + v;
  const parts = [];
  if (q.p_present !== null) parts.push(`P(present) = ${q.p_present.toFixed(3)}`);
  if (q.verdict_reason) parts.push(q.verdict_reason);
  detail.textContent = parts.join(" · ");
  let decisive = null;
  for (const e of q.evidence) {
    const li = document.createElement("li");
    li.className = "evidence-item" + (e.decisive ? " decisive" : "");
    const found = e.detections.map((d) => `${d.target} ${d.confidence.toFixed(2)}`).join(", ");
    const text = `${e.index + 1}: ` + (e.viewpoint_id >= 0 ? `viewpoint ${e.viewpoint_id}` : "re-framed") +
      `, t = ${e.time_s.toFixed(1)} s, ${(100 * e.field_mass).toFixed(0)} % of the field` +
      (found ? `, ${found}` : ", nothing detected");
    if (e.image_url) {
      const b = document.createElement("button");
      b.type = "button";
      b.title = "show this image above";
      const img = document.createElement("img");
      img.src = e.image_url;
      img.alt = `evidence image ${e.index + 1}` + (found ? `: ${found}` : "");
      img.loading = "lazy";
      b.appendChild(img);
      b.onclick = () => { $("answer-image").src = e.image_url; };
      li.appendChild(b);
      if (e.decisive) decisive = e.image_url;
    }
    const caption = document.createElement("span");
    caption.className = "evidence-caption";
    caption.textContent = text;
    li.appendChild(caption);
    if (e.decisive) {
      const badge = document.createElement("strong");
      badge.className = "badge";
      badge.textContent = "decisive";
      li.appendChild(badge);
    }
    strip.appendChild(li);
  }
  return decisive;
}

function showAnswer(q) {
  const img = $("answer-image");
  const decisive = showVerdict(q);
  if (!q.image_url && !decisive) {
    img.hidden = true;
    $("answer-caption").textContent = `“${q.text}”: ${q.status}${q.reason ? ": " + q.reason : ""}`;
    return;
  }
  img.src = decisive || q.image_url;
  img.hidden = false;
  const v = q.best
    ? ` from viewpoint ${q.best.viewpoint_id} (x ${q.best.x.toFixed(2)} m, y ${q.best.y.toFixed(2)} m,` +
      ` heading ${(q.best.theta * 180 / Math.PI).toFixed(0)}°), score ${q.best.score.toFixed(3)}`
    : "";
  const when = q.finished_at ? ` at ${clock(q.finished_at)}` : "";
  const source = q.from_memory ? " (from memory)" : ` (robot clock t = ${Number(q.image_stamp).toFixed(1)} s)`;
  $("answer-caption").textContent = `“${q.text}”: image taken${when}${source}${v}.`;
}

// The events a person follows, and how each reads; the others (depth frames, movement, v*
// re-estimated) only move the robot on the map.
const LISTED = {
  started: "started",
  goal_sent: "goal chosen",
  navigation_failed: "could not get there",
  arrived: "arrived",
  image_captured: "image taken",
  looked: "looked",
  finished: "finished",
};
let lastMapRefresh = 0;

function addEvent(e) {
  const now = Date.now();
  if (now - lastMapRefresh > 500) {  // movement shows on the map, at most twice a second
    lastMapRefresh = now;
    refreshMap();
  }
  const label = LISTED[e.kind];
  if (!label) return;
  const li = document.createElement("li");
  li.dataset.kind = e.kind;
  let text = `t = ${e.time.toFixed(1)} s ${label}`;
  if (e.viewpoint && e.kind !== "finished") text += ` (viewpoint ${e.viewpoint.viewpoint_id})`;
  if (e.message) text += `: ${e.message}`;
  li.textContent = text;
  $("events").appendChild(li);
  $("events").scrollTop = $("events").scrollHeight;
}

async function showQuestion(id) {
  const r = await fetch(`/api/questions/${id}`);
  if (!r.ok) return;
  const q = await r.json();
  showAnswer(q);
  const bad = q.status === "failed" || q.status === "no_memory";
  setMessage(`Question ${id} ${q.status.replace("_", " ")}${bad || q.status === "cancelled" ? ": " + q.reason : "."}`, bad);
}

function follow(id) {
  if (stream) stream.close();
  $("events").textContent = "";
  stream = new EventSource(`/api/questions/${id}/events`);
  stream.onmessage = (m) => {
    const e = JSON.parse(m.data);
    addEvent(e);
    if (e.kind === "started" || e.kind === "goal_sent") setMessage(`Question ${id}: the robot is driving.`, false);
  };
  stream.addEventListener("end", async () => {
    stream.close();
    stream = null;
    await showQuestion(id);
    refreshMap();
    refreshList();
    refreshRobot();
  });
}

async function refreshList() {
  const r = await fetch("/api/questions?limit=20");
  if (!r.ok) return;
  const { questions } = await r.json();
  const ul = $("questions");
  ul.textContent = "";
  for (const q of questions) {
    const li = document.createElement("li");
    li.dataset.id = q.id;
    const s = document.createElement("span");
    s.className = "status " + q.status;
    s.textContent = q.status.replace("_", " ") + (q.position ? ` #${q.position}` : "");
    li.appendChild(s);
    const label = q.text || (q.descriptor ? `${q.descriptor.target} in ${q.descriptor.location}` : "");
    li.appendChild(document.createTextNode(label + (q.asker ? ` (${q.asker})` : "")));
    if (q.image_url) {
      const b = document.createElement("button");
      b.textContent = "show";
      b.onclick = () => showAnswer(q);
      li.appendChild(b);
    }
    if (q.status === "queued" || q.status === "driving") {
      const b = document.createElement("button");
      b.textContent = "cancel";
      b.onclick = () => fetch(`/api/questions/${q.id}`, { method: "DELETE", headers: headers() }).then(refreshList);
      li.appendChild(b);
    }
    ul.appendChild(li);
  }
}

async function refreshRobot() {
  try {
    const r = await fetch("/api/robot");
    if (!r.ok) throw new Error(r.status);
    const robot = await r.json();
    $("token-row").hidden = !robot.token_required;
    // The question it drives for is named to the one who asked it only.
    $("robot-status").textContent = robot.status === "driving"
      ? (robot.question ? `driving: ${robot.question.text}` : "driving for someone else's question")
      : robot.waiting ? "busy" : "idle";
  } catch (e) {
    $("robot-status").textContent = "server unreachable";
  }
}

async function submit(event) {
  event.preventDefault();
  const text = $("question").value.trim();
  const asker = $("asker").value.trim();
  localStorage.setItem("qaview-asker", asker);
  $("alternatives").textContent = "";
  const r = await fetch("/api/questions", {
    method: "POST",
    headers: headers(),
    body: JSON.stringify(asker ? { text, asker } : { text }),
  });
  const body = await r.json().catch(() => ({}));
  if (r.status === 202) {
    setMessage(`Question ${body.id} queued (position ${body.position}).`, false);
    follow(body.id);
  } else if (r.status === 200) {  // answered at once (past tense)
    showAnswer(body);
    setMessage(`${body.status.replace("_", " ")}: ${body.reason}`, body.status !== "answered");
  } else {
    if (r.status === 401) $("token-row").hidden = false;
    const wait = r.headers.get("Retry-After");
    setMessage((body.reason || body.error || `error ${r.status}`) + (wait ? ` (retry in ${wait} s)` : ""), true);
    for (const alt of body.questions || []) {
      const li = document.createElement("li");
      const b = document.createElement("button");
      b.textContent = alt.text;
      b.onclick = () => { $("question").value = alt.text; };
      li.appendChild(b);
      $("alternatives").appendChild(li);
    }
  }
  refreshList();
}

$("ask-form").addEventListener("submit", submit);
$("asker").value = localStorage.getItem("qaview-asker") || "";
refreshList();
refreshRobot();
setInterval(refreshRobot, 2000);
setInterval(refreshList, 3000);
setInterval(refreshMap, 3000);

// The page of qaview-serve: submit questions, follow the robot through Server-Sent Events,
// refresh the map, show the answer image. Plain JavaScript, no build step, no CDN.
"use strict";

const $ = (id) => document.getElementById(id);
let stream = null;      // the EventSource of the question being followed
let followed = null;    // its id

function setMessage(text, isError) {
  $("message").textContent = text;
  $("message").className = isError ? "error" : "";
}

function refreshMap() {
  $("map").src = "/api/map.png?t=" + Date.now();
}

function showAnswer(q) {
  if (!q.image_url) return;
  const img = $("answer-image");
  img.src = q.image_url + "?t=" + q.id;
  img.hidden = false;
  const v = q.best ? ` at viewpoint ${q.best.viewpoint_id} (x ${q.best.x.toFixed(2)} m, y ${q.best.y.toFixed(2)} m), score ${q.best.score.toFixed(3)}` : "";
  $("answer-caption").textContent = `“${q.text}”: image taken at t = ${Number(q.image_stamp).toFixed(1)} s${v}.`;
}

function addEvent(e) {
  if (e.kind === "frame_integrated") return;  // counted, not listed
  const li = document.createElement("li");
  let text = `t = ${e.time.toFixed(1)} s ${e.kind.replace(/_/g, " ")}`;
  if (e.viewpoint) text += ` (viewpoint ${e.viewpoint.viewpoint_id}, score ${e.viewpoint.score.toFixed(3)})`;
  if (e.message) text += `: ${e.message}`;
  li.textContent = text;
  $("events").appendChild(li);
  $("events").scrollTop = $("events").scrollHeight;
  refreshMap();
}

function follow(id) {
  if (stream) stream.close();
  followed = id;
  $("events").textContent = "";
  stream = new EventSource(`/api/questions/${id}/events`);
  stream.onmessage = (m) => addEvent(JSON.parse(m.data));
  stream.addEventListener("end", async () => {
    stream.close();
    stream = null;
    const q = await (await fetch(`/api/questions/${id}`)).json();
    if (q.status === "answered") showAnswer(q);
    else setMessage(`Question ${id} ${q.status}: ${q.reason}`, q.status !== "cancelled");
    refreshMap();
    refreshList();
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
    s.textContent = q.status + (q.position ? ` #${q.position}` : "");
    li.appendChild(s);
    li.appendChild(document.createTextNode(q.text || (q.descriptor ? `${q.descriptor.target} in ${q.descriptor.location}` : "")));
    if (q.image_url) {
      const a = document.createElement("a");
      a.href = q.image_url;
      a.textContent = " image";
      li.appendChild(a);
    }
    if (q.status === "queued" || q.status === "driving") {
      const b = document.createElement("button");
      b.textContent = "cancel";
      b.onclick = () => fetch(`/api/questions/${q.id}`, { method: "DELETE" }).then(refreshList);
      li.appendChild(b);
    }
    ul.appendChild(li);
  }
}

async function refreshRobot() {
  const r = await fetch("/api/robot");
  if (!r.ok) return;
  const robot = await r.json();
  $("robot-status").textContent = robot.status === "driving" ? `(driving: ${robot.question.text})` : "(idle)";
}

async function submit(event) {
  event.preventDefault();
  const text = $("question").value.trim();
  const asker = $("asker").value.trim();
  localStorage.setItem("qaview-asker", asker);
  $("alternatives").textContent = "";
  const r = await fetch("/api/questions", {
    method: "POST",
    headers: { "Content-Type": "application/json" },
    body: JSON.stringify(asker ? { text, asker } : { text }),
  });
  const body = await r.json();
  if (r.status === 202) {
    setMessage(`Question ${body.id} queued (position ${body.position}).`, false);
    follow(body.id);
  } else if (r.status === 200) {  // answered at once (past tense)
    if (body.status === "answered") showAnswer(body);
    setMessage(`${body.status}: ${body.reason}`, body.status !== "answered");
  } else {
    setMessage(body.reason || body.error || `error ${r.status}`, true);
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

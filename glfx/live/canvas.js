// glfx.live front end (an anywidget module): shows the frames the kernel renders and sends
// the mouse back. Flow control: at most one camera message is in flight; motion that happens
// meanwhile is accumulated and sent with the next one, when the frame it caused has arrived
// (so nothing queues up however slow the rung). The split view's divider moves here, without
// the kernel. Each frame drawn is logged in window.__glfx_live (seq, time, size) for the tests
// and the latency benchmark.

function render({ model, el }) {
  const root = document.createElement("div");
  root.className = "glfx-live-view";
  const canvas = document.createElement("canvas");
  canvas.className = "glfx-live-canvas";
  canvas.tabIndex = 0;
  const hud = document.createElement("div");
  hud.className = "glfx-live-hud";
  root.appendChild(canvas);
  root.appendChild(hud);
  el.appendChild(root);
  const g = canvas.getContext("2d");
  let A = null, B = null;           // decoded frames (ImageBitmap)
  let drawnSeq = -1, decoding = 0;
  let pending = false, pendingTimer = null;
  let acc = { ox: 0, oy: 0, px: 0, py: 0, wheel: 0 };
  let drag = null;                  // "orbit" | "pan" | "divider"
  let lastX = 0, lastY = 0, ending = false;
  let divider = model.get("divider");
  const arrivals = [];
  const log = (window.__glfx_live = window.__glfx_live || []);

  function paneSize() { return [model.get("css_width"), model.get("css_height")]; }

  function layout() {
    const [w, h] = paneSize();
    const side = model.get("split") === "side" && B;
    const cw = side ? 2 * w + 4 : w;
    if (canvas.width !== cw || canvas.height !== h) { canvas.width = cw; canvas.height = h; }
    canvas.style.width = cw + "px";
    canvas.style.height = h + "px";
    canvas.style.cursor = model.get("orbit") ? "grab" : "default";
  }

  function label(text, x, y, align) {
    if (!text) return;
    g.font = "12px sans-serif";
    g.textAlign = align;
    const m = g.measureText(text).width;
    g.fillStyle = "rgba(0,0,0,0.55)";
    g.fillRect(align === "right" ? x - m - 6 : x - 3, y - 13, m + 9, 17);
    g.fillStyle = "#fff";
    g.fillText(text, x, y);
  }

  function draw() {
    layout();
    if (!A) return;
    const [w, h] = paneSize();
    const split = B ? model.get("split") : "";
    const labels = model.get("labels") || [];
    g.imageSmoothingEnabled = true;
    g.clearRect(0, 0, canvas.width, canvas.height);
    g.drawImage(A, 0, 0, w, h);
    if (split === "side") {
      g.fillStyle = "#fff";
      g.fillRect(w, 0, 4, h);
      g.drawImage(B, w + 4, 0, w, h);
      label(labels[0], 6, 16, "left");
      label(labels[1], w + 10, 16, "left");
    } else if (split === "divider") {
      const x = Math.round(divider * w);
      g.save();
      g.beginPath();
      g.rect(x, 0, w - x, h);
      g.clip();
      g.drawImage(B, 0, 0, w, h);
      g.restore();
      g.fillStyle = "#fff";
      g.fillRect(x - 1, 0, 2, h);
      g.beginPath();
      g.arc(x, h / 2, 7, 0, 2 * Math.PI);
      g.fill();
      label(labels[0], 6, 16, "left");
      label(labels[1], w - 6, 16, "right");
    }
  }

  async function decode(bytes) {
    if (!bytes || bytes.byteLength === 0) return null;
    const blob = new Blob([bytes], { type: model.get("mime") });
    return await createImageBitmap(blob);
  }

  async function onFrame(initial) {
    if (!root.isConnected && drawnSeq >= 0) return;   // a view the output area has replaced
    const seq = model.get("seq");
    const stateText = model.get("state");
    decoding++;
    let a, b;
    try {
      [a, b] = await Promise.all([decode(model.get("frame")), decode(model.get("frame_b"))]);
    } finally {
      decoding--;
    }
    if (seq < drawnSeq || !a) return;     // an older frame finished decoding late
    A = a; B = b; drawnSeq = seq;
    draw();
    const t = performance.now();
    arrivals.push(t);
    while (arrivals.length && t - arrivals[0] > 1000) arrivals.shift();
    hud.textContent = `${a.width}x${a.height} · ${arrivals.length} fps`;
    let st = {};
    try { st = JSON.parse(stateText || "{}"); } catch (e) { st = {}; }
    root.dataset.state = stateText;
    root.dataset.quality = st.quality || "";
    root.dataset.size = `${a.width}x${a.height}`;
    root.dataset.viewId = model.get("view_id");
    root.dataset.seq = String(seq);
    if (initial !== true) log.push({ id: model.get("view_id"), seq, t, w: a.width, h: a.height });
    release();
  }

  function release() {
    pending = false;
    if (pendingTimer) { clearTimeout(pendingTimer); pendingTimer = null; }
    flush();
  }

  function flush() {
    if (pending) return;
    const a = acc;
    if (!a.ox && !a.oy && !a.px && !a.py && !a.wheel) {
      if (ending) { ending = false; model.send({ type: "end" }); }
      return;
    }
    acc = { ox: 0, oy: 0, px: 0, py: 0, wheel: 0 };
    pending = true;
    pendingTimer = setTimeout(release, 1000);   // a lost frame must not freeze the view
    model.send({ type: "camera", orbit: [a.ox, a.oy], pan: [a.px, a.py], wheel: a.wheel, t: performance.now() });
  }

  function nearDivider(ev) {
    if (model.get("split") !== "divider" || !B) return false;
    const r = canvas.getBoundingClientRect();
    const x = (ev.clientX - r.left) * (canvas.width / r.width);
    return Math.abs(x - divider * paneSize()[0]) < 10;
  }

  canvas.addEventListener("pointerdown", (ev) => {
    if (nearDivider(ev)) drag = "divider";
    else if (!model.get("orbit")) return;
    else drag = ev.button === 2 || ev.shiftKey || ev.button === 1 ? "pan" : "orbit";
    lastX = ev.clientX; lastY = ev.clientY;
    canvas.setPointerCapture(ev.pointerId);
    canvas.style.cursor = drag === "divider" ? "ew-resize" : "grabbing";
    ev.preventDefault();
  });
  canvas.addEventListener("pointermove", (ev) => {
    if (!drag) {
      canvas.style.cursor = nearDivider(ev) ? "ew-resize" : (model.get("orbit") ? "grab" : "default");
      return;
    }
    if (drag === "divider") {
      const r = canvas.getBoundingClientRect();
      const x = (ev.clientX - r.left) * (canvas.width / r.width);
      divider = Math.min(1, Math.max(0, x / paneSize()[0]));
      draw();
      return;
    }
    const dx = ev.clientX - lastX, dy = ev.clientY - lastY;
    lastX = ev.clientX; lastY = ev.clientY;
    if (drag === "orbit") { acc.ox += dx; acc.oy += dy; }
    else { acc.px += dx; acc.py += dy; }
    flush();
  });
  const end = (ev) => {
    if (!drag) return;
    if (drag === "divider") {
      model.set("divider", divider);
      model.save_changes();
    } else {
      ending = true;     // sent once the motion accumulated so far has gone out
      flush();
    }
    drag = null;
    canvas.style.cursor = model.get("orbit") ? "grab" : "default";
  };
  canvas.addEventListener("pointerup", end);
  canvas.addEventListener("pointercancel", end);
  canvas.addEventListener("contextmenu", (ev) => ev.preventDefault());
  canvas.addEventListener("wheel", (ev) => {
    if (!model.get("orbit")) return;
    ev.preventDefault();
    acc.wheel += Math.sign(ev.deltaY) * Math.min(3, Math.abs(ev.deltaY) / 100 || 1);
    flush();
    clearTimeout(canvas._wheelEnd);
    canvas._wheelEnd = setTimeout(() => { ending = true; flush(); }, 200);
  }, { passive: false });
  canvas.addEventListener("dblclick", () => model.send({ type: "reset" }));

  const onSeq = () => onFrame(false);
  model.on("change:seq", onSeq);
  model.on("change:split", draw);
  model.on("change:labels", draw);
  model.on("change:divider", () => { if (drag !== "divider") { divider = model.get("divider"); draw(); } });
  model.on("msg:custom", (msg) => { if (msg && msg.type === "ack") release(); });
  onFrame(true);
  return () => { model.off("change:seq", onSeq); };
}

export default { render };

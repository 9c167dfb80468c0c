// glfx.live front end (an anywidget module): shows the frames the kernel renders and sends
// the mouse back. Flow control: at most one camera message is in flight; motion that happens
// meanwhile is accumulated and sent with the next one once the kernel has acknowledged the
// message before (it does so as the frame for it starts to render: the next motion travels
// while the frame renders, and the kernel coalesces what arrives into one frame, so nothing
// queues up however slow the rung). The frames drawn are reported (those the kernel asks about, alone or on the
// next camera message): the kernel keeps at most five frames in flight. The split view's divider moves here, without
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
  // The state of the interaction lives per view id, not per rendered instance: the front end
  // may render the view again (a refreshed output) in the middle of a drag, and the drag, the
  // message in flight and the last frames must carry over to the new instance.
  const views = (window.__glfx_views = window.__glfx_views || {});
  const vid = model.get("view_id");
  const S = views[vid] || (views[vid] = { A: null, B: null, drawnSeq: -1, pending: false, timer: null,
    acc: { ox: 0, oy: 0, px: 0, py: 0, wheel: 0 }, drag: null, lastX: 0, lastY: 0, ending: false,
    divider: model.get("divider"), arrivals: [], current: null, listening: false });
  const me = {};
  S.current = me;
  let decoding = 0;
  const log = (window.__glfx_live = window.__glfx_live || []);
  const inst = Math.random().toString(36).slice(2, 7);   // which rendered instance (the tests count them)
  (window.__glfx_renders = window.__glfx_renders || []).push([vid, inst, performance.now()]);

  function paneSize() { return [model.get("css_width"), model.get("css_height")]; }

  function layout() {
    const [w, h] = paneSize();
    const side = model.get("split") === "side" && S.B;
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
    const A = S.A, B = S.B;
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
      const x = Math.round(S.divider * w);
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
    if (S.current !== me) return;   // an instance the output area has replaced
    const seq = model.get("seq");
    const stateText = model.get("state");
    decoding++;
    let a, b;
    try {
      [a, b] = await Promise.all([decode(model.get("frame")), decode(model.get("frame_b"))]);
    } finally {
      decoding--;
    }
    if (seq < S.drawnSeq || !a) return;     // an older frame finished decoding late
    S.A = a; S.B = b; S.drawnSeq = seq;
    draw();
    const t = performance.now();
    S.arrivals.push(t);
    while (S.arrivals.length && t - S.arrivals[0] > 1000) S.arrivals.shift();
    let st = {};
    try { st = JSON.parse(stateText || "{}"); } catch (e) { st = {}; }
    if (!S.hudT || t - S.hudT > 250 || st.quality === "full") {   // text changes cost a layout: 4 a second
      S.hudT = t;
      hud.textContent = `${a.width}x${a.height} · ${S.arrivals.length} fps`;
    }
    root.dataset.state = stateText;
    root.dataset.quality = st.quality || "";
    root.dataset.size = `${a.width}x${a.height}`;
    root.dataset.viewId = model.get("view_id");
    root.dataset.seq = String(seq);
    if (initial !== true) log.push({ id: model.get("view_id"), seq, t, w: a.width, h: a.height, inst });
    if (st.ack) {                 // the kernel keeps a few frames ahead of what is drawn: say where we are,
      const a = S.acc;            // on the camera message release() sends now if motion waits, else alone
      if (!(a.ox || a.oy || a.px || a.py || a.wheel)) model.send({ type: "drawn", seq });
    }
    release();
  }

  function release() {
    S.pending = false;
    if (S.timer) { clearTimeout(S.timer); S.timer = null; }
    flush();
  }

  function flush() {
    if (S.pending) return;
    const a = S.acc;
    if (!a.ox && !a.oy && !a.px && !a.py && !a.wheel) {
      if (S.ending) { S.ending = false; model.send({ type: "end" }); }
      return;
    }
    S.acc = { ox: 0, oy: 0, px: 0, py: 0, wheel: 0 };
    S.pending = true;
    S.timer = setTimeout(release, 1000);   // a lost frame must not freeze the view
    const t = performance.now();
    (window.__glfx_sent = window.__glfx_sent || []).push([vid, t]);
    model.send({ type: "camera", orbit: [a.ox, a.oy], pan: [a.px, a.py], wheel: a.wheel, t, drawn: S.drawnSeq });
  }

  function nearDivider(ev) {
    if (model.get("split") !== "divider" || !S.B) return false;
    const r = canvas.getBoundingClientRect();
    const x = (ev.clientX - r.left) * (canvas.width / r.width);
    return Math.abs(x - S.divider * paneSize()[0]) < 10;
  }

  canvas.addEventListener("pointerdown", (ev) => {
    if (nearDivider(ev)) S.drag = "divider";
    else if (!model.get("orbit")) return;
    else S.drag = ev.button === 2 || ev.shiftKey || ev.button === 1 ? "pan" : "orbit";
    S.lastX = ev.clientX; S.lastY = ev.clientY;
    canvas.style.cursor = S.drag === "divider" ? "ew-resize" : "grabbing";
    ev.preventDefault();
    ev.stopPropagation();
  });
  canvas.addEventListener("pointermove", (ev) => {
    if (!S.drag) canvas.style.cursor = nearDivider(ev) ? "ew-resize" : (model.get("orbit") ? "grab" : "default");
  });
  // keep the notebook's own mouse handling (cell selection, drag and drop) out of the view
  for (const t of ["mousedown", "mousemove", "mouseup", "dragstart"]) {
    canvas.addEventListener(t, (ev) => { ev.stopPropagation(); if (t === "dragstart") ev.preventDefault(); });
  }
  canvas.addEventListener("contextmenu", (ev) => ev.preventDefault());
  canvas.addEventListener("wheel", (ev) => {
    if (!model.get("orbit")) return;
    ev.preventDefault();
    S.acc.wheel += Math.sign(ev.deltaY) * Math.min(3, Math.abs(ev.deltaY) / 100 || 1);
    flush();
    clearTimeout(S.wheelEnd);
    S.wheelEnd = setTimeout(() => { S.ending = true; S.current.flush(); }, 200);
  }, { passive: false });
  canvas.addEventListener("dblclick", () => model.send({ type: "reset" }));

  // While a button is down the motion is followed on the window, wherever the pointer goes and
  // whichever instance of the view is current; registered once per view id.
  me.flush = flush;
  me.draw = draw;
  me.canvas = canvas;
  if (!S.listening) {
    S.listening = true;
    window.addEventListener("pointermove", (ev) => {
      if (!S.drag || !S.current) return;
      const cur = S.current;
      if (S.drag === "divider") {
        const r = cur.canvas.getBoundingClientRect();
        const x = (ev.clientX - r.left) * (cur.canvas.width / r.width);
        S.divider = Math.min(1, Math.max(0, x / model.get("css_width")));
        cur.draw();
        return;
      }
      const dx = ev.clientX - S.lastX, dy = ev.clientY - S.lastY;
      S.lastX = ev.clientX; S.lastY = ev.clientY;
      if (S.drag === "orbit") { S.acc.ox += dx; S.acc.oy += dy; } else { S.acc.px += dx; S.acc.py += dy; }
      cur.flush();
    }, true);
    window.addEventListener("pointerup", () => {
      if (!S.drag) return;
      if (S.drag === "divider") {
        model.set("divider", S.divider);
        model.save_changes();
      } else {
        S.ending = true;     // "end" goes out once the motion accumulated so far has
        if (S.current) S.current.flush();
      }
      S.drag = null;
      if (S.current) S.current.canvas.style.cursor = model.get("orbit") ? "grab" : "default";
    }, true);
  }

  const onSeq = () => onFrame(false);
  const onDivider = () => { if (S.drag !== "divider") { S.divider = model.get("divider"); draw(); } };
  const onMsg = (msg) => { if (msg && msg.type === "ack" && S.current === me) release(); };
  model.on("change:seq", onSeq);
  model.on("change:split", draw);
  model.on("change:labels", draw);
  model.on("change:divider", onDivider);
  model.on("msg:custom", onMsg);
  if (S.A) draw();        // a new instance of a live view: the last frame at once
  onFrame(true);
  return () => {
    model.off("change:seq", onSeq);
    model.off("change:split", draw);
    model.off("change:labels", draw);
    model.off("change:divider", onDivider);
    model.off("msg:custom", onMsg);
    if (S.current === me) S.current = null;
  };
}

export default { render };

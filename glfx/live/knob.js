// glfx.live knob (an anywidget module): a slider for one control of a live view that sends its
// value to the kernel as a custom message, with the camera's flow control: one value in flight,
// acknowledged by the kernel as the frame for it starts to render; the value the pointer reaches
// meanwhile is sent with the next one, so the kernel coalesces and nothing queues up.
// An ipywidgets slider syncs its value instead, and ipywidgets sends the next value only once the
// kernel has reported idle after the previous one, a round trip through a busy page each time.
// The knob is drawn and dragged here (pointer events, the keyboard's arrows, Page Up/Down, Home
// and End); the value the kernel holds comes back through the model and is shown once the knob
// is let go and nothing is in flight.

function render({ model, el }) {
  const make = (tag, cls) => { const e = document.createElement(tag); e.className = cls; return e; };
  const root = make("div", "glfx-knob"), label = make("span", "glfx-knob-label");
  const track = make("div", "glfx-knob-track"), rail = make("div", "glfx-knob-rail");
  const fill = make("div", "glfx-knob-fill"), thumb = make("div", "glfx-knob-thumb");
  const readout = make("span", "glfx-knob-readout");
  thumb.tabIndex = 0;
  thumb.setAttribute("role", "slider");
  rail.appendChild(fill);
  track.append(rail, thumb);
  root.append(label, track, readout);
  el.appendChild(root);

  let shown = model.get("value");
  // values sent and not yet acknowledged: two, so that one waits at the kernel while it renders
  // the other (its journey through the page and the server overlaps the render)
  const IN_FLIGHT = 2;
  let sent = 0, pending = undefined, timer = null, dragging = false;

  // positions are step indices 0..count: a linear range by step, a log range by the step of the
  // exponent (min and max are exponents, as in ipywidgets' FloatLogSlider), or the choices
  function count() {
    const ch = model.get("choices");
    if (ch && ch.length) return ch.length - 1;
    const lo = model.get("min"), hi = model.get("max"), st = model.get("step");
    return Math.max(1, Math.round((hi - lo) / st));
  }
  function valueAt(i) {
    i = Math.min(count(), Math.max(0, Math.round(i)));
    const ch = model.get("choices");
    if (ch && ch.length) return ch[i];
    const lo = model.get("min"), hi = model.get("max"), st = model.get("step");
    const x = Math.min(hi, lo + i * st);
    if (model.get("log")) return Number(Math.pow(10, x).toPrecision(12));
    if (model.get("integer")) return Math.round(x);
    return Number(x.toPrecision(12));
  }
  function indexOf(v) {
    const ch = model.get("choices");
    if (ch && ch.length) {
      let best = 0;
      ch.forEach((c, i) => { if (Math.abs(c - v) < Math.abs(ch[best] - v)) best = i; });
      return best;
    }
    const lo = model.get("min"), st = model.get("step");
    const x = model.get("log") ? Math.log10(Math.max(v, 1e-300)) : v;
    return Math.min(count(), Math.max(0, Math.round((x - lo) / st)));
  }
  function text(v) {
    const f = model.get("readout_format") || "";
    const m = /^\.(\d+)([fg])$/.exec(f);
    if (typeof v !== "number") return String(v);
    if (m && m[2] === "f") return v.toFixed(+m[1]);
    if (m) return String(Number(v.toPrecision(+m[1])));
    return String(v);
  }
  function show(v) {
    shown = v;
    const f = indexOf(v) / count();
    thumb.style.left = (100 * f) + "%";
    fill.style.width = (100 * f) + "%";
    readout.textContent = text(v);
    thumb.setAttribute("aria-valuenow", String(v));
  }
  function dress() {
    label.textContent = model.get("description");
    root.title = model.get("tooltip") || "";
    thumb.setAttribute("aria-label", model.get("description"));
    root.classList.toggle("glfx-knob-disabled", !!model.get("disabled"));
    thumb.tabIndex = model.get("disabled") ? -1 : 0;
    root.dataset.min = String(valueAt(0));          // the range as values (the tests read them)
    root.dataset.max = String(valueAt(count()));
    thumb.setAttribute("aria-valuemin", root.dataset.min);
    thumb.setAttribute("aria-valuemax", root.dataset.max);
    show(shown);
  }

  function flush() {
    if (sent >= IN_FLIGHT || pending === undefined) return;
    const v = pending;
    pending = undefined;
    sent++;
    if (timer) clearTimeout(timer);
    timer = setTimeout(() => { sent = 0; release(true); }, 1000);   // a lost acknowledgement must not freeze it
    const t = performance.now();
    (window.__glfx_knob_sent = window.__glfx_knob_sent || []).push(t);   // for the tests and the benchmark
    model.send({ type: "value", value: v, t });
  }
  function release(lost) {
    if (!lost) sent = Math.max(0, sent - 1);
    if (!sent && timer) { clearTimeout(timer); timer = null; }
    if (pending !== undefined) flush();
    else if (!dragging && !sent) show(model.get("value"));     // what the kernel holds (it may have refused)
  }
  function propose(i) {
    if (model.get("disabled")) return;
    const v = valueAt(i);
    if (v === shown && pending === undefined) return;
    show(v);
    pending = v;
    flush();
  }

  function atPointer(ev) {
    const r = rail.getBoundingClientRect();
    return count() * Math.min(1, Math.max(0, (ev.clientX - r.left) / Math.max(1, r.width)));
  }
  const onMove = (ev) => { if (dragging) { propose(atPointer(ev)); ev.preventDefault(); } };
  const onUp = () => {
    if (!dragging) return;
    dragging = false;
    window.removeEventListener("pointermove", onMove, true);
    window.removeEventListener("pointerup", onUp, true);
    if (!sent && pending === undefined) show(model.get("value"));
  };
  track.addEventListener("pointerdown", (ev) => {
    if (model.get("disabled") || ev.button !== 0) return;
    dragging = true;
    window.addEventListener("pointermove", onMove, true);
    window.addEventListener("pointerup", onUp, true);
    thumb.focus();
    propose(atPointer(ev));
    ev.preventDefault();
    ev.stopPropagation();
  });
  // keep the notebook's own mouse handling (cell selection, drag and drop) out of the knob
  for (const t of ["mousedown", "mousemove", "mouseup", "dragstart"]) {
    track.addEventListener(t, (ev) => { ev.stopPropagation(); if (t === "dragstart") ev.preventDefault(); });
  }
  thumb.addEventListener("keydown", (ev) => {
    const i = indexOf(shown), big = Math.max(1, Math.round(count() / 10));
    const to = { ArrowRight: i + 1, ArrowUp: i + 1, ArrowLeft: i - 1, ArrowDown: i - 1,
                 PageUp: i + big, PageDown: i - big, Home: 0, End: count() }[ev.key];
    if (to === undefined) return;
    propose(to);
    ev.preventDefault();
    ev.stopPropagation();   // not the notebook's command mode
  });

  const onMsg = (msg) => {
    if (!msg || msg.type !== "ack") return;
    (window.__glfx_knob_acks = window.__glfx_knob_acks || []).push(performance.now());
    release(false);
  };
  const onValue = () => { if (!dragging && !sent && pending === undefined) show(model.get("value")); };
  model.on("msg:custom", onMsg);
  model.on("change:value", onValue);
  const DRESS = ["disabled", "description", "tooltip", "min", "max", "step", "choices", "log", "readout_format"];
  for (const k of DRESS) model.on(`change:${k}`, dress);
  dress();
  return () => {
    model.off("msg:custom", onMsg);
    model.off("change:value", onValue);
    for (const k of DRESS) model.off(`change:${k}`, dress);
    onUp();
    if (timer) clearTimeout(timer);
  };
}

export default { render };

// costeer input shim: keyboard and Gamepad API state for the operator station.
//
// viser has no keyboard or gamepad events, so the server sends this script to each browser
// (viser's RunJavascriptMessage). It reports what is held -- key codes, gamepad axes and
// buttons, the on-screen jog direction -- as JSON into a hidden text field of the station's
// panel, through viser's own websocket (window.__viserMutable.sendMessage, a GuiUpdateMessage
// like any edited field). The server thus knows which client sent it and applies its control
// lock and token. viser delivers only the field's latest value when updates come fast, so
// presses are also counted per key ("taps"): a tap is never lost, however short. The state is sent on every change and repeated every 100 ms while anything
// is held (the server treats a silent stream as "hold still"), and every second otherwise.
// Keys typed into form fields (the goal entry) are ignored; losing focus releases all keys.
(function () {
  const CONFIG = __COSTEER_CONFIG__;
  const S = window.__costeerShim || (window.__costeerShim = {
    keys: new Set(), taps: {}, seq: 0, installed: false, lastSent: 0, uuid: null,
  });
  S.uuid = CONFIG.uuid;
  S.known = new Set(CONFIG.keys);
  const params = new URLSearchParams(window.location.search);
  S.token = params.get("token") || "";

  function editing(target) {
    if (!target) return false;
    const tag = (target.tagName || "").toUpperCase();
    return tag === "INPUT" || tag === "TEXTAREA" || tag === "SELECT" || !!target.isContentEditable;
  }
  function pads() {
    const out = [];
    const list = (navigator.getGamepads && navigator.getGamepads()) || [];
    for (const pad of list) {
      if (!pad || !pad.connected) continue;
      out.push({
        mapping: pad.mapping,
        axes: Array.from(pad.axes, (a) => (Math.abs(a) < 0.08 ? 0 : a)),
        buttons: Array.from(pad.buttons, (b) => !!(b && b.pressed)),
      });
    }
    return out;
  }
  function active(p) {
    return S.keys.size > 0 || p.some((pad) => pad.axes.some((a) => a !== 0) ||
                                              pad.buttons.some((b) => b));
  }
  function send() {
    const m = window.__viserMutable;
    if (!m || !S.uuid) return false;
    const p = pads();
    S.seq += 1;
    const value = JSON.stringify({ seq: S.seq, keys: Array.from(S.keys), taps: S.taps,
                                   pads: p, token: S.token });
    m.sendMessage({ type: "GuiUpdateMessage", uuid: S.uuid, updates: { value: value } });
    S.lastSent = Date.now();
    S.wasActive = active(p);
    return true;
  }
  S.send = send;
  if (!S.installed) {
    S.installed = true;
    // Capture phase on window: runs before viser's own (camera) key handlers.
    window.addEventListener("keydown", (e) => {
      if (editing(e.target) || !S.known.has(e.code)) return;
      e.preventDefault();
      e.stopPropagation();
      if (!S.keys.has(e.code)) {
        S.keys.add(e.code);
        S.taps[e.code] = (S.taps[e.code] || 0) + 1;
        send();
      }
    }, true);
    window.addEventListener("keyup", (e) => {
      if (!S.keys.has(e.code)) return;
      e.preventDefault();
      e.stopPropagation();
      S.keys.delete(e.code);
      send();
    }, true);
    const releaseAll = () => { if (S.keys.size) { S.keys.clear(); send(); } };
    window.addEventListener("blur", releaseAll);
    document.addEventListener("visibilitychange", () => { if (document.hidden) releaseAll(); });
    setInterval(() => {
      const p = pads();
      const now = Date.now();
      const isActive = active(p);
      if (isActive || S.wasActive || now - S.lastSent > 1000) send();
    }, 100);
  }
  send();
})();

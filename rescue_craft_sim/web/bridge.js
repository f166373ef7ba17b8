// Bridge display page: one WebSocket feed from the bridge_display node, no other source.
// The page shows STALE on its own when the feed stops (node gone, connection lost).
'use strict';
(function () {
  const LEVELS = ['GO', 'CAUTION', 'NO-GO', 'STALE'];
  const COLOURS = { CAUTION: '#e0a000', 'NO-GO': '#d32424' };
  let lastState = null;
  let lastMessageMs = 0;
  let socket = null;

  const $ = (id) => document.getElementById(id);
  const pct = (p) => (p === null || p === undefined ? 'n/a' : (100 * p).toFixed(1) + ' %');
  const secs = (s) => (s === null || s === undefined ? 'unknown' : s.toFixed(1) + ' s');

  function feedTimeoutMs() {
    const period = lastState && lastState.display ? lastState.display.update_period_s : 0.25;
    return Math.max(2000, 4000 * period);
  }

  function setLevel(level, staleReason) {
    if (LEVELS.indexOf(level) < 0) { level = 'STALE'; }
    const box = $('advisory');
    box.className = 'level-' + level;
    $('level').textContent = level;
    $('level').dataset.level = level;
    $('stale-reason').textContent = staleReason || '';
  }

  function render(state) {
    setLevel(state.level, state.stale_reason);
    $('reason').textContent = state.reason || '';
    let age = 'advisory age: ' + secs(state.age_s);
    if (state.received_s_ago !== null && state.received_s_ago !== undefined) {
      age += ' \u00b7 last heard ' + secs(state.received_s_ago) + ' ago';
    }
    if (state.advisory_level && state.advisory_level !== state.level) {
      age += ' \u00b7 last advisory said ' + state.advisory_level;
    }
    $('age').textContent = age;
    $('design').textContent = state.design || '?';
    $('sea').textContent = state.sea_state || '?';
    $('source').textContent = state.source || '?';
    $('runs').textContent = state.runs || '?';
    renderLimiting(state.limiting);
    $('phase').textContent = state.phase || 'unknown';
    $('phase-age').textContent = state.phase_s_ago === null || state.phase_s_ago === undefined
      ? 'no launch/phase received' : 'since ' + secs(state.phase_s_ago);
    const w = state.launch_window;
    if (w) {
      $('window').textContent = w.level + ': ' + (w.message || '');
      $('window-detail').textContent = 'received ' + secs(w.received_s_ago) + ' ago';
    } else {
      $('window').textContent = 'none published';
      $('window-detail').textContent = '';
    }
    $('history').textContent = state.accel.history_s.toFixed(0);
    drawAccel(state.accel);
  }

  function renderLimiting(lim) {
    if (!lim) {
      $('limiting-name').textContent = 'none';
      $('limiting-text').textContent = 'no prediction';
      $('limiting-bar').style.width = '0';
      return;
    }
    $('limiting-name').textContent = lim.criterion;
    const scale = Math.max(2 * (lim.trigger || 0.1), (lim.p_upper || 0) * 1.1, 0.01);
    $('limiting-bar').style.width = Math.min(100, 100 * (lim.p_upper || 0) / scale) + '%';
    $('limiting-bar').style.background = lim.triggered ? (COLOURS[lim.kind] || '#d32424') : '#1f9d3a';
    $('limiting-trigger').style.left = Math.min(100, 100 * (lim.trigger || 0) / scale) + '%';
    const level = lim.threshold === null ? ' its ' + lim.kind + ' level'
      : ' the ' + lim.kind + ' level ' + lim.threshold.toPrecision(3) + ' ' + lim.unit;
    $('limiting-text').textContent = 'P(reaching' + level + ') = ' + pct(lim.p) + ', upper bound ' + pct(lim.p_upper)
      + (lim.confidence ? ' at ' + (100 * lim.confidence).toFixed(0) + ' %' : '')
      + (lim.triggered ? ' \u2265 ' : ' < ') + pct(lim.trigger) + ' ' + lim.kind + ' trigger';
  }

  function drawPanel(ctx, x0, y0, w, h, title, t, lo, hi, limits, tEnd, span) {
    let ymax = 0.5;
    limits.forEach((l) => { ymax = Math.max(ymax, Math.abs(l.value_g) * 1.1); });
    for (let i = 0; i < t.length; i++) { ymax = Math.max(ymax, Math.abs(lo[i]) * 1.1, Math.abs(hi[i]) * 1.1); }
    const X = (ts) => x0 + w * (1 - (tEnd - ts) / span);
    const Y = (g) => y0 + h / 2 - (g / ymax) * (h / 2);
    ctx.strokeStyle = '#334155'; ctx.lineWidth = 1;
    ctx.strokeRect(x0, y0, w, h);
    ctx.beginPath(); ctx.moveTo(x0, Y(0)); ctx.lineTo(x0 + w, Y(0)); ctx.stroke();
    ctx.fillStyle = '#8593a3'; ctx.font = '14px sans-serif';
    ctx.fillText(title, x0 + 6, y0 + 16);
    ctx.fillText('+' + ymax.toFixed(2), x0 - 48, y0 + 12);
    ctx.fillText('-' + ymax.toFixed(2), x0 - 48, y0 + h - 2);
    ctx.fillText('0', x0 - 16, Y(0) + 5);
    limits.forEach((l) => {
      ctx.strokeStyle = COLOURS[l.outcome] || '#fff'; ctx.lineWidth = 2; ctx.setLineDash([8, 5]);
      ctx.beginPath(); ctx.moveTo(x0, Y(l.value_g)); ctx.lineTo(x0 + w, Y(l.value_g)); ctx.stroke();
      ctx.setLineDash([]);
      ctx.fillStyle = COLOURS[l.outcome] || '#fff'; ctx.font = '12px sans-serif';
      ctx.fillText(l.value_g.toFixed(3) + ' g', x0 + w - (l.outcome === 'NO-GO' ? 64 : 134), Y(l.value_g) + (l.value_g >= 0 ? -4 : 13));
    });
    if (t.length > 0) {
      ctx.fillStyle = 'rgba(120, 190, 255, 0.35)';
      ctx.beginPath();
      for (let i = 0; i < t.length; i++) { ctx.lineTo(X(t[i]), Y(hi[i])); }
      for (let i = t.length - 1; i >= 0; i--) { ctx.lineTo(X(t[i]), Y(lo[i])); }
      ctx.closePath(); ctx.fill();
      ctx.strokeStyle = '#78beff'; ctx.lineWidth = 1.5;
      ctx.beginPath();
      for (let i = 0; i < t.length; i++) { ctx.lineTo(X(t[i]), Y((hi[i] + lo[i]) / 2)); }
      ctx.stroke();
    }
  }

  function drawAccel(a) {
    const canvas = $('accel');
    const ctx = canvas.getContext('2d');
    ctx.clearRect(0, 0, canvas.width, canvas.height);
    const left = 60, right = 10, gap = 30, top = 8, bottom = 26;
    const w = canvas.width - left - right;
    const h = (canvas.height - top - bottom - gap) / 2;
    const span = a.history_s;
    const tEnd = a.latest_t_s === null ? 0 : a.latest_t_s;
    const lim = (c) => a.limits.filter((l) => l.channel === c);
    drawPanel(ctx, left, top, w, h, 'horizontal a_y (outboard +)', a.t_s, a.y_min, a.y_max, lim('y'), tEnd, span);
    drawPanel(ctx, left, top + h + gap, w, h, 'vertical a_z (up +; down levels: beyond free fall)',
      a.t_s, a.z_min, a.z_max, lim('z'), tEnd, span);
    ctx.fillStyle = '#8593a3'; ctx.font = '13px sans-serif';
    for (let k = 0; k <= 6; k++) {
      const s = -span + k * span / 6;
      ctx.fillText(s.toFixed(0) + ' s', left + w * k / 6 - 14, canvas.height - 6);
    }
    $('accel-latest').textContent = a.latest_t_s === null ? 'no craft acceleration received'
      : 'latest: a_y ' + a.latest_y_g.toFixed(3) + ' g, a_z ' + a.latest_z_g.toFixed(3) + ' g'
        + (a.rejected ? ' (' + a.rejected + ' non-finite samples rejected)' : '');
  }

  function setConnection(up, text) {
    const c = $('connection');
    c.className = up ? 'conn-up' : 'conn-down';
    c.textContent = text;
  }

  function connect() {
    const url = (location.protocol === 'https:' ? 'wss://' : 'ws://') + location.host + '/ws';
    socket = new WebSocket(url);
    socket.onopen = () => setConnection(true, 'live');
    socket.onmessage = (event) => {
      lastState = JSON.parse(event.data);
      lastMessageMs = Date.now();
      render(lastState);
    };
    socket.onclose = () => {
      setConnection(false, 'display feed lost: reconnecting');
      socket = null;
      setTimeout(connect, 1000);
    };
    socket.onerror = () => { if (socket) { socket.close(); } };
  }

  // Fail safe on the page itself: no news from the display node means STALE.
  setInterval(() => {
    if (lastMessageMs === 0) { return; }
    const silentMs = Date.now() - lastMessageMs;
    if (silentMs > feedTimeoutMs()) {
      setLevel('STALE', 'display feed lost: no update for ' + (silentMs / 1000).toFixed(1) + ' s');
      setConnection(false, 'no updates');
    }
  }, 500);

  connect();
}());

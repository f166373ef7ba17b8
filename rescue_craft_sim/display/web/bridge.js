// Bridge display page: one WebSocket feed from the bridge_display node, no other source.
// The page shows STALE on its own when the feed stops (node gone, connection lost).
'use strict';
(function () {
  const LEVELS = ['GO', 'CAUTION', 'NO-GO', 'STALE'];
  const COLOURS = { CAUTION: '#e0a000', 'NO-GO': '#d32424' };
  let lastState = null;
  let lastMessageMs = 0;
  let socket = null;

  const RANK = { GO: 0, CAUTION: 1, 'NO-GO': 2 };
  const SVG_NS = document.getElementById('side-view').namespaceURI;   // the page's inline svg: no URL here
  const ALERT_REPEAT_MS = 10000;   // an unacknowledged alert sounds again this often while its level holds
  let shownLevel = 'STALE';        // what the page shows now (it starts STALE)
  let lastKnownLevel = 'GO';       // the last level other than STALE: a worsening out of STALE is judged from it
  let muted = false;
  let audio = null;
  let alertLevel = null;           // the level of the unacknowledged alert, null: none
  let alertSoundedMs = 0;

  const $ = (id) => document.getElementById(id);
  // Probabilities come formatted by the node (bridge_view.py: one format everywhere); ages and
  // accelerations get their unit here.
  const secs = (s) => (s === null || s === undefined ? 'unknown' : s.toFixed(1) + ' s');
  const metres = (m) => m.toFixed(2) + ' m';

  // -- the officer of the watch's alert: sound (muteable) and a banner (never hidden by mute) --
  function worsened(from, to) {
    if (to === from) { return false; }
    if (to === 'STALE') { return true; }
    const reference = from === 'STALE' ? lastKnownLevel : from;
    return RANK[to] > RANK[reference];
  }

  function ensureAudio() {
    const Context = window.AudioContext || window.webkitAudioContext;
    if (!audio && Context) { audio = new Context(); }
    if (audio && audio.state === 'suspended') { audio.resume().catch(() => {}).then(showSoundState); }
    return audio;
  }

  function beep(level) {
    const box = $('alert');
    if (muted) { return; }
    const ctx = ensureAudio();
    box.dataset.beeps = String(Number(box.dataset.beeps || '0') + 1);
    if (!ctx) { return; }
    const pitch = level === 'STALE' ? 660 : level === 'NO-GO' ? 1040 : 880;   // Hz, generated: no sound file
    const start = ctx.currentTime + 0.02;
    for (let k = 0; k < 3; k++) {
      const t = start + k * 0.3;
      const osc = ctx.createOscillator();
      const gain = ctx.createGain();
      osc.type = 'square';
      osc.frequency.value = pitch;
      gain.gain.setValueAtTime(0.0001, t);
      gain.gain.exponentialRampToValueAtTime(0.25, t + 0.02);
      gain.gain.exponentialRampToValueAtTime(0.0001, t + 0.18);
      osc.connect(gain);
      gain.connect(ctx.destination);
      osc.start(t);
      osc.stop(t + 0.2);
    }
    alertSoundedMs = Date.now();
  }

  function raiseAlert(from, to) {
    alertLevel = to;
    const box = $('alert');
    box.className = 'alert-on level-' + to;
    box.dataset.active = 'true';
    box.dataset.level = to;
    $('alert-text').textContent = 'LEVEL WORSENED: ' + from + ' \u2192 ' + to + ' at '
      + new Date().toISOString().slice(11, 19) + ' UTC';
    beep(to);
  }

  function acknowledgeAlert() {
    alertLevel = null;
    const box = $('alert');
    box.className = 'alert-off';
    box.dataset.active = 'false';
    $('alert-text').textContent = '';
  }

  function noteLevel(level) {
    if (worsened(shownLevel, level)) { raiseAlert(shownLevel, level); }
    if (level !== 'STALE') { lastKnownLevel = level; }
    shownLevel = level;
  }

  function showSoundState() {
    const button = $('mute');
    button.setAttribute('aria-pressed', muted ? 'true' : 'false');
    button.dataset.muted = muted ? 'true' : 'false';
    if (muted) {
      button.textContent = 'sound muted (alerts still shown)';
    } else if (audio && audio.state === 'suspended') {
      button.textContent = 'sound on (click the page to allow it)';
    } else {
      button.textContent = 'sound on';
    }
  }

  $('mute').addEventListener('click', () => {
    muted = !muted;
    if (!muted) { ensureAudio(); }
    showSoundState();
  });
  $('alert-ack').addEventListener('click', acknowledgeAlert);
  // browsers start audio only after a gesture: the first click or key on the page allows it
  document.addEventListener('click', () => { if (!muted) { ensureAudio(); showSoundState(); } });
  document.addEventListener('keydown', () => { if (!muted) { ensureAudio(); showSoundState(); } });
  ensureAudio();        // made now (suspended until a gesture, if the browser says so): the button tells
  showSoundState();
  setInterval(() => {   // an unacknowledged alert sounds again while its level holds
    if (alertLevel !== null && alertLevel === shownLevel && Date.now() - alertSoundedMs >= ALERT_REPEAT_MS) {
      beep(alertLevel);
    }
  }, 1000);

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
    noteLevel(level);
    return level;
  }

  // A window (the launch window, the lift window) as the node's view shows it (bridge_view.py
  // decides validity) into the elements `id` and `id`-detail; the page only repeats the one rule
  // it can see itself: never a window GO beside a STALE advisory. Returns [level, why STALE].
  function showWindow(id, w, advisoryLevel) {
    let level = LEVELS.indexOf(w.level) < 0 ? 'STALE' : w.level;
    let why = w.stale_reason || (level === 'STALE' ? 'not valid' : '');
    if (level !== 'STALE' && advisoryLevel === 'STALE') { level = 'STALE'; why = 'advisory STALE'; }
    // a STALE window shows why, never its message ("launch now", "haul in now")
    $(id).textContent = level + ': ' + (level === 'STALE' ? why : (w.message || ''));
    $(id).dataset.level = level;
    let detail = w.received_s_ago === null || w.received_s_ago === undefined ? ''
      : 'received ' + secs(w.received_s_ago) + ' ago';
    if (level === 'STALE' && w.published_level && w.published_level !== 'STALE') {
      detail += ' \u00b7 last window said ' + w.published_level + ' (not valid now)';
    }
    $(id + '-detail').textContent = detail;
    return [level, why];
  }

  function setWindow(w, advisoryLevel) {
    if (!w) {
      $('window').textContent = 'none published';
      $('window').dataset.level = '';
      $('window-detail').textContent = '';
      drawTimeline(null, 'STALE', 'no launch window published', '', 'start');
      return;
    }
    const [level, why] = showWindow('window', w, advisoryLevel);
    drawTimeline(w.timeline, level, why, '', 'start');
  }

  // The lift window (a window node with operation: recovery): its card and timeline only once
  // one is published.
  function setLift(w, advisoryLevel) {
    $('lift-card').hidden = !w;
    if (!w) { return; }
    const [level, why] = showWindow('lift', w, advisoryLevel);
    drawTimeline(w.timeline, level, why, 'lift-', 'haul-in');
  }

  // The lee advice (launch_advisor davits / heading_control): never shown valid beside a STALE advisory.
  // [level, why STALE] of what follows the advisory (lee, recovery): STALE beside a STALE advisory.
  function followUpLevel(f, advisoryLevel) {
    const level = LEVELS.indexOf(f.level) < 0 ? 'STALE' : f.level;
    if (level !== 'STALE' && advisoryLevel === 'STALE') { return ['STALE', 'advisory STALE']; }
    return [level, f.stale_reason || (level === 'STALE' ? 'not valid' : '')];
  }

  function setLee(l, advisoryLevel) {
    $('lee-card').hidden = !l;
    if (!l) { return; }
    const [level, why] = followUpLevel(l, advisoryLevel);
    // the best level a davit or heading reaches, then the advice (the advisory above stays the verdict)
    $('lee').textContent = level === 'STALE' ? 'STALE: ' + why : level + ' reachable: ' + (l.advice || '');
    $('lee').dataset.level = level;
    const judged = level === 'STALE' ? [] : (l.judged || []);
    $('lee-detail').textContent = judged.map((j) => j.key.replace(/^side\./, '')
      .replace(/^heading\.([^.]+)\./, 'heading $1\u00b0 ') + ' ' + j.level + (j.lee ? ' (lee)' : '')
      + (j.heading_deg ? ', steer ' + j.heading_deg + '\u00b0' : '')).join(' \u00b7 ');
  }

  // The recovery advisory (launch_advisor recovery_advisory): never shown valid beside a STALE advisory.
  function setRecovery(r, advisoryLevel) {
    $('recovery-card').hidden = !r;
    if (!r) { return; }
    const [level, why] = followUpLevel(r, advisoryLevel);
    // the level and its limiting criterion large, the decision's reason below it
    $('recovery').textContent = level === 'STALE' ? 'STALE: ' + why
      : level + (r.limiting && r.limiting.criterion ? ': ' + r.limiting.criterion : '');
    $('recovery-reason').textContent = level === 'STALE' ? '' : r.reason || '';
    $('recovery').dataset.level = level;
    const detail = [];
    if (level !== 'STALE') {
      if (r.runs) { detail.push(r.runs + ' recoveries'); }
      if (r.runs_with_recontact !== null && r.runs_with_recontact !== undefined) {
        detail.push('re-contact in ' + r.runs_with_recontact);
      }
      if (r.runs_with_liftoff_snap !== null && r.runs_with_liftoff_snap !== undefined) {
        detail.push('snap after lift-off in ' + r.runs_with_liftoff_snap);
      }
      if (r.dnv_hoist_outruns_water) {
        detail.push(r.dnv_hoist_outruns_water === 'true' ? 'the hoist outruns the water (DNV)'
          : 're-contact expected (DNV)');
      }
    }
    $('recovery-detail').textContent = detail.join(' \u00b7 ');
  }

  function render(state) {
    const shown = setLevel(state.level, state.stale_reason);
    let reason = state.reason || '';
    if (state.advisory_level && state.advisory_level !== state.level) {
      reason = 'last advisory said ' + state.advisory_level + ' (not valid now): ' + reason;
    }
    $('reason').textContent = reason;
    // the advisory's age, in this one place (ROS time now minus the time the advisory is for)
    $('age').textContent = 'advisory age: ' + secs(state.age_s);
    $('design').textContent = state.design || '?';
    $('sea').textContent = state.sea_state || '?';
    $('source').textContent = state.source || '?';
    $('runs').textContent = state.runs ? state.runs + ' runs' : '?';
    renderLimiting(state.limiting);
    $('phase').textContent = state.phase || 'unknown';
    $('phase-age').textContent = state.phase_s_ago === null || state.phase_s_ago === undefined
      ? 'no launch/phase received' : 'since ' + secs(state.phase_s_ago);
    setWindow(state.launch_window, shown);
    setLift(state.lift_window, shown);
    setLee(state.lee_advice, shown);
    setRecovery(state.recovery_advisory, shown);
    $('history').textContent = state.accel.history_s.toFixed(0);
    drawAccel(state.accel);
    drawSide(state.side_view);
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
    $('limiting-text').textContent = 'P(reaching' + level + ') = ' + lim.p_text + ', upper bound ' + lim.p_upper_text
      + (lim.confidence ? ' at ' + lim.confidence_text + ' confidence' : '')
      + (lim.triggered ? ' \u2265 ' : ' < ') + lim.trigger_text + ' ' + lim.kind + ' trigger';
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
    ctx.fillText('+' + ymax.toFixed(2) + ' g', x0 - 58, y0 + 12);
    ctx.fillText('-' + ymax.toFixed(2) + ' g', x0 - 58, y0 + h - 2);
    ctx.fillText('0 g', x0 - 26, Y(0) + 5);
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
    const left = 66, right = 10, gap = 30, top = 8, bottom = 26;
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

  // -- the window timelines (the launch window's; the lift window's, its element ids prefixed
  // 'lift-'): now at the left, the search horizon at the right; every time comes from the node
  // as s from ROS now (bridge_view.window_timeline). STALE greys it and never labels a best
  // start (a best haul-in) as one to act on.
  const TIMELINE = { x0: 30, x1: 585, top: 6, axis: 42, label: 58 };
  function setTimelineStale(p, stale, why) {
    $(p + 'timeline-box').dataset.stale = stale ? 'true' : 'false';
    $(p + 'timeline-stale').textContent = stale ? 'timeline STALE: ' + why : '';
  }

  // p: the element ids' prefix; start: what a candidate starts ('start', or 'haul-in' for the lift)
  function drawTimeline(tl, level, why, p, start) {
    const stale = level === 'STALE';
    if (tl === undefined) {   // no new timeline: the last one, greyed, its best start no longer one to act on
      setTimelineStale(p, true, why);
      const label = $(p + 'timeline-best-label');
      if (label) { label.textContent = 'last best ' + start + ' (not valid now)'; }
      return;
    }
    const group = $(p + 'timeline-drawing');
    while (group.firstChild) { group.removeChild(group.firstChild); }
    setTimelineStale(p, stale || !tl, why || 'no window');
    if (!tl) { return; }
    const span = tl.horizon_s;
    const svg = $(p + 'window-timeline');
    svg.dataset.x0 = String(TIMELINE.x0);
    svg.dataset.x1 = String(TIMELINE.x1);
    svg.dataset.horizonS = String(span);
    const inView = (s) => s !== null && s !== undefined && s >= 0 && s <= span;
    const X = (s) => TIMELINE.x0 + (TIMELINE.x1 - TIMELINE.x0) * Math.min(Math.max(s, 0), span) / span;
    const text = (x, y, words, cls, anchor) => {
      const t = svgElement('text', { x: x.toFixed(2), y: y, 'text-anchor': anchor || 'middle' }, cls);
      t.textContent = words;
      group.appendChild(t);
      return t;
    };
    const from = tl.valid_from_in_s, until = tl.valid_until_in_s;
    if (from !== null && until !== null && until > 0 && from < span) {   // the window's validity
      const band = svgElement('rect', { x: X(from).toFixed(2), y: TIMELINE.axis - 9,
        width: Math.max(1, X(until) - X(from)).toFixed(2), height: 18 }, 'tl-valid');
      band.setAttribute('id', p + 'timeline-valid');
      group.appendChild(band);
    }
    group.appendChild(svgElement('line', { x1: TIMELINE.x0, y1: TIMELINE.axis, x2: TIMELINE.x1, y2: TIMELINE.axis },
      'tl-axis'));
    const step = span <= 120 ? 10 : span <= 300 ? 30 : 60;
    for (let s = 0; s <= span + 1e-9; s += step) {
      group.appendChild(svgElement('line', { x1: X(s), y1: TIMELINE.axis - 3, x2: X(s), y2: TIMELINE.axis + 3 },
        'tl-tick'));
      text(X(s), TIMELINE.label, s === 0 ? 'now' : '+' + s.toFixed(0) + ' s', 'tl-label');
    }
    (tl.candidates || []).forEach((c) => {
      if (!inView(c.in_s) || LEVELS.indexOf(c.level) < 0) { return; }
      group.appendChild(svgElement('circle', { cx: X(c.in_s).toFixed(2), cy: TIMELINE.axis, r: 3 },
        'tl-cand-' + c.level));
    });
    if (tl.timed_entry && inView(tl.best_entry_in_s)) {
      const entry = svgElement('line', { x1: X(tl.best_entry_in_s).toFixed(2), y1: TIMELINE.top + 10,
        x2: X(tl.best_entry_in_s).toFixed(2), y2: TIMELINE.axis + 9 }, 'tl-entry');
      entry.setAttribute('id', p + 'timeline-entry');
      entry.dataset.inS = tl.best_entry_in_s.toFixed(3);
      group.appendChild(entry);
    }
    if (tl.best_start_in_s !== null && tl.best_start_in_s <= span) {
      const s = Math.max(0, tl.best_start_in_s);
      const best = svgElement('line', { x1: X(s).toFixed(2), y1: TIMELINE.top + 10, x2: X(s).toFixed(2),
        y2: TIMELINE.axis + 9 }, 'tl-best');
      best.setAttribute('id', p + 'timeline-best');
      best.dataset.inS = tl.best_start_in_s.toFixed(3);
      group.appendChild(best);
      const words = stale ? 'last best ' + start + ' (not valid now)'
        : (s < 0.5 ? 'best ' + start + ': now' : 'best ' + start + ' in ' + secs(s));
      const anchor = X(s) < TIMELINE.x0 + 60 ? 'start' : X(s) > TIMELINE.x1 - 60 ? 'end' : 'middle';
      text(X(s), TIMELINE.top + 6, words, 'tl-best-label', anchor).setAttribute('id', p + 'timeline-best-label');
    }
  }

  // -- the side view: points from the node (bridge_view.side_view, the scene node's geometry), in
  // metres: u outboard, z up; drawn in an SVG whose user unit is one metre (y = -z)
  function svgElement(kind, attributes, cls) {
    const element = document.createElementNS(SVG_NS, kind);
    Object.keys(attributes).forEach((name) => element.setAttribute(name, String(attributes[name])));
    if (cls) { element.setAttribute('class', cls); }
    return element;
  }

  const pointList = (points) => points.map((p) => p[0].toFixed(3) + ',' + (-p[1]).toFixed(3)).join(' ');

  function setSideStale(stale, why) {
    $('side-card').dataset.stale = stale ? 'true' : 'false';
    $('side-stale').textContent = stale ? 'STALE: ' + why : '';
  }

  function drawSide(view) {
    const group = $('side-drawing');
    while (group.firstChild) { group.removeChild(group.firstChild); }
    if (!view) {
      $('side-title').textContent = 'no geometry';
      setSideStale(true, 'the display has no launch geometry');
      $('side-detail').textContent = '';
      return;
    }
    setSideStale(view.stale, view.stale_reason);
    $('side-title').textContent = (view.design || '?') + ' davit, ' + (view.launch_side || '?') + ' side';
    if (!view.ready) {
      $('side-detail').textContent = 'waiting for fpso/odom and nock/odom';
      return;
    }
    const f = view.frame;
    $('side-view').setAttribute('viewBox', [f.u_min_m, -f.z_max_m, f.u_max_m - f.u_min_m, f.z_max_m - f.z_min_m]
      .map((v) => v.toFixed(3)).join(' '));
    group.appendChild(svgElement('rect', { x: f.u_min_m, y: -f.z_max_m, width: f.u_max_m - f.u_min_m,
      height: f.z_max_m - f.z_min_m }, 'sky'));
    const sea = view.sea.concat([[view.sea[view.sea.length - 1][0], f.z_min_m - 1], [view.sea[0][0], f.z_min_m - 1]]);
    group.appendChild(svgElement('polygon', { points: pointList(sea) }, 'water'));
    group.appendChild(svgElement('line', { x1: f.u_min_m, y1: 0, x2: f.u_max_m, y2: 0 }, 'still-water'));
    group.appendChild(svgElement('polygon', { points: pointList(view.hull) }, 'hull'));
    group.appendChild(svgElement('polyline', { points: pointList(view.davit) }, 'davit'));
    group.appendChild(svgElement('circle', { cx: view.head[0], cy: -view.head[1], r: 0.4 }, 'davit-head'));
    if (view.wire) {
      const wire = svgElement('polyline', { points: pointList(view.wire.points) },
        view.wire.taut ? 'wire taut' : 'wire slack');
      wire.setAttribute('id', 'side-wire');
      group.appendChild(wire);
      group.appendChild(svgElement('circle', { cx: view.hook[0], cy: -view.hook[1], r: 0.25 }, 'hook'));
    }
    if (view.craft && view.hook) {   // the sling from the hook to the craft's CoG (l_rc, MODEL.md §5)
      group.appendChild(svgElement('line', { x1: view.hook[0], y1: -view.hook[1], x2: view.craft.cog[0],
        y2: -view.craft.cog[1] }, 'sling'));
    }
    if (view.craft) {
      const craft = svgElement('polygon', { points: pointList(view.craft.corners) }, 'craft');
      craft.setAttribute('id', 'side-craft');
      craft.dataset.u = view.craft.cog[0].toFixed(3);
      craft.dataset.z = view.craft.cog[1].toFixed(3);
      group.appendChild(craft);
    }
    const fender = view.fender;
    if (fender && fender.contact) {
      const mark = svgElement('circle', { cx: fender.at[0], cy: -fender.at[1], r: 0.7 }, 'fender-contact');
      mark.setAttribute('id', 'side-fender');
      group.appendChild(mark);
    }
    const parts = ['phase ' + (view.phase || '?').replace('_', ' ')];
    if (view.wire) { parts.push('wire ' + view.wire.tension_kn.toFixed(1) + ' kN' + (view.wire.taut ? '' : ' (slack)')); }
    if (view.craft) { parts.push('craft angle ' + view.craft.angle_deg.toFixed(1) + ' \u00b0'); }
    if (fender) {
      parts.push(fender.contact ? 'FENDER CONTACT, compressed ' + metres(fender.indentation_m)
        : 'fender clearance ' + metres(fender.clearance_m));
    }
    if (!view.sea_known) { parts.push('still waterline: no sea_state yet'); }
    $('side-detail').textContent = parts.join(' \u00b7 ');
    $('side-detail').dataset.fender = fender && fender.contact ? 'contact' : 'clear';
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
      const why = 'display feed lost: no update for ' + (silentMs / 1000).toFixed(1) + ' s';
      setLevel('STALE', why);
      setSideStale(true, why);
      if (lastState && lastState.launch_window) {
        setWindow({ level: 'STALE', stale_reason: why, published_level: lastState.launch_window.published_level },
          'STALE');
      }
      if (lastState && lastState.lift_window) {
        setLift({ level: 'STALE', stale_reason: why, published_level: lastState.lift_window.published_level },
          'STALE');
      }
      if (lastState && lastState.lee_advice) { setLee({ level: 'STALE', stale_reason: why }, 'STALE'); }
      if (lastState && lastState.recovery_advisory) { setRecovery({ level: 'STALE', stale_reason: why }, 'STALE'); }
      setConnection(false, 'no updates');
    }
  }, 500);

  connect();
}());

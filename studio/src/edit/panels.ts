// Edit mode's panels: the rig tree, pose sliders, clips, clock, timeline, dope sheet, history,
// amplitude choices and measurements, each drawn from the App's state (the core's Session and
// what the user is doing); the App calls them after every change.
import type { App } from '../main';
import { AXES, type ProjectFile } from '../core';
import { $, esc } from '../dom';

export function renderRig(app: App): void {
  const r = app.report;
  const inferred = r.joints.filter((j) => j.found_by === 'inferred').length;
  $('rig-summary').textContent =
    `${r.joints.length} joints${inferred ? ` (${inferred} inferred inside whole-limb chunks)` : ''} · height ${r.height.toFixed(2)} m · ` +
    `${r.body_plan}, ${r.legs.length} legs${r.humanoid ? ' · humanoid' : ''} · faces ${r.facing}`;
  $('rig-summary').dataset.plan = r.body_plan;
  // The limit table the rig used: the body plan's bundled one unless the user gave a file.
  $('rig-limits-name').textContent = r.limits_profile;
  // A height implausible for the body plan: say so, and offer the unit it is likely in.
  const u = r.unit_guess;
  const odd = u.unit !== 'm';
  $('unit-note').hidden = !odd;
  if (odd) {
    $('unit-note-text').textContent = `${r.height.toFixed(2)} units is implausible as metres for a ${r.body_plan}; the file is likely in ${u.unit} (${u.height_m.toFixed(2)} m tall).`;
    $('unit-fix').textContent = `Read as ${u.unit}`;
    $('unit-fix').title = 'Re-rig the model in metres, as if its numbers were ' + u.unit + ' (undoable)';
  }
  const tree = $('joint-tree');
  tree.replaceChildren();
  const children = (parent: string | null) => r.joints.map((j, i) => [j, i] as const).filter(([j]) => j.parent === parent);
  const build = (ul: HTMLElement, parent: string | null) => {
    for (const [j, i] of children(parent)) {
      const li = document.createElement('li');
      const span = document.createElement('span');
      span.dataset.joint = String(i);
      span.dataset.testid = `joint-${j.name}`;
      span.setAttribute('data-testid', `joint-${j.name}`);
      span.innerHTML = `${esc(j.name)} <span class="how">${esc(j.kind)} · ${esc(j.side)} · ${esc(j.found_by)}</span>`;
      if (j.found_by === 'inferred') span.classList.add('inferred');
      span.title = `part "${j.part}", found by ${j.found_by}`;
      span.onclick = () => app.select(i);
      li.appendChild(span);
      const sub = document.createElement('ul');
      build(sub, j.name);
      if (sub.children.length) li.appendChild(sub);
      ul.appendChild(li);
    }
  };
  build(tree, null);
  const warn = $('rig-warnings');
  warn.replaceChildren(...r.warnings.map((w) => Object.assign(document.createElement('li'), { textContent: w })));
  const root = $<HTMLSelectElement>('rig-root');
  root.replaceChildren(new Option('automatic (chest-like part)', ''), ...r.parts.filter((p) => p.role === 'body').map((p) => new Option(p.name, p.name)));
  root.value = (JSON.parse(app.session.project()) as ProjectFile).rig.root ?? '';
  app.select(app.selected);
}

export function renderPose(app: App, rebuild = true): void {
  if (!app.editPose) return;
  const j = app.report.joints[app.selected];
  $('joint-name').textContent = j ? `${j.name} (${j.kind})` : '';
  const host = $('pose-axes');
  if (!j) return void host.replaceChildren();
  const a = app.editPose.joints[j.name] ?? [0, 0, 0];
  if (rebuild || host.dataset.joint !== j.name) {
    host.dataset.joint = j.name;
    host.replaceChildren();
    AXES.forEach((axis, k) => {
      const lim = j.limits[axis];
      const row = document.createElement('div');
      row.className = lim ? 'axis' : 'axis locked';
      const range = Object.assign(document.createElement('input'), { type: 'range', step: '0.1', disabled: !lim });
      const num = Object.assign(document.createElement('input'), { type: 'number', step: '0.5', disabled: !lim });
      range.setAttribute('data-testid', `slider-${axis}`);
      num.setAttribute('data-testid', `value-${axis}`);
      if (lim) {
        range.min = num.min = String(lim[0]);
        range.max = num.max = String(lim[1]);
      }
      range.oninput = () => app.setAngle(j, k, Number(range.value));
      num.onchange = () => app.setAngle(j, k, Number(num.value));
      const label = Object.assign(document.createElement('span'), { textContent: axis });
      const limits = Object.assign(document.createElement('div'), {
        className: 'limits',
        textContent: lim ? `${lim[0]}° … ${lim[1]}°` : 'locked (this joint does not turn this way)',
      });
      row.append(label, range, num, limits);
      host.appendChild(row);
    });
  }
  host.querySelectorAll<HTMLInputElement>('input[type=range]').forEach((r, k) => (r.value = String(a[k])));
  // Values changed but not keyed are orange, in the fields and on their joints (as Blender marks them).
  const keyed = app.keyedPose?.joints[j.name] ?? a;
  host.querySelectorAll<HTMLInputElement>('input[type=number]').forEach((n, k) => {
    n.value = String(Math.round(a[k] * 100) / 100);
    n.classList.toggle('unkeyed', app.poseDirty && Math.abs(a[k] - keyed[k]) > 1e-6);
  });
  const changed = new Set(app.poseDirty ? unkeyedJoints(app) : []);
  document.querySelectorAll<HTMLElement>('#joint-tree span[data-joint]').forEach((s) => s.classList.toggle('unkeyed', changed.has(app.report.joints[Number(s.dataset.joint)]?.name)));
  $('root-move').hidden = j.parent !== null;
  ['root-x', 'root-y', 'root-z'].forEach((id, k) => ($<HTMLInputElement>(id).value = app.editPose.root[k].toFixed(3)));
  if (!app.poseDirty) $('pose-note').textContent = app.current().keys.includes(app.frame) ? `key at frame ${app.frame}` : '';
}

/** The joints whose pose differs from the clip's at this frame (changed, not keyed). */
export function unkeyedJoints(app: App): string[] {
  const was = app.keyedPose?.joints ?? {};
  return Object.entries(app.editPose.joints)
    .filter(([name, a]) => a.some((v, k) => Math.abs(v - (was[name]?.[k] ?? 0)) > 1e-6))
    .map(([name]) => name);
}

/** The blend menus offer the session's clips too (`@NAME`: a captured clip blended with a walk). */
function renderClipChoices(app: App): void {
  const clips = app.clips().filter((c) => c.keys.length > 1 && !/[+,]/.test(c.name));
  for (const id of ['blend-a', 'blend-b']) {
    const s = $<HTMLSelectElement>(id);
    const was = s.value;
    [...s.options].filter((o) => o.value.startsWith('@')).forEach((o) => o.remove());
    clips.forEach((c) => s.add(new Option(`clip: ${c.name}`, `@${c.name}`)));
    if ([...s.options].some((o) => o.value === was)) s.value = was;
  }
}

export function renderClips(app: App): void {
  renderClipChoices(app);
  const sel = $<HTMLSelectElement>('clip');
  const cs = app.clips();
  // A clip's length: the frames to its last key (one key: a single pose).
  const length = (n: number) => (n === 1 ? 'one pose' : `${n} frames`);
  sel.replaceChildren(...cs.map((c, i) => new Option(`${c.name} (${length(c.last_frame + 1)})`, String(i))));
  sel.value = String(app.clip);
  const c = cs[app.clip];
  $<HTMLSelectElement>('interp').value = c.interp;
  $<HTMLInputElement>('fps').value = String(c.fps);
  $<HTMLInputElement>('inbetweens').value = String(Math.round(app.session.inbetweens(app.clip) * 10) / 10);
}

export function renderClock(app: App): void {
  const c = app.current();
  $('current-frame').textContent = String(Math.floor(app.frame));
  $('clock').textContent = (app.frame / c.fps).toFixed(2);
  $<HTMLInputElement>('scrub').value = String(app.frame);
  const cursor = document.querySelector<HTMLElement>('.dopesheet .cursor');
  if (cursor) cursor.style.left = `calc(96px + (100% - 96px) * ${app.frame / app.end})`;
}

export function renderTimeline(app: App): void {
  const c = app.current();
  $('last-frame').textContent = String(c.last_frame);
  $<HTMLInputElement>('frame-input').value = String(Math.round(app.frame));
  $<HTMLInputElement>('end-frame').value = String(app.end);
  const scrub = $<HTMLInputElement>('scrub');
  scrub.max = String(app.end);
  app.renderDopeSheet();
  app.renderClock();
}

export function renderDopeSheet(app: App): void {
  if (!app.session.clips().includes('{')) return;
  const ds = $('dopesheet');
  const clip = (JSON.parse(app.session.project()) as ProjectFile).clips[app.clip];
  const x = (f: number) => `${(f / app.end) * 100}%`;
  const rows: HTMLElement[] = [];
  const row = (label: string, joint: number | null) => {
    const r = document.createElement('div');
    r.className = 'dsrow';
    if (joint !== null) r.dataset.joint = String(joint);
    const l = Object.assign(document.createElement('span'), { className: 'label', textContent: label });
    if (joint !== null) l.onclick = () => app.select(joint);
    const track = document.createElement('div');
    track.className = 'track';
    track.onpointerdown = (e) => {
      if (e.target !== track) return;
      const b = track.getBoundingClientRect();
      app.setFrame(((e.clientX - b.left) / b.width) * app.end);
    };
    r.append(l, track);
    rows.push(r);
    return track;
  };
  const all = row('keys', null);
  clip.keys.forEach((k) => all.appendChild(app.keyMark(k.frame, x(k.frame), false)));
  app.report.joints.forEach((j, i) => {
    const t = row(j.name, i);
    clip.keys.forEach((k, n) => {
      const prev = n > 0 ? clip.keys[n - 1].joints[j.name] : null;
      const same = !!prev && prev.every((v, a) => Math.abs(v - k.joints[j.name][a]) < 1e-3);
      t.appendChild(app.keyMark(k.frame, x(k.frame), same));
    });
  });
  const cursor = document.createElement('div');
  cursor.className = 'cursor';
  rows[0].appendChild(cursor);
  ds.replaceChildren(...rows);
  app.select(app.selected);
}

export function keyMark(app: App, frame: number, left: string, same: boolean): HTMLElement {
  const k = document.createElement('div');
  k.className = same ? 'key same' : 'key';
  k.style.left = left;
  k.dataset.frame = String(frame);
  k.title = `key at frame ${frame} (drag to move)`;
  k.onpointerdown = (e) => {
    e.preventDefault();
    const track = k.parentElement!;
    const b = track.getBoundingClientRect();
    k.setPointerCapture(e.pointerId);
    let to = frame;
    k.onpointermove = (m) => {
      to = Math.max(0, Math.round(((m.clientX - b.left) / b.width) * app.end));
      k.style.left = `${(to / app.end) * 100}%`;
    };
    k.onpointerup = () => {
      k.onpointermove = k.onpointerup = null;
      if (to === frame) return app.setFrame(frame);
      if (app.edit(() => app.session.move_key(app.clip, frame, to))) app.setFrame(to);
      else app.renderDopeSheet();
    };
  };
  return k;
}

export function renderHistory(app: App): void {
  const h = app.mode === 'edit' ? app.history : app.scenes.history;
  const where = app.mode === 'edit' ? 'in Edit mode' : 'in this scene';
  const undo = $<HTMLButtonElement>('undo');
  const redo = $<HTMLButtonElement>('redo');
  undo.disabled = !h.canUndo;
  redo.disabled = !h.canRedo;
  // A greyed button says why (Ctrl+Z / Ctrl+Y do the same).
  undo.title = h.canUndo ? 'Undo the last edit (Ctrl+Z)' : `Nothing to undo ${where} yet`;
  redo.title = h.canRedo ? 'Redo (Ctrl+Y)' : 'Nothing undone to redo';
}

export function renderAmplitudeChoices(app: App): void {
  const kinds = [...new Set(app.report.joints.slice(1).map((j) => j.kind))];
  const names = app.report.joints.slice(1).map((j) => j.name).filter((n) => !kinds.includes(n));
  $<HTMLSelectElement>('amp-what').replaceChildren(
    new Option('all joints', 'all'),
    ...kinds.map((k) => new Option(`every ${k}`, k)),
    ...names.map((n) => new Option(n, n)),
  );
  renderMotionChoices(app);
  const note = app.session.gait_note();
  $<HTMLButtonElement>('generate').disabled = !app.session.can_move;
  $<HTMLButtonElement>('generate').title = note;
  $('motion-note').textContent = note ? `${note}: key it by hand` : '';
}

/** The motion menus offer what the core says this rig can do (a dog's walk, trot, gallop). */
function renderMotionChoices(app: App): void {
  const motions: string[] = JSON.parse(app.session.motions());
  const label: Record<string, string> = { walk: 'walk (start, cycle, stop)', 'mark-time': 'mark time' };
  const gait = $<HTMLSelectElement>('gait');
  const was = gait.value;
  gait.replaceChildren(...motions.map((m) => new Option(label[m] ?? m, m)));
  if (motions.includes(was)) gait.value = was;
  const stepping = motions.filter((m) => !['jump', 'stand'].includes(m));
  for (const [id, pick] of [['blend-a', 0], ['blend-b', 1]] as const) {
    const s = $<HTMLSelectElement>(id);
    s.replaceChildren(...stepping.map((m) => new Option(m, m)));
    s.value = stepping[Math.min(pick, stepping.length - 1)] ?? '';
  }
  $('blend-a').dispatchEvent(new Event('input'));
}

export function renderMeasurements(app: App): void {
  const t = $('measurements');
  let m: Record<string, any>;
  try {
    m = JSON.parse(app.session.measure(app.clip));
  } catch (e) {
    t.replaceChildren();
    return;
  }
  const rows: [string, string][] = [];
  if (m.feet) {
    // A many-legged body: per foot, then the whole.
    rows.push(['worst foot slip', `${m.max_slip_cm.toFixed(2)} cm`]);
    for (const f of m.feet) rows.push([`${f.leg}: duty, phase`, `${f.duty.toFixed(2)}, ${f.phase.toFixed(2)}`]);
    rows.push(['strides', `${m.stride_hz.toFixed(2)} /s`]);
    rows.push(['speed', `${m.speed_mps.toFixed(2)} m/s`]);
  }
  if (m.slip_cm) {
    rows.push(['worst foot slip', `${m.slip_cm.max.toFixed(2)} cm`]);
    rows.push(['stances', String(m.stances)]);
    rows.push(['deepest sole below ground', `${m.sink_cm.toFixed(2)} cm`]);
    rows.push(['knee peak L / R', `${m.knee_peak_deg.left.toFixed(1)}° / ${m.knee_peak_deg.right.toFixed(1)}°`]);
    rows.push(['cadence', `${m.cadence_spm.toFixed(1)} steps/min`]);
    rows.push(['speed', `${m.speed_mps.toFixed(2)} m/s`]);
  }
  rows.push(['limit violations', String(m.limit_violations)]);
  t.replaceChildren(
    ...rows.map(([k, v]) => {
      const tr = document.createElement('tr');
      tr.innerHTML = `<td>${esc(k)}</td><td>${esc(v)}</td>`;
      return tr;
    }),
  );
  t.dataset.measured = JSON.stringify(m);
}

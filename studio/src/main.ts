// actorkit studio: the movement edit system (paper Fig. 6a). State lives in the core's Session;
// this file turns clicks and keys into calls on it and shows the answers.
import './style.css';
import { AXES, type Angles, type ClipInfo, type JointInfo, type ModelFiles, type Pose, type ProjectFile, type Report, Session, isModel, isProject, loadCore, openModel } from './core';
import { History } from './history';
import * as store from './store';
import { View } from './view';
import { EMPTY_SCENE, SceneMode, type SceneFile } from './scene';

const $ = <T extends HTMLElement = HTMLElement>(id: string) => document.getElementById(id) as T;
const MANNEQUIN = 'mannequin.3ds';
const ONION = 5;

class App {
  session!: Session;
  report!: Report;
  reportText = '';
  /** The opened model's files; null for the bundled mannequin. */
  model: ModelFiles | null = null;
  clip = 0;
  frame = 0;
  end = 60;
  playing = false;
  editPose!: Pose;
  /** The sliders moved since the pose was read from the clip (press I to key it). */
  poseDirty = false;
  selected = 0;
  clipboard: Pose | null = null;
  history = new History();
  view: View;
  private saveTimer = 0;
  private measureTimer = 0;

  scenes: SceneMode;
  mode: 'edit' | 'control' | 'scene' = 'edit';

  constructor() {
    this.view = new View($('viewport'));
    this.view.onPick = (j) => j >= 0 && this.select(j);
    this.scenes = new SceneMode(this.view);
    this.scenes.onToast = (t, info) => this.toast(t, info);
  }

  setMode(m: 'edit' | 'control' | 'scene'): void {
    if (m !== 'edit' && !this.scenes.scene.actors.length) {
      // A scene to start from: the actor being edited, standing at the origin.
      this.scenes.set({ ...structuredClone(EMPTY_SCENE), actors: [{ name: 'A', model: this.session.file, path: [{ at: [0, 0] }, { at: [0, 0], action: 'stand', frames: 30 }] }] }, false);
      if (this.model && this.model.name !== MANNEQUIN) this.model.files.forEach((f) => this.scenes.addFile(f.name, f.bytes));
      this.scenes.set(this.scenes.scene, false);
    }
    this.mode = m;
    document.body.dataset.mode = m;
    $<HTMLSelectElement>('mode').value = m;
    this.view.setEditorVisible(m === 'edit');
    this.scenes.mode = m === 'control' ? 'control' : 'scene';
    this.scenes.play(false);
    if (m === 'control') this.scenes.startLive();
    else this.scenes.stopLive();
    if (m !== 'edit') {
      this.scenes.rebuild();
      this.scenes.frame();
    } else this.view.frameAll();
    this.renderHistory();
    store.saveMode(m).catch(() => {});
  }

  // --- session --------------------------------------------------------------------------

  async boot(): Promise<void> {
    await loadCore();
    this.scenes.init();
    let session: Session | null = null;
    try {
      const m = await store.loadModel();
      if (m) {
        session = openModel(m);
        this.model = m;
      }
    } catch (e) {
      this.toast(`autosaved model could not be reopened: ${msg(e)}`);
    }
    this.use(session ?? new Session());
    try {
      const st = await store.loadState();
      if (st) {
        this.session.load_project(st.project);
        this.clip = st.clip;
        this.end = st.end;
        this.frame = st.frame;
        this.afterRigChange();
      }
    } catch (e) {
      this.toast(`autosaved session could not be restored: ${msg(e)}`);
    }
    this.ensureClip();
    this.setFrame(this.frame);
    try {
      await this.scenes.restore();
      this.renderModelChoices();
      const m = await store.loadMode();
      if (m === 'scene' || m === 'control') this.setMode(m);
    } catch (e) {
      this.toast(`autosaved scene could not be restored: ${msg(e)}`);
    }
  }

  /** Takes a new session (a model opened): fresh rig, fresh history. */
  use(s: Session): void {
    this.session?.free();
    this.session = s;
    this.clip = 0;
    this.frame = 0;
    this.selected = 0;
    this.history.clear();
    this.afterRigChange();
  }

  ensureClip(): void {
    if (this.clips().length === 0) this.session.add_clip('clip 1', 30);
    this.clip = Math.min(Math.max(0, this.clip), this.clips().length - 1);
  }

  clips(): ClipInfo[] {
    return JSON.parse(this.session.clips());
  }
  /** The clip being edited (a session always has one: a re-rig may drop every clip). */
  current(): ClipInfo {
    this.ensureClip();
    return this.clips()[this.clip];
  }

  snapshot(): string {
    return JSON.stringify({ project: this.session.project(), clip: this.clip, frame: this.frame, end: this.end });
  }

  restore(text: string): void {
    const s = JSON.parse(text);
    this.session.load_project(s.project);
    this.clip = s.clip;
    this.end = s.end;
    this.afterRigChange();
    this.ensureClip();
    this.setFrame(s.frame);
    this.changed();
  }

  /** Runs one edit as one undo step; an edit that throws changes nothing. */
  edit(f: () => void): boolean {
    const before = this.snapshot();
    try {
      f();
    } catch (e) {
      this.restoreQuietly(before);
      this.toast(msg(e));
      return false;
    }
    this.history.push(before);
    this.changed();
    return true;
  }

  private restoreQuietly(text: string): void {
    const s = JSON.parse(text);
    this.session.load_project(s.project);
    this.clip = s.clip;
  }

  undo(): void {
    if (this.mode !== 'edit') return this.scenes.undo(), this.renderHistory();
    const s = this.history.undo(this.snapshot());
    if (s) this.restore(s);
  }
  redo(): void {
    if (this.mode !== 'edit') return this.scenes.redo(), this.renderHistory();
    const s = this.history.redo(this.snapshot());
    if (s) this.restore(s);
  }

  /** After any edit: redraw panels, autosave, re-measure. */
  changed(): void {
    const c = this.current();
    this.end = Math.max(this.end, c.last_frame);
    this.renderTimeline();
    this.renderClips();
    this.renderHistory();
    window.clearTimeout(this.saveTimer);
    this.saveTimer = window.setTimeout(() => this.autosave(), 150);
    window.clearTimeout(this.measureTimer);
    this.measureTimer = window.setTimeout(() => this.renderMeasurements(), 60);
  }

  async autosave(): Promise<void> {
    try {
      await store.saveState({ project: this.session.project(), clip: this.clip, frame: Math.round(this.frame), end: this.end });
      document.body.dataset.saved = String(Date.now());
    } catch (e) {
      this.toast(`autosave failed: ${msg(e)}`);
    }
  }

  /** The rig may have changed (open, re-rig, undo): rebuild what depends on it. */
  afterRigChange(): void {
    this.ensureClip();
    const text = this.session.report();
    if (text !== this.reportText) {
      this.reportText = text;
      this.report = JSON.parse(text);
      // Joint names may differ now: read the pose afresh from the clip.
      this.editPose = JSON.parse(this.session.pose_at(this.clip, this.frame));
      this.poseDirty = false;
      this.view.setActor(this.session, this.report);
      this.selected = Math.min(this.selected, this.report.joints.length - 1);
      this.renderRig();
      this.renderAmplitudeChoices();
    }
    $('joint-count').textContent = String(this.session.joint_count);
    $('file-name').textContent = this.session.file;
  }

  // --- frames and poses -----------------------------------------------------------------

  setFrame(f: number): void {
    this.frame = Math.max(0, Math.round(f));
    this.editPose = JSON.parse(this.session.pose_at(this.clip, this.frame));
    this.poseDirty = false;
    this.showPose();
    this.renderPose();
    this.renderTimeline();
  }

  showPose(): void {
    const m = this.poseDirty
      ? this.session.pose_matrices(JSON.stringify(this.editPose))
      : this.session.play_matrices(this.clip, this.frame);
    this.view.setMatrices(m);
    if (this.view.toggles.onion) {
      const last = this.current().last_frame;
      const at = (f: number) => (f >= 0 && f <= last && f !== this.frame ? this.session.play_matrices(this.clip, f) : null);
      this.view.setOnion(at(this.frame - ONION), at(this.frame + ONION));
    } else this.view.setOnion(null, null);
  }

  /** A slider or number box moved: the value goes through the core's clamp. */
  setAngle(joint: JointInfo, axis: number, value: number): void {
    const a = [...(this.editPose.joints[joint.name] ?? [0, 0, 0])] as Angles;
    a[axis] = value;
    this.editPose.joints[joint.name] = a;
    const r = JSON.parse(this.session.clamp_pose(JSON.stringify(this.editPose)));
    this.editPose = r.pose;
    const note = r.clamps
      .filter((c: { joint: string }) => c.joint === joint.name)
      .map((c: { axis: string }) => {
        const [lo, hi] = joint.limits[c.axis as 'bend']!;
        return `${joint.name} ${c.axis} stops at ${value > hi ? hi : lo}° (limit ${lo}..${hi}°)`;
      });
    $('pose-note').textContent = note.join('; ') || 'pose changed: press I to key it';
    this.poseDirty = true;
    this.showPose();
    this.renderPose(false);
  }

  setRoot(axis: number, value: number): void {
    if (!Number.isFinite(value)) return;
    this.editPose.root[axis] = value;
    this.poseDirty = true;
    $('pose-note').textContent = 'pose changed: press I to key it';
    this.showPose();
  }

  select(j: number): void {
    this.selected = j;
    this.view.select(j);
    this.renderPose();
    document.querySelectorAll('#joint-tree span.selected').forEach((e) => e.classList.remove('selected'));
    document.querySelector(`#joint-tree span[data-joint="${j}"]`)?.classList.add('selected');
    document.querySelectorAll('.dsrow').forEach((r) => r.classList.toggle('selected', (r as HTMLElement).dataset.joint === String(j)));
  }

  insertKey(): void {
    let clamps: unknown[] = [];
    const pose = JSON.stringify(this.editPose);
    if (this.edit(() => (clamps = JSON.parse(this.session.set_key(this.clip, this.frame, pose))))) {
      $('pose-note').textContent = clamps.length ? `key at ${this.frame}: ${clamps.length} values clamped into the limits` : `key at frame ${this.frame}`;
      this.setFrame(this.frame);
    }
  }

  deleteKey(): void {
    if (!this.current().keys.includes(this.frame)) return this.toast(`no key at frame ${this.frame}`);
    if (this.current().keys.length === 1) return this.toast('a clip keeps at least one key');
    if (this.edit(() => this.session.delete_key(this.clip, this.frame))) this.setFrame(this.frame);
  }

  play(on = !this.playing): void {
    this.playing = on;
    $('play').textContent = on ? 'Pause' : 'Play';
    if (!on) return this.setFrame(this.frame);
    const c = this.current();
    const last = Math.max(1, c.last_frame);
    if (this.frame >= last) this.frame = 0;
    let t0 = performance.now();
    let f = this.frame;
    const tick = (now: number) => {
      if (!this.playing) return;
      f += ((now - t0) / 1000) * c.fps;
      t0 = now;
      if (f > last) {
        if (($('loop') as HTMLInputElement).checked) f %= last;
        else {
          this.frame = last;
          return this.play(false);
        }
      }
      this.frame = f;
      this.view.setMatrices(this.session.play_matrices(this.clip, f));
      this.renderClock();
      requestAnimationFrame(tick);
    };
    requestAnimationFrame(tick);
  }

  // --- files ----------------------------------------------------------------------------

  async openFiles(list: FileList | File[]): Promise<void> {
    const files = await Promise.all([...list].map(async (f) => ({ name: f.name, bytes: new Uint8Array(await f.arrayBuffer()) })));
    document.body.dataset.busy = '1';
    try {
      const jsons = files.filter((f) => isProject(f.name)).map((f) => ({ f, v: JSON.parse(new TextDecoder().decode(f.bytes)) }));
      const sceneFile = jsons.find((j) => Array.isArray(j.v.actors));
      if (sceneFile) return await this.openScene(sceneFile.v, files.filter((f) => f !== sceneFile.f));
      const modelFile = files.find((f) => isModel(f.name));
      const projectFile = files.find((f) => isProject(f.name) && !isModel(f.name));
      const projectText = projectFile && new TextDecoder().decode(projectFile.bytes);
      if (modelFile && this.mode !== 'edit') {
        // In the scene modes a model becomes a choice for new actors.
        files.forEach((f) => this.scenes.addFile(f.name, f.bytes));
        this.renderModelChoices();
        this.toast(`${modelFile.name}: ready for new actors (Add actor)`, true);
      } else if (modelFile) {
        const m: ModelFiles = { name: modelFile.name, files: files.filter((f) => f !== projectFile) };
        const s = openModel(m);
        if (projectText) s.load_project(projectText);
        this.model = m;
        this.reportText = '';
        this.use(s);
        await store.saveModel(m);
        this.setFrame(0);
        this.changed();
      } else if (projectText) {
        const wants = Session.project_model(projectText);
        if (wants === this.session.file) {
          this.edit(() => this.session.load_project(projectText));
          this.afterRigChange();
        } else if (wants === MANNEQUIN) {
          const s = new Session();
          s.load_project(projectText);
          this.model = null;
          this.use(s);
          await store.saveModel(null);
        } else {
          throw new Error(`this project is for ${wants}: open it together with that model (select both files)`);
        }
        this.ensureClip();
        this.setFrame(0);
        this.changed();
      } else throw new Error('no model or project file among the files (3DS, PRJ, OBJ, glTF, GLB, .json)');
    } catch (e) {
      this.toast(msg(e));
    } finally {
      delete document.body.dataset.busy;
    }
  }

  /** A scene file (with the model files it names): the scene modes take it. */
  async openScene(v: SceneFile, files: { name: string; bytes: Uint8Array }[]): Promise<void> {
    files.forEach((f) => this.scenes.addFile(f.name, f.bytes));
    this.scenes.history.clear();
    if (this.scenes.set(v, false)) {
      this.scenes.t = 0;
      this.setMode(this.mode === 'edit' ? 'scene' : this.mode);
      this.scenes.frame();
      this.renderModelChoices();
    }
  }

  renderModelChoices(): void {
    const names = [MANNEQUIN, ...this.scenes.files.map((f) => f.name).filter((n) => isModel(n))];
    $<HTMLSelectElement>('actor-model').replaceChildren(...[...new Set(names)].map((n) => new Option(n, n)));
  }

  async newSession(): Promise<void> {
    document.body.dataset.busy = '1';
    window.clearTimeout(this.saveTimer); // a pending save of the old session must not outlive it
    try {
      await store.clearAll();
      this.model = null;
      this.use(new Session());
      this.end = 60;
      this.setFrame(0);
      this.changed();
    } finally {
      delete document.body.dataset.busy;
    }
  }

  base(): string {
    return this.session.file.replace(/\.[^.]+$/, '');
  }

  download(data: BlobPart, name: string, type: string): void {
    const a = document.createElement('a');
    a.href = URL.createObjectURL(new Blob([data], { type }));
    a.download = name;
    document.body.appendChild(a);
    a.click();
    a.remove();
    setTimeout(() => URL.revokeObjectURL(a.href), 10_000);
  }

  toast(text: string, info = false): void {
    const t = $('toast');
    t.textContent = text;
    t.className = info ? 'toast info' : 'toast';
    t.hidden = false;
    window.clearTimeout(Number(t.dataset.timer));
    t.dataset.timer = String(window.setTimeout(() => (t.hidden = true), 6000));
  }

  // --- panels ---------------------------------------------------------------------------

  renderRig(): void {
    const r = this.report;
    const inferred = r.joints.filter((j) => j.found_by === 'inferred').length;
    $('rig-summary').textContent =
      `${r.joints.length} joints${inferred ? ` (${inferred} inferred inside whole-limb chunks)` : ''} · height ${r.height.toFixed(2)} m · ` +
      `${r.body_plan}, ${r.legs.length} legs${r.humanoid ? ' · humanoid' : ''} · faces ${r.facing}`;
    $('rig-summary').dataset.plan = r.body_plan;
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
        span.onclick = () => this.select(i);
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
    root.value = (JSON.parse(this.session.project()) as ProjectFile).rig.root ?? '';
    this.select(this.selected);
  }

  renderPose(rebuild = true): void {
    if (!this.editPose) return;
    const j = this.report.joints[this.selected];
    $('joint-name').textContent = j ? `${j.name} (${j.kind})` : '';
    const host = $('pose-axes');
    if (!j) return void host.replaceChildren();
    const a = this.editPose.joints[j.name] ?? [0, 0, 0];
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
        range.oninput = () => this.setAngle(j, k, Number(range.value));
        num.onchange = () => this.setAngle(j, k, Number(num.value));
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
    host.querySelectorAll<HTMLInputElement>('input[type=number]').forEach((n, k) => (n.value = String(Math.round(a[k] * 100) / 100)));
    $('root-move').hidden = j.parent !== null;
    ['root-x', 'root-y', 'root-z'].forEach((id, k) => ($<HTMLInputElement>(id).value = this.editPose.root[k].toFixed(3)));
    if (!this.poseDirty) $('pose-note').textContent = this.current().keys.includes(this.frame) ? `key at frame ${this.frame}` : '';
  }

  renderClips(): void {
    const sel = $<HTMLSelectElement>('clip');
    const cs = this.clips();
    sel.replaceChildren(...cs.map((c, i) => new Option(`${c.name} (${c.last_frame + 1} frames)`, String(i))));
    sel.value = String(this.clip);
    const c = cs[this.clip];
    $<HTMLSelectElement>('interp').value = c.interp;
    $<HTMLInputElement>('fps').value = String(c.fps);
    $<HTMLInputElement>('inbetweens').value = String(Math.round(this.session.inbetweens(this.clip) * 10) / 10);
  }

  renderClock(): void {
    const c = this.current();
    $('current-frame').textContent = String(Math.floor(this.frame));
    $('clock').textContent = (this.frame / c.fps).toFixed(2);
    $<HTMLInputElement>('scrub').value = String(this.frame);
    const cursor = document.querySelector<HTMLElement>('.dopesheet .cursor');
    if (cursor) cursor.style.left = `calc(96px + (100% - 96px) * ${this.frame / this.end})`;
  }

  renderTimeline(): void {
    const c = this.current();
    $('last-frame').textContent = String(c.last_frame);
    $<HTMLInputElement>('frame-input').value = String(Math.round(this.frame));
    $<HTMLInputElement>('end-frame').value = String(this.end);
    const scrub = $<HTMLInputElement>('scrub');
    scrub.max = String(this.end);
    this.renderDopeSheet();
    this.renderClock();
  }

  /** One row for all keys, one per joint: a joint's key is bright where it changes. */
  renderDopeSheet(): void {
    if (!this.session.clips().includes('{')) return;
    const ds = $('dopesheet');
    const clip = (JSON.parse(this.session.project()) as ProjectFile).clips[this.clip];
    const x = (f: number) => `${(f / this.end) * 100}%`;
    const rows: HTMLElement[] = [];
    const row = (label: string, joint: number | null) => {
      const r = document.createElement('div');
      r.className = 'dsrow';
      if (joint !== null) r.dataset.joint = String(joint);
      const l = Object.assign(document.createElement('span'), { className: 'label', textContent: label });
      if (joint !== null) l.onclick = () => this.select(joint);
      const track = document.createElement('div');
      track.className = 'track';
      track.onpointerdown = (e) => {
        if (e.target !== track) return;
        const b = track.getBoundingClientRect();
        this.setFrame(((e.clientX - b.left) / b.width) * this.end);
      };
      r.append(l, track);
      rows.push(r);
      return track;
    };
    const all = row('keys', null);
    clip.keys.forEach((k) => all.appendChild(this.keyMark(k.frame, x(k.frame), false)));
    this.report.joints.forEach((j, i) => {
      const t = row(j.name, i);
      clip.keys.forEach((k, n) => {
        const prev = n > 0 ? clip.keys[n - 1].joints[j.name] : null;
        const same = !!prev && prev.every((v, a) => Math.abs(v - k.joints[j.name][a]) < 1e-3);
        t.appendChild(this.keyMark(k.frame, x(k.frame), same));
      });
    });
    const cursor = document.createElement('div');
    cursor.className = 'cursor';
    rows[0].appendChild(cursor);
    ds.replaceChildren(...rows);
    this.select(this.selected);
  }

  /** A key diamond: click goes to its frame, drag moves the key. */
  keyMark(frame: number, left: string, same: boolean): HTMLElement {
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
        to = Math.max(0, Math.round(((m.clientX - b.left) / b.width) * this.end));
        k.style.left = `${(to / this.end) * 100}%`;
      };
      k.onpointerup = () => {
        k.onpointermove = k.onpointerup = null;
        if (to === frame) return this.setFrame(frame);
        if (this.edit(() => this.session.move_key(this.clip, frame, to))) this.setFrame(to);
        else this.renderDopeSheet();
      };
    };
    return k;
  }

  renderHistory(): void {
    const h = this.mode === 'edit' ? this.history : this.scenes.history;
    $<HTMLButtonElement>('undo').disabled = !h.canUndo;
    $<HTMLButtonElement>('redo').disabled = !h.canRedo;
  }

  renderAmplitudeChoices(): void {
    const kinds = [...new Set(this.report.joints.slice(1).map((j) => j.kind))];
    const names = this.report.joints.slice(1).map((j) => j.name).filter((n) => !kinds.includes(n));
    $<HTMLSelectElement>('amp-what').replaceChildren(
      new Option('all joints', 'all'),
      ...kinds.map((k) => new Option(`every ${k}`, k)),
      ...names.map((n) => new Option(n, n)),
    );
    const note = this.session.gait_note();
    $<HTMLButtonElement>('generate').disabled = !this.session.humanoid;
    $<HTMLButtonElement>('generate').title = note;
    $('motion-note').textContent = note ? `${note}: key it by hand` : '';
  }

  renderMeasurements(): void {
    const t = $('measurements');
    let m: Record<string, any>;
    try {
      m = JSON.parse(this.session.measure(this.clip));
    } catch (e) {
      t.replaceChildren();
      return;
    }
    const rows: [string, string][] = [];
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

  generate(spec: string): void {
    let res: { index: number; transitions: unknown[]; clamps: unknown[] } | null = null;
    const req = { spec, seconds: Number($<HTMLInputElement>('gait-seconds').value) || 6, fps: this.current().fps };
    document.body.dataset.busy = '1';
    // Let the page paint "busy" before the core works.
    setTimeout(() => {
      if (this.edit(() => (res = JSON.parse(this.session.generate(JSON.stringify(req)))))) {
        this.clip = res!.index;
        this.end = this.current().last_frame;
        this.setFrame(0);
        this.changed();
        $('motion-note').textContent = `${spec}: ${this.current().keys.length} keys, ${res!.transitions.length} transitions, ${res!.clamps.length} clamps`;
      }
      delete document.body.dataset.busy;
    }, 10);
  }
}

function msg(e: unknown): string {
  return e instanceof Error ? e.message : String(e);
}
function esc(s: string): string {
  return s.replace(/[&<>"]/g, (c) => ({ '&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;' })[c]!);
}

// --- wiring -----------------------------------------------------------------------------

const app = new App();
(window as unknown as { studio: App }).studio = app;

function wire(): void {
  const click = (id: string, f: () => void) => ($(id).onclick = f);
  $<HTMLInputElement>('model-input').onchange = (e) => {
    const input = e.target as HTMLInputElement;
    if (input.files?.length) app.openFiles(input.files).finally(() => (input.value = ''));
  };
  const vp = $('viewport');
  vp.ondragover = (e) => e.preventDefault();
  vp.ondrop = (e) => {
    e.preventDefault();
    if (e.dataTransfer?.files.length) app.openFiles(e.dataTransfer.files);
  };
  click('new', () => app.newSession());
  click('undo', () => app.undo());
  click('redo', () => app.redo());
  click('export-glb', () => {
    if (app.mode === 'edit') return app.download(app.session.export_glb() as BlobPart, `${app.base()}.glb`, 'model/gltf-binary');
    try {
      app.download(app.scenes.stage.glb() as BlobPart, 'scene.glb', 'model/gltf-binary');
    } catch (e) {
      app.toast(msg(e));
    }
  });
  click('export-csv', () => {
    try {
      app.download(app.scenes.stage.report(0.05), 'scene.csv', 'text/csv');
    } catch (e) {
      app.toast(msg(e));
    }
  });
  click('export-video', () => {
    if (!app.scenes.scene.actors.length) return app.toast('add an actor first');
    app.scenes.recordVideo((b, name) => app.download(b, name, 'video/webm'));
  });
  click('save-scene', () => app.download(JSON.stringify(app.scenes.scene, null, 2), 'scene.json', 'application/json'));
  click('new-scene', () => {
    app.scenes.stopLive();
    app.scenes.set(structuredClone(EMPTY_SCENE));
    app.scenes.frame();
    app.renderHistory();
  });
  $<HTMLSelectElement>('mode').onchange = (e) => app.setMode((e.target as HTMLSelectElement).value as App['mode']);
  const sc = app.scenes;
  click('add-actor', () => sc.setTool('place-actor'));
  click('remove-actor', () => {
    if (!sc.scene.actors.length) return;
    sc.edit((s) => s.actors.splice(sc.actor, 1));
    app.renderHistory();
  });
  $<HTMLInputElement>('actor-name').onchange = (e) => {
    const name = (e.target as HTMLInputElement).value.trim();
    if (name) sc.edit((s) => (s.actors[sc.actor].name = name));
  };
  $<HTMLInputElement>('actor-heading').onchange = (e) => sc.edit((s) => (s.actors[sc.actor].heading = Number((e.target as HTMLInputElement).value) || 0));
  click('add-point', () => sc.setTool(sc.tool === 'add-point' ? 'none' : 'add-point'));
  click('delete-point', () => sc.deletePoint());
  click('hold-point', () => sc.addHold());
  click('measure', () => sc.setTool(sc.tool === 'measure' ? 'none' : 'measure'));
  click('add-label', () => sc.setTool('label'));
  click('add-camera', () => {
    const p = app.view.camera.position;
    const t = app.view.controls.target;
    const r = (v: number) => Math.round(v * 100) / 100;
    sc.edit((s) => s.cameras.push({ name: `camera ${s.cameras.length + 1}`, position: [r(p.x), r(p.y), r(p.z)], look_at: [r(t.x), r(t.y), r(t.z)], fov: Math.round(app.view.camera.fov) }));
  });
  click('add-prop', () => {
    const t = app.view.controls.target;
    sc.edit((s) => s.props.push({ name: `box ${s.props.length + 1}`, box: [1, 1, 1], position: [Math.round(t.x * 10) / 10, 0.5, Math.round(t.z * 10) / 10] }));
    sc.prop = sc.scene.props.length - 1;
    sc.rebuild();
  });
  $<HTMLInputElement>('prop-input').onchange = async (e) => {
    const input = e.target as HTMLInputElement;
    const files = await Promise.all([...(input.files ?? [])].map(async (f) => ({ name: f.name, bytes: new Uint8Array(await f.arrayBuffer()) })));
    input.value = '';
    const main = files.find((f) => isModel(f.name));
    if (!main) return app.toast('no model file among them (3DS, OBJ, glTF, GLB)');
    files.forEach((f) => sc.addFile(f.name, f.bytes));
    const t = app.view.controls.target;
    sc.edit((s) => s.props.push({ name: main.name.replace(/\.[^.]+$/, ''), file: main.name, position: [Math.round(t.x * 10) / 10, 0, Math.round(t.z * 10) / 10] }));
  };
  click('remove-prop', () => {
    if (sc.prop < 0) return app.toast('select a prop first');
    sc.edit((s) => s.props.splice(sc.prop, 1));
    sc.prop = -1;
    sc.rebuild();
  });
  click('record', () => sc.toggleRecord());
  click('scene-play', () => sc.play());
  $<HTMLInputElement>('scene-scrub').oninput = (e) => {
    sc.t = Number((e.target as HTMLInputElement).value);
    sc.show();
  };
  ['los-from', 'los-to'].forEach((id) => ($(id).onchange = () => (sc.renderPanels(), sc.show())));
  $('view-select').onchange = () => sc.show();
  window.addEventListener('keyup', (e) => {
    if (app.mode === 'control' && sc.key(e, false)) e.preventDefault();
  });
  click('export-bvh', () => app.download(app.session.export_bvh(app.clip), `${app.base()}-${app.current().name}.bvh`, 'text/plain'));
  click('export-project', () => app.download(JSON.stringify(JSON.parse(app.session.project()), null, 1), `${app.base()}.actorkit.json`, 'application/json'));
  click('help', () => ($('help-overlay').hidden = !$('help-overlay').hidden));
  click('help-close', () => ($('help-overlay').hidden = true));
  click('frame-all', () => app.view.frameAll());
  click('insert-key', () => app.insertKey());
  click('delete-key', () => app.deleteKey());
  click('play', () => app.play());
  click('step', () => app.setFrame(app.frame + 1));
  click('step-back', () => app.setFrame(app.frame - 1));
  click('first', () => app.setFrame(0));
  click('copy-pose', () => (app.clipboard = structuredClone(app.editPose)));
  click('paste-pose', () => {
    if (!app.clipboard) return app.toast('nothing copied yet');
    app.editPose = structuredClone(app.clipboard);
    app.poseDirty = true;
    app.showPose();
    app.renderPose();
    $('pose-note').textContent = 'pose pasted: press I to key it';
  });
  click('mirror-pose', () => {
    app.editPose = JSON.parse(app.session.mirror_pose(JSON.stringify(app.editPose)));
    app.poseDirty = true;
    app.showPose();
    app.renderPose();
    $('pose-note').textContent = 'pose mirrored: press I to key it';
  });
  ['root-x', 'root-y', 'root-z'].forEach((id, k) => ($<HTMLInputElement>(id).onchange = (e) => app.setRoot(k, Number((e.target as HTMLInputElement).value))));
  $<HTMLInputElement>('scrub').oninput = (e) => app.setFrame(Number((e.target as HTMLInputElement).value));
  $<HTMLInputElement>('frame-input').onchange = (e) => app.setFrame(Number((e.target as HTMLInputElement).value));
  $<HTMLInputElement>('end-frame').onchange = (e) => {
    app.end = Math.max(1, app.current().last_frame, Math.round(Number((e.target as HTMLInputElement).value)) || 60);
    app.renderTimeline();
    app.autosave();
  };
  $<HTMLSelectElement>('clip').onchange = (e) => {
    app.clip = Number((e.target as HTMLSelectElement).value);
    app.end = Math.max(60, app.current().last_frame);
    app.setFrame(0);
    app.changed();
  };
  click('new-clip', () => {
    if (app.edit(() => (app.clip = app.session.add_clip(`clip ${app.clips().length + 1}`, app.current().fps)))) app.setFrame(0);
  });
  click('delete-clip', () => {
    if (app.clips().length === 1) return app.toast('the last clip stays (make a new one first)');
    if (app.edit(() => (app.session.remove_clip(app.clip), (app.clip = Math.max(0, app.clip - 1))))) app.setFrame(0);
  });
  $<HTMLSelectElement>('interp').onchange = (e) => {
    if (app.edit(() => app.session.set_interp(app.clip, (e.target as HTMLSelectElement).value))) app.setFrame(app.frame);
  };
  $<HTMLInputElement>('fps').onchange = (e) => app.edit(() => app.session.set_fps(app.clip, Number((e.target as HTMLInputElement).value)));
  click('generate', () => app.generate($<HTMLSelectElement>('gait').value));
  const gaits = ['walk', 'run', 'mark-time', 'jump', 'stand'];
  $<HTMLSelectElement>('blend-a').replaceChildren(...gaits.map((g) => new Option(g, g)));
  $<HTMLSelectElement>('blend-b').replaceChildren(...gaits.map((g) => new Option(g, g)));
  $<HTMLSelectElement>('blend-b').value = 'run';
  const blendSpec = () => {
    const w = Number($<HTMLInputElement>('blend-w').value);
    return `${$<HTMLSelectElement>('blend-a').value}:${w}+${$<HTMLSelectElement>('blend-b').value}:${100 - w}`;
  };
  const showBlend = () => ($('blend-label').textContent = blendSpec().replace(/:(\d+)/g, ' $1%').replace('+', ' + '));
  ['blend-a', 'blend-b', 'blend-w'].forEach((id) => ($(id).oninput = showBlend));
  showBlend();
  click('blend', () => app.generate(blendSpec()));
  click('generate-sequence', () => app.generate($<HTMLInputElement>('sequence').value));
  click('amplitude', () => {
    let clamps: unknown[] = [];
    const what = $<HTMLSelectElement>('amp-what').value;
    const t = Number($<HTMLInputElement>('amp-t').value);
    if (app.edit(() => (clamps = JSON.parse(app.session.amplitude(app.clip, what, t))))) {
      $('motion-note').textContent = `amplitude ${what} × ${t}: ${clamps.length} values clamped into the limits`;
      app.setFrame(app.frame);
    }
  });
  click('set-inbetweens', () => {
    const n = Math.max(0, Math.round(Number($<HTMLInputElement>('inbetweens').value)));
    if (app.edit(() => app.session.set_inbetweens(app.clip, n))) app.setFrame(app.frame);
  });
  let limits: unknown = null;
  $<HTMLInputElement>('rig-limits').onchange = async (e) => {
    const f = (e.target as HTMLInputElement).files?.[0];
    if (!f) return;
    try {
      limits = JSON.parse(await f.text());
      $('rig-limits-name').textContent = f.name;
    } catch (err) {
      app.toast(`${f.name}: ${msg(err)}`);
    }
  };
  click('unit-fix', () => rerig({ root: $<HTMLSelectElement>('rig-root').value || null, height: null, limits, metric: true }));
  click('rerig', () => {
    const height = Number($<HTMLInputElement>('rig-height').value) || null;
    rerig({ root: $<HTMLSelectElement>('rig-root').value || null, height, limits });
  });
  function rerig(opts: object): void {
    let dropped: string[] = [];
    if (app.edit(() => (dropped = JSON.parse(app.session.rerig(JSON.stringify(opts)))))) {
      app.afterRigChange();
      app.ensureClip();
      app.setFrame(app.frame);
      app.changed();
      app.toast(dropped.length ? `${dropped.join('; ')} (Undo brings them back)` : 're-rigged', !dropped.length);
    }
  }
  const toggle = (id: string, key: keyof View['toggles']) =>
    ($<HTMLInputElement>(id).onchange = (e) => {
      app.view.toggles[key] = (e.target as HTMLInputElement).checked;
      app.view.applyToggles();
      app.showPose();
    });
  toggle('show-loops', 'loops');
  toggle('show-joints', 'joints');
  toggle('show-bones', 'bones');
  toggle('show-frames', 'frames');
  toggle('show-accessories', 'accessories');
  toggle('show-onion', 'onion');

  window.addEventListener('keydown', (e) => {
    // Typing into a field keeps its keys; a number box only needs digits, signs and arrows, so
    // letter shortcuts (I after typing an angle) still work from it.
    const t = e.target as HTMLInputElement;
    const typing = t.tagName === 'TEXTAREA' || (t.tagName === 'INPUT' && !['range', 'checkbox', 'number', 'file'].includes(t.type));
    const numberKey = t.type === 'number' && !/^[a-zA-Z?]$/.test(e.key);
    if (typing || numberKey || (t.tagName === 'SELECT' && !e.ctrlKey)) return;
    const k = e.key;
    const ctrl = e.ctrlKey || e.metaKey;
    if (app.mode === 'control' && !ctrl && sc.key(e, true)) return e.preventDefault();
    if (app.mode !== 'edit' && !ctrl) {
      if (k === ' ') sc.play();
      else if (k === 'Escape') sc.setTool('none');
      else if ((k === 'Delete' || k === 'Backspace') && app.mode === 'scene') sc.deletePoint();
      else if (k === '?') $('help').click();
      else return;
      return e.preventDefault();
    }
    if (ctrl && k.toLowerCase() === 'z') (e.shiftKey ? app.redo() : app.undo());
    else if (ctrl && k.toLowerCase() === 'y') app.redo();
    else if (ctrl && k.toLowerCase() === 'c') $('copy-pose').click();
    else if (ctrl && k.toLowerCase() === 'v') $('paste-pose').click();
    else if (ctrl) return;
    else if (k === ' ') app.play();
    else if (k === 'ArrowRight') app.setFrame(app.frame + 1);
    else if (k === 'ArrowLeft') app.setFrame(app.frame - 1);
    else if (k === 'Home') app.setFrame(0);
    else if (k === 'i' || k === 'I') app.insertKey();
    else if (k === 'Delete' || k === 'Backspace') app.deleteKey();
    else if (k === 'm' || k === 'M') $('mirror-pose').click();
    else if (k === 'f' || k === 'F') app.view.frameAll();
    else if (k === 'o' || k === 'O') $('show-onion').click();
    else if (k === '?') $('help').click();
    else if (k === 'Escape') $('help-overlay').hidden = true;
    else return;
    e.preventDefault();
  });
}

wire();
app
  .boot()
  .then(() => {
    app.changed();
    document.body.dataset.mode = app.mode;
    document.body.dataset.ready = '1';
  })
  .catch((e) => app.toast(`the core did not start: ${msg(e)}`));

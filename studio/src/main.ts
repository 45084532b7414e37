// actorkit studio: the movement edit system (paper Fig. 6a). State lives in the core's Session;
// this file turns clicks and keys into calls on it and shows the answers.
import './style.css';
import { AXES, type Angles, type ClipInfo, type JointInfo, type ModelFiles, type Pose, type ProjectFile, type Report, Session, isModel, isProject, loadCore } from './core';
import { Jobs } from './work/jobs';
import * as work from './edit/work';
import { History } from './history';
import * as store from './store';
import { $, esc, msg, nextTask } from './dom';
import * as panels from './edit/panels';
import { wire } from './edit/controls';
import { View } from './view';
import { EMPTY_SCENE, SceneMode, type SceneFile } from './scene/mode';

const MANNEQUIN = 'mannequin.3ds';
const ONION = 5;

export class App {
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
  /** The pose as the clip gives it at this frame: what the unkeyed marks compare with. */
  keyedPose!: Pose;
  selected = 0;
  clipboard: Pose | null = null;
  history = new History();
  /** The worker that reads, rigs, makes motions and exports (the page only draws and edits). */
  jobs = new Jobs();
  /** The last motion capture retargeted (to retarget again with another mapping). */
  capture: { name: string; bytes: Uint8Array } | null = null;
  /** This model's rigs made so far, as snapshot bytes by their options (see edit/work.ts). */
  rigs = new Map<string, Uint8Array>();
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
    this.scenes.onChange = () => this.renderHistory();
    this.scenes.jobs = this.jobs;
    this.jobs.onProgress = (text) => {
      $('work').hidden = text === null;
      $('work-text').textContent = text ?? '';
    };
  }

  async setMode(m: 'edit' | 'control' | 'scene'): Promise<void> {
    if (m !== 'edit' && !this.scenes.scene.actors.length) {
      // A scene to start from: the actor being edited, standing at the origin.
      if (this.model && this.model.name !== MANNEQUIN) this.model.files.forEach((f) => this.scenes.addFile(f.name, f.bytes));
      this.scenes.set({ ...structuredClone(EMPTY_SCENE), actors: [{ name: 'A', model: this.session.file, path: [{ at: [0, 0] }, { at: [0, 0], action: 'stand', frames: 30 }] }] }, false);
    }
    await this.scenes.staging; // the actors' models rigged in the worker first
    this.mode = m;
    document.body.dataset.mode = m;
    $<HTMLSelectElement>('mode').value = m;
    this.view.setEditorVisible(m === 'edit');
    this.view.setGridFor(m === 'edit' ? this.report.height : 1); // scenes are in metres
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

  /** Starts on the bundled mannequin; an autosaved model is rigged in the background after. */
  async boot(): Promise<void> {
    await loadCore();
    this.scenes.init();
    this.use(new Session());
    this.ensureClip();
    this.setFrame(0);
    try {
      await this.scenes.restore();
      this.renderModelChoices();
      const m = await store.loadMode();
      if (m === 'scene' || m === 'control') await this.setMode(m);
    } catch (e) {
      this.toast(`autosaved scene could not be restored: ${msg(e)}`);
    }
  }

  /** The autosaved model and session, back as they were (the model rigged in the worker). */
  async reopen(): Promise<void> {
    const first = this.session;
    document.body.dataset.busy = '1';
    try {
      const m = await store.loadModel();
      const st = await store.loadState();

      const s = m ? await work.openModel(this, m) : null;
      if (this.session !== first) return s?.free(); // the user opened something else meanwhile
      if (s) {
        this.model = m ?? null;
        this.use(s);
      }
      if (st) {
        await work.loadProject(this, st.project);
        this.clip = st.clip;
        this.end = st.end;
        this.afterRigChange();
        this.ensureClip();
        this.setFrame(st.frame);
      }
      this.changed();
      // Nothing autosaved: a first visit. Say where to begin until the user does something.
      $('hint').hidden = !!(m || st);
    } catch (e) {
      work.say(this, new Error(`the autosaved session could not be reopened: ${msg(e)}`));
    } finally {
      if (!this.jobs.busy) delete document.body.dataset.busy;
    }
  }

  /** Takes a new session (a model opened): fresh rig, fresh history. */
  use(s: Session): void {
    this.session?.free();
    this.session = s;
    this.rigs.clear();
    this.capture = null; // a capture's mapping is for the rig it was made on
    $('capture-box').hidden = true;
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
    if (!work.applyProject(this, s.project)) return this.toast('that step’s rig is no longer kept: it cannot be restored');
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
    work.applyProject(this, s.project);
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
    if (document.body.dataset.ready) $('hint').hidden = true;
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
      this.keyedPose = structuredClone(this.editPose);
      this.poseDirty = false;
      this.view.setActor(this.session, this.report);
      this.view.setGridFor(this.mode === 'edit' ? this.report.height : 1);
      this.selected = Math.min(this.selected, this.report.joints.length - 1);
      this.renderRig();
      this.renderAmplitudeChoices();
    }
    $('joint-count').textContent = String(this.session.joint_count);
    $('file-name').textContent = this.session.file;
  }

  // --- frames and poses -----------------------------------------------------------------

  setFrame(f: number): void {
    const to = Math.max(0, Math.round(f));
    // A pose not keyed would be the clip's again on another frame: ask first (key it, or let it go).
    if (this.poseDirty && to !== this.frame) {
      const at = this.frame;
      if (window.confirm(`The pose at frame ${at} has changes that are not keyed (marked orange). Key them at frame ${at} before moving on? Cancel lets them go.`)) this.insertKey();
      else this.toast(`the changes at frame ${at} were not keyed and are gone (press I to key a pose)`, true);
    }
    this.frame = to;
    this.editPose = JSON.parse(this.session.pose_at(this.clip, this.frame));
    this.keyedPose = structuredClone(this.editPose);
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
    this.view.follow([this.editPose.root[0], this.editPose.root[2]]);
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
    document.body.dataset.busy = '1';
    try {
      const files = await Promise.all([...list].map(async (f) => ({ name: f.name, bytes: new Uint8Array(await f.arrayBuffer()) })));
      const jsons = files.filter((f) => isProject(f.name)).map((f) => ({ f, v: JSON.parse(new TextDecoder().decode(f.bytes)) }));
      const sceneFile = jsons.find((j) => Array.isArray(j.v.actors));
      if (sceneFile) return await this.openScene(sceneFile.v, files.filter((f) => f !== sceneFile.f));
      const capture = files.find((f) => f.name.toLowerCase().endsWith('.bvh'));
      if (capture && this.mode === 'edit' && !files.some((f) => isModel(f.name))) return await work.retarget(this, capture);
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
        const s = await work.openModel(this, m, projectText);
        this.model = m;
        this.reportText = '';
        this.use(s);
        await store.saveModel(m);
        this.setFrame(0);
        this.changed();
      } else if (projectText) {
        const wants = Session.project_model(projectText);
        if (wants === this.session.file) {
          const before = this.snapshot();
          await work.loadProject(this, projectText);
          this.history.push(before);
          this.afterRigChange();
        } else if (wants === MANNEQUIN) {
          this.model = null;
          this.use(new Session());
          await work.loadProject(this, projectText);
          this.afterRigChange();
          await store.saveModel(null);
        } else {
          throw new Error(`this project is for ${wants}: open it together with that model (select both files)`);
        }
        this.ensureClip();
        this.setFrame(0);
        this.changed();
      } else throw new Error('no model, project or capture among the files (3DS, PRJ, OBJ, glTF, GLB, .json, .bvh)');
    } catch (e) {
      work.say(this, e);
    } finally {
      if (!this.jobs.busy) delete document.body.dataset.busy;
    }
  }

  /** A scene file (with the model files it names): the scene modes take it. */
  async openScene(v: SceneFile, files: { name: string; bytes: Uint8Array }[]): Promise<void> {
    files.forEach((f) => this.scenes.addFile(f.name, f.bytes));
    this.scenes.history.clear();
    if (this.scenes.set(v, false)) {
      await this.scenes.staging;
      await nextTask(); // the scene staged and drawn in one task, the mode's panels in the next
      this.scenes.t = 0;
      await this.setMode(this.mode === 'edit' ? 'scene' : this.mode);
      this.scenes.frame();
      this.renderModelChoices();
    }
  }

  renderModelChoices(): void {
    const names = [MANNEQUIN, ...this.scenes.files.map((f) => f.name).filter((n) => isModel(n))];
    $<HTMLSelectElement>('actor-model').replaceChildren(...[...new Set(names)].map((n) => new Option(n, n)));
  }

  async newSession(): Promise<void> {
    // Starting over loses the session: ask first when there is anything to lose.
    const work = this.model !== null || this.clips().length > 1 || this.current().keys.length > 1;
    if (work && !window.confirm('Start over with the default actor? The clips and the autosave are cleared (Save project first to keep them).')) return;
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

  /** A message: news fades after 6 s; an error stays until it is clicked away, so it can be read. */
  toast(text: string, info = false): void {
    const t = $('toast');
    t.textContent = text;
    t.className = info ? 'toast info' : 'toast';
    t.title = info ? '' : 'click to close';
    t.hidden = false;
    t.onclick = () => (t.hidden = true);
    window.clearTimeout(Number(t.dataset.timer));
    if (info) t.dataset.timer = String(window.setTimeout(() => (t.hidden = true), 6000));
  }

  // --- panels ---------------------------------------------------------------------------

  renderRig(): void {
    panels.renderRig(this);
  }

  renderPose(rebuild = true): void {
    panels.renderPose(this, rebuild);
  }

  renderClips(): void {
    panels.renderClips(this);
  }

  renderClock(): void {
    panels.renderClock(this);
  }

  renderTimeline(): void {
    panels.renderTimeline(this);
  }

  /** One row for all keys, one per joint: a joint's key is bright where it changes. */
  renderDopeSheet(): void {
    panels.renderDopeSheet(this);
  }

  /** A key diamond: click goes to its frame, drag moves the key. */
  keyMark(frame: number, left: string, same: boolean): HTMLElement {
    return panels.keyMark(this, frame, left, same);
  }

  renderHistory(): void {
    panels.renderHistory(this);
  }

  renderAmplitudeChoices(): void {
    panels.renderAmplitudeChoices(this);
  }

  renderMeasurements(): void {
    panels.renderMeasurements(this);
  }

  generate(spec: string): Promise<void> {
    return work.generate(this, spec);
  }
}


// --- wiring -----------------------------------------------------------------------------

const app = new App();
(window as unknown as { studio: App }).studio = app;


wire(app);
app
  .boot()
  .then(() => {
    app.changed();
    document.body.dataset.mode = app.mode;
    document.body.dataset.ready = '1';
    return app.reopen();
  })
  .catch((e) => app.toast(`the core did not start: ${msg(e)}`));

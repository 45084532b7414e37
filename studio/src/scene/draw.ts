// Drawing helpers Scene and Control modes share.
import * as THREE from 'three';
import type { ActorState, PathPoint } from './mode';

/** Places an actor's part groups by their matrices (16 floats each, column-major). */
export function place(groups: THREE.Group[] | undefined, m: Float32Array): void {
  groups?.forEach((g, i) => {
    g.matrix.fromArray(m, i * 16);
    g.matrixWorldNeedsUpdate = true;
  });
}

/** A state's position as the status line shows it. */
export const fmt = (s: ActorState) => `${s.x.toFixed(3)}, ${s.y.toFixed(3)}, ${s.z.toFixed(3)}`;

/** A text label floating in the scene (a sprite that always faces the camera). */
export function label(text: string, at: THREE.Vector3): THREE.Sprite {
  const c = Object.assign(document.createElement('canvas'), { width: 256, height: 64 });
  const g = c.getContext('2d')!;
  g.fillStyle = 'rgba(20,24,28,0.75)';
  g.fillRect(0, 0, 256, 64);
  g.fillStyle = '#ffe080';
  g.font = '28px sans-serif';
  g.textAlign = 'center';
  g.textBaseline = 'middle';
  g.fillText(text, 128, 32, 240);
  const s = new THREE.Sprite(new THREE.SpriteMaterial({ map: new THREE.CanvasTexture(c), depthTest: false }));
  s.position.copy(at);
  s.scale.set(1.2, 0.3, 1);
  s.renderOrder = 6;
  return s;
}

/**
 * What one rebuild of the scene drew that the next may reuse: each actor part's geometry (the
 * same for every actor of one model and height) and one material per colour. The rest a rebuild
 * drew is freed when the next starts: WebGL buffers and textures live until disposed.
 */
export class Kept {
  private geometries = new Map<string, THREE.BufferGeometry>();
  private materials = new Map<string, THREE.Material>();

  geometry(key: string, make: () => THREE.BufferGeometry): THREE.BufferGeometry {
    let g = this.geometries.get(key);
    if (!g) this.geometries.set(key, (g = make()));
    return g;
  }

  material(key: string, make: () => THREE.Material): THREE.Material {
    let m = this.materials.get(key);
    if (!m) this.materials.set(key, (m = make()));
    return m;
  }

  /** Drops the geometries (a model file was replaced: its parts may differ). */
  forgetGeometry(): void {
    this.geometries.forEach((g) => g.dispose());
    this.geometries.clear();
  }

  /** Frees what is drawn under `root` and not kept, leaving the subtrees in `skip` alone. */
  free(root: THREE.Object3D, skip: THREE.Object3D[]): void {
    const kept = new Set<object>([...this.geometries.values(), ...this.materials.values()]);
    const visit = (o: THREE.Object3D) => {
      if (skip.includes(o)) return;
      const drawn = o as Partial<THREE.Mesh>;
      if (drawn.geometry && !kept.has(drawn.geometry)) drawn.geometry.dispose();
      for (const m of [drawn.material ?? []].flat()) {
        if (kept.has(m)) continue;
        (m as THREE.SpriteMaterial).map?.dispose();
        m.dispose();
      }
      o.children.forEach(visit);
    };
    root.children.forEach(visit);
  }
}

/**
 * An actor's path (the line as the core rounds it, `line` its x, z pairs) and its points, the
 * selected one white; each point knows its actor and index for picking.
 */
export function pathMarks(kept: Kept, line: Float32Array, path: PathPoint[], color: number, selected: number, actor: number): THREE.Object3D[] {
  const marks: THREE.Object3D[] = [];
  const xyz = new Float32Array((line.length / 2) * 3);
  for (let k = 0; k < line.length / 2; k++) xyz.set([line[2 * k], 0.01, line[2 * k + 1]], 3 * k);
  const track = new THREE.BufferGeometry().setAttribute('position', new THREE.BufferAttribute(xyz, 3));
  if (line.length > 2) marks.push(new THREE.Line(track, kept.material(`line ${color}`, () => new THREE.LineBasicMaterial({ color }))));
  const disc = kept.geometry('point', () => new THREE.CylinderGeometry(0.12, 0.12, 0.04, 20));
  path.forEach((p, k) => {
    const look = k === selected ? 0xffffff : color;
    const m = new THREE.Mesh(disc, kept.material(`point ${look}`, () => new THREE.MeshBasicMaterial({ color: look })));
    m.position.set(p.at[0], 0.02, p.at[1]);
    m.userData.point = [actor, k];
    marks.push(m);
  });
  return marks;
}

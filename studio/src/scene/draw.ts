// Drawing helpers Scene and Control modes share.
import * as THREE from 'three';
import type { ActorState } from '../scene';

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

// Drawing helpers Scene and Control modes share.
import type * as THREE from 'three';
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

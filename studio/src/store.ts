// Autosave in IndexedDB: the model's files (written when a model is opened) and the session state
// (written after every edit). A reload restores both; "New" clears them.
import type { ModelFiles } from './core';

export interface SavedState {
  project: string;
  clip: number;
  frame: number;
  end: number;
}

const DB = 'actorkit-studio';
const STORE = 'session';

function open(): Promise<IDBDatabase> {
  return new Promise((resolve, reject) => {
    const r = indexedDB.open(DB, 1);
    r.onupgradeneeded = () => r.result.createObjectStore(STORE);
    r.onsuccess = () => resolve(r.result);
    r.onerror = () => reject(r.error);
  });
}

async function run<T>(mode: IDBTransactionMode, f: (s: IDBObjectStore) => IDBRequest<T> | void): Promise<T | undefined> {
  const db = await open();
  try {
    return await new Promise<T | undefined>((resolve, reject) => {
      const tx = db.transaction(STORE, mode);
      const req = f(tx.objectStore(STORE));
      tx.oncomplete = () => resolve(req ? req.result : undefined);
      tx.onerror = () => reject(tx.error);
    });
  } finally {
    db.close();
  }
}

export const saveModel = (m: ModelFiles | null) => run('readwrite', (s) => s.put(m, 'model'));
export const saveState = (st: SavedState) => run('readwrite', (s) => s.put(st, 'state'));
export const loadModel = () => run<ModelFiles | null>('readonly', (s) => s.get('model'));
export const loadState = () => run<SavedState>('readonly', (s) => s.get('state'));
export const clearAll = () => run('readwrite', (s) => s.clear());

export interface SavedScene {
  text: string;
  files: { name: string; bytes: Uint8Array }[];
  t: number;
}
export const saveScene = (s: SavedScene | null) => run('readwrite', (st) => st.put(s, 'scene'));
export const loadScene = () => run<SavedScene | null>('readonly', (s) => s.get('scene'));
export const saveMode = (m: string) => run('readwrite', (s) => s.put(m, 'mode'));
export const loadMode = () => run<string>('readonly', (s) => s.get('mode'));

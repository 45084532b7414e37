// Undo / redo over whole-session snapshots (the project JSON and which clip is current): every
// edit, rig changes included, is one step back.
export class History {
  private back: string[] = [];
  private ahead: string[] = [];
  constructor(private readonly limit = 200) {}

  /** Call with the state as it was before an edit. */
  push(before: string): void {
    this.back.push(before);
    if (this.back.length > this.limit) this.back.shift();
    this.ahead = [];
  }
  /** The state to go back to, given the current one (kept for redo). */
  undo(current: string): string | undefined {
    const s = this.back.pop();
    if (s !== undefined) this.ahead.push(current);
    return s;
  }
  redo(current: string): string | undefined {
    const s = this.ahead.pop();
    if (s !== undefined) this.back.push(current);
    return s;
  }
  clear(): void {
    this.back = [];
    this.ahead = [];
  }
  get canUndo(): boolean {
    return this.back.length > 0;
  }
  get canRedo(): boolean {
    return this.ahead.length > 0;
  }
}

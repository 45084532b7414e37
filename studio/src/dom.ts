// Small DOM helpers every panel uses.

/** The element with this id (the page's markup is fixed, so a missing id is a bug). */
export const $ = <T extends HTMLElement = HTMLElement>(id: string) => document.getElementById(id) as T;

/** A thrown value as a message. */
export function msg(e: unknown): string {
  return e instanceof Error ? e.message : String(e);
}

/** Text made safe for innerHTML. */
export function esc(s: string): string {
  return s.replace(/[&<>"]/g, (c) => ({ '&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;' })[c]!);
}

/** `v` rounded to `d` decimals. */
export const round = (v: number, d = 2) => Math.round(v * 10 ** d) / 10 ** d;

/** Lets the page draw and answer input before going on (a new task). */
export const nextTask = () => new Promise<void>((resolve) => setTimeout(resolve, 0));

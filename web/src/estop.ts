// The emergency stop's page side (issue 15): a keyboard shortcut that never acts on a form
// control's key presses, and the failure alarm (a red banner, role=alert) that stays until the
// next successful press or an explicit dismiss.

/** The e-stop key. Escape: no form control of the page uses it for anything an operator would
 *  miss, and it is the key a hand finds without looking. Documented on the button and in
 *  docs/hmi.md. */
export const ESTOP_KEY = 'Escape';

/** True when a key press belongs to a form control (typing, choosing) and must not trigger a
 *  page shortcut: inputs, selects, text areas, contenteditable, and an open select's popup. */
export function inFormControl(target: EventTarget | null): boolean {
  const el = target as HTMLElement | null;
  if (!el || !el.tagName) return false;
  const tag = el.tagName;
  return tag === 'INPUT' || tag === 'SELECT' || tag === 'TEXTAREA' || el.isContentEditable;
}

/** Calls `fire` on the e-stop key outside form controls while `enabled()` (signed in). */
export function installEstopShortcut(enabled: () => boolean, fire: () => void) {
  window.addEventListener('keydown', (e) => {
    if (e.key !== ESTOP_KEY || e.repeat || !enabled() || inFormControl(e.target)) return;
    e.preventDefault();
    fire();
  });
}

/** The alarm banner: shown with the message, hidden by clear(). */
export class EstopAlarm {
  constructor(private el: HTMLElement, private text: HTMLElement) {}
  raise(message: string) {
    this.text.textContent = message;
    this.el.hidden = false;
  }
  clear() {
    this.text.textContent = '';
    this.el.hidden = true;
  }
  get raised() {
    return !this.el.hidden;
  }
}

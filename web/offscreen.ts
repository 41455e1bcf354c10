// Drawing in a worker (OffscreenCanvas): the camera controls there listen to a stand-in for the
// canvas, fed with the page's pointer events by message. Both halves are here.

/** What the camera controls need of an element, for events that come by message. */
export class ElementProxy extends EventTarget {
  style: Record<string, string> = {};
  clientWidth = 1;
  clientHeight = 1;
  left = 0;
  top = 0;
  get ownerDocument(): this {
    return this;
  }
  getBoundingClientRect() {
    return { left: this.left, top: this.top, width: this.clientWidth, height: this.clientHeight, right: this.left + this.clientWidth, bottom: this.top + this.clientHeight, x: this.left, y: this.top };
  }
  getRootNode(): this {
    return this;
  }
  setPointerCapture(): void {}
  releasePointerCapture(): void {}
  hasPointerCapture(): boolean {
    return false;
  }
  focus(): void {}
  /** Sets the element's place and size (the page's layout). */
  place(r: { width: number; height: number; left: number; top: number }): void {
    Object.assign(this, { clientWidth: r.width, clientHeight: r.height, left: r.left, top: r.top });
  }
  /** Delivers an event the page forwarded. */
  deliver(data: Record<string, unknown>): void {
    const e = new Event(data.type as string, { cancelable: true });
    Object.assign(e, data, { preventDefault() {}, stopPropagation() {} });
    this.dispatchEvent(e);
  }
}

/** Whether this browser can hand a canvas to a worker. */
export const canOffscreen = () => typeof HTMLCanvasElement !== 'undefined' && 'transferControlToOffscreen' in HTMLCanvasElement.prototype;

const fields = ['type', 'clientX', 'clientY', 'pointerId', 'pointerType', 'button', 'buttons', 'ctrlKey', 'metaKey', 'shiftKey', 'altKey', 'isPrimary', 'deltaX', 'deltaY', 'deltaMode'] as const;

/**
 * Forwards the events the camera controls read from `canvas` to `send` (a drag's moves and end
 * from the window, as pointer capture would); `skip(e)` keeps a pointer-down (and its drag) here.
 */
export function forwardEvents(canvas: HTMLElement, send: (e: Record<string, unknown>) => void, skip: (e: PointerEvent) => boolean = () => false): void {
  const data = (e: Event) => Object.fromEntries(fields.map((k) => [k, (e as unknown as Record<string, unknown>)[k]]));
  let dragging = 0;
  canvas.addEventListener('pointerdown', (e) => {
    if (skip(e)) return;
    dragging++;
    send(data(e));
  });
  for (const t of ['pointermove', 'pointerup', 'pointercancel']) {
    window.addEventListener(t, (e) => {
      if (!dragging) return;
      send(data(e));
      if (t !== 'pointermove') dragging = Math.max(0, dragging - 1);
    });
  }
  canvas.addEventListener(
    'wheel',
    (e) => {
      e.preventDefault();
      send(data(e));
    },
    { passive: false },
  );
  canvas.addEventListener('contextmenu', (e) => e.preventDefault());
}

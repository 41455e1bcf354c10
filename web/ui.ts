// What the three pages share: messages, charts with axes that fit their panel, and a link's state.

export const $ = <T extends HTMLElement>(id: string) => document.getElementById(id) as T;

/** A message in `el`: an error (styled, announced) or a notice; '' clears it. */
export function say(el: HTMLElement, text: string, kind: 'error' | 'notice' = 'error'): void {
  el.textContent = text;
  el.classList.toggle('error', kind === 'error' && text !== '');
  el.classList.toggle('notice', kind === 'notice' && text !== '');
}

/** An error as words for a person: the library's message without its prefix. */
export function words(e: unknown): string {
  return (e instanceof Error ? e.message : String(e)).replace(/^ptri: /, '');
}

export interface Series {
  values: ArrayLike<number>;
  /** x of each value (default: its index). */
  xs?: ArrayLike<number>;
  colour: string;
  label: string;
}

export interface ChartOptions {
  xLabel: string;
  yLabel: string;
  log?: boolean;
  /** A vertical marker (the shown version), in x units. */
  marker?: number;
}

const nice = (x: number) => {
  const e = 10 ** Math.floor(Math.log10(x));
  const m = x / e;
  return (m < 1.5 ? 1 : m < 3.5 ? 2 : m < 7.5 ? 5 : 10) * e;
};

const short = (x: number) => {
  const a = Math.abs(x);
  if (a >= 1e9) return `${+(x / 1e9).toPrecision(3)}G`;
  if (a >= 1e6) return `${+(x / 1e6).toPrecision(3)}M`;
  if (a >= 1e3) return `${+(x / 1e3).toPrecision(3)}k`;
  if (a > 0 && a < 0.01) return x.toExponential(0);
  return `${+x.toPrecision(3)}`;
};

/** Line series against x with labelled axes, drawn at the canvas's CSS size (sharp at any DPR). */
export function drawChart(canvas: HTMLCanvasElement, series: Series[], o: ChartOptions): void {
  const dpr = Math.min(window.devicePixelRatio || 1, 2);
  const w = Math.max(canvas.clientWidth, 120);
  const h = Math.max(canvas.clientHeight, 90);
  if (canvas.width !== Math.round(w * dpr) || canvas.height !== Math.round(h * dpr)) {
    canvas.width = Math.round(w * dpr);
    canvas.height = Math.round(h * dpr);
  }
  const g = canvas.getContext('2d');
  if (!g) return;
  g.setTransform(dpr, 0, 0, dpr, 0, 0);
  g.fillStyle = '#1b1e25';
  g.fillRect(0, 0, w, h);
  g.font = '11px system-ui, sans-serif';
  const pad = { l: 44, r: 8, t: 8, b: 30 };
  const pw = w - pad.l - pad.r;
  const ph = h - pad.t - pad.b;
  let [x0, x1, y0, y1] = [Infinity, -Infinity, Infinity, -Infinity];
  for (const s of series) {
    // the range from a sample of at most a few thousand values, and the ends
    const step = Math.max(1, Math.floor(s.values.length / 4096));
    for (let i = 0; i < s.values.length; i = i + step < s.values.length || i === s.values.length - 1 ? i + step : s.values.length - 1) {
      const x = s.xs ? s.xs[i] : i;
      const y = s.values[i];
      if (!Number.isFinite(y) || (o.log && y <= 0)) continue;
      x0 = Math.min(x0, x);
      x1 = Math.max(x1, x);
      y0 = Math.min(y0, y);
      y1 = Math.max(y1, y);
    }
  }
  g.fillStyle = '#9aa0aa';
  if (!Number.isFinite(x0)) {
    g.fillText('no data yet', pad.l + 8, pad.t + ph / 2);
    return;
  }
  if (!o.log) y0 = Math.min(y0, 0);
  if (x1 === x0) x1 = x0 + 1;
  if (y1 === y0) y1 = y0 + 1;
  const ly = (y: number) => (o.log ? Math.log10(y) : y);
  const [ly0, ly1] = [ly(y0), ly(y1)];
  const X = (x: number) => pad.l + ((x - x0) / (x1 - x0)) * pw;
  const Y = (y: number) => pad.t + ph - ((ly(Math.max(y, o.log ? y0 : -Infinity)) - ly0) / (ly1 - ly0)) * ph;
  // axes and ticks
  g.strokeStyle = '#3a3f4b';
  g.beginPath();
  g.moveTo(pad.l, pad.t);
  g.lineTo(pad.l, pad.t + ph);
  g.lineTo(pad.l + pw, pad.t + ph);
  g.stroke();
  g.textAlign = 'right';
  g.textBaseline = 'middle';
  const yTicks: number[] = [];
  if (o.log) {
    for (let e = Math.ceil(ly0); e <= Math.floor(ly1); e++) yTicks.push(10 ** e);
    if (yTicks.length < 2) yTicks.push(y0, y1);
  } else {
    const st = nice((y1 - y0) / 4);
    for (let y = Math.ceil(y0 / st) * st; y <= y1 + 1e-9 * st; y += st) yTicks.push(y);
  }
  for (const y of yTicks) {
    g.fillText(short(y), pad.l - 4, Y(y));
    g.strokeStyle = '#262a33';
    g.beginPath();
    g.moveTo(pad.l + 1, Y(y));
    g.lineTo(pad.l + pw, Y(y));
    g.stroke();
  }
  g.textAlign = 'center';
  g.textBaseline = 'top';
  const xs = nice((x1 - x0) / Math.max(2, Math.floor(pw / 70)));
  for (let x = Math.ceil(x0 / xs) * xs; x <= x1 + 1e-9 * xs; x += xs) g.fillText(short(x), X(x), pad.t + ph + 3);
  g.fillText(o.xLabel, pad.l + pw / 2, pad.t + ph + 16);
  g.save();
  g.translate(10, pad.t + ph / 2);
  g.rotate(-Math.PI / 2);
  g.textBaseline = 'middle';
  g.fillText(o.yLabel, 0, 0);
  g.restore();
  // the series, one point per pixel column at most
  for (const s of series) {
    g.strokeStyle = s.colour;
    g.lineWidth = 1.5;
    g.beginPath();
    const n = s.values.length;
    const stride = Math.max(1, Math.floor(n / pw));
    let first = true;
    for (let i = 0; i < n; i += stride) {
      const y = s.values[i];
      if (!Number.isFinite(y) || (o.log && y <= 0)) continue;
      const px = X(s.xs ? s.xs[i] : i);
      const py = Y(y);
      if (first) g.moveTo(px, py);
      else g.lineTo(px, py);
      first = false;
    }
    g.stroke();
  }
  if (o.marker !== undefined && Number.isFinite(o.marker)) {
    g.strokeStyle = '#fff';
    g.lineWidth = 1;
    g.beginPath();
    g.moveTo(X(o.marker), pad.t);
    g.lineTo(X(o.marker), pad.t + ph);
    g.stroke();
  }
}

/** Writes `params` into the address bar (no history entry). */
export function writeParams(params: Record<string, string | number | undefined>, hash = ''): void {
  const p = new URLSearchParams();
  for (const [k, v] of Object.entries(params)) if (v !== undefined && v !== '') p.set(k, String(v));
  history.replaceState(null, '', `?${p}${hash ? `#${hash}` : ''}`);
}

/** Bytes as base64url (for small point sets in a link). */
export function toBase64(bytes: Uint8Array): string {
  let s = '';
  for (let i = 0; i < bytes.length; i += 0x8000) s += String.fromCharCode(...bytes.subarray(i, i + 0x8000));
  return btoa(s).replace(/\+/g, '-').replace(/\//g, '_').replace(/=+$/, '');
}

export function fromBase64(text: string): Uint8Array {
  const s = atob(text.replace(/-/g, '+').replace(/_/g, '/'));
  const out = new Uint8Array(s.length);
  for (let i = 0; i < s.length; i++) out[i] = s.charCodeAt(i);
  return out;
}

/** Saves bytes or text as a download. */
export function download(name: string, data: BlobPart): void {
  const a = document.createElement('a');
  a.href = URL.createObjectURL(new Blob([data]));
  a.download = name;
  document.body.append(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(a.href), 1000);
}

/** Whether `bytes` begin with a ptri history file's magic word (`PTRIHIST`): a `.ptrih` from any page or `ptri … --save`. */
export function isHistoryFile(bytes: ArrayBuffer | Uint8Array): boolean {
  const b = bytes instanceof Uint8Array ? bytes : new Uint8Array(bytes);
  return b.length >= 8 && [...'PTRIHIST'].every((ch, i) => b[i] === ch.charCodeAt(0));
}

/** A history file's variant word (its header's fifth word): 0 the store itself (read), 1 the compact file (replayed). */
export function historyVariant(bytes: ArrayBuffer | Uint8Array): number {
  const b = bytes instanceof Uint8Array ? bytes : new Uint8Array(bytes);
  return b.length >= 20 ? new DataView(b.buffer, b.byteOffset, 20).getUint32(16, true) : -1;
}

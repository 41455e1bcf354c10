// The hull page's drawing in a worker of its own (see render.ts).
import { renderHost, type RenderRequest } from './render';

const handle = renderHost((m) => (self as unknown as Worker).postMessage(m));
self.onmessage = (ev: MessageEvent<RenderRequest>) => handle(ev.data);

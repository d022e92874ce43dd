// The connection to the server (docs/viewer.md): JSON messages out, each
// change numbered (`seq`); JSON messages and binary frames in. A frame is a
// little-endian u32 header length, the JSON header, then JPEG or PNG bytes.
// Keeps the counters the status line and scripts read (window.chiaro.stats).

const LATENCY_WINDOW = 30;

export class Connection {
  constructor(url, handlers) {
    this.handlers = handlers;
    this.seq = 0;
    this.sentAt = new Map();
    this.latencies = [];
    this.lastSeq = 0;
    this.stats = { frames: 0, last_latency_ms: 0, median_latency_ms: 0 };
    this.ws = new WebSocket(url);
    this.ws.binaryType = 'arraybuffer';
    this.ws.onopen = () => handlers.open?.();
    this.ws.onclose = () => handlers.close?.();
    this.ws.onmessage = (e) => this.receive(e.data);
  }

  // Sends a message; a change (anything but ack, pick, save, reload) gets a number.
  send(message) {
    if (this.ws.readyState !== WebSocket.OPEN) return;
    const out = { ...message };
    if (!['ack', 'pick', 'save', 'reload'].includes(message.type)) {
      out.seq = ++this.seq;
      this.sentAt.set(out.seq, performance.now());
    }
    this.ws.send(JSON.stringify(out));
  }

  async receive(data) {
    if (typeof data === 'string') {
      const message = JSON.parse(data);
      this.handlers[message.type]?.(message);
      return;
    }
    const view = new DataView(data);
    const length = view.getUint32(0, true);
    const header = JSON.parse(new TextDecoder().decode(new Uint8Array(data, 4, length)));
    // Acked on arrival: the server renders the next frame while this one decodes.
    this.send({ type: 'ack', frame: header.frame });
    const type = header.format === 'png' ? 'image/png' : 'image/jpeg';
    const blob = new Blob([new Uint8Array(data, 4 + length)], { type });
    const bitmap = await createImageBitmap(blob);
    if (header.frame < (this.shown ?? 0)) return; // a newer frame was decoded first
    this.shown = header.frame;
    this.count(header);
    await this.handlers.frame?.(header, bitmap, blob);
  }

  // Event-to-frame latency: from sending change `seq` to the first frame showing it.
  count(header) {
    this.stats.frames += 1;
    if (header.seq > this.lastSeq && this.sentAt.has(header.seq)) {
      const latency = performance.now() - this.sentAt.get(header.seq);
      for (const s of this.sentAt.keys()) if (s <= header.seq) this.sentAt.delete(s);
      this.lastSeq = header.seq;
      this.latencies.push(latency);
      if (this.latencies.length > LATENCY_WINDOW) this.latencies.shift();
      const sorted = [...this.latencies].sort((a, b) => a - b);
      this.stats.last_latency_ms = latency;
      this.stats.median_latency_ms = sorted[Math.floor(sorted.length / 2)];
    }
  }
}

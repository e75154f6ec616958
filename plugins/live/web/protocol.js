// A small Foxglove WebSocket protocol client for the page (subprotocol foxglove.websocket.v1):
// serverInfo, advertise, subscribe, binary message data, parameters and status messages.
"use strict";

class LiveClient {
  constructor(url, handlers) {
    this.handlers = handlers;
    this.channels = new Map();  // id -> channel
    this.subs = new Map();      // subscription id -> channel id
    this.nextSub = 1;
    this.ws = new WebSocket(url, ["foxglove.websocket.v1"]);
    this.ws.binaryType = "arraybuffer";
    this.ws.onopen = () => handlers.open && handlers.open();
    this.ws.onclose = () => handlers.close && handlers.close();
    this.ws.onmessage = (e) => this.receive(e.data);
  }

  receive(data) {
    if (typeof data === "string") {
      const m = JSON.parse(data);
      if (m.op === "advertise") for (const c of m.channels) this.channels.set(c.id, c);
      const h = this.handlers[m.op];
      if (h) h(m);
      return;
    }
    const view = new DataView(data);
    const op = view.getUint8(0);
    if (op === 1) {
      const sub = view.getUint32(1, true);
      const stamp = view.getBigUint64(5, true);
      const channel = this.channels.get(this.subs.get(sub));
      if (!channel || !this.handlers.message) return;
      const text = new TextDecoder().decode(new Uint8Array(data, 13));
      this.handlers.message(channel, JSON.parse(text), stamp);
    } else if (op === 2 && this.handlers.time) {
      this.handlers.time(view.getBigUint64(1, true));
    }
  }

  send(m) { if (this.ws.readyState === WebSocket.OPEN) this.ws.send(JSON.stringify(m)); }

  subscribe(channelId) {
    const id = this.nextSub++;
    this.subs.set(id, channelId);
    this.send({ op: "subscribe", subscriptions: [{ id, channelId }] });
    return id;
  }

  unsubscribe(id) {
    this.subs.delete(id);
    this.send({ op: "unsubscribe", subscriptionIds: [id] });
  }

  getParameters(names, id) { this.send({ op: "getParameters", parameterNames: names, id }); }
  setParameters(params, id) { this.send({ op: "setParameters", parameters: params, id }); }
  subscribeParameterUpdates(names) { this.send({ op: "subscribeParameterUpdates", parameterNames: names }); }
}

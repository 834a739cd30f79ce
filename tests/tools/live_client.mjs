#!/usr/bin/env node
// A live-view client built on Foxglove's own libraries: @foxglove/ws-protocol's
// FoxgloveClient (over `ws`) receives the advertisements and subscribes; every message is
// decoded with @foxglove/omgidl-serialization from the advertised omgidl schema text.
//
//   node live_client.mjs ws://127.0.0.1:PORT --seconds S [--topics a,b] [--bad MODE[,MODE...]]
// --seconds: how long to receive, from the first advertisement.
// --topics: subscribe to these (default: every advertised channel).
// --bad: one connection per listed mode, each misbehaving on its own connection, to test
//   the server's defences (one process for all: fewer node start-ups on a loaded machine):
//   malformed (text that is not JSON), unknown-op, unknown-channel (subscribe to id 999999),
//   binary (a binary client frame), errors (20 malformed messages), flood (2000 valid
//   unsubscribe messages at once), no-subprotocol (handshake without foxglove.websocket.v1),
//   stall (subscribe, then stop reading the socket).
// Prints one JSON object per connection (an array with --bad): {mode, serverName,
// subprotocol, advertised:[...], received:{topic: {schemaName, count, samples:[decoded...]}},
// statuses:[{level, message}], closed:{code, reason}|null, error}.
import WebSocket from "ws";
import wsProtocol from "@foxglove/ws-protocol";
import { readerFor, toJson } from "./omgidl_decode.mjs";

const { FoxgloveClient } = wsProtocol;  // a CommonJS package

const args = process.argv.slice(2);
const url = args[0];
const option = (name, fallback) => {
  const i = args.indexOf(name);
  return i >= 0 ? args[i + 1] : fallback;
};
const seconds = Number(option("--seconds", "1.5"));
const topics = option("--topics", "") ? option("--topics").split(",") : null;
const badModes = option("--bad", "") ? option("--bad").split(",") : null;

function misbehave(ws, mode) {
  if (mode === "malformed") ws.send("{not json");
  if (mode === "unknown-op") ws.send(JSON.stringify({ op: "launch", target: "moon" }));
  if (mode === "unknown-channel") ws.send(JSON.stringify({ op: "subscribe", subscriptions: [{ id: 77, channelId: 999999 }] }));
  if (mode === "binary") ws.send(new Uint8Array([1, 2, 3, 4]));
  if (mode === "errors") for (let i = 0; i < 20; ++i) ws.send("][");
  if (mode === "stall") ws._socket.pause();  // `ws` exposes its net.Socket; nothing reads it now
  if (mode === "flood") {
    for (let i = 0; i < 2000; ++i) ws.send(JSON.stringify({ op: "unsubscribe", subscriptionIds: [] }));
  }
}

// One connection; resolves with its result when its window ends or the server closes it.
function connect(mode) {
  return new Promise((resolve) => {
    const out = { mode, serverName: null, subprotocol: null, advertised: [], received: {}, statuses: [], closed: null, error: null };
    let done = false;
    const finish = () => {
      if (done) return;
      done = true;
      resolve(out);
    };
    const protocols = mode === "no-subprotocol" ? [] : [FoxgloveClient.SUPPORTED_SUBPROTOCOL];
    const ws = new WebSocket(url, protocols);
    ws.on("unexpected-response", (_req, res) => {
      out.error = `handshake refused: HTTP ${res.statusCode}`;
      finish();
    });
    const client = new FoxgloveClient({ ws });
    const bySubscription = new Map();
    // The window starts with the first advertisement, not at open: on a loaded machine a
    // starved process would otherwise run its timer before the data that arrived meanwhile.
    let windowStarted = false;
    client.on("open", () => (out.subprotocol = ws.protocol));
    client.on("serverInfo", (info) => (out.serverName = info.name));
    client.on("status", (s) => out.statuses.push({ level: s.level, message: s.message }));
    client.on("close", (e) => {
      out.closed = { code: e.code, reason: e.reason };
      finish();
    });
    client.on("error", (e) => (out.error = String(e?.message ?? e)));
    client.on("advertise", (channels) => {
      for (const c of channels) {
        out.advertised.push({ id: c.id, topic: c.topic, encoding: c.encoding, schemaName: c.schemaName, schemaEncoding: c.schemaEncoding });
        if (topics && !topics.includes(c.topic)) continue;
        const reader = readerFor(c.schemaName, c.schema, `channel ${c.topic}`);
        const id = client.subscribe(c.id);
        bySubscription.set(id, { topic: c.topic, reader });
        out.received[c.topic] = { schemaName: c.schemaName, count: 0, samples: [] };
      }
      if (!windowStarted) {
        windowStarted = true;
        if (mode) misbehave(ws, mode);
        setTimeout(finish, seconds * 1000);
      }
    });
    client.on("message", ({ subscriptionId, data }) => {
      const sub = bySubscription.get(subscriptionId);
      if (!sub) return;
      const entry = out.received[sub.topic];
      entry.count += 1;
      entry.samples.push(sub.reader.readMessage(new Uint8Array(data.buffer, data.byteOffset, data.byteLength)));
    });
  });
}

const results = await Promise.all((badModes ?? [null]).map(connect));
// Exit only once the pipe took everything: a large output is written asynchronously.
process.stdout.write(toJson(badModes ? results : results[0]) + "\n", () => process.exit(0));

#!/usr/bin/env node
// Decodes every message of an MCAP file with Foxglove's own decoder: the channel's omgidl
// schema text goes through @foxglove/omgidl-parser and @foxglove/omgidl-serialization, as in
// the Foxglove app, so a schema that Foxglove cannot parse or a payload it reads differently
// from our encoder shows up here. Prints one JSON object on stdout:
//   {topic: {schemaName, count, first, last}}   (first/last: decoded messages)
// Exit code 1 (message on stderr) if a schema does not parse or a message does not decode.
import { readFileSync } from "node:fs";
import { McapStreamReader } from "@mcap/core";
import { loadDecompressHandlers } from "@mcap/support";
import { parseIDL } from "@foxglove/omgidl-parser";
import { MessageReader } from "@foxglove/omgidl-serialization";

export function fail(message) {
  process.stderr.write(`omgidl_decode: ${message}\n`);
  process.exit(1);
}

// BigInt (int64/uint64 fields) and typed arrays become plain JSON numbers and arrays.
export function toJson(value) {
  return JSON.stringify(value, (_key, v) => {
    if (typeof v === "bigint") return Number(v);
    if (ArrayBuffer.isView(v)) return Array.from(v, (x) => (typeof x === "bigint" ? Number(x) : x));
    return v;
  });
}

// One MessageReader per schema, as Foxglove builds it from the advertised/recorded text.
export function readerFor(schemaName, schemaText, where) {
  try {
    return new MessageReader(schemaName, parseIDL(schemaText));
  } catch (error) {
    fail(`${where}: schema '${schemaName}' does not parse: ${error.message}`);
  }
}

async function main() {
  const file = process.argv[2];
  if (!file) {
    process.stderr.write("usage: omgidl_decode.mjs FILE\n");
    process.exit(2);
  }
  // Chunks may be zstd or lz4 compressed: the codecs Foxglove itself loads (@mcap/support).
  const decompressHandlers = await loadDecompressHandlers();
  const stream = new McapStreamReader({ validateCrcs: true, decompressHandlers });
  stream.append(readFileSync(file));
  const schemas = new Map();
  const channels = new Map();
  const out = {};
  for (let record; (record = stream.nextRecord()); ) {
    if (record.type === "Schema") schemas.set(record.id, record);
    // The summary repeats schema and channel records: keep the first.
    if (record.type === "Channel" && !channels.has(record.id)) {
      const schema = schemas.get(record.schemaId);
      const text = new TextDecoder().decode(schema.data);
      channels.set(record.id, { topic: record.topic, reader: readerFor(schema.name, text, file) });
      out[record.topic] = { schemaName: schema.name, count: 0, first: null, last: null };
    }
    if (record.type === "Message") {
      const channel = channels.get(record.channelId);
      let message;
      try {
        message = channel.reader.readMessage(record.data);
      } catch (error) {
        fail(`${file}: ${channel.topic} message ${record.sequence}: ${error.message}`);
      }
      const entry = out[channel.topic];
      entry.count += 1;
      if (entry.first === null) entry.first = message;
      entry.last = message;
    }
  }
  process.stdout.write(toJson(out) + "\n");
}

if (import.meta.url === `file://${process.argv[1]}`) await main();

#!/usr/bin/env node
// Independent validity check of an MCAP file, using the reference TypeScript reader
// (@mcap/core) rather than our own C++ reader, so a bug shared by our writer and reader
// cannot hide. Prints one JSON object on stdout:
//   {indexed, complete, channels:[{id, topic, schemaName, messageEncoding}],
//    schemas:[{id, name, encoding}], messageCounts:{topic: n}, statisticsCounts:{topic: n}}
// messageCounts come from streaming every record (McapStreamReader); when the file has a
// summary, channels/schemas/statistics are also read through McapIndexedReader, and the two
// views must agree, also the messages read back through the chunk and message indexes. Exit code 1 (message on stderr) if either reader rejects the file.
import { readFileSync } from "node:fs";
import { McapIndexedReader, McapStreamReader } from "@mcap/core";
import { loadDecompressHandlers } from "@mcap/support";

function fail(message) {
  process.stderr.write(`mcap_check: ${message}\n`);
  process.exit(1);
}

const file = process.argv[2];
if (!file) {
  process.stderr.write("usage: mcap_check.mjs FILE\n");
  process.exit(2);
}

let bytes;
try {
  bytes = readFileSync(file);
} catch (error) {
  fail(`${file}: ${error.message}`);
}

// Chunks may be zstd or lz4 compressed: the codecs Foxglove itself loads (@mcap/support).
const decompressHandlers = await loadDecompressHandlers();
// Stream every record: counts messages per topic and checks the record structure.
const stream = new McapStreamReader({ validateCrcs: true, decompressHandlers });
const streamChannels = new Map();
const streamSchemas = new Map();
const streamCounts = new Map();
try {
  stream.append(bytes);
  for (let record; (record = stream.nextRecord()); ) {
    if (record.type === "Schema") streamSchemas.set(record.id, record);
    if (record.type === "Channel") streamChannels.set(record.id, record);
    if (record.type === "Message") {
      const topic = streamChannels.get(record.channelId).topic;
      streamCounts.set(topic, (streamCounts.get(topic) ?? 0) + 1);
    }
  }
} catch (error) {
  fail(`${file}: stream reader: ${error.message}`);
}
const complete = stream.done();

let indexed;
if (complete) {
  const readable = {
    size: async () => BigInt(bytes.length),
    read: async (offset, size) => bytes.subarray(Number(offset), Number(offset + size)),
  };
  try {
    indexed = await McapIndexedReader.Initialize({ readable, decompressHandlers });
  } catch (error) {
    if (!/not indexed/.test(error.message)) fail(`${file}: indexed reader: ${error.message}`);
  }
}

const channelsById = indexed ? indexed.channelsById : streamChannels;
const schemasById = indexed ? indexed.schemasById : streamSchemas;
const byId = (a, b) => a.id - b.id;
const channels = [...channelsById.values()].sort(byId).map((c) => ({
  id: c.id,
  topic: c.topic,
  schemaName: schemasById.get(c.schemaId)?.name ?? null,
  messageEncoding: c.messageEncoding,
}));
const schemas = [...schemasById.values()]
  .sort(byId)
  .map((s) => ({ id: s.id, name: s.name, encoding: s.encoding }));

if (indexed) {
  // The summary must describe what the data section holds.
  for (const [id, c] of streamChannels) {
    const s = indexed.channelsById.get(id);
    if (!s || s.topic !== c.topic || s.schemaId !== c.schemaId) {
      fail(`${file}: summary channel ${id} differs from the data section`);
    }
  }
}

if (indexed) {
  // Reading every message through the chunk and message indexes must give what streaming
  // gave, in log-time order: the indexes point at the right records.
  const indexedCounts = new Map();
  let lastTime = -1n;
  try {
    for await (const m of indexed.readMessages({ validateCrcs: true })) {
      if (m.logTime < lastTime) fail(`${file}: indexed reader: messages out of log-time order`);
      lastTime = m.logTime;
      const topic = indexed.channelsById.get(m.channelId).topic;
      indexedCounts.set(topic, (indexedCounts.get(topic) ?? 0) + 1);
    }
  } catch (error) {
    fail(`${file}: indexed reader: ${error.message}`);
  }
  for (const topic of new Set([...streamCounts.keys(), ...indexedCounts.keys()])) {
    if (streamCounts.get(topic) !== indexedCounts.get(topic)) {
      fail(`${file}: ${topic}: ${indexedCounts.get(topic) ?? 0} messages through the indexes, ` +
        `${streamCounts.get(topic) ?? 0} streamed`);
    }
  }
}

const messageCounts = {};
for (const c of channels) messageCounts[c.topic] = streamCounts.get(c.topic) ?? 0;
let statisticsCounts = null;
if (indexed?.statistics) {
  statisticsCounts = {};
  for (const c of channels) {
    statisticsCounts[c.topic] = Number(indexed.statistics.channelMessageCounts.get(c.id) ?? 0n);
  }
}

process.stdout.write(
  JSON.stringify({
    indexed: Boolean(indexed),
    complete,
    channels,
    schemas,
    messageCounts,
    statisticsCounts,
  }) + "\n",
);

#!/usr/bin/env node
// Seeks into an MCAP file the way a viewer does: @mcap/core's McapIndexedReader opens it
// (footer, summary: chunk indexes) and reads the messages of one log-time window through
// the chunk and message indexes. The IReadable we hand it counts every byte it asks for,
// so a caller can check that the seek did not scan the file. Prints one JSON object:
//   {fileSize, bytesRead, reads, chunks, chunksRead, count, firstTime, lastTime}
// (times in ns; chunksRead = chunk indexes overlapping the window).
//   usage: mcap_seek.mjs FILE START_NS END_NS
import { open } from "node:fs/promises";
import { McapIndexedReader } from "@mcap/core";
import { loadDecompressHandlers } from "@mcap/support";

function fail(message) {
  process.stderr.write(`mcap_seek: ${message}\n`);
  process.exit(1);
}

const [file, start, end] = process.argv.slice(2);
if (!file || start === undefined || end === undefined) {
  process.stderr.write("usage: mcap_seek.mjs FILE START_NS END_NS\n");
  process.exit(2);
}
const startTime = BigInt(start), endTime = BigInt(end);

const handle = await open(file, "r");
const fileSize = BigInt((await handle.stat()).size);
let bytesRead = 0n, reads = 0;
const readable = {
  size: async () => fileSize,
  read: async (offset, size) => {
    bytesRead += size;
    reads += 1;
    const buffer = new Uint8Array(Number(size));
    await handle.read(buffer, 0, buffer.length, Number(offset));
    return buffer;
  },
};

let reader;
try {
  reader = await McapIndexedReader.Initialize({
    readable,
    decompressHandlers: await loadDecompressHandlers(),
  });
} catch (error) {
  fail(`${file}: ${error.message}`);
}
let count = 0, firstTime = null, lastTime = null;
try {
  for await (const m of reader.readMessages({ startTime, endTime, validateCrcs: true })) {
    if (m.logTime < startTime || m.logTime > endTime) fail(`${file}: message at ${m.logTime} outside the window`);
    if (lastTime !== null && m.logTime < lastTime) fail(`${file}: messages out of log-time order`);
    firstTime ??= m.logTime;
    lastTime = m.logTime;
    count += 1;
  }
} catch (error) {
  fail(`${file}: readMessages: ${error.message}`);
}
await handle.close();
const chunksRead = reader.chunkIndexes.filter(
  (c) => c.messageStartTime <= endTime && c.messageEndTime >= startTime,
).length;
process.stdout.write(
  JSON.stringify({
    fileSize: Number(fileSize),
    bytesRead: Number(bytesRead),
    reads,
    chunks: reader.chunkIndexes.length,
    chunksRead,
    count,
    firstTime: firstTime === null ? null : Number(firstTime),
    lastTime: lastTime === null ? null : Number(lastTime),
  }) + "\n",
);

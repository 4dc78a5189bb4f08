#!/usr/bin/env node
// Independent check of an MCAP file with Foxglove's reference implementation:
//   - @mcap/core McapStreamReader (validateCrcs) reads every record from start to end;
//   - @mcap/core McapIndexedReader reads every message through the summary and message indexes;
//   - @foxglove/crc recomputes the data-section CRC stored in DataEnd;
//   - @foxglove/omgidl-parser + @foxglove/omgidl-serialization decode every message given the
//     schema stored in the file.
// Prints one JSON object (counts per topic; with --dump, the decoded messages) and exits
// non-zero on any failure.
//
// Usage: node check_mcap.mjs [--deps DIR] [--dump] [--no-index] FILE
//   --deps DIR   folder holding node_modules (tests/mcap/install_npm_deps.sh DIR)
//   --no-index   the file has no summary: skip the indexed pass
import { readFile } from "node:fs/promises";
import { createRequire } from "node:module";
import path from "node:path";
import { pathToFileURL } from "node:url";

function usage(message) {
  console.error(`check_mcap: ${message}\nusage: node check_mcap.mjs [--deps DIR] [--dump] [--no-index] FILE`);
  process.exit(2);
}

const args = process.argv.slice(2);
let depsDir = process.env.VIGOR_MCAP_NPM_DIR ?? process.cwd();
let dump = false;
let indexed = true;
let file;
for (let i = 0; i < args.length; ++i) {
  if (args[i] === "--deps") depsDir = args[++i] ?? usage("--deps needs a folder");
  else if (args[i] === "--dump") dump = true;
  else if (args[i] === "--no-index") indexed = false;
  else if (args[i].startsWith("-")) usage(`unknown option ${args[i]}`);
  else if (file === undefined) file = args[i];
  else usage("only one FILE");
}
if (file === undefined) usage("FILE missing");

const requireFromDeps = createRequire(path.join(path.resolve(depsDir), "package.json"));
async function load(name) {
  return import(pathToFileURL(requireFromDeps.resolve(name)).href);
}

// JSON-friendly copy of a decoded message: bigint -> string, typed arrays -> arrays.
function plain(value) {
  if (typeof value === "bigint") return value.toString();
  if (ArrayBuffer.isView(value)) return Array.from(value, plain);
  if (Array.isArray(value)) return value.map(plain);
  if (value instanceof Map) return Object.fromEntries([...value].map(([k, v]) => [k, plain(v)]));
  if (value && typeof value === "object") {
    return Object.fromEntries(Object.entries(value).map(([k, v]) => [k, plain(v)]));
  }
  return value;
}

async function main() {
  const { McapIndexedReader, McapStreamReader } = await load("@mcap/core");
  const { loadDecompressHandlers } = await load("@mcap/support");
  const { parseIDL } = await load("@foxglove/omgidl-parser");
  const { MessageReader } = await load("@foxglove/omgidl-serialization");
  const { crc32 } = await load("@foxglove/crc");

  const bytes = new Uint8Array(await readFile(file));
  const decompressHandlers = await loadDecompressHandlers();

  const decoders = new Map(); // schema id -> MessageReader
  function decoderFor(schema, channel) {
    if (channel.messageEncoding !== "cdr") {
      throw new Error(`channel ${channel.topic}: message encoding '${channel.messageEncoding}', expected 'cdr'`);
    }
    if (!schema) throw new Error(`channel ${channel.topic}: no schema`);
    if (schema.encoding !== "omgidl") {
      throw new Error(`schema ${schema.name}: encoding '${schema.encoding}', expected 'omgidl'`);
    }
    let decoder = decoders.get(schema.id);
    if (!decoder) {
      const text = new TextDecoder().decode(schema.data);
      decoder = new MessageReader(schema.name, parseIDL(text));
      decoders.set(schema.id, decoder);
    }
    return decoder;
  }

  // Pass 1: every record, start to end, CRCs validated.
  const stream = new McapStreamReader({ validateCrcs: true, decompressHandlers });
  stream.append(bytes);
  const schemas = new Map();
  const channels = new Map();
  const topics = {};
  const decoded = {};
  let messages = 0;
  let dataEnd;
  let footer;
  let dataEndOffset;
  for (let record; (record = stream.nextRecord()); ) {
    switch (record.type) {
      case "Schema": schemas.set(record.id, record); break;
      case "Channel": channels.set(record.id, record); break;
      case "DataEnd": dataEnd = record; break;
      case "Footer": footer = record; break;
      case "Message": {
        const channel = channels.get(record.channelId);
        if (!channel) throw new Error(`message on unknown channel ${record.channelId}`);
        const value = decoderFor(schemas.get(channel.schemaId), channel).readMessage(record.data);
        const entry = (topics[channel.topic] ??= {
          count: 0, schema: schemas.get(channel.schemaId).name, indexed_count: 0,
        });
        entry.count += 1;
        messages += 1;
        if (dump) {
          (decoded[channel.topic] ??= []).push({
            sequence: record.sequence, log_time: record.logTime.toString(),
            publish_time: record.publishTime.toString(), value: plain(value),
          });
        }
        break;
      }
      default: break;
    }
  }
  if (!stream.done()) throw new Error("stream reader: file ends before its Footer and magic");
  if (!footer) throw new Error("stream reader: no Footer");

  // Data section CRC: all bytes before the DataEnd record.
  let dataCrc = "absent";
  if (dataEnd && dataEnd.dataSectionCrc !== 0 && footer.summaryStart !== 0n) {
    dataEndOffset = Number(footer.summaryStart) - 13;
    if (bytes[dataEndOffset] !== 0x0f) throw new Error("no DataEnd record just before the summary");
    const computed = crc32(bytes.subarray(0, dataEndOffset));
    if (computed !== dataEnd.dataSectionCrc) {
      throw new Error(`data section CRC ${computed} != DataEnd ${dataEnd.dataSectionCrc}`);
    }
    dataCrc = "ok";
  }

  // Pass 2: through the summary (chunk indexes, message indexes, statistics).
  let statistics;
  if (indexed) {
    const readable = {
      size: async () => BigInt(bytes.length),
      read: async (offset, length) => bytes.subarray(Number(offset), Number(offset + length)),
    };
    const reader = await McapIndexedReader.Initialize({ readable, decompressHandlers });
    let count = 0;
    let previous = -1n;
    for await (const message of reader.readMessages({ validateCrcs: true })) {
      const channel = reader.channelsById.get(message.channelId);
      decoderFor(reader.schemasById.get(channel.schemaId), channel).readMessage(message.data);
      if (message.logTime < previous) throw new Error("indexed reader: messages out of log-time order");
      previous = message.logTime;
      (topics[channel.topic] ??= { count: 0, indexed_count: 0 }).indexed_count += 1;
      count += 1;
    }
    if (count !== messages) throw new Error(`indexed reader saw ${count} messages, stream reader ${messages}`);
    statistics = reader.statistics;
    if (!statistics) throw new Error("summary has no Statistics record");
    if (statistics.messageCount !== BigInt(messages)) {
      throw new Error(`Statistics says ${statistics.messageCount} messages, the file holds ${messages}`);
    }
    for (const [id, n] of statistics.channelMessageCounts) {
      const topic = reader.channelsById.get(id)?.topic;
      if ((topics[topic]?.count ?? 0) !== Number(n)) {
        throw new Error(`Statistics says ${n} messages on ${topic}, the file holds ${topics[topic]?.count ?? 0}`);
      }
    }
  }

  const result = {
    file, ok: true, messages, topics, data_section_crc: dataCrc,
    indexed, chunks: statistics ? statistics.chunkCount : undefined,
  };
  if (dump) result.decoded = decoded;
  console.log(JSON.stringify(result));
}

main().catch((error) => {
  console.error(`check_mcap: ${file}: ${error?.stack ?? error}`);
  console.log(JSON.stringify({ file, ok: false, error: String(error?.message ?? error) }));
  process.exit(1);
});

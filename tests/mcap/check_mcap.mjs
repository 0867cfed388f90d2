// Reads MCAP files with the ecosystem's own reader (@mcap/core) and decodes every message:
// ros2msg schemas with @foxglove/rosmsg and CDR payloads with @foxglove/rosmsg2-serialization,
// json ones with JSON.parse (each message's keys against its JSON schema's properties). Chunks
// compressed with zstd or lz4 are inflated by Foxglove's own decompressors (@foxglove/wasm-zstd,
// @foxglove/wasm-lz4). Each file is read twice: streamed record by record with every CRC
// validated (chunks, data section, summary), and through its summary and indexes, which must
// agree with the stream and the statistics. Prints one JSON object: messages per topic, the
// seconds from its first to its last message (span_s), messages per CAN id on each CAN channel,
// the first decoded message of each topic and the chunks per compression. Exit status 1 on any failure,
// naming the file and the message.
//   node check_mcap.mjs NODE_MODULES_DIR FILE.mcap...
import { createRequire } from "node:module";
import { open, readFile } from "node:fs/promises";

const [modules, ...files] = process.argv.slice(2);
const require = createRequire(modules + "/");
const { McapStreamReader, McapIndexedReader } = require("@mcap/core");
const { parse } = require("@foxglove/rosmsg");
const { MessageReader } = require("@foxglove/rosmsg2-serialization");
const zstd = require("@foxglove/wasm-zstd");
const lz4 = require("@foxglove/wasm-lz4");
await zstd.isLoaded;
await lz4.isLoaded;
const decompressHandlers = {
  zstd: (data, size) => zstd.decompress(data, Number(size)),
  lz4: (data, size) => lz4(data, Number(size)),
};

function fail(message) {
  console.error(message);
  process.exit(1);
}

const text = new TextDecoder();
const decoders = new Map();  // schema id -> (bytes) => object, per file
function decoderFor(file, schema, channel) {
  if (channel.messageEncoding === "cdr" && schema.encoding === "ros2msg") {
    const reader = new MessageReader(parse(text.decode(schema.data), { ros2: true }));
    return (bytes) => reader.readMessage(bytes);
  }
  if (channel.messageEncoding === "json" && schema.encoding === "jsonschema") {
    const jsonSchema = JSON.parse(text.decode(schema.data));
    const properties = new Set(Object.keys(jsonSchema.properties ?? {}));
    const required = jsonSchema.required ?? [];
    return (bytes) => {
      const message = JSON.parse(text.decode(bytes));
      for (const key of Object.keys(message))
        if (!properties.has(key)) throw new Error(`key ${key} is not in schema ${schema.name}`);
      for (const key of required)
        if (!(key in message)) throw new Error(`required key ${key} of ${schema.name} is missing`);
      return message;
    };
  }
  fail(`${file}: channel ${channel.topic}: no decoder for ${channel.messageEncoding}/${schema.encoding}`);
}

// A PointCloud2 says how long its data is: the decoded message must agree.
function checkMessage(file, topic, schemaName, message) {
  if (schemaName === "sensor_msgs/msg/PointCloud2") {
    if (message.data.length !== message.row_step * message.height ||
        message.row_step !== message.point_step * message.width)
      fail(`${file}: ${topic}: PointCloud2 data ${message.data.length} bytes, ` +
           `${message.width}x${message.height} points of ${message.point_step}`);
  }
  if (message.header && typeof message.header.stamp?.sec !== "number")
    fail(`${file}: ${topic}: no header stamp`);
}

const summary = { files: 0, messages: 0, topics: {}, span_s: {}, can_ids: {}, first: {},
                  compression: {} };
const spans = {};  // topic -> [first, last] log time (s), over every file
for (const file of files) {
  const bytes = await readFile(file);
  const stream = new McapStreamReader({ validateCrcs: true, decompressHandlers });
  stream.append(bytes);
  const schemas = new Map(), channels = new Map();
  let streamed = 0, footer = false;
  for (let record; (record = stream.nextRecord()) !== undefined;) {
    if (record.type === "Schema") schemas.set(record.id, record);
    if (record.type === "Channel") channels.set(record.id, record);
    if (record.type === "Footer") footer = true;
    if (record.type !== "Message") continue;
    const channel = channels.get(record.channelId);
    if (!channel) fail(`${file}: message ${record.sequence} on unknown channel ${record.channelId}`);
    const schema = schemas.get(channel.schemaId);
    const key = `${file}:${channel.id}`;
    if (!decoders.has(key)) decoders.set(key, decoderFor(file, schema, channel));
    let message;
    try {
      message = decoders.get(key)(record.data);
    } catch (e) {
      fail(`${file}: ${channel.topic} message ${record.sequence}: ${e.message}`);
    }
    checkMessage(file, channel.topic, schema.name, message);
    summary.topics[channel.topic] = (summary.topics[channel.topic] ?? 0) + 1;
    const t = Number(record.logTime) / 1e9;
    const span = (spans[channel.topic] ??= [t, t]);
    span[0] = Math.min(span[0], t);
    span[1] = Math.max(span[1], t);
    if (schema.name === "zeus_msgs/CanFrame") {
      const ids = (summary.can_ids[channel.topic] ??= {});
      ids[message.id] = (ids[message.id] ?? 0) + 1;
    }
    if (!(channel.topic in summary.first))
      summary.first[channel.topic] = JSON.parse(JSON.stringify(message, (k, v) =>
        typeof v === "bigint" ? Number(v) : (ArrayBuffer.isView(v) ? `${v.length} bytes` : v)));
    ++streamed;
  }
  if (!stream.done() || !footer) fail(`${file}: the stream ends before the footer`);

  const handle = await open(file, "r");
  const readable = {
    size: async () => BigInt((await handle.stat()).size),
    read: async (offset, length) => {
      const buffer = new Uint8Array(Number(length));
      await handle.read(buffer, 0, Number(length), Number(offset));
      return buffer;
    },
  };
  const indexed = await McapIndexedReader.Initialize({ readable, decompressHandlers });
  for (const chunk of indexed.chunkIndexes) {
    const name = chunk.compression === "" ? "none" : chunk.compression;
    summary.compression[name] = (summary.compression[name] ?? 0) + 1;
  }
  let viaIndex = 0;
  for await (const message of indexed.readMessages()) {
    if (!indexed.channelsById.has(message.channelId)) fail(`${file}: indexed message on no channel`);
    ++viaIndex;
  }
  await handle.close();
  const stated = Number(indexed.statistics?.messageCount ?? -1);
  if (viaIndex !== streamed || stated !== streamed)
    fail(`${file}: ${streamed} messages streamed, ${viaIndex} through the index, ${stated} in the statistics`);
  summary.files += 1;
  summary.messages += streamed;
}
for (const [topic, [first, last]] of Object.entries(spans)) summary.span_s[topic] = last - first;
console.log(JSON.stringify(summary));

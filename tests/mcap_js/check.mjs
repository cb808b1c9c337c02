#!/usr/bin/env node
// Independent MCAP validator for DEVRE recordings (it shares no code with the C++ recorder).
//
//   node check.mjs FILE.mcap [--expect-messages N] [--verbose]
//
// Reads the file twice, with two different readers of @mcap/core:
//   1. McapIndexedReader (random access through the summary section, the chunk indexes and the
//      message indexes), every message through readMessages() with CRC validation; every message
//      is decoded with the channel's OMG IDL schema (@foxglove/omgidl-parser + MessageReader of
//      @foxglove/omgidl-serialization), its sequence/string bounds and enum values are checked,
//      and no more than 3 bytes (final alignment padding) may be left after the decoded sample.
//   2. McapStreamReader over the whole file front to back (chunk CRCs validated), counting every
//      record by type; the data section CRC of the DataEnd record is recomputed.
// The two reads must agree with each other and with the Statistics record.
//
// Success: one JSON line on stdout and exit 0:
//   {"ok":true,"messages":N,"channels":{topic:count,...},"chunks":K,"schemas":S,"decoded":N}
// Any problem: one line "mcap-check: FILE: problem" on stderr and exit 1 (bad command line: exit 2).

import fs from "node:fs/promises";
import zlib from "node:zlib";
import { createRequire } from "node:module";

import { McapIndexedReader, McapStreamReader } from "@mcap/core";
import zstd from "@foxglove/wasm-zstd";
import lz4 from "@foxglove/wasm-lz4";
import { parseIDL } from "@foxglove/omgidl-parser";
import { MessageReader } from "@foxglove/omgidl-serialization";

// The CdrReader class that @foxglove/omgidl-serialization itself uses (resolved from that package, so
// it is the very same module instance); needed only to learn how many bytes a decode consumed.
let CdrReader;
try {
  const requireFromSerialization = createRequire(
    createRequire(import.meta.url).resolve("@foxglove/omgidl-serialization"),
  );
  ({ CdrReader } = requireFromSerialization("@foxglove/cdr"));
} catch {
  CdrReader = undefined;
}

const MCAP_MAGIC = Uint8Array.from([0x89, 0x4d, 0x43, 0x41, 0x50, 0x30, 0x0d, 0x0a]); // \x89MCAP0\r\n
const STREAM_PIECE_BYTES = 4 * 1024 * 1024;
const MAX_TRAILING_PADDING = 3; // CDR samples may be padded to a multiple of 4 bytes

class CheckError extends Error {}
const fail = (message) => {
  throw new CheckError(message);
};

// ---------------------------------------------------------------------------------------------
// Command line

function parseArgs(argv) {
  const usage = "usage: node check.mjs FILE.mcap [--expect-messages N] [--verbose]";
  let file;
  let expectMessages;
  let verbose = false;
  for (let i = 0; i < argv.length; i++) {
    const arg = argv[i];
    let value;
    if (arg === "--expect-messages") {
      value = argv[++i];
    } else if (arg.startsWith("--expect-messages=")) {
      value = arg.slice("--expect-messages=".length);
    } else if (arg === "--verbose" || arg === "-v") {
      verbose = true;
      continue;
    } else if (arg === "--help" || arg === "-h") {
      process.stdout.write(usage + "\n");
      process.exit(0);
    } else if (arg.startsWith("-") && arg !== "-") {
      return { error: `unknown option ${arg}; ${usage}` };
    } else if (file === undefined) {
      file = arg;
      continue;
    } else {
      return { error: `more than one file given; ${usage}` };
    }
    if (value === undefined || !/^\d+$/.test(value)) {
      return { error: `--expect-messages needs a non-negative integer; ${usage}` };
    }
    expectMessages = BigInt(value);
  }
  if (file === undefined) {
    return { error: usage };
  }
  return { file, expectMessages, verbose };
}

// ---------------------------------------------------------------------------------------------
// Random-access readable over a file (the IReadable interface of @mcap/core)

class FileReadable {
  #handle;
  #size;
  constructor(handle, size) {
    this.#handle = handle;
    this.#size = size;
  }
  async size() {
    return this.#size;
  }
  async read(offset, length) {
    if (offset < 0n || length < 0n || offset + length > this.#size) {
      throw new Error(
        `read past the end of the file (offset ${offset}, length ${length}, file size ${this.#size})`,
      );
    }
    if (length > BigInt(0x7fffffff)) {
      throw new Error(`read of ${length} bytes at offset ${offset} is too large`);
    }
    const n = Number(length);
    const buffer = new Uint8Array(n); // a fresh buffer each time: callers may keep it
    let done = 0;
    while (done < n) {
      const { bytesRead } = await this.#handle.read(buffer, done, n - done, Number(offset) + done);
      if (bytesRead === 0) {
        throw new Error(`unexpected end of file at offset ${Number(offset) + done}`);
      }
      done += bytesRead;
    }
    return buffer;
  }
}

// ---------------------------------------------------------------------------------------------
// Decompression (the same wasm builds of zstd and lz4 that Foxglove's @mcap/support uses)

function checkedSize(kind, output, expected) {
  if (BigInt(output.byteLength) !== expected) {
    throw new Error(
      `${kind} chunk decompressed to ${output.byteLength} bytes, its uncompressed_size says ${expected}`,
    );
  }
  return output;
}

function decompressWith(kind, decompress) {
  return (buffer, size) => {
    let output;
    try {
      output = decompress(buffer, Number(size));
    } catch (error) {
      throw new Error(`${kind} chunk of ${buffer.byteLength} bytes does not decompress: ${describe(error)}`);
    }
    return checkedSize(kind, output, size);
  };
}

const decompressHandlers = {
  zstd: decompressWith("zstd", (buffer, size) => zstd.decompress(buffer, size)),
  lz4: decompressWith("lz4", (buffer, size) => lz4(buffer, size)),
};

// ---------------------------------------------------------------------------------------------
// CRC32 (zlib's, as MCAP uses), incremental

const crc32 =
  typeof zlib.crc32 === "function"
    ? (data, value = 0) => zlib.crc32(data, value)
    : (() => {
        const table = new Uint32Array(256);
        for (let n = 0; n < 256; n++) {
          let c = n;
          for (let k = 0; k < 8; k++) c = c & 1 ? 0xedb88320 ^ (c >>> 1) : c >>> 1;
          table[n] = c >>> 0;
        }
        return (data, value = 0) => {
          let c = ~value >>> 0;
          for (let i = 0; i < data.length; i++) c = table[(c ^ data[i]) & 0xff] ^ (c >>> 8);
          return ~c >>> 0;
        };
      })();

// An order-independent digest of a channel's messages, to prove both reads saw the same ones.
class MessageDigest {
  count = 0n;
  sum = 0;
  xor = 0;
  #meta = new DataView(new ArrayBuffer(20));
  add(message) {
    this.#meta.setUint32(0, message.sequence >>> 0, true);
    this.#meta.setBigUint64(4, message.logTime, true);
    this.#meta.setBigUint64(12, message.publishTime, true);
    const c = crc32(message.data, crc32(new Uint8Array(this.#meta.buffer)));
    this.count++;
    this.sum = (this.sum + c) >>> 0;
    this.xor = (this.xor ^ Math.imul(c, 0x9e3779b1)) >>> 0;
  }
  equals(other) {
    return this.count === other.count && this.sum === other.sum && this.xor === other.xor;
  }
}

// ---------------------------------------------------------------------------------------------
// Schemas: OMG IDL text -> MessageReader for the root type, plus a checker of the decoded value

const ENCAPSULATION_KINDS = new Map([
  [0x00, "CDR_BE"], [0x01, "CDR_LE"], [0x02, "PL_CDR_BE"], [0x03, "PL_CDR_LE"],
  [0x06, "CDR2_BE"], [0x07, "CDR2_LE"], [0x08, "D_CDR2_BE"], [0x09, "D_CDR2_LE"],
  [0x0a, "PL_CDR2_BE"], [0x0b, "PL_CDR2_LE"],
]);

class SchemaDecoder {
  constructor(schema) {
    this.schema = schema;
    let text;
    try {
      text = new TextDecoder("utf-8", { fatal: true }).decode(schema.data);
    } catch {
      fail(`schema ${schema.id} (${schema.name}): data is not valid UTF-8`);
    }
    let definitions;
    try {
      definitions = parseIDL(text);
    } catch (error) {
      const first = String(error?.message ?? error).split("\n").find((l) => l.trim()) ?? "";
      fail(`schema ${schema.id} (${schema.name}): OMG IDL does not parse: ${first.trim()}`);
    }
    this.byName = new Map(definitions.map((d) => [d.name, d]));
    const root = this.byName.get(schema.name);
    if (root === undefined || (root.aggregatedKind !== "struct" && root.aggregatedKind !== "union")) {
      const types = definitions
        .filter((d) => d.aggregatedKind === "struct" || d.aggregatedKind === "union")
        .map((d) => d.name);
      fail(
        `schema ${schema.id}: name "${schema.name}" is not a struct or union defined in its IDL ` +
          `(defined: ${types.join(", ") || "none"})`,
      );
    }
    try {
      this.reader = new MessageReader(schema.name, definitions);
    } catch (error) {
      fail(`schema ${schema.id} (${schema.name}): cannot build a CDR reader: ${error.message}`);
    }
    this.enumValues = new Map();
    this.canCountBytes = CdrReader !== undefined && typeof this.reader.readAggregatedType === "function";
  }

  // Returns { value, consumed } (consumed undefined if it cannot be known).
  decode(data) {
    if (data.byteLength < 4) {
      throw new Error(`sample of ${data.byteLength} bytes has no 4-byte encapsulation header`);
    }
    if (data[0] !== 0 || !ENCAPSULATION_KINDS.has(data[1])) {
      const hex = Buffer.from(data.subarray(0, 4)).toString("hex");
      throw new Error(`unknown CDR encapsulation header ${hex}`);
    }
    if (!this.canCountBytes) {
      return { value: this.reader.readMessage(data), consumed: undefined };
    }
    // Same as MessageReader.readMessage(), keeping hold of the CdrReader to see its offset.
    const cdr = new CdrReader(data);
    const value = this.reader.readAggregatedType(this.reader.rootDefinition, cdr, {
      usesDelimiterHeader: cdr.usesDelimiterHeader,
      usesMemberHeader: cdr.usesMemberHeader,
    });
    return { value, consumed: cdr.decodedBytes };
  }

  #enumSet(name) {
    let set = this.enumValues.get(name);
    if (set === undefined) {
      const def = this.byName.get(name);
      set = new Set((def?.definitions ?? []).filter((c) => c.isConstant).map((c) => Number(c.value)));
      this.enumValues.set(name, set);
    }
    return set;
  }

  // Bounds of strings and sequences, and enum values, which the decoder itself does not check.
  // Returns a problem description or undefined.
  validate(value) {
    const root = this.byName.get(this.schema.name);
    if (root.aggregatedKind !== "struct") return undefined;
    return this.#checkStruct(root, value, "");
  }

  #checkStruct(def, value, path) {
    if (value === null || typeof value !== "object") return `${path || "sample"}: not a struct`;
    for (const field of def.definitions) {
      if (field.isConstant === true) continue;
      const problem = this.#checkField(field, value[field.name], path ? `${path}.${field.name}` : field.name);
      if (problem) return problem;
    }
    return undefined;
  }

  #checkField(field, v, path) {
    if (v === undefined) return undefined; // @optional member absent
    if (field.isArray === true) {
      if (field.arrayLengths === undefined && field.arrayUpperBound !== undefined && v.length > field.arrayUpperBound) {
        return `${path}: sequence of ${v.length} elements exceeds its bound ${field.arrayUpperBound}`;
      }
      if (!field.isComplex && field.type !== "string" && field.type !== "wstring" && field.enumType === undefined) {
        return undefined; // primitive array: nothing to check per element
      }
      const elements = field.arrayLengths !== undefined && field.arrayLengths.length > 1 ? flatten(v) : v;
      for (let i = 0; i < elements.length; i++) {
        const problem = this.#checkScalar(field, elements[i], `${path}[${i}]`);
        if (problem) return problem;
      }
      return undefined;
    }
    return this.#checkScalar(field, v, path);
  }

  #checkScalar(field, v, path) {
    if (field.isComplex === true) {
      const def = this.byName.get(field.type);
      if (def?.aggregatedKind === "struct") return this.#checkStruct(def, v, path);
      return undefined; // unions: decoded as given
    }
    if (field.enumType !== undefined) {
      const set = this.#enumSet(field.enumType);
      if (set.size > 0 && !set.has(Number(v))) {
        return `${path}: value ${v} is not an enumerator of ${field.enumType}`;
      }
      return undefined;
    }
    if ((field.type === "string" || field.type === "wstring") && field.upperBound !== undefined) {
      const length = typeof v === "string" ? Buffer.byteLength(v, "utf8") : 0;
      if (length > field.upperBound) {
        return `${path}: string of ${length} bytes exceeds its bound ${field.upperBound}`;
      }
    }
    return undefined;
  }
}

function flatten(v) {
  const out = [];
  const walk = (x) => {
    if (Array.isArray(x)) x.forEach(walk);
    else if (ArrayBuffer.isView(x)) out.push(...x);
    else out.push(x);
  };
  walk(v);
  return out;
}

// ---------------------------------------------------------------------------------------------
// The checks

function describe(error) {
  return String(error?.message ?? error).split("\n")[0];
}

async function indexedPass(readable) {
  let reader;
  try {
    reader = await McapIndexedReader.Initialize({ readable, decompressHandlers });
  } catch (error) {
    fail(`indexed read: ${describe(error)}`);
  }

  // Every channel: an omgidl schema whose root type parses, and the cdr message encoding.
  const decoders = new Map(); // schema id -> SchemaDecoder
  const topicOf = new Map();
  for (const channel of reader.channelsById.values()) {
    const where = `channel ${channel.id} (${channel.topic})`;
    topicOf.set(channel.id, channel.topic);
    if (channel.messageEncoding !== "cdr") {
      fail(`${where}: message encoding "${channel.messageEncoding}", expected "cdr"`);
    }
    if (channel.schemaId === 0) fail(`${where}: has no schema (schema id 0)`);
    const schema = reader.schemasById.get(channel.schemaId);
    if (schema === undefined) fail(`${where}: schema ${channel.schemaId} is not in the summary`);
    if (schema.encoding !== "omgidl") {
      fail(`${where}: schema ${schema.id} (${schema.name}) has encoding "${schema.encoding}", expected "omgidl"`);
    }
    if (!decoders.has(schema.id)) decoders.set(schema.id, new SchemaDecoder(schema));
  }

  const perChannel = new Map(); // channel id -> count
  const digests = new Map();
  let messages = 0n;
  let decoded = 0n;
  let minLogTime;
  let maxLogTime;
  let current; // the message being looked at, for error messages
  try {
    for await (const message of reader.readMessages({ validateCrcs: true })) {
      current = message;
      const channel = reader.channelsById.get(message.channelId);
      if (channel === undefined) fail(`message on unknown channel ${message.channelId}`);
      const index = perChannel.get(channel.id) ?? 0n;
      const where =
        `topic ${channel.topic} message #${index} (log_time ${message.logTime}, ` +
        `sequence ${message.sequence}, ${message.data.byteLength} bytes)`;
      const decoder = decoders.get(channel.schemaId);
      let result;
      try {
        result = decoder.decode(message.data);
      } catch (error) {
        fail(`${where}: does not decode as ${decoder.schema.name}: ${describe(error)}`);
      }
      if (result.consumed !== undefined) {
        const left = message.data.byteLength - result.consumed;
        if (left < 0 || left > MAX_TRAILING_PADDING) {
          fail(`${where}: ${left} bytes left after decoding ${decoder.schema.name} (${result.consumed} of ${message.data.byteLength} used)`);
        }
      }
      const problem = decoder.validate(result.value);
      if (problem) fail(`${where}: ${decoder.schema.name}: ${problem}`);
      decoded++;
      messages++;
      perChannel.set(channel.id, index + 1n);
      let digest = digests.get(channel.id);
      if (!digest) digests.set(channel.id, (digest = new MessageDigest()));
      digest.add(message);
      if (minLogTime === undefined || message.logTime < minLogTime) minLogTime = message.logTime;
      if (maxLogTime === undefined || message.logTime > maxLogTime) maxLogTime = message.logTime;
    }
  } catch (error) {
    if (error instanceof CheckError) throw error;
    const after = current ? ` after ${messages} messages (last: channel ${current.channelId}, log_time ${current.logTime})` : "";
    fail(`indexed read of messages${after}: ${describe(error)}`);
  }
  return { reader, perChannel, digests, messages, decoded, minLogTime, maxLogTime, topicOf };
}

async function streamPass(handle, size, dataEndOffset) {
  const stream = new McapStreamReader({ includeChunks: true, decompressHandlers, validateCrcs: true });
  const counts = new Map(); // record type -> count
  const perChannel = new Map();
  const digests = new Map();
  const channels = new Map();
  const schemas = new Map();
  let dataEnd;
  let dataEndStart;
  let footer;
  let statistics;
  let dataCrc = 0;
  let appended = 0;
  const piece = new Uint8Array(STREAM_PIECE_BYTES);
  const sizeNum = Number(size);
  const dataEndNum = Number(dataEndOffset);

  const take = (record) => {
    counts.set(record.type, (counts.get(record.type) ?? 0) + 1);
    switch (record.type) {
      case "Message": {
        perChannel.set(record.channelId, (perChannel.get(record.channelId) ?? 0n) + 1n);
        let digest = digests.get(record.channelId);
        if (!digest) digests.set(record.channelId, (digest = new MessageDigest()));
        digest.add(record);
        break;
      }
      case "Channel":
        channels.set(record.id, record);
        break;
      case "Schema": {
        const seen = schemas.get(record.id);
        if (seen && (seen.name !== record.name || seen.encoding !== record.encoding ||
                     Buffer.compare(Buffer.from(seen.data), Buffer.from(record.data)) !== 0)) {
          fail(`stream read: schema ${record.id} is defined twice with different contents`);
        }
        schemas.set(record.id, record);
        break;
      }
      case "DataEnd":
        dataEnd = record;
        dataEndStart = appended - stream.bytesRemaining() - 13; // opcode + length + crc
        break;
      case "Statistics":
        statistics = record;
        break;
      case "Footer":
        footer = record;
        break;
    }
  };

  try {
    while (appended < sizeNum) {
      const want = Math.min(piece.length, sizeNum - appended);
      const { bytesRead } = await handle.read(piece, 0, want, appended);
      if (bytesRead === 0) fail(`stream read: unexpected end of file at offset ${appended}`);
      const bytes = piece.subarray(0, bytesRead);
      if (appended < dataEndNum) {
        dataCrc = crc32(bytes.subarray(0, Math.min(bytesRead, dataEndNum - appended)), dataCrc);
      }
      if (stream.done()) {
        fail(`stream read: ${sizeNum - appended} bytes after the footer's closing magic`);
      }
      stream.append(bytes);
      appended += bytesRead;
      for (let record; (record = stream.nextRecord()); ) take(record);
    }
  } catch (error) {
    if (error instanceof CheckError) throw error;
    fail(`stream read at or before offset ${appended}: ${describe(error)}`);
  }
  if (!stream.done()) {
    fail(`stream read: file ends before a complete Footer (${stream.bytesRemaining()} bytes unparsed at the end; truncated?)`);
  }
  return { counts, perChannel, digests, channels, schemas, dataEnd, dataEndStart, dataCrc, footer, statistics };
}

function sameChannel(a, b) {
  if (a.id !== b.id || a.topic !== b.topic || a.schemaId !== b.schemaId || a.messageEncoding !== b.messageEncoding) {
    return false;
  }
  const ma = [...a.metadata.entries()].sort();
  const mb = [...b.metadata.entries()].sort();
  return JSON.stringify(ma) === JSON.stringify(mb);
}

async function check(file, expectMessages) {
  let handle;
  try {
    handle = await fs.open(file, "r");
  } catch (error) {
    fail(`cannot open: ${error.code ?? describe(error)}`);
  }
  try {
    const size = BigInt((await handle.stat()).size);
    const readable = new FileReadable(handle, size);

    // Plain framing first, for a clear message on a truncated or foreign file.
    if (size < 2n * BigInt(MCAP_MAGIC.length)) fail(`file of ${size} bytes is too small to be MCAP`);
    const head = await readable.read(0n, 8n);
    if (Buffer.compare(Buffer.from(head), Buffer.from(MCAP_MAGIC)) !== 0) fail("does not start with the MCAP magic");
    const tail = await readable.read(size - 8n, 8n);
    if (Buffer.compare(Buffer.from(tail), Buffer.from(MCAP_MAGIC)) !== 0) {
      fail("does not end with the MCAP magic (truncated, or the writer was not closed)");
    }

    await zstd.isLoaded;
    await lz4.isLoaded;

    const indexed = await indexedPass(readable);
    const { reader } = indexed;
    const streamed = await streamPass(handle, size, reader.dataEndOffset);

    // Records present.
    const count = (type) => streamed.counts.get(type) ?? 0;
    if (count("Header") !== 1) fail(`stream read: ${count("Header")} Header records, expected 1`);
    if (count("DataEnd") !== 1) fail(`stream read: ${count("DataEnd")} DataEnd records, expected 1`);
    if (count("Footer") !== 1 || streamed.footer === undefined) fail("stream read: no Footer record");
    if (count("Statistics") > 1) fail(`stream read: ${count("Statistics")} Statistics records`);
    if (streamed.dataEndStart !== Number(reader.dataEndOffset)) {
      fail(`DataEnd found at offset ${streamed.dataEndStart} by the stream read, the footer's summary_start puts it at ${reader.dataEndOffset}`);
    }
    if (streamed.footer.summaryStart !== reader.footer.summaryStart ||
        streamed.footer.summaryOffsetStart !== reader.footer.summaryOffsetStart) {
      fail("the two reads found different Footer records");
    }

    // Data section CRC (the library checks the summary CRC, not this one).
    const expectedDataCrc = streamed.dataEnd.dataSectionCrc;
    if (expectedDataCrc !== 0 && expectedDataCrc !== streamed.dataCrc) {
      fail(`data section CRC ${streamed.dataCrc} does not match DataEnd's ${expectedDataCrc}`);
    }

    // Schemas and channels: the data section's and the summary's must agree.
    for (const [id, schema] of streamed.schemas) {
      const s = reader.schemasById.get(id);
      if (s === undefined) fail(`schema ${id} (${schema.name}) is in the data section but not in the summary`);
      if (s.name !== schema.name || s.encoding !== schema.encoding ||
          Buffer.compare(Buffer.from(s.data), Buffer.from(schema.data)) !== 0) {
        fail(`schema ${id} differs between the data section and the summary`);
      }
    }
    for (const [id, channel] of streamed.channels) {
      const c = reader.channelsById.get(id);
      if (c === undefined) fail(`channel ${id} (${channel.topic}) is in the data section but not in the summary`);
      if (!sameChannel(c, channel)) fail(`channel ${id} (${channel.topic}) differs between the data section and the summary`);
    }
    for (const [id, channel] of reader.channelsById) {
      if (!streamed.channels.has(id)) fail(`channel ${id} (${channel.topic}) is in the summary but not in the data section`);
    }

    // Message counts: stream vs index, per channel, and the same messages.
    const streamedMessages = BigInt(count("Message"));
    if (streamedMessages !== indexed.messages) {
      fail(`${streamedMessages} Message records in the file, ${indexed.messages} reachable through the index`);
    }
    for (const id of new Set([...streamed.perChannel.keys(), ...indexed.perChannel.keys()])) {
      const a = streamed.perChannel.get(id) ?? 0n;
      const b = indexed.perChannel.get(id) ?? 0n;
      const topic = indexed.topicOf.get(id) ?? `channel ${id}`;
      if (a !== b) fail(`topic ${topic}: ${a} messages in the file, ${b} through the index`);
      if (!streamed.digests.get(id).equals(indexed.digests.get(id))) {
        fail(`topic ${topic}: the index leads to different messages than the file holds`);
      }
    }

    // Chunks.
    const chunks = count("Chunk");
    if (chunks !== reader.chunkIndexes.length) {
      fail(`${chunks} Chunk records in the file, ${reader.chunkIndexes.length} Chunk Index records in the summary`);
    }

    // Statistics.
    const stats = reader.statistics;
    if (stats !== undefined) {
      if (stats.messageCount !== indexed.messages) {
        fail(`Statistics message_count ${stats.messageCount}, the file holds ${indexed.messages} messages`);
      }
      for (const id of new Set([...stats.channelMessageCounts.keys(), ...indexed.perChannel.keys()])) {
        const a = stats.channelMessageCounts.get(id) ?? 0n;
        const b = indexed.perChannel.get(id) ?? 0n;
        if (a !== b) {
          const topic = indexed.topicOf.get(id) ?? `channel ${id}`;
          fail(`Statistics channel_message_counts: topic ${topic} ${a}, the file holds ${b}`);
        }
      }
      if (stats.chunkCount !== chunks) fail(`Statistics chunk_count ${stats.chunkCount}, the file holds ${chunks} chunks`);
      if (stats.channelCount !== reader.channelsById.size) {
        fail(`Statistics channel_count ${stats.channelCount}, the summary holds ${reader.channelsById.size} channels`);
      }
      if (stats.schemaCount !== reader.schemasById.size) {
        fail(`Statistics schema_count ${stats.schemaCount}, the summary holds ${reader.schemasById.size} schemas`);
      }
      if (stats.attachmentCount !== count("Attachment")) {
        fail(`Statistics attachment_count ${stats.attachmentCount}, the file holds ${count("Attachment")}`);
      }
      if (stats.metadataCount !== count("Metadata")) {
        fail(`Statistics metadata_count ${stats.metadataCount}, the file holds ${count("Metadata")}`);
      }
      if (indexed.messages > 0n &&
          (stats.messageStartTime !== indexed.minLogTime || stats.messageEndTime !== indexed.maxLogTime)) {
        fail(`Statistics time range [${stats.messageStartTime}, ${stats.messageEndTime}], messages span [${indexed.minLogTime}, ${indexed.maxLogTime}]`);
      }
    }

    if (expectMessages !== undefined && indexed.messages !== expectMessages) {
      fail(`${indexed.messages} messages, expected ${expectMessages}`);
    }

    const channels = {};
    for (const channel of [...reader.channelsById.values()].sort((a, b) => a.id - b.id)) {
      channels[channel.topic] = (channels[channel.topic] ?? 0) + Number(indexed.perChannel.get(channel.id) ?? 0n);
    }
    return {
      summary: {
        ok: true,
        messages: Number(indexed.messages),
        channels,
        chunks,
        schemas: reader.schemasById.size,
        decoded: Number(indexed.decoded),
      },
      records: Object.fromEntries([...streamed.counts.entries()].sort()),
    };
  } finally {
    await handle.close();
  }
}

const args = parseArgs(process.argv.slice(2));
if (args.error) {
  process.stderr.write(`mcap-check: ${args.error}\n`);
  process.exit(2);
}
try {
  const { summary, records } = await check(args.file, args.expectMessages);
  if (args.verbose) process.stderr.write(`mcap-check: ${args.file}: records ${JSON.stringify(records)}\n`);
  process.stdout.write(JSON.stringify(summary) + "\n");
  process.exit(0);
} catch (error) {
  const text = error instanceof CheckError ? error.message : `internal error: ${describe(error)}`;
  process.stderr.write(`mcap-check: ${args.file}: ${text.replace(/\s*\n\s*/g, " ")}\n`);
  process.exit(1);
}

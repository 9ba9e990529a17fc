#!/usr/bin/env node
// ROS 2 bags and CDR with Foxglove's libraries (the ones Foxglove and
// Lichtblick read ROS 2 bags with): an implementation independent of
// twintag's, to check twintag's against.
//
//   bagtool.mjs convert ROS1.bag OUT --storage mcap|sqlite3 [--compression zstd|lz4|none] [--distro humble|jazzy]
//                       [--limit N]
//       A ROS 1 bag as `ros2 bag record` would have recorded the same messages
//       (the first N with --limit: small bags, e.g. to seed a fuzzer).
//   bagtool.mjs check BAG --json OUT.json
//       Reads a rosbag2 folder, .mcap (@mcap/core's indexed reader) or .db3
//       (sql.js), decodes every message with @foxglove/rosmsg2-serialization,
//       re-encodes it and compares the bytes, and writes what it decoded.
//   bagtool.mjs golden OUTDIR
//       The CDR of fixed values of each message type twintag uses.

import { Bag } from "@foxglove/rosbag";
import { FileReader } from "@foxglove/rosbag/node.js";
import { parse as parseMessageDefinition } from "@foxglove/rosmsg";
import { ros2humble, ros2jazzy } from "@foxglove/rosmsg-msgs-common";
import { MessageReader as Ros1Reader } from "@foxglove/rosmsg-serialization";
import { MessageReader, MessageWriter } from "@foxglove/rosmsg2-serialization";
import { CdrWriter, CdrSizeCalculator } from "@foxglove/cdr";
import Bzip2 from "@foxglove/wasm-bz2";
import lz4Decompress from "@foxglove/wasm-lz4";
import * as zstd from "@foxglove/wasm-zstd";
import { McapIndexedReader, McapWriter } from "@mcap/core";
import { FileHandleReadable, FileHandleWritable } from "@mcap/nodejs";
import { loadDecompressHandlers } from "@mcap/support";
import lz4js from "lz4js";
import initSqlJs from "sql.js";
import { createHash } from "node:crypto";
import fs from "node:fs";
import path from "node:path";

// @foxglove/cdr 3.5.0 writes a string's length as its count of UTF-16 code
// units, not of UTF-8 bytes: a non-ASCII frame_id comes out truncated. The
// tool writes strings as the CDR specification (and rmw) does.
const utf8 = new TextEncoder();
CdrWriter.prototype.string = function string(value, writeLength = true) {
  const bytes = utf8.encode(value);
  if (writeLength) this.uint32(bytes.length + 1);
  this.resizeIfNeeded(bytes.length + 1);
  new Uint8Array(this.buffer, this.offset, bytes.length).set(bytes);
  this.view.setUint8(this.offset + bytes.length, 0);
  this.offset += bytes.length + 1;
  return this;
};
CdrSizeCalculator.prototype.string = function string(length) {
  this.uint32();
  this.offset += length + 1;
  return this.offset;
};

function fail(message) {
  process.stderr.write(`bagtool: ${message}\n`);
  process.exit(2);
}

function parseArgs(argv) {
  const positional = [];
  const flags = {};
  for (let i = 0; i < argv.length; ++i) {
    if (argv[i].startsWith("--")) flags[argv[i].slice(2)] = argv[++i];
    else positional.push(argv[i]);
  }
  return { positional, flags };
}

// ---------------------------------------------------------------------------
// Type definitions: msgs-common names them "sensor_msgs/LaserScan"; bags and
// type names use "sensor_msgs/msg/LaserScan".
function ros2Name(type) {
  return type.includes("/msg/") ? type : type.replace("/", "/msg/");
}
function commonName(type) {
  return type.replace("/msg/", "/");
}

function definitionsFor(type, distro) {
  const table = distro === "humble" ? ros2humble : ros2jazzy;
  const root = table[commonName(type)];
  if (!root) throw new Error(`no definition of ${type}`);
  const out = [{ ...root, name: undefined }];
  const seen = new Set();
  const visit = (def) => {
    for (const field of def.definitions) {
      if (!field.isComplex || seen.has(field.type)) continue;
      seen.add(field.type);
      const nested = table[field.type];
      out.push(nested);
      visit(nested);
    }
  };
  visit(root);
  return out;
}

// The ros2msg text rosbag2 stores: the type's fields, then each dependency
// once after 80 '=' and "MSG: pkg/Type" (named without /msg/).
function fieldLine(field) {
  const suffix = field.isArray ? `[${field.arrayLength ?? ""}]` : "";
  if (field.isConstant) return `${field.type} ${field.name}=${field.valueText ?? field.value}`;
  return `${field.type}${suffix} ${field.name}`;
}
function definitionText(type, distro) {
  const table = distro === "humble" ? ros2humble : ros2jazzy;
  const seen = new Set();
  const text = (def) => {
    let out = def.definitions.map(fieldLine).join("\n") + "\n";
    for (const field of def.definitions) {
      if (!field.isComplex || seen.has(field.type)) continue;
      seen.add(field.type);
      out += "\n" + "=".repeat(80) + "\nMSG: " + field.type + "\n" + text(table[field.type]);
    }
    return out;
  };
  return text(table[commonName(type)]);
}

// ROS 1 values to ROS 2 field names: time {sec, nsec} -> {sec, nanosec},
// no Header.seq, CameraInfo's D K R P -> d k r p.
function toRos2(value) {
  if (Array.isArray(value) || ArrayBuffer.isView(value)) {
    return ArrayBuffer.isView(value) ? value : value.map(toRos2);
  }
  if (value === null || typeof value !== "object") return value;
  const keys = Object.keys(value);
  if (keys.length === 2 && "sec" in value && "nsec" in value) return { sec: value.sec, nanosec: value.nsec };
  const out = {};
  for (const [k, v] of Object.entries(value)) {
    if (k === "seq") continue;
    const name = ["D", "K", "R", "P"].includes(k) ? k.toLowerCase() : k;
    out[name] = toRos2(v);
  }
  return out;
}

// ---------------------------------------------------------------------------
// QoS as rosbag2 records a publisher's offer (rosbag2_storage/qos.cpp).
function qosText(transientLocal, version) {
  const inf = "    sec: 9223372036\n    nsec: 854775807";
  const named = version >= 9;
  return (
    `- history: ${named ? "unknown" : 3}\n  depth: 0\n` +
    `  reliability: ${named ? "reliable" : 1}\n` +
    `  durability: ${named ? (transientLocal ? "transient_local" : "volatile") : transientLocal ? 1 : 2}\n` +
    `  deadline:\n${inf}\n  lifespan:\n${inf}\n  liveliness: ${named ? "automatic" : 1}\n` +
    `  liveliness_lease_duration:\n${inf}\n  avoid_ros_namespace_conventions: false`
  );
}

function metadataYaml({ version, storage, file, topics, start, end, count, distro, hashes }) {
  let y = "rosbag2_bagfile_information:\n";
  y += `  version: ${version}\n  storage_identifier: ${storage}\n`;
  y += `  duration:\n    nanoseconds: ${end - start}\n`;
  y += `  starting_time:\n    nanoseconds_since_epoch: ${start}\n  message_count: ${count}\n`;
  y += "  topics_with_message_count:\n";
  for (const t of topics) {
    y += `    - topic_metadata:\n        name: ${t.name}\n        type: ${t.type}\n        serialization_format: cdr\n`;
    // A YAML text before version 9, a YAML sequence from 9 on (rosbag2_storage/yaml.hpp).
    y += version >= 9
      ? `        offered_qos_profiles:\n${qosText(t.latched, version).split("\n").map((l) => "          " + l).join("\n")}\n`
      : `        offered_qos_profiles: ${JSON.stringify(qosText(t.latched, version))}\n`;
    if (version >= 7) y += `        type_description_hash: ${hashes ? (t.hash ?? "") : ""}\n`;
    y += `      message_count: ${t.count}\n`;
  }
  y += '  compression_format: ""\n  compression_mode: ""\n';
  y += `  relative_file_paths:\n    - ${file}\n`;
  y += `  files:\n    - path: ${file}\n      starting_time:\n        nanoseconds_since_epoch: ${start}\n`;
  y += `      duration:\n        nanoseconds: ${end - start}\n      message_count: ${count}\n`;
  if (version >= 6) y += "  custom_data: ~\n";
  if (version >= 8) y += `  ros_distro: ${distro}\n`;
  return y;
}

// ---------------------------------------------------------------------------
async function readRos1(bagPath) {
  const bzip2 = await Bzip2.init();
  await lz4Decompress.isLoaded;
  const bag = new Bag(new FileReader(bagPath), {
    decompress: {
      bz2: (buffer, size) => bzip2.decompress(buffer, size, { small: false }),
      lz4: (buffer, size) => lz4Decompress(buffer, size),
    },
  });
  await bag.open();
  const readers = new Map();
  const types = new Map();
  for (const [id, c] of bag.connections) {
    readers.set(id, new Ros1Reader(parseMessageDefinition(c.messageDefinition)));
    types.set(c.topic, c.type);
  }
  return { bag, readers, types };
}

async function convert(args) {
  const [bagPath, out] = args.positional;
  const storage = args.flags.storage ?? "mcap";
  const distro = args.flags.distro ?? (storage === "sqlite3" ? "humble" : "jazzy");
  const compression = args.flags.compression ?? "zstd";
  const limit = args.flags.limit ? Number(args.flags.limit) : Infinity;
  if (!bagPath || !out) fail("usage: convert ROS1.bag OUT --storage mcap|sqlite3");
  const version = distro === "humble" ? 5 : 9;
  const { bag, readers, types } = await readRos1(bagPath);
  const topics = [...types.keys()].sort().map((name) => ({
    name,
    type: ros2Name(types.get(name)),
    latched: name === "/tf_static",
    count: 0,
  }));
  const writers = new Map(topics.map((t) => [t.name, new MessageWriter(definitionsFor(t.type, distro))]));
  fs.mkdirSync(out, { recursive: true });
  const base = path.basename(path.resolve(out));
  const file = `${base}_0.${storage === "mcap" ? "mcap" : "db3"}`;
  let start = null;
  let end = 0n;
  let count = 0;

  let writeMessage;
  let close;
  if (storage === "mcap") {
    await zstd.isLoaded;
    const handle = await fs.promises.open(path.join(out, file), "w");
    const writer = new McapWriter({
      writable: new FileHandleWritable(handle),
      useChunks: true,
      chunkSize: 786432,
      compressChunk:
        compression === "none"
          ? undefined
          : (data) => ({
              compression,
              compressedData: compression === "zstd" ? zstd.compress(data, 1) : new Uint8Array(lz4js.compress(data)),
            }),
    });
    await writer.start({ profile: "ros2", library: "bagtool (@mcap/core)" });
    const channels = new Map();
    const schemas = new Map();
    for (const t of topics) {
      if (!schemas.has(t.type)) {
        schemas.set(
          t.type,
          await writer.registerSchema({ name: t.type, encoding: "ros2msg", data: utf8.encode(definitionText(t.type, distro)) }),
        );
      }
      const metadata = new Map([["offered_qos_profiles", qosText(t.latched, version)]]);
      if (distro !== "humble") metadata.set("topic_type_hash", "");
      channels.set(t.name, await writer.registerChannel({ topic: t.name, schemaId: schemas.get(t.type), messageEncoding: "cdr", metadata }));
    }
    let sequence = 0;
    writeMessage = async (topic, time, data) =>
      writer.addMessage({ channelId: channels.get(topic), sequence: sequence++, logTime: time, publishTime: time, data });
    close = async () => {
      await writer.end();
      await handle.close();
    };
  } else {
    const SQL = await initSqlJs();
    const db = new SQL.Database();
    const schema = distro === "humble" ? 3 : 4;
    db.run("CREATE TABLE schema(schema_version INTEGER PRIMARY KEY,ros_distro TEXT NOT NULL);");
    db.run("CREATE TABLE metadata(id INTEGER PRIMARY KEY,metadata_version INTEGER NOT NULL,metadata TEXT NOT NULL);");
    if (schema === 3) {
      db.run("CREATE TABLE topics(id INTEGER PRIMARY KEY,name TEXT NOT NULL,type TEXT NOT NULL,serialization_format TEXT NOT NULL,offered_qos_profiles TEXT NOT NULL);");
    } else {
      db.run("CREATE TABLE topics(id INTEGER PRIMARY KEY,name TEXT NOT NULL,type TEXT NOT NULL,serialization_format TEXT NOT NULL,offered_qos_profiles TEXT NOT NULL,type_description_hash TEXT NOT NULL);");
      db.run("CREATE TABLE message_definitions(id INTEGER PRIMARY KEY,topic_type TEXT NOT NULL,encoding TEXT NOT NULL,encoded_message_definition TEXT NOT NULL,type_description_hash TEXT NOT NULL);");
    }
    db.run("CREATE TABLE messages(id INTEGER PRIMARY KEY,topic_id INTEGER NOT NULL,timestamp INTEGER NOT NULL, data BLOB NOT NULL);");
    db.run("CREATE INDEX timestamp_idx ON messages (timestamp ASC);");
    db.run("INSERT INTO schema (schema_version, ros_distro) VALUES (?, ?)", [schema, distro]);
    const ids = new Map();
    topics.forEach((t, i) => {
      if (schema === 3) {
        db.run("INSERT INTO topics (id, name, type, serialization_format, offered_qos_profiles) VALUES (?, ?, ?, 'cdr', ?)",
          [i + 1, t.name, t.type, qosText(t.latched, version)]);
      } else {
        db.run("INSERT INTO topics (id, name, type, serialization_format, offered_qos_profiles, type_description_hash) VALUES (?, ?, ?, 'cdr', ?, '')",
          [i + 1, t.name, t.type, qosText(t.latched, version)]);
      }
      ids.set(t.name, i + 1);
    });
    db.run("BEGIN TRANSACTION;");
    const insert = db.prepare("INSERT INTO messages (timestamp, topic_id, data) VALUES (?, ?, ?)");
    writeMessage = async (topic, time, data) => insert.run([Number(time), ids.get(topic), data]);
    close = async () => {
      insert.free();
      db.run("COMMIT;");
      fs.writeFileSync(path.join(out, file), db.export());
      db.close();
    };
  }

  for await (const event of bag.messageIterator({ topics: topics.map((t) => t.name) })) {
    if (count >= limit) break;
    const value = toRos2(readers.get(event.connectionId).readMessage(event.data));
    const data = writers.get(event.topic).writeMessage(value);
    const time = BigInt(event.timestamp.sec) * 1000000000n + BigInt(event.timestamp.nsec);
    if (start === null) start = time;
    end = time > end ? time : end;
    ++count;
    topics.find((t) => t.name === event.topic).count++;
    await writeMessage(event.topic, time, data);
  }
  await close();
  fs.writeFileSync(
    path.join(out, "metadata.yaml"),
    metadataYaml({ version, storage, file, topics, start, end, count, distro, hashes: false }),
  );
  process.stdout.write(`converted ${count} messages of ${bagPath} into ${path.join(out, file)}\n`);
}

// ---------------------------------------------------------------------------
function sha256(bytes) {
  return createHash("sha256").update(bytes).digest("hex");
}
function floatBits(values) {
  const view = new DataView(new ArrayBuffer(4));
  return Array.from(values, (v) => {
    view.setFloat32(0, v, true);
    return view.getUint32(0, true).toString(16).padStart(8, "0");
  });
}
function bytesEqual(a, b) {
  if (a.length !== b.length) return false;
  for (let i = 0; i < a.length; ++i) if (a[i] !== b[i]) return false;
  return true;
}

// Each storage file's messages: [{topic, type, definition, logTime, data}].
async function* storageMessages(file) {
  const head = Buffer.alloc(16);
  const fd = fs.openSync(file, "r");
  fs.readSync(fd, head, 0, 16, 0);
  fs.closeSync(fd);
  if (head.subarray(0, 8).equals(Buffer.from([0x89, 0x4d, 0x43, 0x41, 0x50, 0x30, 0x0d, 0x0a]))) {
    const handle = await fs.promises.open(file, "r");
    const reader = await McapIndexedReader.Initialize({
      readable: new FileHandleReadable(handle),
      decompressHandlers: await loadDecompressHandlers(),
    });
    for await (const record of reader.readMetadata()) {
      yield { metadataRecord: record.name, entries: Object.fromEntries(record.metadata) };
    }
    for await (const m of reader.readMessages()) {
      const channel = reader.channelsById.get(m.channelId);
      const schema = reader.schemasById.get(channel.schemaId);
      yield { topic: channel.topic, type: schema.name, definition: new TextDecoder().decode(schema.data), logTime: m.logTime, data: m.data, qos: channel.metadata.get("offered_qos_profiles"), hash: channel.metadata.get("topic_type_hash") };
    }
    await handle.close();
  } else if (head.toString("latin1", 0, 15) === "SQLite format 3") {
    const SQL = await initSqlJs();
    const db = new SQL.Database(fs.readFileSync(file));
    const topicRows = db.exec("SELECT id, name, type FROM topics")[0].values;
    const byId = new Map(topicRows.map(([id, name, type]) => [id, { name, type }]));
    const statement = db.prepare("SELECT topic_id, timestamp, data FROM messages ORDER BY timestamp, id");
    while (statement.step()) {
      const [id, time, data] = statement.get();
      const t = byId.get(id);
      yield { topic: t.name, type: t.type, definition: null, logTime: BigInt(time), data };
    }
    statement.free();
    db.close();
  } else {
    throw new Error(`${file}: neither MCAP nor sqlite3`);
  }
}

function storageFiles(bagPath) {
  if (!fs.statSync(bagPath).isDirectory()) return [bagPath];
  const meta = path.join(bagPath, "metadata.yaml");
  const listed = fs.existsSync(meta)
    ? [...fs.readFileSync(meta, "utf8").matchAll(/^\s+- path: (.+)$/gm)].map((m) => path.join(bagPath, m[1].trim()))
    : [];
  return listed.length > 0
    ? listed
    : fs.readdirSync(bagPath).filter((f) => /\.(mcap|db3)$/.test(f)).sort().map((f) => path.join(bagPath, f));
}

async function check(args) {
  const [bagPath] = args.positional;
  const distro = args.flags.distro ?? "jazzy";
  if (!bagPath || !args.flags.json) fail("usage: check BAG --json OUT.json");
  const summary = { files: [], topics: {}, reencoded_identical: 0, reencoded_different: [], first: {}, images: [], scans: [] };
  const readers = new Map();
  const writers = new Map();
  for (const file of storageFiles(bagPath)) {
    summary.files.push(file);
    for await (const m of storageMessages(file)) {
      if (m.metadataRecord) {
        (summary.mcap_metadata ??= {})[m.metadataRecord] = m.entries;
        continue;
      }
      if (!readers.has(m.type)) {
        // The bag's own definition when it has one (MCAP), else the distro's.
        const definitions = m.definition
          ? parseMessageDefinition(m.definition, { ros2: true })
          : definitionsFor(m.type, distro);
        readers.set(m.type, new MessageReader(definitions));
        writers.set(m.type, new MessageWriter(definitions));
      }
      const value = readers.get(m.type).readMessage(m.data);
      const again = writers.get(m.type).writeMessage(value);
      if (bytesEqual(again, m.data)) summary.reencoded_identical++;
      else if (summary.reencoded_different.length < 5) summary.reencoded_different.push({ topic: m.topic, logTime: String(m.logTime), bytes: m.data.length, reencoded: again.length });
      const t = (summary.topics[m.topic] ??= { type: m.type, count: 0, qos: m.qos ?? null, hash: m.hash ?? null });
      t.count++;
      if (!summary.first[m.topic]) {
        const first = { log_time: String(m.logTime), stamp: value.header ? [value.header.stamp.sec, value.header.stamp.nanosec] : null, frame_id: value.header?.frame_id ?? null };
        if (m.type.endsWith("LaserScan")) Object.assign(first, { ranges: floatBits(value.ranges), angle_min: floatBits([value.angle_min])[0], range_max: floatBits([value.range_max])[0] });
        if (m.type.endsWith("CameraInfo")) Object.assign(first, { k: Array.from(value.k), d: Array.from(value.d), distortion_model: value.distortion_model });
        if (m.type.endsWith("Odometry")) Object.assign(first, { position: value.pose.pose.position, orientation: value.pose.pose.orientation, child_frame_id: value.child_frame_id });
        if (m.type.endsWith("TFMessage")) Object.assign(first, { transforms: value.transforms.map((x) => ({ parent: x.header.frame_id, child: x.child_frame_id, translation: x.transform.translation, rotation: x.transform.rotation })) });
        summary.first[m.topic] = first;
      }
      if (m.type.endsWith("LaserScan")) {
        // Each scan's ranges as float32 little-endian bytes, hashed: bit for bit.
        const bytes = new Uint8Array(value.ranges.length * 4);
        const view = new DataView(bytes.buffer);
        value.ranges.forEach((r, i) => view.setFloat32(4 * i, r, true));
        summary.scans.push({ stamp: [value.header.stamp.sec, value.header.stamp.nanosec], ranges_sha256: sha256(bytes) });
      }
      if (m.type.endsWith("/Image") || m.type.endsWith("CompressedImage")) {
        summary.images.push({ stamp: [value.header.stamp.sec, value.header.stamp.nanosec], encoding: value.encoding ?? value.format, width: value.width ?? 0, height: value.height ?? 0, step: value.step ?? 0, sha256: sha256(value.data) });
      }
    }
  }
  fs.writeFileSync(args.flags.json, JSON.stringify(summary, null, 1));
  process.stdout.write(`checked ${summary.reencoded_identical} messages of ${bagPath}: ${summary.reencoded_different.length} re-encoded differently\n`);
}

// ---------------------------------------------------------------------------
// Fixed values of each type (tests/rosmsg/cdr_golden_test.cc builds the same).
function goldenValues() {
  const header = (frame) => ({ stamp: { sec: 1700000000, nanosec: 123456789 }, frame_id: frame });
  const pose = { position: { x: 1.5, y: -2.25, z: 0.125 }, orientation: { x: 0, y: 0, z: 0.6, w: 0.8 } };
  const cov = Array.from({ length: 36 }, (_, i) => i * 0.5);
  return {
    "sensor_msgs/msg/LaserScan": { header: header("laser"), angle_min: -1.5707963705062866, angle_max: 1.5707963705062866, angle_increment: 0.01745329238474369, time_increment: 0, scan_time: 0.07999999821186066, range_min: 0.10000000149011612, range_max: 30, ranges: new Float32Array([1, Infinity, NaN, 0.5, 29.999000549316406]), intensities: new Float32Array([7]) },
    "sensor_msgs/msg/Image": { header: header("camera"), height: 2, width: 3, encoding: "mono8", is_bigendian: 0, step: 3, data: new Uint8Array([1, 2, 3, 4, 5, 6]) },
    "sensor_msgs/msg/CompressedImage": { header: header("camera"), format: "mono8; png compressed mono8", data: new Uint8Array([0x89, 0x50, 0x4e, 0x47]) },
    "sensor_msgs/msg/CameraInfo": { header: header("camera"), height: 480, width: 640, distortion_model: "plumb_bob", d: [0.1, -0.2, 0.001, 0.002, 0.03], k: [500, 0, 319.5, 0, 501, 239.5, 0, 0, 1], r: [1, 0, 0, 0, 1, 0, 0, 0, 1], p: [500, 0, 319.5, 0, 0, 501, 239.5, 0, 0, 0, 1, 0], binning_x: 0, binning_y: 0, roi: { x_offset: 0, y_offset: 0, height: 0, width: 0, do_rectify: false } },
    "nav_msgs/msg/Odometry": { header: header("odom"), child_frame_id: "base_link", pose: { pose, covariance: cov }, twist: { twist: { linear: { x: 0.5, y: 0, z: 0 }, angular: { x: 0, y: 0, z: -0.25 } }, covariance: cov } },
    "nav_msgs/msg/OccupancyGrid": { header: header("map"), info: { map_load_time: { sec: 5, nanosec: 6 }, resolution: 0.05000000074505806, width: 2, height: 2, origin: pose }, data: new Int8Array([-1, 0, 100, 50]) },
    "tf2_msgs/msg/TFMessage": { transforms: [{ header: header("odom"), child_frame_id: "base_link", transform: { translation: { x: 1, y: 2, z: 0 }, rotation: { x: 0, y: 0, z: 0.6, w: 0.8 } } }, { header: header("base_link"), child_frame_id: "kamera_\u00e4\u00f6", transform: { translation: { x: 0.2, y: 0, z: 0.5 }, rotation: { x: -0.5, y: 0.5, z: -0.5, w: 0.5 } } }] },
    "geometry_msgs/msg/TransformStamped": { header: header("base_link"), child_frame_id: "laser", transform: { translation: { x: 0.2, y: 0, z: 0.3 }, rotation: { x: 0, y: 0, z: 0, w: 1 } } },
    "geometry_msgs/msg/PoseStamped": { header: header("map"), pose },
    "geometry_msgs/msg/PoseWithCovarianceStamped": { header: header("map"), pose: { pose, covariance: cov } },
  };
}

async function golden(args) {
  const [outDir] = args.positional;
  if (!outDir) fail("usage: golden OUTDIR");
  fs.mkdirSync(outDir, { recursive: true });
  for (const [type, value] of Object.entries(goldenValues())) {
    const bytes = new MessageWriter(definitionsFor(type, "jazzy")).writeMessage(value);
    const name = type.replaceAll("/", "_").replace("_msg_", "__") + ".cdr";
    fs.writeFileSync(path.join(outDir, name), bytes);
    process.stdout.write(`${name} ${bytes.length} bytes\n`);
  }
}

const commands = { convert, check, golden };
const [command, ...rest] = process.argv.slice(2);
if (!commands[command]) fail("usage: bagtool.mjs convert|check|golden ...");
commands[command](parseArgs(rest)).catch((error) => fail(error.stack ?? String(error)));

// CDR decoding and encoding of one topic against the self-contained OMG IDL schema the bridge
// advertises for it (schemaEncoding "omgidl"). Enumerators are looked up by name in that schema,
// so the console never assumes an enum's order.

import { parseIDL } from "@foxglove/omgidl-parser";
import { MessageReader, MessageWriter } from "@foxglove/omgidl-serialization";
import { normalize } from "./util.js";

const CDR_LE = 1; // @foxglove/cdr EncapsulationKind.CDR_LE

export class TopicCodec {
  constructor(schemaName, schemaText) {
    this.schemaName = schemaName;
    this.definitions = parseIDL(schemaText);
    this.reader = new MessageReader(schemaName, this.definitions);
    this.writer = null;
    // enum name ("devre::system::SourceMode", also its last component "SourceMode")
    //   -> {byName: Map(enumerator -> value), byValue: Map(value -> enumerator)}
    this.enums = new Map();
    for (const def of this.definitions) {
      if (def.aggregatedKind !== "module" || !def.definitions.every((d) => d.isConstant)) continue;
      const e = { byName: new Map(), byValue: new Map() };
      for (const c of def.definitions) {
        e.byName.set(c.name, c.value);
        e.byValue.set(c.value, c.name);
      }
      this.enums.set(def.name, e);
      this.enums.set(def.name.split("::").pop(), e);
    }
  }

  decode(bytes) {
    return normalize(this.reader.readMessage(bytes));
  }

  encode(sample) {
    if (!this.writer) this.writer = new MessageWriter(this.schemaName, this.definitions, { kind: CDR_LE });
    return this.writer.writeMessage(sample);
  }

  // enumValue("SourceMode", "SOURCE_MODE_OFF") -> 0; throws on an unknown name (a contract change
  // the console must not paper over).
  enumValue(enumName, enumerator) {
    const e = this.enums.get(enumName);
    const v = e?.byName.get(enumerator);
    if (v === undefined) throw new Error(`${this.schemaName}: no enumerator ${enumName}::${enumerator} in the advertised schema`);
    return v;
  }

  // enumName("SourceMode", 1) -> "SOURCE_MODE_REAL", or the number itself when unknown.
  enumName(enumName, value) {
    return this.enums.get(enumName)?.byValue.get(value) ?? String(value);
  }
}

// A zeroed header: the bridge rewrites stamp, seq and source_id of everything the console publishes.
export function zeroHeader() {
  return { stamp_ns: 0n, seq: 0n, source: 0, source_id: "" };
}

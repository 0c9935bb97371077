#pragma once
// The compact form of telemetry samples in the archive (table sample_blocks, schema migration 2).
//
// A layout lists a sample's fields in order, each a number or a text; it is stored once in
// sample_layouts as JSON ([{"key":"t_s","type":"number"}, ...]) and every block names the layout
// it was written with, so a block decodes after the telemetry dictionary has grown.
//
// A block (the `data` BLOB of one sample_blocks row) holds samples of one run in one layout:
//   u8 format (1), u32 count, then `count` records of
//   i64 seq, f64 t_s,
//   a nibble per number field (two a byte, the first field in the low nibble): n, 0..8,
//   then each field of the layout in order:
//     number: the n low bytes of x = bits(value) XOR bits(the field in the block's previous
//             record; 0 for the first record), the 8 - n high bytes of x being zero: a value that
//             did not change takes no byte, and the IEEE 754 binary64 bits come back exactly
//             (NaN is JSON null, as nlohmann writes it);
//     text:   u32 byte length and the UTF-8 bytes, or u32 0xFFFFFFFF: the previous record's text;
//     json:   as text, JSON text (values of a v1 archive that were neither numbers nor strings).
// All integers and floats little-endian.

#include <cstdint>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "core/simulation_result.h"

namespace lass::storage {

enum class FieldType : std::uint8_t { kNumber, kText, kJson };

struct SampleLayout {
  struct Field {
    std::string key;
    FieldType type = FieldType::kNumber;
    int slot = 0;  // index into StoredSample::numbers (numbers) or ::texts (text, json)
  };
  std::vector<Field> fields;
  int numbers = 0, texts = 0;  // how many fields of each kind

  explicit SampleLayout(std::vector<std::pair<std::string, FieldType>> fields);
  // The stored form, sample_layouts.fields_json.
  const std::string& fields_json() const { return json_; }
  // Throws StorageError when the text is not a layout.
  static std::shared_ptr<const SampleLayout> from_json(std::string_view text);
  // The telemetry dictionary's keys and types (api/telemetry.h), the layout add_sample writes.
  static const std::shared_ptr<const SampleLayout>& dictionary();
  int find(std::string_view key) const;  // the field's index, -1 when absent

 private:
  std::string json_;
};

// One stored sample, decoded: the values of its layout's fields.
struct StoredSample {
  std::int64_t seq = 0;
  double t_s = 0;
  std::shared_ptr<const SampleLayout> layout;
  std::vector<double> numbers;     // by Field::slot
  std::vector<std::string> texts;  // by Field::slot

  double number(int field) const { return numbers[static_cast<std::size_t>(slot(field))]; }
  const std::string& text(int field) const { return texts[static_cast<std::size_t>(slot(field))]; }
  FieldType type(int field) const { return layout->fields[static_cast<std::size_t>(field)].type; }
  // Field `field` as JSON: a number (NaN is dumped as null), a string, or the stored JSON value.
  nlohmann::json value(int field) const;
  // Every field: for a sample written by add_sample, equal to api::sample_to_json of it (and its
  // dump() byte for byte).
  nlohmann::json to_json() const;

 private:
  int slot(int field) const { return layout->fields[static_cast<std::size_t>(field)].slot; }
};

// The fields of `s` in the dictionary layout (no JSON), as a block record stores them after
// seq and t_s.
std::string pack_sample(const Sample& s);
// The fields of a decoded sample in its own layout.
std::string pack_stored(const StoredSample& s);
// The fields of a JSON object in `layout`, which from_object_keys made of it (v1 migration).
std::string pack_json(const nlohmann::json& object, const SampleLayout& layout);
// The layout of a JSON object's keys and value types (strings: text; numbers, null: number;
// other values: json). The dictionary's layout when the keys and types are the dictionary's.
std::shared_ptr<const SampleLayout> layout_of(const nlohmann::json& object);

// Builds one block's data from packed fields (pack_sample: numbers as f64, texts as u32 length
// and bytes, in the layout's order).
class BlockWriter {
 public:
  explicit BlockWriter(std::shared_ptr<const SampleLayout> layout = {});
  // Starts an empty block in `layout`.
  void clear(std::shared_ptr<const SampleLayout> layout);
  void clear() { clear(layout_); }
  void add(std::int64_t seq, double t_s, std::string_view packed_fields);
  const std::shared_ptr<const SampleLayout>& layout() const { return layout_; }
  std::uint32_t count() const { return count_; }
  std::int64_t first_seq() const { return first_seq_; }
  std::int64_t last_seq() const { return last_seq_; }
  double t_min() const { return t_min_; }
  double t_max() const { return t_max_; }
  const std::string& data();  // the block, count filled in

 private:
  std::shared_ptr<const SampleLayout> layout_;
  std::string data_;  // used_ bytes of it written
  std::size_t used_ = 0;
  std::vector<std::uint64_t> prev_;     // the previous record's number bits, by slot
  std::vector<std::string> prev_text_;  // and texts
  std::uint32_t count_ = 0;
  std::int64_t first_seq_ = 0, last_seq_ = 0;
  double t_min_ = 0, t_max_ = 0;
};

// Decodes a block; calls `keep(seq, t_s)` first and decodes only the samples it accepts, appends
// them to `out`. Returns false once `keep` asked to stop (it returned -1). Throws StorageError
// for a malformed block.
// keep: 1 decode, 0 skip, -1 stop.
bool decode_block(std::string_view data, const std::shared_ptr<const SampleLayout>& layout,
                  const std::function<int(std::int64_t, double)>& keep,
                  std::vector<StoredSample>& out);

}  // namespace lass::storage

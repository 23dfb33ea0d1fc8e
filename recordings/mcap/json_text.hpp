// JSON text for MCAP messages of the "json" encoding, written straight into a string: nlohmann-json stays in
// recordings' session code (architecture.md), and a message per frame and channel wants no DOM. Numbers are
// std::to_chars' shortest text that reads back to the same double; NaN and infinities, which JSON lacks, are
// null.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace pav::mcap {

/// Appends a JSON document to a string, commas and nesting kept by the writer: w.beginObject().key("x")
/// .number(1.5).endObject() gives {"x":1.5}. Misuse (a value without its key, an unclosed container at
/// take()) is a std::logic_error.
class JsonText {
 public:
  JsonText& beginObject();
  JsonText& endObject();
  JsonText& beginArray();
  JsonText& endArray();
  JsonText& key(std::string_view k);
  JsonText& number(double v);
  JsonText& integer(std::int64_t v);
  JsonText& boolean(bool v);
  JsonText& string(std::string_view s);
  JsonText& null();
  /// A value that is already JSON text (a schema's piece, another document).
  JsonText& raw(std::string_view json);
  /// The document (every container closed); the writer starts over empty.
  std::string take();
  const std::string& text() const { return out_; }

 private:
  void beforeValue();
  JsonText& open(char bracket, bool object);  // a container after its separator
  JsonText& close(char bracket);              // the innermost container, checked by the caller
  JsonText& value(std::string_view text);     // a value's text after its separator
  std::string out_;
  std::vector<bool> in_object_, first_;  // one entry per open container
  bool after_key_ = false;
};

/// s as a JSON string literal, quotes included.
std::string jsonQuote(std::string_view s);

}  // namespace pav::mcap

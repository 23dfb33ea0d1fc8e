#include "recordings/mcap/json_text.hpp"

#include <charconv>
#include <cmath>
#include <stdexcept>

namespace pav::mcap {

void JsonText::beforeValue() {
  if (after_key_) {
    after_key_ = false;
    return;
  }
  if (!in_object_.empty()) {
    if (in_object_.back()) throw std::logic_error("JsonText: a value in an object needs its key");
    if (!first_.back()) out_ += ',';
    first_.back() = false;
  } else if (!out_.empty()) {
    throw std::logic_error("JsonText: a second document");
  }
}

JsonText& JsonText::beginObject() {
  beforeValue();
  out_ += '{';
  in_object_.push_back(true);
  first_.push_back(true);
  return *this;
}

JsonText& JsonText::endObject() {
  if (in_object_.empty() || !in_object_.back() || after_key_) throw std::logic_error("JsonText: endObject");
  out_ += '}';
  in_object_.pop_back();
  first_.pop_back();
  return *this;
}

JsonText& JsonText::beginArray() {
  beforeValue();
  out_ += '[';
  in_object_.push_back(false);
  first_.push_back(true);
  return *this;
}

JsonText& JsonText::endArray() {
  if (in_object_.empty() || in_object_.back()) throw std::logic_error("JsonText: endArray");
  out_ += ']';
  in_object_.pop_back();
  first_.pop_back();
  return *this;
}

JsonText& JsonText::key(std::string_view k) {
  if (in_object_.empty() || !in_object_.back() || after_key_)
    throw std::logic_error("JsonText: key outside an object");
  if (!first_.back()) out_ += ',';
  first_.back() = false;
  out_ += jsonQuote(k);
  out_ += ':';
  after_key_ = true;
  return *this;
}

JsonText& JsonText::number(double v) {
  beforeValue();
  if (!std::isfinite(v)) {
    out_ += "null";
    return *this;
  }
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  out_.append(buf, r.ptr);
  return *this;
}

JsonText& JsonText::integer(std::int64_t v) {
  beforeValue();
  char buf[24];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  out_.append(buf, r.ptr);
  return *this;
}

JsonText& JsonText::boolean(bool v) {
  beforeValue();
  out_ += v ? "true" : "false";
  return *this;
}

JsonText& JsonText::string(std::string_view s) {
  beforeValue();
  out_ += jsonQuote(s);
  return *this;
}

JsonText& JsonText::null() {
  beforeValue();
  out_ += "null";
  return *this;
}

JsonText& JsonText::raw(std::string_view json) {
  beforeValue();
  out_ += json;
  return *this;
}

std::string JsonText::take() {
  if (!in_object_.empty() || after_key_) throw std::logic_error("JsonText: take() with an open container");
  std::string s;
  s.swap(out_);
  return s;
}

std::string jsonQuote(std::string_view s) {
  std::string out = "\"";
  for (const char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    switch (ch) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\r':
        out += "\\r";
        break;
      case '\t':
        out += "\\t";
        break;
      default:
        if (c < 0x20) {
          static const char* kHex = "0123456789abcdef";
          out += "\\u00";
          out += kHex[c >> 4];
          out += kHex[c & 0xF];
        } else {
          out += ch;
        }
    }
  }
  out += '"';
  return out;
}

}  // namespace pav::mcap

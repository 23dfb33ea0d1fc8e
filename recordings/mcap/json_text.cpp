#include "recordings/mcap/json_text.hpp"

#include <charconv>
#include <cmath>
#include <stdexcept>

#include "core/escape.hpp"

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

JsonText& JsonText::open(char bracket, bool object) {
  beforeValue();
  out_ += bracket;
  in_object_.push_back(object);
  first_.push_back(true);
  return *this;
}

JsonText& JsonText::close(char bracket) {
  out_ += bracket;
  in_object_.pop_back();
  first_.pop_back();
  return *this;
}

JsonText& JsonText::beginObject() {
  return open('{', true);
}

JsonText& JsonText::endObject() {
  if (in_object_.empty() || !in_object_.back() || after_key_) throw std::logic_error("JsonText: endObject");
  return close('}');
}

JsonText& JsonText::beginArray() {
  return open('[', false);
}

JsonText& JsonText::endArray() {
  if (in_object_.empty() || in_object_.back()) throw std::logic_error("JsonText: endArray");
  return close(']');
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

JsonText& JsonText::value(std::string_view text) {
  beforeValue();
  out_ += text;
  return *this;
}

JsonText& JsonText::number(double v) {
  if (!std::isfinite(v)) return null();
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return value(std::string_view(buf, static_cast<std::size_t>(r.ptr - buf)));
}

JsonText& JsonText::integer(std::int64_t v) {
  char buf[24];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return value(std::string_view(buf, static_cast<std::size_t>(r.ptr - buf)));
}

JsonText& JsonText::boolean(bool v) {
  return value(v ? "true" : "false");
}

JsonText& JsonText::string(std::string_view s) {
  return value(jsonQuote(s));
}

JsonText& JsonText::null() {
  return value("null");
}

JsonText& JsonText::raw(std::string_view json) {
  return value(json);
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
    if (core::appendBackslashEscape(ch, out)) continue;
    const auto c = static_cast<unsigned char>(ch);
    if (c < 0x20) {
      static const char* kHex = "0123456789abcdef";
      out += "\\u00";
      out += kHex[c >> 4];
      out += kHex[c & 0xF];
    } else {
      out += ch;
    }
  }
  out += '"';
  return out;
}

}  // namespace pav::mcap

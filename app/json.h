#pragma once
// A minimal JSON writer for the subcommands' --json output: objects, arrays,
// numbers (the shortest text that reads back as the same double; non-finite
// as null), strings with escapes.
#include <charconv>
#include <cmath>
#include <string>
#include <vector>

#include "analysis/summary.h"

namespace shakebox::app {

class Json {
 public:
  Json& begin(char bracket) {
    comma();
    out_ += bracket;
    first_ = true;
    return *this;
  }
  Json& end(char bracket) {
    out_ += bracket;
    first_ = false;
    return *this;
  }
  Json& key(const std::string& k) {
    comma();
    string(k);
    out_ += ':';
    first_ = true;
    return *this;
  }
  Json& value(double v) {
    comma();
    if (!std::isfinite(v)) {
      out_ += "null";
      return *this;
    }
    // The shortest text that reads back as the same double.
    char text[32];
    const auto end = std::to_chars(text, text + sizeof text, v).ptr;
    out_.append(text, end);
    return *this;
  }
  Json& value(long long v) {
    comma();
    out_ += std::to_string(v);
    return *this;
  }
  Json& value(long v) { return value(static_cast<long long>(v)); }
  Json& value(std::size_t v) { return value(static_cast<long long>(v)); }
  Json& value(int v) { return value(static_cast<long long>(v)); }
  Json& value(bool v) {
    comma();
    out_ += v ? "true" : "false";
    return *this;
  }
  Json& value(const std::string& v) {
    comma();
    string(v);
    return *this;
  }
  Json& value(const char* v) { return value(std::string(v)); }
  template <class T>
  Json& field(const std::string& k, const T& v) {
    key(k);
    return value(v);
  }
  template <class T>
  Json& array(const std::string& k, const std::vector<T>& values) {
    key(k);
    begin('[');
    for (const T& v : values) value(v);
    return end(']');
  }
  const std::string& str() const { return out_; }

 private:
  void comma() {
    if (!first_) out_ += ',';
    first_ = false;
  }
  void string(const std::string& s) {
    out_ += '"';
    for (char c : s) {
      switch (c) {
        case '"':
          out_ += "\\\"";
          break;
        case '\\':
          out_ += "\\\\";
          break;
        case '\n':
          out_ += "\\n";
          break;
        case '\t':
          out_ += "\\t";
          break;
        case '\r':
          out_ += "\\r";
          break;
        default:
          if (static_cast<unsigned char>(c) < 0x20) {
            out_ +=
                analysis::format("\\u%04x", static_cast<unsigned>(static_cast<unsigned char>(c)));
          } else {
            out_ += c;
          }
      }
    }
    out_ += '"';
  }
  std::string out_;
  bool first_ = true;
};

}  // namespace shakebox::app

#pragma once
// A small JSON object writer for event lines and machine-readable output.
#include <cstdint>
#include <string>
#include <vector>

namespace shearcell {

class JsonObject {
 public:
  JsonObject& add(const std::string& key, const std::string& value);
  JsonObject& add(const std::string& key, const char* value) {
    return add(key, std::string(value));
  }
  JsonObject& add(const std::string& key, double value);
  JsonObject& add(const std::string& key, std::uint64_t value);
  JsonObject& add(const std::string& key, std::int64_t value);
  JsonObject& add(const std::string& key, int value) { return add(key, std::int64_t{value}); }
  JsonObject& add(const std::string& key, bool value);
  JsonObject& add_raw(const std::string& key, const std::string& json);
  std::string str() const { return "{" + body_ + "}"; }
  bool empty() const { return body_.empty(); }

 private:
  void key(const std::string& k);
  std::string body_;
};

std::string json_quote(const std::string& s);

// A number as text with `digits` significant digits (%g): 10 for messages, 17 for values
// that must read back exactly, 6 for tables.
std::string number_text(double v, int digits = 10);

// Reading back what JsonObject wrote (our own flat lines, not general JSON): the value of
// the first "key": (a string unquoted, an object or array as raw text, a number as text;
// "" when absent), and the items of an array's raw text.
std::string json_field(const std::string& text, const std::string& key);
std::vector<std::string> json_array_items(const std::string& array);

}  // namespace shearcell

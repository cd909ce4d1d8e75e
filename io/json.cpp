#include "json.hpp"

#include <cmath>
#include <cstdio>

namespace shearcell {

std::string json_quote(const std::string& s) {
  std::string out = "\"";
  for (const char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += ch;
    } else if (c < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", c);
      out += buf;
    } else {
      out += ch;
    }
  }
  return out + "\"";
}

void JsonObject::key(const std::string& k) {
  if (!body_.empty()) body_ += ",";
  body_ += json_quote(k) + ":";
}

JsonObject& JsonObject::add(const std::string& k, const std::string& v) {
  key(k);
  body_ += json_quote(v);
  return *this;
}

JsonObject& JsonObject::add(const std::string& k, double v) {
  key(k);
  if (!std::isfinite(v)) {
    body_ += "null";
    return *this;
  }
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  body_ += buf;
  return *this;
}

JsonObject& JsonObject::add(const std::string& k, std::uint64_t v) {
  key(k);
  body_ += std::to_string(v);
  return *this;
}

JsonObject& JsonObject::add(const std::string& k, std::int64_t v) {
  key(k);
  body_ += std::to_string(v);
  return *this;
}

JsonObject& JsonObject::add(const std::string& k, bool v) {
  key(k);
  body_ += v ? "true" : "false";
  return *this;
}

JsonObject& JsonObject::add_raw(const std::string& k, const std::string& json) {
  key(k);
  body_ += json;
  return *this;
}

// Value of the first "key": in one of our own JSON texts: a string unquoted, an object or
// array as its raw text, a number as written.
std::string json_field(const std::string& line, const std::string& key) {
  const std::string tag = "\"" + key + "\":";
  const auto at = line.find(tag);
  if (at == std::string::npos) return {};
  const std::size_t b = at + tag.size();
  if (b >= line.size()) return {};
  if (line[b] == '"') {
    std::string out;
    for (std::size_t k = b + 1; k < line.size(); ++k) {
      if (line[k] == '\\' && k + 1 < line.size()) {
        out += line[++k];
        continue;
      }
      if (line[k] == '"') return out;
      out += line[k];
    }
    return {};
  }
  if (line[b] == '{' || line[b] == '[') {
    const char open = line[b], close = open == '{' ? '}' : ']';
    int depth = 0;
    bool in_string = false;
    for (std::size_t k = b; k < line.size(); ++k) {
      const char c = line[k];
      if (in_string) {
        if (c == '\\')
          ++k;
        else if (c == '"')
          in_string = false;
      } else if (c == '"') {
        in_string = true;
      } else if (c == open) {
        ++depth;
      } else if (c == close && --depth == 0) {
        return line.substr(b, k - b + 1);
      }
    }
    return {};
  }
  const auto e = line.find_first_of(",}", b);
  return line.substr(b, e - b);
}

std::vector<std::string> json_array_items(const std::string& array) {
  std::vector<std::string> out;
  int depth = 0;
  bool in_string = false;
  std::size_t begin = 0;
  for (std::size_t k = 0; k < array.size(); ++k) {
    const char c = array[k];
    if (in_string) {
      if (c == '\\')
        ++k;
      else if (c == '"')
        in_string = false;
      continue;
    }
    if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (depth++ == 0 && c == '[') begin = k + 1;
    } else if (c == ']' || c == '}') {
      if (--depth == 0 && c == ']' && k > begin) out.push_back(array.substr(begin, k - begin));
    } else if (c == ',' && depth == 1) {
      out.push_back(array.substr(begin, k - begin));
      begin = k + 1;
    }
  }
  return out;
}

std::string number_text(double v, int digits) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

}  // namespace shearcell

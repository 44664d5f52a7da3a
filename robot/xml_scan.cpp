#include "robot/xml_scan.h"

#include <cstring>

namespace robot {

const std::string* XmlElement::attr(const std::string& name) const {
  for (const auto& a : attrs)
    if (a.first == name) return &a.second;
  return nullptr;
}

namespace {

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }
bool is_name_char(char c) {
  return !is_space(c) && c != '=' && c != '>' && c != '/' && c != '<' && c != '"' && c != '\'';
}

// the five predefined entities and numeric references below 128; anything else is kept verbatim
std::string decode_entities(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  for (size_t i = 0; i < s.size(); ++i) {
    if (s[i] != '&') {
      out += s[i];
      continue;
    }
    size_t semi = s.find(';', i);
    if (semi == std::string::npos) {
      out += s[i];
      continue;
    }
    std::string ent = s.substr(i + 1, semi - i - 1);
    char c = 0;
    if (ent == "amp") c = '&';
    else if (ent == "lt") c = '<';
    else if (ent == "gt") c = '>';
    else if (ent == "quot") c = '"';
    else if (ent == "apos") c = '\'';
    else if (ent.size() > 1 && ent[0] == '#') {
      long v = ent[1] == 'x' ? std::strtol(ent.c_str() + 2, nullptr, 16) : std::strtol(ent.c_str() + 1, nullptr, 10);
      if (v > 0 && v < 128) c = static_cast<char>(v);
    }
    if (c == 0) {
      out += s[i];
      continue;
    }
    out += c;
    i = semi;
  }
  return out;
}

}  // namespace

bool scan_xml(const std::string& xml, std::vector<XmlElement>& out, std::string& error) {
  out.clear();
  std::vector<int> stack;
  int line = 1;
  size_t i = 0, n = xml.size();
  // advance to position `to`, counting newlines
  auto advance = [&](size_t to) {
    for (; i < to && i < n; ++i)
      if (xml[i] == '\n') ++line;
  };
  // skip past the terminator `end` of a construct that started at i
  auto skip_past = [&](const char* end, const char* what) {
    size_t e = xml.find(end, i);
    if (e == std::string::npos) {
      error = "line " + std::to_string(line) + ": unterminated " + what;
      return false;
    }
    advance(e + std::strlen(end));
    return true;
  };
  while (i < n) {
    if (xml[i] != '<') {
      advance(i + 1);
      continue;
    }
    if (xml.compare(i, 4, "<!--") == 0) {
      if (!skip_past("-->", "comment")) return false;
    } else if (xml.compare(i, 9, "<![CDATA[") == 0) {
      if (!skip_past("]]>", "CDATA section")) return false;
    } else if (xml.compare(i, 2, "<?") == 0) {
      if (!skip_past("?>", "processing instruction")) return false;
    } else if (xml.compare(i, 2, "<!") == 0) {
      if (!skip_past(">", "declaration")) return false;
    } else if (xml.compare(i, 2, "</") == 0) {
      // closing tag: must match the open element
      size_t e = xml.find('>', i);
      if (e == std::string::npos) {
        error = "line " + std::to_string(line) + ": unterminated closing tag";
        return false;
      }
      std::string name = xml.substr(i + 2, e - i - 2);
      while (!name.empty() && is_space(name.back())) name.pop_back();
      if (stack.empty() || out[stack.back()].tag != name) {
        error = "line " + std::to_string(line) + ": unexpected </" + name + ">";
        if (!stack.empty())
          error += " while <" + out[stack.back()].tag + "> of line " + std::to_string(out[stack.back()].line) +
                   " is open";
        return false;
      }
      stack.pop_back();
      advance(e + 1);
    } else {
      // start tag: name, attributes, then '>' or '/>'
      XmlElement el;
      el.line = line;
      el.parent = stack.empty() ? -1 : stack.back();
      el.depth = static_cast<int>(stack.size());
      size_t p = i + 1;
      while (p < n && is_name_char(xml[p])) ++p;
      el.tag = xml.substr(i + 1, p - i - 1);
      if (el.tag.empty()) {
        error = "line " + std::to_string(line) + ": '<' without an element name";
        return false;
      }
      bool closed = false, ended = false;
      while (p < n) {
        while (p < n && is_space(xml[p])) ++p;
        if (p >= n) break;
        if (xml[p] == '>') {
          ended = true;
          ++p;
          break;
        }
        if (xml.compare(p, 2, "/>") == 0) {
          ended = closed = true;
          p += 2;
          break;
        }
        size_t a = p;
        while (p < n && is_name_char(xml[p])) ++p;
        std::string aname = xml.substr(a, p - a);
        while (p < n && is_space(xml[p])) ++p;
        if (aname.empty() || p >= n || xml[p] != '=') break;
        ++p;
        while (p < n && is_space(xml[p])) ++p;
        if (p >= n || (xml[p] != '"' && xml[p] != '\'')) break;
        char q = xml[p++];
        size_t e = xml.find(q, p);
        if (e == std::string::npos) break;
        el.attrs.emplace_back(aname, decode_entities(xml.substr(p, e - p)));
        p = e + 1;
      }
      if (!ended) {
        error = "line " + std::to_string(line) + ": malformed start tag <" + el.tag + ">";
        return false;
      }
      if (el.depth == 0 && !out.empty() && stack.empty()) {
        error = "line " + std::to_string(line) + ": a second document element <" + el.tag + ">";
        return false;
      }
      out.push_back(std::move(el));
      if (!closed) stack.push_back(static_cast<int>(out.size()) - 1);
      advance(p);
    }
  }
  if (!stack.empty()) {
    error = "element <" + out[stack.back()].tag + "> of line " + std::to_string(out[stack.back()].line) +
            " is never closed";
    return false;
  }
  if (out.empty()) {
    error = "no element";
    return false;
  }
  return true;
}

}  // namespace robot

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

// the scan's place in the text (index and line) and where it writes why it stopped
struct Cursor {
  const std::string& xml;
  std::string& error;
  size_t i = 0;
  int line = 1;

  // advance to position `to`, counting newlines
  void advance(size_t to) {
    for (; i < to && i < xml.size(); ++i)
      if (xml[i] == '\n') ++line;
  }
  // stop with "line <line>: <what>"
  bool fail(const std::string& what) {
    error = "line " + std::to_string(line) + ": " + what;
    return false;
  }
  // skip past the terminator `end` of a construct that started at i
  bool skip_past(const char* end, const char* what) {
    size_t e = xml.find(end, i);
    if (e == std::string::npos) return fail(std::string("unterminated ") + what);
    advance(e + std::strlen(end));
    return true;
  }
};

// a closing tag at c.i: it must match the innermost open element
bool closing_tag(Cursor& c, const std::vector<XmlElement>& out, std::vector<int>& open) {
  size_t e = c.xml.find('>', c.i);
  if (e == std::string::npos) return c.fail("unterminated closing tag");
  std::string name = c.xml.substr(c.i + 2, e - c.i - 2);
  while (!name.empty() && is_space(name.back())) name.pop_back();
  if (open.empty() || out[open.back()].tag != name) {
    c.fail("unexpected </" + name + ">");
    if (!open.empty())
      c.error += " while <" + out[open.back()].tag + "> of line " + std::to_string(out[open.back()].line) + " is open";
    return false;
  }
  open.pop_back();
  c.advance(e + 1);
  return true;
}

// a start tag's attributes from p up to its '>' or '/>' (then `closed`); false if the tag is malformed
bool read_attributes(const std::string& xml, size_t& p, XmlElement& el, bool& closed) {
  const size_t n = xml.size();
  while (p < n) {
    while (p < n && is_space(xml[p])) ++p;
    if (p >= n) break;
    if (xml[p] == '>') {
      ++p;
      return true;
    }
    if (xml.compare(p, 2, "/>") == 0) {
      closed = true;
      p += 2;
      return true;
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
  return false;
}

// a start tag at c.i: name, attributes, then '>' (the element opens) or '/>'
bool start_tag(Cursor& c, std::vector<XmlElement>& out, std::vector<int>& open) {
  XmlElement el;
  el.line = c.line;
  el.parent = open.empty() ? -1 : open.back();
  el.depth = static_cast<int>(open.size());
  size_t p = c.i + 1;
  while (p < c.xml.size() && is_name_char(c.xml[p])) ++p;
  el.tag = c.xml.substr(c.i + 1, p - c.i - 1);
  if (el.tag.empty()) return c.fail("'<' without an element name");
  bool closed = false;
  if (!read_attributes(c.xml, p, el, closed)) return c.fail("malformed start tag <" + el.tag + ">");
  if (el.depth == 0 && !out.empty() && open.empty()) return c.fail("a second document element <" + el.tag + ">");
  out.push_back(std::move(el));
  if (!closed) open.push_back(static_cast<int>(out.size()) - 1);
  c.advance(p);
  return true;
}

}  // namespace

bool scan_xml(const std::string& xml, std::vector<XmlElement>& out, std::string& error) {
  out.clear();
  std::vector<int> open;  // the elements open at the cursor, innermost last
  Cursor c{xml, error};
  while (c.i < xml.size()) {
    bool ok = true;
    if (xml[c.i] != '<') c.advance(c.i + 1);
    else if (xml.compare(c.i, 4, "<!--") == 0) ok = c.skip_past("-->", "comment");
    else if (xml.compare(c.i, 9, "<![CDATA[") == 0) ok = c.skip_past("]]>", "CDATA section");
    else if (xml.compare(c.i, 2, "<?") == 0) ok = c.skip_past("?>", "processing instruction");
    else if (xml.compare(c.i, 2, "<!") == 0) ok = c.skip_past(">", "declaration");
    else if (xml.compare(c.i, 2, "</") == 0) ok = closing_tag(c, out, open);
    else ok = start_tag(c, out, open);
    if (!ok) return false;
  }
  if (!open.empty()) {
    error = "element <" + out[open.back()].tag + "> of line " + std::to_string(out[open.back()].line) +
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

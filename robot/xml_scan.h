// A light XML scan: every element's tag, attributes, line and parent, in file order. urdfdom keeps
// joints in a std::map; this scan gives the file order and the line numbers for error messages.
#pragma once
#include <string>
#include <utility>
#include <vector>

namespace robot {

struct XmlElement {
  std::string tag;
  std::vector<std::pair<std::string, std::string>> attrs;  // entities decoded
  int line = 0;                                            // 1-based line of the '<'
  int parent = -1;                                         // index of the enclosing element
  int depth = 0;                                           // 0 for the document element

  // value of attribute `name`, or nullptr
  const std::string* attr(const std::string& name) const;
};

// Scans `xml` into `out` (document order). Returns false, with a reason in `error`, on a structure
// this scanner cannot follow (unbalanced tags, an unterminated comment or attribute); the caller then
// relies on the real parser's message.
bool scan_xml(const std::string& xml, std::vector<XmlElement>& out, std::string& error);

}  // namespace robot

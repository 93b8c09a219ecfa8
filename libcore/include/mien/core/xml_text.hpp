// Text written into XML (imglab datasets) and SVG (plots). Thread-safety: a pure function.
#pragma once

#include <string>

namespace mien {

// `text` as an XML attribute value or element text: & < > ' " as their entities.
std::string xml_escaped(const std::string& text);

}  // namespace mien

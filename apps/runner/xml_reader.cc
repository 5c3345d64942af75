#include "runner/xml_reader.h"

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>

namespace dualhex::runner::xml {

std::string fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

bool Range::contains(double v) const {
  if (min_exclusive ? !(v > min) : !(v >= min)) return false;
  if (max_exclusive ? !(v < max) : !(v <= max)) return false;
  return true;
}

std::string Range::text() const {
  std::string s;
  if (std::isinf(max) && std::isinf(min)) {
    s = "any finite number";
  } else if (std::isinf(max)) {
    s = (min_exclusive ? "> " : ">= ") + fmt(min);
  } else if (std::isinf(min)) {
    s = (max_exclusive ? "< " : "<= ") + fmt(max);
  } else {
    s = std::string(min_exclusive ? "(" : "[") + fmt(min) + ", " + fmt(max) + (max_exclusive ? ")" : "]");
  }
  if (!unit.empty()) s += " " + unit;
  return s;
}

Range closed(double lo, double hi, std::string unit) { return Range{lo, hi, false, false, std::move(unit)}; }
Range left_open(double lo, double hi, std::string unit) { return Range{lo, hi, true, false, std::move(unit)}; }
Range at_least(double lo, std::string unit) { return Range{lo, HUGE_VAL, false, false, std::move(unit)}; }
Range any_finite() { return Range{}; }

bool is_name(const std::string& s) {
  if (s.empty() || s.size() > kMaxNameLength) return false;
  for (char c : s)
    if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_')) return false;
  return true;
}

std::string trim(const std::string& s) {
  const char* ws = " \t\r\n";
  const std::size_t b = s.find_first_not_of(ws);
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(ws) - b + 1);
}

std::vector<std::string> split_ws(const std::string& s) {
  std::istringstream in(s);
  std::vector<std::string> out;
  std::string w;
  while (in >> w) out.push_back(w);
  return out;
}

bool parse_number(const std::string& text, double* v) {
  if (text.empty()) return false;
  for (char c : text)
    if (!((c >= '0' && c <= '9') || c == '.' || c == '-' || c == '+' || c == 'e' || c == 'E')) return false;
  errno = 0;
  char* end = nullptr;
  const double x = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size()) return false;
  if (!std::isfinite(x)) return false;  // overflow gives inf
  *v = x;
  return true;
}

std::string join(std::initializer_list<const char*> names) {
  std::string s;
  for (const char* n : names) s += (s.empty() ? "" : ", ") + std::string(n);
  return s;
}

std::string join(const std::vector<std::string>& names) {
  std::string s;
  for (const std::string& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

void load_document(const std::string& path, tinyxml2::XMLDocument* doc) {
  {
    std::ifstream probe(path);
    if (!probe) throw XmlError{path + ": cannot read file: " + std::strerror(errno)};
  }
  if (doc->LoadFile(path.c_str()) != tinyxml2::XML_SUCCESS) {
    std::string msg = path;
    if (doc->ErrorLineNum() > 0) msg += ":" + std::to_string(doc->ErrorLineNum());
    throw XmlError{msg + ": malformed XML: " + (doc->ErrorStr() ? doc->ErrorStr() : "unknown error")};
  }
}

// Messages quote what the file says, which may hold line breaks (a newline inside an
// attribute value, or &#10;): every message stays one line, control characters escaped.
std::string one_line(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  for (const char ch : s) {
    const unsigned char c = static_cast<unsigned char>(ch);
    if (c == '\n') out += "\\n";
    else if (c == '\r') out += "\\r";
    else if (c == '\t') out += "\\t";
    else if (c < 0x20 || c == 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", c);
      out += buf;
    } else out += ch;
  }
  return out;
}

void Reader::fail(const tinyxml2::XMLElement* e, const std::string& field, const std::string& problem,
                  const std::string& allowed) const {
  std::string msg = file_;
  if (e != nullptr && e->GetLineNum() > 0) msg += ":" + std::to_string(e->GetLineNum());
  msg += ": " + field + ": " + problem;
  if (!allowed.empty()) msg += "; allowed: " + allowed;
  throw XmlError{one_line(msg)};
}

std::string Reader::field(const tinyxml2::XMLElement* e, const char* attr) {
  return std::string(e->Name()) + "/" + attr;
}

void Reader::check_attributes(const tinyxml2::XMLElement* e, const std::vector<std::string>& allowed) const {
  for (const tinyxml2::XMLAttribute* a = e->FirstAttribute(); a != nullptr; a = a->Next()) {
    bool known = false;
    for (const std::string& n : allowed) known = known || n == a->Name();
    if (!known)
      fail(e, field(e, a->Name()), "unknown attribute", allowed.size() == 0 ? std::string("no attributes") : join(allowed));
  }
}

void Reader::check_children(const tinyxml2::XMLElement* e, std::initializer_list<const char*> allowed) const {
  for (const tinyxml2::XMLNode* n = e->FirstChild(); n != nullptr; n = n->NextSibling()) {
    if (n->ToComment() != nullptr) continue;
    if (const tinyxml2::XMLText* t = n->ToText()) {
      if (trim(t->Value() ? t->Value() : "").empty()) continue;
      fail(e, e->Name(), "unexpected text \"" + trim(t->Value()).substr(0, 40) + "\"",
           allowed.size() == 0 ? std::string("no content") : "elements " + join(allowed));
    }
    const tinyxml2::XMLElement* c = n->ToElement();
    if (c == nullptr) fail(e, e->Name(), "unexpected XML node", "elements " + join(allowed));
    bool known = false;
    for (const char* name : allowed) known = known || std::strcmp(name, c->Name()) == 0;
    if (!known)
      fail(c, std::string(e->Name()) + "/" + c->Name(), "unknown element",
           allowed.size() == 0 ? std::string("no child elements") : join(allowed));
  }
}

const tinyxml2::XMLElement* Reader::single(const tinyxml2::XMLElement* parent, const char* name) const {
  const tinyxml2::XMLElement* c = parent->FirstChildElement(name);
  if (c != nullptr && c->NextSiblingElement(name) != nullptr)
    fail(c->NextSiblingElement(name), std::string(parent->Name()) + "/" + name,
         "element given more than once (first at line " + std::to_string(c->GetLineNum()) + ")", "at most one");
  return c;
}

void Reader::require(const tinyxml2::XMLElement* e, const char* attr, const std::string& what) const {
  if (e->Attribute(attr) == nullptr) fail(e, field(e, attr), "missing (required)", what);
}

bool Reader::number(const tinyxml2::XMLElement* e, const char* attr, const Range& r, double* v) const {
  const char* raw = e->Attribute(attr);
  if (raw == nullptr) return false;
  const std::string text = trim(raw);
  double x = 0.0;
  if (!parse_number(text, &x)) fail(e, field(e, attr), "\"" + std::string(raw) + "\" is not a finite number", r.text());
  if (!r.contains(x)) fail(e, field(e, attr), text + " is out of range", r.text());
  *v = x;
  return true;
}

namespace {
// Parses the whitespace-separated numbers of raw into out, each in r; label names one item in
// messages ("item", "component"), allowed is what the message offers.
void parse_list(const Reader& reader, const tinyxml2::XMLElement* e, const char* attr, const Range& r,
                const std::string& label, const std::string& allowed, std::vector<double>* out) {
  const char* raw = e->Attribute(attr);
  const std::vector<std::string> words = split_ws(raw);
  out->assign(words.size(), 0.0);
  for (std::size_t i = 0; i < words.size(); ++i) {
    const std::string where = " (" + label + " " + std::to_string(i + 1) + " of \"" + std::string(raw) + "\")";
    if (!parse_number(words[i], &(*out)[i]))
      reader.fail(e, Reader::field(e, attr), "\"" + words[i] + "\" is not a finite number" + where, allowed);
    if (!r.contains((*out)[i])) reader.fail(e, Reader::field(e, attr), words[i] + " is out of range" + where, allowed);
  }
}
}  // namespace

bool Reader::numbers(const tinyxml2::XMLElement* e, const char* attr, const Range& r, std::vector<double>* v) const {
  const char* raw = e->Attribute(attr);
  if (raw == nullptr) return false;
  if (split_ws(raw).empty()) fail(e, field(e, attr), "no numbers", "one or more numbers, each in " + r.text());
  parse_list(*this, e, attr, r, "item", r.text(), v);
  return true;
}

bool Reader::vector(const tinyxml2::XMLElement* e, const char* attr, std::size_t n, const Range& r, double* v) const {
  const char* raw = e->Attribute(attr);
  if (raw == nullptr) return false;
  const std::string allowed = std::to_string(n) + " numbers, each in " + r.text();
  const std::size_t count = split_ws(raw).size();
  if (count != n)
    fail(e, field(e, attr), "\"" + std::string(raw) + "\" has " + std::to_string(count) + " numbers, not " + std::to_string(n),
         allowed);
  std::vector<double> tmp;
  parse_list(*this, e, attr, r, "component", allowed, &tmp);
  for (std::size_t i = 0; i < n; ++i) v[i] = tmp[i];
  return true;
}

bool Reader::vec3(const tinyxml2::XMLElement* e, const char* attr, const Range& r, Eigen::Vector3d* v) const {
  double tmp[3];
  if (!vector(e, attr, 3, r, tmp)) return false;
  *v = Eigen::Vector3d(tmp[0], tmp[1], tmp[2]);
  return true;
}

bool Reader::array6(const tinyxml2::XMLElement* e, const char* attr, const Range& r, std::array<double, 6>* v) const {
  return vector(e, attr, 6, r, v->data());
}

bool Reader::boolean(const tinyxml2::XMLElement* e, const char* attr, bool* v) const {
  const char* raw = e->Attribute(attr);
  if (raw == nullptr) return false;
  const std::string text = trim(raw);
  if (text == "true") *v = true;
  else if (text == "false") *v = false;
  else fail(e, field(e, attr), "\"" + std::string(raw) + "\" is not a boolean", "true, false");
  return true;
}

int Reader::choice(const tinyxml2::XMLElement* e, const char* attr, std::initializer_list<const char*> words) const {
  const char* raw = e->Attribute(attr);
  if (raw == nullptr) return -1;
  const std::string text = trim(raw);
  int i = 0;
  for (const char* w : words) {
    if (text == w) return i;
    ++i;
  }
  fail(e, field(e, attr), "\"" + std::string(raw) + "\" is not a known value", join(words));
}

bool Reader::name(const tinyxml2::XMLElement* e, const char* attr, std::string* v) const {
  const char* raw = e->Attribute(attr);
  if (raw == nullptr) return false;
  if (!is_name(raw))
    fail(e, field(e, attr), "\"" + std::string(raw) + "\" is not a valid name",
         "1 to " + std::to_string(kMaxNameLength) + " characters of [a-z0-9_]");
  *v = raw;
  return true;
}

}  // namespace dualhex::runner::xml

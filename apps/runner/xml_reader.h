// Strict XML attribute reading shared by the scenario and sweep parsers: unknown elements or
// attributes, malformed or non-finite numbers and out-of-range values are errors with the
// message "FILE:LINE: ELEMENT/ATTRIBUTE: problem; allowed: RANGE" (thrown as XmlError; the
// public load_* functions catch it and return false).
#pragma once

#include <tinyxml2.h>

#include <array>
#include <cmath>
#include <initializer_list>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace dualhex::runner::xml {

struct XmlError {
  std::string message;
};

std::string fmt(double v);

// An interval with its unit, printed as "[lo, hi] unit", "(lo, hi] unit", ">= lo unit", ...
struct Range {
  double min = -HUGE_VAL, max = HUGE_VAL;
  bool min_exclusive = false, max_exclusive = false;
  std::string unit;
  bool contains(double v) const;
  std::string text() const;
};
Range closed(double lo, double hi, std::string unit);
Range left_open(double lo, double hi, std::string unit);
Range at_least(double lo, std::string unit);
Range any_finite();

constexpr std::size_t kMaxNameLength = 100;
bool is_name(const std::string& s);  // 1..100 characters of [a-z0-9_]
std::string trim(const std::string& s);
std::vector<std::string> split_ws(const std::string& s);
bool parse_number(const std::string& text, double* v);  // decimal, fully consumed, finite
std::string join(std::initializer_list<const char*> names);
std::string join(const std::vector<std::string>& names);
// s with line breaks and other control characters escaped (\n, \x01): messages stay one line.
std::string one_line(const std::string& s);

// Loads path into doc; throws XmlError for a missing/unreadable file or malformed XML.
void load_document(const std::string& path, tinyxml2::XMLDocument* doc);

class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}
  const std::string& file() const { return file_; }

  [[noreturn]] void fail(const tinyxml2::XMLElement* e, const std::string& field, const std::string& problem,
                         const std::string& allowed) const;
  static std::string field(const tinyxml2::XMLElement* e, const char* attr);
  void check_attributes(const tinyxml2::XMLElement* e, const std::vector<std::string>& allowed) const;
  void check_children(const tinyxml2::XMLElement* e, std::initializer_list<const char*> allowed) const;
  const tinyxml2::XMLElement* single(const tinyxml2::XMLElement* parent, const char* name) const;
  void require(const tinyxml2::XMLElement* e, const char* attr, const std::string& what) const;
  // Each returns false (value untouched) when the attribute is absent.
  bool number(const tinyxml2::XMLElement* e, const char* attr, const Range& r, double* v) const;
  bool vector(const tinyxml2::XMLElement* e, const char* attr, std::size_t n, const Range& r, double* v) const;
  bool numbers(const tinyxml2::XMLElement* e, const char* attr, const Range& r, std::vector<double>* v) const;
  bool vec3(const tinyxml2::XMLElement* e, const char* attr, const Range& r, Eigen::Vector3d* v) const;
  bool array6(const tinyxml2::XMLElement* e, const char* attr, const Range& r, std::array<double, 6>* v) const;
  bool boolean(const tinyxml2::XMLElement* e, const char* attr, bool* v) const;
  int choice(const tinyxml2::XMLElement* e, const char* attr, std::initializer_list<const char*> words) const;
  bool name(const tinyxml2::XMLElement* e, const char* attr, std::string* v) const;

 private:
  std::string file_;
};

}  // namespace dualhex::runner::xml

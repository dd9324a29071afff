#include "yaml_util.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

namespace ctxsar::world::detail {

int lineOf(const YAML::Node& node) {
  if (!node.IsDefined()) return 0;
  const YAML::Mark mark = node.Mark();
  return mark.is_null() ? 0 : mark.line + 1;
}

void YamlDoc::fail(const YAML::Node& node, const std::string& message) const {
  throw InputError(file.string(), lineOf(node), message);
}

YamlDoc loadYamlFile(const std::filesystem::path& file) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) {
    throw InputError(file.string(), 0, "file does not exist or is not a regular file");
  }
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file.string(), 0, "cannot open the file for reading");
  YamlDoc doc{file, {}};
  try {
    doc.root = YAML::Load(in);
  } catch (const YAML::Exception& e) {
    throw InputError(file.string(), e.mark.is_null() ? 0 : e.mark.line + 1,
                     "YAML syntax error: " + e.msg);
  }
  return doc;
}

void requireMap(const YamlDoc& doc, const YAML::Node& node, const std::string& what) {
  if (!node.IsDefined() || node.IsNull())
    doc.fail(node, what + " is empty; expected a mapping of keys");
  if (!node.IsMap()) doc.fail(node, what + " must be a mapping of keys (key: value)");
}

void rejectUnknownKeys(const YamlDoc& doc, const YAML::Node& map,
                       std::initializer_list<const char*> allowed, const std::string& what) {
  for (const auto& kv : map) {
    const std::string key =
        kv.first.IsScalar() ? kv.first.Scalar() : std::string("<non-scalar key>");
    bool ok = false;
    for (const char* a : allowed) ok = ok || key == a;
    if (ok) continue;
    std::string list;
    for (const char* a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
    doc.fail(kv.first, "unknown key '" + key + "' in " + what + "; expected one of: " + list);
  }
}

YAML::Node requireKey(const YamlDoc& doc, const YAML::Node& map, const char* key) {
  YAML::Node value = map[key];
  if (!value.IsDefined()) doc.fail(map, std::string("missing key '") + key + "'");
  return value;
}

namespace {
std::string describe(const YAML::Node& node) {
  if (node.IsScalar()) return "'" + node.Scalar() + "'";
  if (node.IsSequence()) return "a sequence";
  if (node.IsMap()) return "a mapping";
  if (node.IsNull()) return "nothing (null)";
  return "an undefined value";
}
}  // namespace

double asDouble(const YamlDoc& doc, const YAML::Node& node, const std::string& what) {
  if (node.IsScalar()) {
    try {
      return node.as<double>();
    } catch (const YAML::Exception&) {
    }
  }
  doc.fail(node, what + " must be a number, got " + describe(node));
}

double asFinite(const YamlDoc& doc, const YAML::Node& node, const std::string& what) {
  const double v = asDouble(doc, node, what);
  if (!std::isfinite(v)) doc.fail(node, what + " must be a finite number, got " + describe(node));
  return v;
}

int asInt(const YamlDoc& doc, const YAML::Node& node, const std::string& what) {
  if (node.IsScalar()) {
    try {
      return node.as<int>();
    } catch (const YAML::Exception&) {
    }
  }
  doc.fail(node, what + " must be an integer, got " + describe(node));
}

bool asBool(const YamlDoc& doc, const YAML::Node& node, const std::string& what) {
  if (node.IsScalar()) {
    try {
      return node.as<bool>();
    } catch (const YAML::Exception&) {
    }
  }
  doc.fail(node, what + " must be true or false, got " + describe(node));
}

std::string asString(const YamlDoc& doc, const YAML::Node& node, const std::string& what) {
  if (!node.IsScalar()) doc.fail(node, what + " must be a string, got " + describe(node));
  return node.Scalar();
}

std::vector<double> asFiniteVector(const YamlDoc& doc, const YAML::Node& node, std::size_t n,
                                   const std::string& what, const std::string& shape) {
  if (!node.IsSequence() || node.size() != n) {
    doc.fail(node,
             what + " must be " + shape + " (" + std::to_string(n) + " numbers), got " +
                 (node.IsSequence() ? std::to_string(node.size()) + " elements" : describe(node)));
  }
  std::vector<double> out;
  out.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    out.push_back(asFinite(doc, node[i], what + " element " + std::to_string(i) + " of " + shape));
  }
  return out;
}

std::string formatNumber(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

std::filesystem::path resolvePath(const YamlDoc& doc, const std::string& path) {
  std::filesystem::path p(path);
  if (p.is_absolute()) return p.lexically_normal();
  return (doc.file.parent_path() / p).lexically_normal();
}

}  // namespace ctxsar::world::detail

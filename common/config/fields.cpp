#include "config/fields.hpp"

namespace teleop::config {

std::string Bound::text(const FieldPaths& paths) const {
  std::string t;
  const auto other = [&] {
    const auto it = paths.find(ref ? static_cast<const void*>(ref) : int_ref);
    return it == paths.end() ? std::string("the key it follows") : it->second;
  };
  switch (op) {
    case kGt: t = "> " + (ref ? other() : format_number(lo)); break;
    case kGe: t = ">= " + (ref ? other() : format_number(lo)); break;
    case kLe: t = "<= " + (ref ? other() : format_number(hi)); break;
    case kClosed: t = "in [" + format_number(lo) + ", " + format_number(hi) + "]"; break;
    case kLeftOpen: t = "in (" + format_number(lo) + ", " + format_number(hi) + "]"; break;
    case kDiffers: t = "differ from '" + other() + "'"; break;
    case kPredicate: return note;
  }
  return note.empty() ? t : t + " " + note;
}

bool Bound::ok(double v) const {
  const double l = ref ? *ref : lo;
  switch (op) {
    case kGt: return v > l;
    case kGe: return v >= l;
    case kLe: return v <= (ref ? *ref : hi);
    case kClosed: return v >= lo && v <= hi;
    case kLeftOpen: return v > lo && v <= hi;
    case kDiffers: return v != static_cast<double>(*int_ref);
    case kPredicate: return predicate(v);
  }
  return false;
}

std::string Rule::text(const FieldPaths& paths) const {
  std::string t;
  for (const Bound& b : bounds) t += (t.empty() ? "" : " and ") + b.text(paths);
  if (text_ok) t += (t.empty() ? "" : " and ") + text_rule;
  if (!unit_of.empty()) t += std::string(t.empty() ? "" : " and ") + "unit " + unit_of;
  return t;
}

void Rule::check(const Map& m, const std::string& key, double value, const FieldPaths& paths,
                 const std::string& entry) const {
  for (const Bound& b : bounds)
    if (!b.ok(value)) {
      const bool verb = b.op == Bound::kDiffers || b.op == Bound::kPredicate;  // the text has its own verb
      m.fail(key, format_number(value),
             std::string(verb ? "must " : "must be ") + b.text(paths) + (entry.empty() ? "" : " (" + entry + ")"));
    }
}

std::string markdown_table(const std::vector<FieldDoc>& rows) {
  std::string out = "| key | type | default | unit | rule | meaning |\n|---|---|---|---|---|---|\n";
  for (const FieldDoc& r : rows) {
    if (r.type == "section") {
      out += "| **`" + r.path + "`** | section | | | " + r.rule + " | " + r.doc + " |\n";
      continue;
    }
    out += "| `" + r.path + "` | " + r.type + " | " + (r.default_value.empty() ? "" : "`" + r.default_value + "`") +
           " | " + r.unit + " | " + r.rule + " | " + r.doc + " |\n";
  }
  return out;
}

}  // namespace teleop::config

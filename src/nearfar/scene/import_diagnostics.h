// What a scene importer reports besides errors: warnings, in the order they arose, and
// approximations, collected by kind so that each kind becomes one message listing what it
// applied to. Shared by the pbrt and glTF importers, whose messages read alike. Not thread-safe:
// one importer fills one instance.
#pragma once

#include <map>
#include <set>
#include <string>
#include <vector>

#include "nearfar/util/error.h"

namespace nearfar {

class ImportDiagnostics {
 public:
  // Adds `message` unless warn() has added the same text before: a problem met again (an
  // included file, a repeated parameter list) is reported once.
  void warn(const std::string& message);
  // warn("<where>: <message>").
  void warn_at(const SourceLocation& where, const std::string& message);
  // Adds `message` even when it repeats an earlier one (one message per shape or primitive).
  void add_warning(const std::string& message);
  // Records that `item` was approximated in the way `kind` describes. Kinds are reported in the
  // order they first arose, each item once.
  void approximate(const std::string& kind, const std::string& item);

  // The warnings, then one "<source>: approximated: <kind>: <item>; <item>..." per kind.
  std::vector<std::string> messages(const std::string& source) const;

 private:
  std::vector<std::string> warnings_;
  std::set<std::string> warned_;  // what warn() added
  std::vector<std::string> approximation_order_;
  std::map<std::string, std::vector<std::string>> approximations_;
};

}  // namespace nearfar

#include "nearfar/scene/import_diagnostics.h"

#include <algorithm>

namespace nearfar {

void ImportDiagnostics::warn(const std::string& message) {
  if (warned_.insert(message).second) warnings_.push_back(message);
}

void ImportDiagnostics::warn_at(const SourceLocation& where, const std::string& message) {
  warn(concat(where.str(), ": ", message));
}

void ImportDiagnostics::add_warning(const std::string& message) { warnings_.push_back(message); }

void ImportDiagnostics::approximate(const std::string& kind, const std::string& item) {
  auto it = approximations_.find(kind);
  if (it == approximations_.end()) {
    approximation_order_.push_back(kind);
    it = approximations_.emplace(kind, std::vector<std::string>{}).first;
  }
  if (std::find(it->second.begin(), it->second.end(), item) == it->second.end()) it->second.push_back(item);
}

std::vector<std::string> ImportDiagnostics::messages(const std::string& source) const {
  std::vector<std::string> out = warnings_;
  for (const std::string& kind : approximation_order_) {
    std::string list;
    for (const std::string& item : approximations_.at(kind)) list += (list.empty() ? "" : "; ") + item;
    out.push_back(concat(source, ": approximated: ", kind, ": ", list));
  }
  return out;
}

}  // namespace nearfar

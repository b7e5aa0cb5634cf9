// Type hierarchy queries shared by the reader and the validator.
#pragma once

#include <map>
#include <set>
#include <string>
#include <vector>

namespace asymov::pddl {

/// type -> its declared parents (several with `either`); "object" is the implicit root.
using TypeParents = std::map<std::string, std::vector<std::string>>;

/// Whether `type` is `want` or one of its descendants.
inline bool is_subtype(const TypeParents& parents, const std::string& type,
                       const std::string& want) {
  if (want == "object" || type == want) return true;
  std::vector<std::string> todo = {type};
  std::set<std::string> seen;
  while (!todo.empty()) {
    const std::string x = todo.back();
    todo.pop_back();
    if (x == want) return true;
    if (!seen.insert(x).second) continue;
    auto it = parents.find(x);
    if (it != parents.end()) todo.insert(todo.end(), it->second.begin(), it->second.end());
  }
  return false;
}

}  // namespace asymov::pddl

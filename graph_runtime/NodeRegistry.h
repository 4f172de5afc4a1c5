#pragma once
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "NodeType.h"

namespace skg {

// The node types a program knows. Registration checks each declaration
// (unique names, defaults valid against their own specs) so a broken node is
// caught when the program starts, not when a user first adds it.
class NodeRegistry {
public:
  void add(NodeTypeInfo info);  // throws std::logic_error on an invalid declaration
  const NodeTypeInfo* find(const std::string& type) const;
  const NodeTypeInfo& get(const std::string& type) const;  // throws GraphError naming the type
  std::vector<std::string> typeNames() const;
  nlohmann::json describe() const;  // every type, for --list-nodes, the editor and the docs

private:
  std::map<std::string, std::shared_ptr<const NodeTypeInfo>> types_;
};

}  // namespace skg

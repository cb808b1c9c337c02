#include "contract.h"

namespace devre::campaign {

Contract registry_contract() {
  Contract c;
  c.type_of = [](const std::string& topic) -> const introspect::Type* {
    const TopicInfo* info = topics::find_named(topic);
    return info == nullptr ? nullptr : introspect::TypeLibrary::embedded().find(info->type_name);
  };
  for (const auto& t : topics::all()) c.topics.emplace_back(t.name);
  return c;
}

}  // namespace devre::campaign

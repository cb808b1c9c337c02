#pragma once
// Files embedded in the binaries at build time (cmake/DevreEmbed.cmake): the IDL topic contract
// and the QoS profiles, so that a deployed executable needs no source tree.

#include <string_view>
#include <vector>

namespace devre {

struct EmbeddedFile {
  std::string_view name;  // file name without directory, e.g. "sensors.idl"
  std::string_view text;
};

namespace embedded {
const std::vector<EmbeddedFile>& files();
}  // namespace embedded

// The embedded file of that name; throws std::out_of_range if there is none.
std::string_view embedded_file(std::string_view name);

}  // namespace devre

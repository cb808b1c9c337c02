// The core/node split is true: no core library links Fast DDS or the component runtime (their
// whole link closure, as CMake computed it), and no core source includes a DDS header or the
// runtime's bus, component, host, topics or scenario headers. Core code is tested without DDS.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

namespace devre {
namespace {

const std::filesystem::path kSource = DEVRE_SOURCE_DIR;

TEST(CoreSplit, NoCoreLibraryLinksDdsOrTheRuntime) {
  std::ifstream in(std::filesystem::path(DEVRE_BINARY_DIR) / "core_link_closure.txt");
  ASSERT_TRUE(in.good());
  std::string line;
  int libraries = 0;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    ++libraries;
    const auto colon = line.find(':');
    const std::string lib = line.substr(0, colon);
    std::stringstream deps(line.substr(colon + 1));
    std::string d;
    while (std::getline(deps, d, ';')) {
      d.erase(0, d.find_first_not_of(' '));
      EXPECT_EQ(d.find("fastrtps"), std::string::npos) << lib << " links " << d;
      EXPECT_EQ(d.find("fastcdr"), std::string::npos) << lib << " links " << d;
      EXPECT_NE(d, "devre_runtime") << lib;
      EXPECT_NE(d, "devre_idl") << lib;
    }
  }
  EXPECT_GE(libraries, 18);  // every component folder with logic of its own has one (tests/CMakeLists.txt)
}

// Every file under components/ and bridge/.
std::vector<std::filesystem::directory_entry> sources() {
  std::vector<std::filesystem::directory_entry> out;
  for (const char* root : {"components", "bridge"}) {
    for (const auto& e : std::filesystem::recursive_directory_iterator(kSource / root)) out.push_back(e);
  }
  return out;
}

TEST(CoreSplit, NoCoreSourceIncludesDdsOrTheRuntime) {
  const std::regex bad(R"(#include\s*[<"](fastdds/|fastrtps/|devre/runtime/(bus|participant|reader|writer|component|node|host|topics|scenario|raw|sources)\.h))");
  int files = 0;
  for (const auto& entry : sources()) {
    if (!entry.is_regular_file()) continue;
    const auto p = entry.path();
    const auto rel = std::filesystem::relative(p, kSource / "components").string();
    // core/*.cc and the headers they publish (component/component/*.h) are the core.
    const auto dir = p.parent_path();
    const bool core = dir.filename() == "core" ||
                      (p.extension() == ".h" && dir.filename() == dir.parent_path().filename() &&
                       std::filesystem::exists(dir.parent_path() / "core"));
    if (!core || rel.rfind("runtime/", 0) == 0) continue;
    ++files;
    std::ifstream in(p);
    std::string line;
    int n = 0;
    while (std::getline(in, line)) {
      ++n;
      EXPECT_FALSE(std::regex_search(line, bad)) << rel << ":" << n << ": " << line;
    }
  }
  EXPECT_GT(files, 20);
}

// The other way round: every source under a node/ folder is a node, i.e. it reaches DDS or the
// component runtime itself or through its own header. A node/ source that does neither is a core
// in the wrong place, which the checks above would never see (the mapper's occupancy grid was).
TEST(CoreSplit, EveryNodeSourceIsANode) {
  const std::regex node(R"(#include\s*[<"](fastdds/|fastrtps/|devre/runtime/(bus|participant|reader|writer|component|node|host|topics|scenario|raw|sources)\.h))");
  const auto reaches = [&](const std::filesystem::path& p) {
    std::ifstream in(p);
    std::string line;
    while (std::getline(in, line)) {
      if (std::regex_search(line, node)) return true;
    }
    return false;
  };
  int files = 0;
  for (const auto& entry : sources()) {
    const auto p = entry.path();
    if (!entry.is_regular_file() || p.parent_path().filename() != "node") continue;
    if (p.extension() != ".h" && p.extension() != ".cc") continue;
    ++files;
    auto own_header = p;
    own_header.replace_extension(".h");
    EXPECT_TRUE(reaches(p) || (p.extension() == ".cc" && std::filesystem::exists(own_header) && reaches(own_header)))
        << std::filesystem::relative(p, kSource).string() << " has no DDS or runtime in it: it belongs in core/";
  }
  EXPECT_GT(files, 40);
}

}  // namespace
}  // namespace devre

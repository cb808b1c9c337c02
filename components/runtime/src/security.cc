#include "devre/runtime/security.h"

#include <algorithm>

#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/log/Log.hpp>
#include <openssl/evp.h>
#include <openssl/pem.h>
#include <openssl/x509.h>

#include <array>
#include <cstdio>
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>

#include "devre/runtime/pattern.h"

namespace devre::security {
namespace {

using eprosima::fastdds::dds::Log;

std::mutex& settings_mutex() {
  static std::mutex m;
  return m;
}

Settings& current() {
  static Settings s;
  return s;
}

// What the security plugins logged: counted, the last kept, each distinct line said once.
class RefusalLog {
 public:
  static RefusalLog& instance() {
    static RefusalLog log;
    return log;
  }
  void add(const std::string& line) {
    if (line.empty()) return;  // Fast DDS logs some failures twice, the second time without text
    bool first = false;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      ++refusals_.count;
      // One refusal is often logged as its reason, then a generic line ("Error verifying
      // certificate"): the reason stays the last one said.
      const bool detailed = line.find('(') != std::string::npos;
      if (detailed || refusals_.last.find('(') == std::string::npos) refusals_.last = line;
      first = said_.insert(line).second && said_.size() < 1000;
    }
    if (first) std::cerr << "devre: security: " << line << '\n';
  }
  Refusals get() {
    std::lock_guard<std::mutex> lock(mutex_);
    return refusals_;
  }

 private:
  std::mutex mutex_;
  Refusals refusals_;
  std::set<std::string> said_;
};

// Whether an entry is a refusal: an error or warning of the security plugins, but not the crypto
// plugin's "no key material yet" (a sample that came before its keys, during discovery).
// Nor "Cannot find local reader/writer": a token for an endpoint this process has just deleted
// (lockstep recreates some at its start).
bool is_refusal(const Log::Entry& e) {
  const std::string category = e.context.category != nullptr ? e.context.category : "";
  if (category.rfind("SECURITY", 0) != 0) return false;
  return category != "SECURITY_CRYPTO" && e.message.rfind("Cannot find local ", 0) != 0;
}

// Fast DDS's text without its source position: "... (./src/cpp/security/x.cpp:12)" -> "...".
std::string clean(std::string line) {
  static const Pattern position(R"(\s*\(\./src/[^()]*:[0-9]+\))");
  static const Pattern spaces(R"(\s+)");
  line = spaces.replace_all(position.replace_all(line, ""), " ");
  while (!line.empty() && line.back() == ' ') line.pop_back();
  return line;
}

// With security on, the process's Fast DDS log goes through here: the security plugins' errors and
// warnings are refusals (their reasons, e.g. a revoked certificate, are warnings); every other
// error is printed as Fast DDS's own console would, other warnings are dropped as before.
class Consumer final : public eprosima::fastdds::dds::LogConsumer {
 public:
  void Consume(const Log::Entry& e) override {
    if (is_refusal(e)) {
      RefusalLog::instance().add(clean(e.message));
    } else if (e.kind == Log::Kind::Error) {
      std::fprintf(stderr, "fastdds: %s: %s\n", e.context.category != nullptr ? e.context.category : "",
                   clean(e.message).c_str());
    }
  }
};

void install_consumer() {
  static std::once_flag once;
  std::call_once(once, [] {
    Log::ClearConsumers();
    Log::RegisterConsumer(std::make_unique<Consumer>());
    Log::SetVerbosity(Log::Kind::Warning);
  });
}

std::string file_uri(const std::filesystem::path& p) { return "file://" + std::filesystem::absolute(p).string(); }

}  // namespace

void configure(const Settings& settings) {
  if (settings.on()) {
    const Layout layout{settings.keystore};
    for (const auto& p : {layout.identity_ca(), layout.permissions_ca(), layout.governance(), layout.crl()}) {
      if (!std::filesystem::exists(p)) {
        throw std::invalid_argument("keystore " + settings.keystore + ": " + p.string() +
                                    " missing (make one with devre security init " + settings.keystore + ")");
      }
    }
    install_consumer();
  }
  std::lock_guard<std::mutex> lock(settings_mutex());
  current() = settings;
}

const Settings& settings() {
  std::lock_guard<std::mutex> lock(settings_mutex());
  return current();
}

std::string identity_name(const std::string& participant_name) {
  std::string id = participant_name.substr(0, participant_name.find('@'));
  std::replace(id.begin(), id.end(), '/', '.');
  return id;
}

std::string identity_of(const std::string& participant_name) {
  const Settings s = settings();
  if (!s.identity.empty()) return s.identity;
  return identity_name(participant_name);
}

void apply(eprosima::fastdds::dds::DomainParticipantQos& qos, const std::string& participant_name) {
  const Settings s = settings();
  if (!s.on()) return;
  const Layout layout{s.keystore};
  const std::string who = identity_of(participant_name);
  for (const auto& p : {layout.cert(who), layout.key(who), layout.permissions(who)}) {
    if (!std::filesystem::exists(p)) {
      throw std::runtime_error("no identity '" + who + "' in keystore " + s.keystore + " (" + p.filename().string() +
                               " missing): add it with devre security add " + s.keystore + " --scenario S");
    }
  }
  auto& props = qos.properties().properties();
  const std::string auth = "dds.sec.auth.builtin.PKI-DH.";
  const std::string access = "dds.sec.access.builtin.Access-Permissions.";
  props.emplace_back("dds.sec.auth.plugin", "builtin.PKI-DH");
  props.emplace_back(auth + "identity_ca", file_uri(layout.identity_ca()));
  props.emplace_back(auth + "identity_certificate", file_uri(layout.cert(who)));
  props.emplace_back(auth + "private_key", file_uri(layout.key(who)));
  props.emplace_back(auth + "identity_crl", file_uri(layout.crl()));
  props.emplace_back("dds.sec.access.plugin", "builtin.Access-Permissions");
  props.emplace_back(access + "permissions_ca", file_uri(layout.permissions_ca()));
  props.emplace_back(access + "governance", file_uri(layout.governance()));
  props.emplace_back(access + "permissions", file_uri(layout.permissions(who)));
  props.emplace_back("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
}

namespace {

using Prefix = std::array<std::uint8_t, 12>;

// The first six bytes of the GUID prefix DDS-Security gives a participant of this certificate
// (DDS-Security 1.1, 9.3.3: 0x80 | the first 47 bits of SHA-256(subject name)).
std::optional<std::array<std::uint8_t, 6>> identity_tag(const std::filesystem::path& cert_pem) {
  std::FILE* f = std::fopen(cert_pem.c_str(), "r");
  if (f == nullptr) return std::nullopt;
  X509* cert = PEM_read_X509(f, nullptr, nullptr, nullptr);
  std::fclose(f);
  if (cert == nullptr) return std::nullopt;
  unsigned char md[EVP_MAX_MD_SIZE];
  unsigned int length = 0;
  const bool ok = X509_NAME_digest(X509_get_subject_name(cert), EVP_sha256(), md, &length) == 1 && length >= 6;
  X509_free(cert);
  if (!ok) return std::nullopt;
  std::array<std::uint8_t, 6> tag{};
  tag[0] = static_cast<std::uint8_t>(0x80 | (md[0] >> 1));
  for (std::size_t i = 1; i < tag.size(); ++i) tag[i] = static_cast<std::uint8_t>((md[i - 1] << 7) | (md[i] >> 1));
  return tag;
}

// The keystore's identities by their tag, read once per keystore.
std::string identity_named_by(const Prefix& prefix, const std::string& keystore) {
  static std::mutex mutex;
  static std::string read_from;
  static std::map<std::array<std::uint8_t, 6>, std::string> names;
  std::lock_guard<std::mutex> lock(mutex);
  if (read_from != keystore) {
    names.clear();
    read_from = keystore;
    std::error_code ec;
    for (const auto& d : std::filesystem::directory_iterator(Layout{keystore}.identities(), ec)) {
      if (const auto tag = identity_tag(d.path() / "cert.pem")) names[*tag] = d.path().filename().string();
    }
  }
  std::array<std::uint8_t, 6> tag{};
  std::copy(prefix.begin(), prefix.begin() + 6, tag.begin());
  const auto it = names.find(tag);
  return it == names.end() ? "" : it->second;
}

// A GUID prefix DDS-Security made from a certificate (its top bit set), not a plain one.
bool secured(const Prefix& prefix) { return (prefix[0] & 0x80) != 0; }

// Who a refused participant is: a secured GUID's first 47 bits are the SHA-256 of its
// certificate's subject name, so an identity of the keystore in force is named ("identity operator
// (participant f9.d2...)"), another is "an identity not in keystore DIR"; a plain GUID is a
// participant without a certificate, named by the process id Fast DDS's prefixes (and
// participant_ids.cc's) carry in bytes 4 to 7.
std::string describe_participant(const Prefix& v) {
  std::ostringstream guid;
  for (std::size_t i = 0; i < v.size(); ++i) guid << (i ? "." : "") << std::hex << std::setw(2) << std::setfill('0') << int(v[i]);
  if (!secured(v)) {
    const std::uint32_t pid = v[4] | (v[5] << 8) | (v[6] << 16) | (static_cast<std::uint32_t>(v[7]) << 24);
    return "a participant without a certificate (process " + std::to_string(pid) + ", participant " + guid.str() + ")";
  }
  const std::string keystore = settings().keystore;
  const std::string name = identity_named_by(v, keystore);
  return (name.empty() ? "an identity not in keystore " + keystore : "identity " + name) + " (participant " + guid.str() + ")";
}

class AuthenticationListener final : public eprosima::fastdds::dds::DomainParticipantListener {
 public:
  void onParticipantAuthentication(eprosima::fastdds::dds::DomainParticipant*,
                                   eprosima::fastrtps::rtps::ParticipantAuthenticationInfo&& info) override {
    if (info.status != eprosima::fastrtps::rtps::ParticipantAuthenticationInfo::UNAUTHORIZED_PARTICIPANT) return;
    Prefix prefix{};
    std::copy(std::begin(info.guid.guidPrefix.value), std::end(info.guid.guidPrefix.value), prefix.begin());
    std::string why;
    if (!secured(prefix)) {
      why = "the governance admits no unauthenticated participant";
    } else {
      // The reason, when there is one, was logged just before by the plugin that refused it.
      Log::Flush();
      const Refusals now = RefusalLog::instance().get();
      std::lock_guard<std::mutex> lock(mutex_);
      if (now.count > seen_) why = now.last;
    }
    RefusalLog::instance().add("refused " + describe_participant(prefix) + (why.empty() ? "" : ": " + why));
    std::lock_guard<std::mutex> lock(mutex_);
    seen_ = RefusalLog::instance().get().count;
  }

 private:
  std::mutex mutex_;
  std::uint64_t seen_ = 0;  // refusals counted when the last handshake failure was said
};

}  // namespace

eprosima::fastdds::dds::DomainParticipantListener* refusal_listener() {
  static AuthenticationListener listener;
  return &listener;
}

Refusals refusals() { return RefusalLog::instance().get(); }

std::string error_since(std::uint64_t count) {
  if (!settings().on()) return "";
  Log::Flush();
  const Refusals now = RefusalLog::instance().get();
  return now.count > count ? now.last : "";
}

}  // namespace devre::security

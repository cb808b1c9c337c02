#pragma once
// DDS-Security for every participant of a process (docs/SECURITY.md).
//
// A keystore (made by `devre security`) holds two certificate authorities, the signed governance,
// the list of revoked identities and one identity per component and tool: a certificate, its key
// and its signed permissions, drawn from the component's ports. With a keystore set for the
// process, every participant it creates authenticates as its identity (a component's is its
// instance name; the host's lockstep and links participants are `lockstep` and `links`; a tool's
// is the one it is given), every topic's data and discovery are encrypted, and a participant
// without a valid certificate, or writing or reading outside its permissions, is refused.
//
// Refusals are not silent: Fast DDS's security log of the process is collected here, printed once
// per distinct line, and counted; the host reports the count and the last one in every
// component's system/health.

#include <cstdint>
#include <filesystem>
#include <string>

namespace eprosima::fastdds::dds {
class DomainParticipantQos;
class DomainParticipantListener;
}

namespace devre::security {

// The keystore's files: the one place the tool that writes them and the bus that reads them agree.
struct Layout {
  std::filesystem::path root;
  std::filesystem::path identity_ca() const { return root / "public" / "identity_ca.pem"; }
  std::filesystem::path permissions_ca() const { return root / "public" / "permissions_ca.pem"; }
  std::filesystem::path governance_xml() const { return root / "public" / "governance.xml"; }
  std::filesystem::path governance() const { return root / "public" / "governance.p7s"; }
  std::filesystem::path crl() const { return root / "public" / "identity_crl.pem"; }
  std::filesystem::path identity_ca_key() const { return root / "private" / "identity_ca.key"; }
  std::filesystem::path permissions_ca_key() const { return root / "private" / "permissions_ca.key"; }
  std::filesystem::path identities() const { return root / "identities"; }
  std::filesystem::path identity(const std::string& name) const { return identities() / name; }
  std::filesystem::path cert(const std::string& name) const { return identity(name) / "cert.pem"; }
  std::filesystem::path key(const std::string& name) const { return identity(name) / "key.pem"; }
  std::filesystem::path permissions_xml(const std::string& name) const { return identity(name) / "permissions.xml"; }
  std::filesystem::path permissions(const std::string& name) const { return identity(name) / "permissions.p7s"; }
};

// The identities every keystore has besides a scenario's components.
inline constexpr const char* kObserver = "observer";  // reads every topic, writes none
inline constexpr const char* kOperator = "operator";  // reads every topic, writes the operator's
inline constexpr const char* kPlayer = "player";      // reads and writes every topic (replay, emulate)

// This process's security: off while `keystore` is empty.
struct Settings {
  std::string keystore;
  // The identity of every participant this process creates (a tool's `--identity`); empty: each
  // participant's own (identity_of).
  std::string identity;
  bool on() const { return !keystore.empty(); }
};

// Set before the first participant is created (the CLI does it from --security, --keystore,
// DEVRE_SECURITY_KEYSTORE or the scenario's `security:`). Throws std::invalid_argument when the
// keystore is not one (names the missing file).
void configure(const Settings& settings);
const Settings& settings();

// The identity a participant of that name authenticates as: the process's fixed one if set, else
// identity_name(participant_name).
std::string identity_of(const std::string& participant_name);
// A participant's own identity: its name up to an '@' ("lockstep@onboard" -> "lockstep"), a
// fleet's vehicle's '/' as '.' ("alpha/navigation" -> "alpha.navigation": a file name).
std::string identity_name(const std::string& participant_name);

// Adds the DDS-Security properties for `participant_name` to `qos` when security is on. Throws
// std::runtime_error naming the identity and the keystore when the identity has no files there.
void apply(eprosima::fastdds::dds::DomainParticipantQos& qos, const std::string& participant_name);

// What Fast DDS's security refused in this process so far (each distinct line is also printed
// once on stderr as "devre: security: ...").
struct Refusals {
  std::uint64_t count = 0;
  std::string last;
};
Refusals refusals();
// The latest security error since refusals().count was `count`, after the log has been flushed
// (why a participant could not be created), or "" when there is none.
std::string error_since(std::uint64_t count);

// The listener a participant without one of its own is created with while security is on (bus.cc):
// a remote participant that fails its handshake with one of this process's is a refusal that names
// it (Fast DDS's log of the reason names nobody): "refused identity operator (participant
// f9.d2...): Invalidation error of certificate (certificate revoked)".
eprosima::fastdds::dds::DomainParticipantListener* refusal_listener();

}  // namespace devre::security

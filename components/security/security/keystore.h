#pragma once
// The keystore of a lab (docs/SECURITY.md): two certificate authorities (identities and
// permissions, ECDSA P-256), the signed governance, the list of revoked identities (a CRL) and
// one identity per component and tool, each with the permissions drawn from its ports.
// OpenSSL's libcrypto does the cryptography; the files' layout is security::Layout
// (devre/runtime/security.h), which the bus reads.

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "devre/runtime/component.h"
#include "devre/runtime/security.h"

namespace devre::security {

class KeystoreError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// What one identity may do: its name (a component's instance name, or a tool's), what it is (for
// `check`) and its ports, from which its permissions are written.
struct Grant {
  std::string name;
  std::string what;
  Ports ports;
};

// Every identity a run of `scenario` needs: each instance (its kind's ports and its heartbeat),
// the host's lockstep and links participants, and the tools' observer, operator and player.
std::vector<Grant> grants_for(const Scenario& scenario, const ComponentRegistry& registry);
// The tools' identities alone.
std::vector<Grant> tool_grants();

// How the governance protects the topics' samples: every topic's data and metadata encrypted, or
// the commands' and the safety topics' encrypted and every other topic's signed (each submessage
// authenticated by its MAC, the sample readable on the wire). docs/BENCHMARKS.md ("Security")
// measures the two.
enum class Protection { kEncrypt, kSign };
// The governance document: every participant authenticated, discovery and liveliness encrypted,
// reading and writing under access control, the samples as `protection` says.
std::string governance_xml(Protection protection = Protection::kEncrypt);
// The permissions document of one identity, valid over [not_before, not_after] (ISO 8601 UTC).
std::string permissions_xml(const Grant& grant, const std::string& not_before, const std::string& not_after);

class Keystore {
 public:
  // Creates the authorities, the governance and an empty revocation list in `dir` (which must not
  // hold a keystore yet), valid for `days`.
  static void init(const std::filesystem::path& dir, int days, Protection protection = Protection::kEncrypt);
  // Opens an existing keystore; throws KeystoreError naming what is missing.
  explicit Keystore(std::filesystem::path dir);

  enum class Added { kNew, kRenewed, kRevoked };
  // Creates or renews `grant`'s identity (a new certificate and signed permissions; an existing
  // key is kept). A revoked identity is left as it is (kRevoked).
  Added add(const Grant& grant, int days);
  // Adds the identity's certificate to the revocation list: refused from then on by every
  // participant that starts with this keystore's list.
  void revoke(const std::string& name);

  struct Finding {
    bool ok;
    std::string text;
  };
  // The authorities, the governance, and every identity: certificate chain and revocation,
  // days left, the permissions' signature; with `expected`, whether each is present and its
  // permissions are the ones its ports give today.
  std::vector<Finding> check(const std::vector<Grant>& expected = {}) const;

  std::vector<std::string> identities() const;
  bool revoked(const std::string& name) const;
  const Layout& layout() const { return layout_; }

 private:
  Layout layout_;
};

// Whether `name` can name an identity (letters, digits, '_', '-', '.'; not empty).
bool valid_identity_name(const std::string& name);

}  // namespace devre::security

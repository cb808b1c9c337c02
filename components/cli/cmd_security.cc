// devre security: the lab's keystore (docs/SECURITY.md).
#include <iostream>

#include "commands.h"
#include "registry.h"
#include "security/keystore.h"

namespace devre::cli {
namespace {

using security::Keystore;
using security::KeystoreError;

// The identities a keystore should hold for `scenario_path` ("" : the tools' only).
bool expected_grants(const std::string& scenario_path, std::vector<security::Grant>& out) {
  if (scenario_path.empty()) {
    out = security::tool_grants();
    return true;
  }
  auto scenario = load_scenario(scenario_path);
  if (!scenario) return false;
  out = security::grants_for(*scenario, builtin_registry());
  return true;
}

}  // namespace

Action add_security(CLI::App& app) {
  app.require_subcommand(1);
  struct Options {
    std::string dir;
    std::string scenario;
    std::string name;
    int days = 365;        // an identity's certificate
    int authority_days = 3650;
    std::string protect = "encrypt";
  };
  auto o = std::make_shared<Options>();
  CLI::App* init = app.add_subcommand("init", "make a keystore: the identity and permissions authorities, the governance");
  init->add_option("dir", o->dir, "the keystore's directory (made; must not hold a keystore)")->required();
  init->add_option("--days", o->authority_days, "how long the authorities are valid [days]")
      ->check(CLI::Range(1, 36500))
      ->capture_default_str();
  init->add_option("--protect", o->protect,
                   "the topics' samples: encrypt (every topic's) or sign (the commands' and the safety topics' "
                   "encrypted, the others' signed: docs/SECURITY.md)")
      ->check(CLI::IsMember({"encrypt", "sign"}))
      ->capture_default_str();

  CLI::App* add = app.add_subcommand(
      "add", "an identity for every component of a scenario (permissions from its ports), the host's and the tools'");
  add->add_option("dir", o->dir, "the keystore")->required();
  add->add_option("--scenario", o->scenario, "the scenario whose components get identities (default: the tools' only)")
      ->check(scenario_file());
  add->add_option("--days", o->days, "how long the certificates are valid [days]")->check(CLI::Range(1, 36500))->capture_default_str();

  CLI::App* revoke = app.add_subcommand("revoke", "refuse an identity from now on (its certificate joins the revocation list)");
  revoke->add_option("dir", o->dir, "the keystore")->required();
  revoke->add_option("name", o->name, "the identity (a component's instance name, observer, operator, ...)")->required();

  CLI::App* check = app.add_subcommand("check", "expiry, signatures, revocations; with --scenario, which components are covered");
  check->add_option("dir", o->dir, "the keystore")->required();
  check->add_option("--scenario", o->scenario, "also check that every identity the scenario needs is there and current")
      ->check(scenario_file());
  app.footer(
      "A lab in three commands (docs/SECURITY.md):\n"
      "  devre security init lab-keys\n"
      "  devre security add lab-keys --scenario scenarios/lab_depth.yaml\n"
      "  DEVRE_SECURITY_KEYSTORE=$PWD/lab-keys devre run scenarios/lab_depth.yaml\n"
      "Copy lab-keys without its private/ directory to each machine of the lab.");

  return [o, init, add, revoke, check]() -> int {
    try {
      if (init->parsed()) {
        Keystore::init(o->dir, o->authority_days, o->protect == "sign" ? security::Protection::kSign : security::Protection::kEncrypt);
        std::cout << "keystore " << o->dir << ": identity and permissions authorities made, governance signed\n"
                  << "next: devre security add " << o->dir << " --scenario SCENARIO\n";
        return 0;
      }
      Keystore keys(o->dir);
      if (add->parsed()) {
        std::vector<security::Grant> grants;
        if (!expected_grants(o->scenario, grants)) return 2;
        for (const auto& g : grants) {
          const auto result = keys.add(g, o->days);
          const char* what = result == Keystore::Added::kNew       ? "added"
                             : result == Keystore::Added::kRenewed ? "renewed"
                                                                   : "revoked, left as it is";
          std::cout << g.name << ": " << what << " (" << g.what << "; writes " << g.ports.writes.size()
                    << ", reads " << g.ports.reads.size() << " topics)\n";
        }
        return 0;
      }
      if (revoke->parsed()) {
        keys.revoke(o->name);
        std::cout << o->name << ": revoked. Participants read the list when they start: restart the lab's "
                  << "processes (deploy/run-site.sh) after copying " << keys.layout().crl().string()
                  << " to every machine\n";
        return 0;
      }
      std::vector<security::Grant> expected;
      if (!o->scenario.empty() && !expected_grants(o->scenario, expected)) return 2;
      bool ok = true;
      for (const auto& f : keys.check(expected)) {
        std::cout << (f.ok ? "ok    " : "FAIL  ") << f.text << '\n';
        ok = ok && f.ok;
      }
      return ok ? 0 : 1;
    } catch (const KeystoreError& e) {
      std::cerr << "devre security: " << e.what() << '\n';
      return 2;
    } catch (const std::filesystem::filesystem_error& e) {
      std::cerr << "devre security: " << e.what() << '\n';
      return 2;
    }
  };
}

}  // namespace devre::cli

#include "security/keystore.h"

#include <openssl/err.h>
#include <openssl/evp.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/rand.h>
#include <openssl/x509.h>
#include <openssl/x509v3.h>
#include <sys/stat.h>

#include <algorithm>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <memory>
#include <sstream>

namespace devre::security {
namespace fs = std::filesystem;
namespace {

// ---------------------------------------------------------------------------------------------
// libcrypto, owned

template <typename T, void (*Free)(T*)>
struct Deleter {
  void operator()(T* p) const { Free(p); }
};
using Key = std::unique_ptr<EVP_PKEY, Deleter<EVP_PKEY, EVP_PKEY_free>>;
using Cert = std::unique_ptr<X509, Deleter<X509, X509_free>>;
using Crl = std::unique_ptr<X509_CRL, Deleter<X509_CRL, X509_CRL_free>>;
using Bio = std::unique_ptr<BIO, Deleter<BIO, BIO_free_all>>;
using Pkcs7 = std::unique_ptr<PKCS7, Deleter<PKCS7, PKCS7_free>>;
using Store = std::unique_ptr<X509_STORE, Deleter<X509_STORE, X509_STORE_free>>;
using StoreCtx = std::unique_ptr<X509_STORE_CTX, Deleter<X509_STORE_CTX, X509_STORE_CTX_free>>;

// The reason libcrypto gave for the last failure, one line.
std::string openssl_error() {
  const unsigned long e = ERR_get_error();
  ERR_clear_error();
  if (e == 0) return "unknown error";
  char buf[256];
  ERR_error_string_n(e, buf, sizeof buf);
  return buf;
}

[[noreturn]] void fail(const std::string& what) { throw KeystoreError(what + ": " + openssl_error()); }

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) throw KeystoreError("cannot read " + p.string());
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Written whole or not at all; `secret` files are readable by their owner only.
void write_text(const fs::path& p, const std::string& text, bool secret = false) {
  fs::create_directories(p.parent_path());
  const fs::path tmp = p.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw KeystoreError("cannot write " + tmp.string());
    if (secret) ::chmod(tmp.c_str(), 0600);
    out << text;
    if (!out.flush()) throw KeystoreError("cannot write " + tmp.string());
  }
  fs::rename(tmp, p);
}

Bio memory_bio() { return Bio(BIO_new(BIO_s_mem())); }

std::string bio_text(BIO* bio) {
  char* data = nullptr;
  const long n = BIO_get_mem_data(bio, &data);
  return std::string(data, static_cast<std::size_t>(n));
}

Key new_key() {
  Key key(EVP_EC_gen("P-256"));
  if (!key) fail("cannot make an ECDSA P-256 key");
  return key;
}

std::string key_pem(EVP_PKEY* key) {
  Bio bio = memory_bio();
  if (PEM_write_bio_PrivateKey(bio.get(), key, nullptr, nullptr, 0, nullptr, nullptr) != 1) fail("cannot write a key");
  return bio_text(bio.get());
}

std::string cert_pem(X509* cert) {
  Bio bio = memory_bio();
  if (PEM_write_bio_X509(bio.get(), cert) != 1) fail("cannot write a certificate");
  return bio_text(bio.get());
}

// A PEM file read with `read` (PEM_read_bio_PrivateKey, _X509, _X509_CRL), or a KeystoreError
// naming `what` and the file.
template <typename T, void (*Free)(T*)>
std::unique_ptr<T, Deleter<T, Free>> read_pem(const fs::path& p, T* (*read)(BIO*, T**, pem_password_cb*, void*),
                                              const std::string& what) {
  const std::string text = read_text(p);
  Bio bio(BIO_new_mem_buf(text.data(), static_cast<int>(text.size())));
  std::unique_ptr<T, Deleter<T, Free>> out(read(bio.get(), nullptr, nullptr, nullptr));
  if (!out) fail("cannot read " + what + " " + p.string());
  return out;
}
Key read_key(const fs::path& p) { return read_pem<EVP_PKEY, EVP_PKEY_free>(p, PEM_read_bio_PrivateKey, "the key"); }
Cert read_cert(const fs::path& p) { return read_pem<X509, X509_free>(p, PEM_read_bio_X509, "the certificate"); }
Crl read_crl(const fs::path& p) {
  return read_pem<X509_CRL, X509_CRL_free>(p, PEM_read_bio_X509_CRL, "the revocation list");
}

void add_extension(X509* cert, X509* issuer, int nid, const char* value) {
  X509V3_CTX ctx;
  X509V3_set_ctx_nodb(&ctx);
  X509V3_set_ctx(&ctx, issuer, cert, nullptr, nullptr, 0);
  X509_EXTENSION* ext = X509V3_EXT_conf_nid(nullptr, &ctx, nid, value);
  if (ext == nullptr) fail(std::string("cannot make the extension ") + value);
  X509_add_ext(cert, ext, -1);
  X509_EXTENSION_free(ext);
}

// A certificate for `cn`, signed by `issuer_key` (self-signed when `issuer` is null).
Cert make_cert(const std::string& cn, EVP_PKEY* key, X509* issuer, EVP_PKEY* issuer_key, int days, bool ca) {
  Cert cert(X509_new());
  X509_set_version(cert.get(), 2);
  std::uint64_t serial = 0;
  if (RAND_bytes(reinterpret_cast<unsigned char*>(&serial), sizeof serial) != 1) fail("no random serial number");
  ASN1_INTEGER_set_uint64(X509_get_serialNumber(cert.get()), serial >> 1);
  X509_gmtime_adj(X509_getm_notBefore(cert.get()), -3600);  // an hour of clock skew between machines
  X509_gmtime_adj(X509_getm_notAfter(cert.get()), static_cast<long>(days) * 86400L);
  X509_set_pubkey(cert.get(), key);
  X509_NAME* name = X509_get_subject_name(cert.get());
  X509_NAME_add_entry_by_txt(name, "CN", MBSTRING_UTF8, reinterpret_cast<const unsigned char*>(cn.c_str()), -1, -1, 0);
  X509_set_issuer_name(cert.get(), issuer != nullptr ? X509_get_subject_name(issuer) : name);
  X509* signer = issuer != nullptr ? issuer : cert.get();
  if (ca) {
    add_extension(cert.get(), signer, NID_basic_constraints, "critical,CA:TRUE");
    add_extension(cert.get(), signer, NID_key_usage, "critical,keyCertSign,cRLSign,digitalSignature");
  } else {
    add_extension(cert.get(), signer, NID_basic_constraints, "critical,CA:FALSE");
    add_extension(cert.get(), signer, NID_key_usage, "critical,digitalSignature,keyAgreement");
  }
  add_extension(cert.get(), signer, NID_subject_key_identifier, "hash");
  if (X509_sign(cert.get(), issuer_key != nullptr ? issuer_key : key, EVP_sha256()) == 0) fail("cannot sign " + cn);
  return cert;
}

// The S/MIME clear-signed form of `text` (what `openssl smime -sign -text` writes; Fast DDS reads it).
std::string smime_sign(const std::string& text, X509* cert, EVP_PKEY* key) {
  const int flags = PKCS7_DETACHED | PKCS7_STREAM | PKCS7_TEXT;
  Bio in(BIO_new_mem_buf(text.data(), static_cast<int>(text.size())));
  Pkcs7 p7(PKCS7_sign(cert, key, nullptr, in.get(), flags));
  if (!p7) fail("cannot sign a document");
  Bio out = memory_bio();
  Bio again(BIO_new_mem_buf(text.data(), static_cast<int>(text.size())));
  if (SMIME_write_PKCS7(out.get(), p7.get(), again.get(), flags) != 1) fail("cannot write a signed document");
  return bio_text(out.get());
}

// Whether `signed_text` verifies against `ca`; the reason when not.
std::string smime_verify(const std::string& signed_text, X509* ca) {
  Bio in(BIO_new_mem_buf(signed_text.data(), static_cast<int>(signed_text.size())));
  BIO* content = nullptr;
  Pkcs7 p7(SMIME_read_PKCS7(in.get(), &content));
  Bio content_owner(content);
  if (!p7) return "not an S/MIME document: " + openssl_error();
  Store store(X509_STORE_new());
  X509_STORE_add_cert(store.get(), ca);
  Bio out = memory_bio();
  if (PKCS7_verify(p7.get(), nullptr, store.get(), content, out.get(), PKCS7_TEXT) != 1) return openssl_error();
  return "";
}

std::string crl_pem(X509_CRL* crl) {
  Bio bio = memory_bio();
  if (PEM_write_bio_X509_CRL(bio.get(), crl) != 1) fail("cannot write the revocation list");
  return bio_text(bio.get());
}

// A revocation list signed by the identity CA, listing `revoked` and whatever `previous` listed.
Crl make_crl(X509* ca, EVP_PKEY* ca_key, X509_CRL* previous, const ASN1_INTEGER* revoke) {
  Crl crl(X509_CRL_new());
  X509_CRL_set_version(crl.get(), 1);
  X509_CRL_set_issuer_name(crl.get(), X509_get_subject_name(ca));
  ASN1_TIME* now = ASN1_TIME_adj(nullptr, std::time(nullptr), 0, -3600);
  X509_CRL_set1_lastUpdate(crl.get(), now);
  // Valid as long as the authority: a list past its next update would refuse everyone.
  X509_CRL_set1_nextUpdate(crl.get(), X509_get0_notAfter(ca));
  ASN1_TIME_free(now);
  auto add = [&](const ASN1_INTEGER* serial) {
    X509_REVOKED* r = X509_REVOKED_new();
    X509_REVOKED_set_serialNumber(r, const_cast<ASN1_INTEGER*>(serial));
    ASN1_TIME* when = ASN1_TIME_set(nullptr, std::time(nullptr));
    X509_REVOKED_set_revocationDate(r, when);
    ASN1_TIME_free(when);
    X509_CRL_add0_revoked(crl.get(), r);
  };
  if (previous != nullptr) {
    STACK_OF(X509_REVOKED)* list = X509_CRL_get_REVOKED(previous);
    for (int i = 0; i < sk_X509_REVOKED_num(list); ++i) add(X509_REVOKED_get0_serialNumber(sk_X509_REVOKED_value(list, i)));
  }
  if (revoke != nullptr) add(revoke);
  X509_CRL_sort(crl.get());
  if (X509_CRL_sign(crl.get(), ca_key, EVP_sha256()) == 0) fail("cannot sign the revocation list");
  return crl;
}

bool listed(X509_CRL* crl, X509* cert) {
  X509_REVOKED* entry = nullptr;
  return X509_CRL_get0_by_serial(crl, &entry, X509_get_serialNumber(cert)) == 1;
}

// ISO 8601 of a certificate time, as the permissions' validity wants it.
std::string iso8601(const ASN1_TIME* t) {
  std::tm tm{};
  ASN1_TIME_to_tm(t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &tm);
  return buf;
}

// How long until `t` [s] (negative: past).
long seconds_left(const ASN1_TIME* t) {
  int days = 0, seconds = 0;
  ASN1_TIME_diff(&days, &seconds, nullptr, t);
  return static_cast<long>(days) * 86400L + seconds;
}

// "12 days left", "5 hours left" (a certificate's last day is not its expiry), "expired".
std::string time_left(long seconds) {
  if (seconds <= 0) return "expired";
  if (seconds >= 86400) return std::to_string(seconds / 86400) + " days left";
  return std::to_string(std::max(1L, seconds / 3600)) + " hours left";
}


}  // namespace

bool valid_identity_name(const std::string& name) {
  return !name.empty() && name != "." && name != ".." && std::all_of(name.begin(), name.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_' || c == '-' || c == '.';
  });
}

void Keystore::init(const fs::path& dir, int days, Protection protection) {
  const Layout layout{dir};
  if (fs::exists(layout.identity_ca()) || fs::exists(layout.identity_ca_key())) {
    throw KeystoreError(dir.string() + " already holds a keystore (" + layout.identity_ca().string() + ")");
  }
  fs::create_directories(dir / "private");
  ::chmod((dir / "private").c_str(), 0700);
  Key identity_key = new_key();
  Cert identity_ca = make_cert("DEVRE identity CA", identity_key.get(), nullptr, nullptr, days, true);
  Key permissions_key = new_key();
  Cert permissions_ca = make_cert("DEVRE permissions CA", permissions_key.get(), nullptr, nullptr, days, true);
  write_text(layout.identity_ca_key(), key_pem(identity_key.get()), true);
  write_text(layout.permissions_ca_key(), key_pem(permissions_key.get()), true);
  write_text(layout.identity_ca(), cert_pem(identity_ca.get()));
  write_text(layout.permissions_ca(), cert_pem(permissions_ca.get()));
  const std::string governance = governance_xml(protection);
  write_text(layout.governance_xml(), governance);
  write_text(layout.governance(), smime_sign(governance, permissions_ca.get(), permissions_key.get()));
  Crl crl = make_crl(identity_ca.get(), identity_key.get(), nullptr, nullptr);
  write_text(layout.crl(), crl_pem(crl.get()));
  fs::create_directories(layout.identities());
}

Keystore::Keystore(fs::path dir) : layout_{std::move(dir)} {
  for (const auto& p : {layout_.identity_ca(), layout_.permissions_ca(), layout_.governance(), layout_.crl()}) {
    if (!fs::exists(p)) {
      throw KeystoreError(layout_.root.string() + " is not a keystore: " + p.string() +
                          " missing (make one with devre security init " + layout_.root.string() + ")");
    }
  }
}

std::vector<std::string> Keystore::identities() const {
  std::vector<std::string> out;
  if (!fs::exists(layout_.identities())) return out;
  for (const auto& e : fs::directory_iterator(layout_.identities())) {
    if (e.is_directory() && fs::exists(layout_.cert(e.path().filename().string()))) {
      out.push_back(e.path().filename().string());
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

bool Keystore::revoked(const std::string& name) const {
  if (!fs::exists(layout_.cert(name))) return false;
  Crl crl = read_crl(layout_.crl());
  Cert cert = read_cert(layout_.cert(name));
  return listed(crl.get(), cert.get());
}

Keystore::Added Keystore::add(const Grant& grant, int days) {
  if (!valid_identity_name(grant.name)) {
    throw KeystoreError("'" + grant.name + "' cannot name an identity (letters, digits, '_', '-', '.')");
  }
  if (!fs::exists(layout_.identity_ca_key()) || !fs::exists(layout_.permissions_ca_key())) {
    throw KeystoreError(layout_.root.string() + " has no authorities' keys (a site's copy?): add identities where "
                        "devre security init made it");
  }
  const bool existed = fs::exists(layout_.cert(grant.name));
  if (existed && revoked(grant.name)) return Added::kRevoked;
  Key ca_key = read_key(layout_.identity_ca_key());
  Cert ca = read_cert(layout_.identity_ca());
  Key perm_key = read_key(layout_.permissions_ca_key());
  Cert perm_ca = read_cert(layout_.permissions_ca());
  Key key = fs::exists(layout_.key(grant.name)) ? read_key(layout_.key(grant.name)) : new_key();
  Cert cert = make_cert(grant.name, key.get(), ca.get(), ca_key.get(), days, false);
  const std::string xml =
      permissions_xml(grant, iso8601(X509_get0_notBefore(cert.get())), iso8601(X509_get0_notAfter(cert.get())));
  write_text(layout_.key(grant.name), key_pem(key.get()), true);
  write_text(layout_.cert(grant.name), cert_pem(cert.get()));
  write_text(layout_.permissions_xml(grant.name), xml);
  write_text(layout_.permissions(grant.name), smime_sign(xml, perm_ca.get(), perm_key.get()));
  return existed ? Added::kRenewed : Added::kNew;
}

void Keystore::revoke(const std::string& name) {
  if (!fs::exists(layout_.cert(name))) {
    throw KeystoreError("no identity '" + name + "' in " + layout_.root.string());
  }
  if (!fs::exists(layout_.identity_ca_key())) {
    throw KeystoreError(layout_.root.string() + " has no identity CA key: revoke where devre security init made it");
  }
  Key ca_key = read_key(layout_.identity_ca_key());
  Cert ca = read_cert(layout_.identity_ca());
  Crl previous = read_crl(layout_.crl());
  Cert cert = read_cert(layout_.cert(name));
  if (listed(previous.get(), cert.get())) return;
  Crl crl = make_crl(ca.get(), ca_key.get(), previous.get(), X509_get_serialNumber(cert.get()));
  write_text(layout_.crl(), crl_pem(crl.get()));
}

std::vector<Keystore::Finding> Keystore::check(const std::vector<Grant>& expected) const {
  std::vector<Finding> out;
  Cert ca = read_cert(layout_.identity_ca());
  Cert perm_ca = read_cert(layout_.permissions_ca());
  Crl crl = read_crl(layout_.crl());
  for (const auto& [label, c] : {std::pair<const char*, X509*>{"identity CA", ca.get()}, {"permissions CA", perm_ca.get()}}) {
    const long left = seconds_left(X509_get0_notAfter(c));
    out.push_back({left > 0, std::string(label) + ": " + time_left(left)});
  }
  {
    Key ca_pub(X509_get_pubkey(ca.get()));
    const bool ok = X509_CRL_verify(crl.get(), ca_pub.get()) == 1;
    out.push_back({ok, std::string("revocation list: ") + (ok ? "signed by the identity CA, " : "NOT signed by the identity CA, ") +
                           std::to_string(std::max(0, sk_X509_REVOKED_num(X509_CRL_get_REVOKED(crl.get())))) + " revoked"});
  }
  {
    const std::string why = smime_verify(read_text(layout_.governance()), perm_ca.get());
    out.push_back({why.empty(), "governance: " + (why.empty() ? std::string("signed by the permissions CA") : "bad signature: " + why)});
  }
  for (const auto& name : identities()) {
    Cert cert = read_cert(layout_.cert(name));
    Store store(X509_STORE_new());
    X509_STORE_add_cert(store.get(), ca.get());
    X509_STORE_add_crl(store.get(), crl.get());
    X509_STORE_set_flags(store.get(), X509_V_FLAG_CRL_CHECK);
    StoreCtx ctx(X509_STORE_CTX_new());
    X509_STORE_CTX_init(ctx.get(), store.get(), cert.get(), nullptr);
    const bool chain = X509_verify_cert(ctx.get()) == 1;
    if (!chain && X509_STORE_CTX_get_error(ctx.get()) == X509_V_ERR_CERT_REVOKED) {
      out.push_back({true, name + ": revoked (every participant that starts with this list refuses it)"});
      continue;
    }
    const std::string chain_why = chain ? "" : X509_verify_cert_error_string(X509_STORE_CTX_get_error(ctx.get()));
    const long left = seconds_left(X509_get0_notAfter(cert.get()));
    std::string perm_why = fs::exists(layout_.permissions(name)) ? smime_verify(read_text(layout_.permissions(name)), perm_ca.get())
                                                                 : "permissions.p7s missing";
    const bool ok = chain && perm_why.empty();
    std::string text = name + ": ";
    if (!chain) {
      text += chain_why;
    } else {
      text += time_left(left);
    }
    text += perm_why.empty() ? ", permissions signed" : ", permissions: " + perm_why;
    out.push_back({ok, text});
  }
  for (const auto& g : expected) {
    if (!fs::exists(layout_.cert(g.name))) {
      out.push_back({false, g.name + " (" + g.what + "): no identity: devre security add " + layout_.root.string() +
                                " --scenario S"});
      continue;
    }
    // Up to date when the stored document has the ports the component has today.
    const std::string stored = read_text(layout_.permissions_xml(g.name));
    Cert cert = read_cert(layout_.cert(g.name));
    const std::string today =
        permissions_xml(g, iso8601(X509_get0_notBefore(cert.get())), iso8601(X509_get0_notAfter(cert.get())));
    const bool same = stored == today;
    out.push_back({same, g.name + " (" + g.what + "): " +
                             (same ? "covered" : "permissions out of date with its ports: run devre security add again")});
  }
  return out;
}

}  // namespace devre::security

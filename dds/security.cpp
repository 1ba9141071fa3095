#include "dds/security.hpp"

#include "dds/dds_options.hpp"

#include <openssl/err.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>
#include <openssl/x509_vfy.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>

namespace sightline::net {
namespace {

namespace fs = std::filesystem;

template <auto Free>
struct Deleter {
  template <class T>
  void operator()(T* p) const { Free(p); }
};
using Bio = std::unique_ptr<BIO, Deleter<BIO_free_all>>;
using Cert = std::unique_ptr<X509, Deleter<X509_free>>;
using Key = std::unique_ptr<EVP_PKEY, Deleter<EVP_PKEY_free>>;
using Store = std::unique_ptr<X509_STORE, Deleter<X509_STORE_free>>;
using StoreCtx = std::unique_ptr<X509_STORE_CTX, Deleter<X509_STORE_CTX_free>>;
using Pkcs7 = std::unique_ptr<PKCS7, Deleter<PKCS7_free>>;

// The reason OpenSSL's last error gives (and the queue cleared for the next check).
std::string openssl_reason() {
  const unsigned long e = ERR_peek_last_error();
  ERR_clear_error();
  if (e == 0) return "unknown OpenSSL error";
  const char* r = ERR_reason_error_string(e);
  return r ? r : "OpenSSL error " + std::to_string(e);
}

std::string bio_text(BIO* b) {
  char* data = nullptr;
  const long n = BIO_get_mem_data(b, &data);
  return n > 0 ? std::string(data, std::size_t(n)) : std::string();
}

std::string time_text(const ASN1_TIME* t) {
  Bio b(BIO_new(BIO_s_mem()));
  ASN1_TIME_print(b.get(), t);
  return bio_text(b.get());
}

Cert read_cert(const std::string& path, std::string& problem) {
  Bio in(BIO_new_file(path.c_str(), "r"));
  Cert c(in ? PEM_read_bio_X509(in.get(), nullptr, nullptr, nullptr) : nullptr);
  if (!c) problem = path + ": not a PEM certificate (" + openssl_reason() + ")";
  return c;
}

Store store_of(X509* ca) {
  Store s(X509_STORE_new());
  X509_STORE_add_cert(s.get(), ca);
  return s;
}

// "" if the S/MIME document at `path` carries a valid signature by `ca`.
std::string check_signed(const std::string& path, X509* ca) {
  Bio in(BIO_new_file(path.c_str(), "r"));
  BIO* content_raw = nullptr;
  Pkcs7 p7(in ? SMIME_read_PKCS7(in.get(), &content_raw) : nullptr);
  Bio content(content_raw);
  if (!p7) return path + ": not an S/MIME signed document (" + openssl_reason() + ")";
  Store store = store_of(ca);
  Bio out(BIO_new(BIO_s_mem()));
  if (PKCS7_verify(p7.get(), nullptr, store.get(), content.get(), out.get(), PKCS7_TEXT) != 1)
    return path + ": bad signature: not signed by permissions_ca.cert.pem, or changed since (" + openssl_reason() + ")";
  return {};
}

const char* env(const char* name) {
  const char* v = std::getenv(name);
  return v && *v ? v : nullptr;
}

}  // namespace

std::optional<SecurityEnclave> resolve_security(const std::string& flag_dir, std::string& problem) {
  problem.clear();
  std::string dir = flag_dir, origin = "--security";
  if (dir.empty()) {
    const char* enable = env("ROS_SECURITY_ENABLE");
    if (!enable || std::string(enable) != "true") return std::nullopt;
    // Sightline never falls back to an unsecured participant once security is asked for: it
    // treats ROS_SECURITY_STRATEGY=Permissive like Enforce.
    const char* keystore = env("ROS_SECURITY_KEYSTORE");
    if (!keystore) {
      problem = "ROS_SECURITY_ENABLE=true but ROS_SECURITY_KEYSTORE is not set";
      return std::nullopt;
    }
    const char* enclave = env("ROS_SECURITY_ENCLAVE_OVERRIDE");
    origin = "ROS_SECURITY_ENCLAVE_OVERRIDE";
    if (!enclave) {
      enclave = env("ROS_SECURITY_ENCLAVE");
      origin = "ROS_SECURITY_ENCLAVE";
    }
    if (!enclave) {
      problem = "ROS_SECURITY_ENABLE=true but neither ROS_SECURITY_ENCLAVE_OVERRIDE nor ROS_SECURITY_ENCLAVE names "
                "an enclave (e.g. /sim)";
      return std::nullopt;
    }
    dir = std::string(keystore) + "/enclaves/" + (enclave[0] == '/' ? enclave + 1 : enclave);
    origin += " (in ROS_SECURITY_KEYSTORE)";
  }
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    problem = origin + ": '" + dir + "' is not a directory";
    return std::nullopt;
  }
  SecurityEnclave e;
  e.dir = fs::absolute(dir, ec).lexically_normal().string();
  e.identity_ca = e.dir + "/identity_ca.cert.pem";
  e.cert = e.dir + "/cert.pem";
  e.key = e.dir + "/key.pem";
  e.permissions_ca = e.dir + "/permissions_ca.cert.pem";
  e.governance = e.dir + "/governance.p7s";
  e.permissions = e.dir + "/permissions.p7s";
  problem = check_enclave(e);
  if (!problem.empty()) return std::nullopt;
  return e;
}

std::string check_enclave(SecurityEnclave& e) {
  for (const std::string* f : {&e.identity_ca, &e.cert, &e.key, &e.permissions_ca, &e.governance, &e.permissions}) {
    std::ifstream in(*f);
    if (!in) return *f + ": missing or unreadable (an enclave holds identity_ca.cert.pem, cert.pem, key.pem, "
                         "permissions_ca.cert.pem, governance.p7s and permissions.p7s)";
  }
  std::string problem;
  const Cert identity_ca = read_cert(e.identity_ca, problem);
  if (!identity_ca) return problem;
  const Cert cert = read_cert(e.cert, problem);
  if (!cert) return problem;
  const Cert permissions_ca = read_cert(e.permissions_ca, problem);
  if (!permissions_ca) return problem;

  // The identity: signed by the identity CA and valid now.
  Store store = store_of(identity_ca.get());
  StoreCtx ctx(X509_STORE_CTX_new());
  X509_STORE_CTX_init(ctx.get(), store.get(), cert.get(), nullptr);
  if (X509_verify_cert(ctx.get()) != 1) {
    const int err = X509_STORE_CTX_get_error(ctx.get());
    if (err == X509_V_ERR_CERT_HAS_EXPIRED)
      return e.cert + ": expired on " + time_text(X509_get0_notAfter(cert.get()));
    if (err == X509_V_ERR_CERT_NOT_YET_VALID)
      return e.cert + ": not valid before " + time_text(X509_get0_notBefore(cert.get()));
    return e.cert + ": not accepted by identity_ca.cert.pem: " + X509_verify_cert_error_string(err);
  }
  {
    Bio in(BIO_new_file(e.key.c_str(), "r"));
    const Key key(in ? PEM_read_bio_PrivateKey(in.get(), nullptr, nullptr, nullptr) : nullptr);
    if (!key) return e.key + ": not a PEM private key (" + openssl_reason() + ")";
    if (X509_check_private_key(cert.get(), key.get()) != 1) {
      ERR_clear_error();
      return e.key + ": does not match cert.pem (the key of another identity)";
    }
  }
  for (const std::string* f : {&e.governance, &e.permissions})
    if (std::string p = check_signed(*f, permissions_ca.get()); !p.empty()) return p;

  Bio name(BIO_new(BIO_s_mem()));
  X509_NAME_print_ex(name.get(), X509_get_subject_name(cert.get()), 0, XN_FLAG_RFC2253);
  e.subject = bio_text(name.get());
  return {};
}

std::string prepare_security(DdsOptions& o) {
  std::string problem;
  o.security = resolve_security(o.security_dir, problem);
  return problem;
}

}  // namespace sightline::net

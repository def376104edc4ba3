// The identity files of a secure participant: where they come from and their check (OpenSSL's
// libcrypto, which both vendors' security plugins use too).
#include "stride/bus/security.hpp"

#include <openssl/bio.h>
#include <openssl/err.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>
#include <openssl/x509_vfy.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <vector>

#include "backends.hpp"
#include "stride/bus/bus.hpp"

namespace stride::bus {
namespace {

template <class T, void (*Free)(T*)>
struct Deleter {
  void operator()(T* p) const { Free(p); }
};
using BioPtr = std::unique_ptr<BIO, Deleter<BIO, BIO_free_all>>;
using X509Ptr = std::unique_ptr<X509, Deleter<X509, X509_free>>;
using KeyPtr = std::unique_ptr<EVP_PKEY, Deleter<EVP_PKEY, EVP_PKEY_free>>;
using StorePtr = std::unique_ptr<X509_STORE, Deleter<X509_STORE, X509_STORE_free>>;
using StoreCtxPtr = std::unique_ptr<X509_STORE_CTX, Deleter<X509_STORE_CTX, X509_STORE_CTX_free>>;
using Pkcs7Ptr = std::unique_ptr<PKCS7, Deleter<PKCS7, PKCS7_free>>;

[[noreturn]] void fail(const std::string& what) {
  ERR_clear_error();
  throw BusError("stride::bus: security: " + what);
}

std::string quoted(const std::string& s) { return "'" + s + "'"; }

// "the private key '/s/plant/key.pem' of identity 'plant'"
std::string named(const SecurityFiles& f, const char* role, const std::string& path) {
  std::string text = std::string("the ") + role + " " + quoted(path);
  if (!f.identity.empty()) text += " of identity " + quoted(f.identity);
  return text;
}

std::string readFile(const SecurityFiles& f, const char* role, const std::string& path) {
  if (path.empty()) fail(std::string("no file given for the ") + role);
  errno = 0;
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    const int err = errno;
    fail("cannot read " + named(f, role, path) + " (" +
         (err != 0 ? std::strerror(err) : "cannot open") + ")");
  }
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) fail("cannot read " + named(f, role, path));
  if (text.str().empty()) fail(named(f, role, path) + " is empty");
  return text.str();
}

BioPtr memoryBio(const std::string& text) {
  return BioPtr(BIO_new_mem_buf(text.data(), static_cast<int>(text.size())));
}

X509Ptr readCertificate(const SecurityFiles& f, const char* role, const std::string& path) {
  const std::string text = readFile(f, role, path);
  BioPtr bio = memoryBio(text);
  X509Ptr cert(PEM_read_bio_X509(bio.get(), nullptr, nullptr, nullptr));
  if (!cert) fail(named(f, role, path) + " is not a PEM X.509 certificate");
  return cert;
}

std::string subjectOf(X509* cert) {
  BioPtr out(BIO_new(BIO_s_mem()));
  X509_NAME_print_ex(out.get(), X509_get_subject_name(cert), 0, XN_FLAG_RFC2253);
  char* data = nullptr;
  const long n = BIO_get_mem_data(out.get(), &data);
  return std::string(data, static_cast<std::size_t>(n));
}

// "CN=plant, O=stride" -> {"cn=plant", "o=stride"}: the attribute order and the spaces and case of
// the keys do not matter (the vendors compare distinguished names the same way).
std::vector<std::string> dnParts(const std::string& dn) {
  std::vector<std::string> parts;
  std::string current;
  auto flush = [&] {
    const auto b = current.find_first_not_of(" \t\r\n");
    const auto e = current.find_last_not_of(" \t\r\n");
    if (b != std::string::npos) {
      std::string part = current.substr(b, e - b + 1);
      const auto eq = part.find('=');
      if (eq != std::string::npos) {
        std::string key = part.substr(0, eq), value = part.substr(eq + 1);
        key.erase(std::remove_if(key.begin(), key.end(), ::isspace), key.end());
        std::transform(key.begin(), key.end(), key.begin(), ::tolower);
        const auto vb = value.find_first_not_of(' ');
        part = key + "=" + (vb == std::string::npos ? std::string() : value.substr(vb));
      }
      parts.push_back(part);
    }
    current.clear();
  };
  for (std::size_t i = 0; i < dn.size(); ++i) {
    if (dn[i] == '\\' && i + 1 < dn.size()) {
      current += dn[++i];
    } else if (dn[i] == ',' || dn[i] == '/') {
      flush();
    } else {
      current += dn[i];
    }
  }
  flush();
  std::sort(parts.begin(), parts.end());
  return parts;
}

StorePtr storeWith(X509* ca) {
  StorePtr store(X509_STORE_new());
  X509_STORE_add_cert(store.get(), ca);
  return store;
}

// Verifies an S/MIME document against the CA; returns the signed content.
std::string verifySmime(const SecurityFiles& f, const char* role, const std::string& path,
                        X509* ca) {
  const std::string text = readFile(f, role, path);
  BioPtr bio = memoryBio(text);
  BIO* content_raw = nullptr;
  Pkcs7Ptr p7(SMIME_read_PKCS7(bio.get(), &content_raw));
  BioPtr content(content_raw);
  if (!p7) fail(named(f, role, path) + " is not an S/MIME signed document");
  StorePtr store = storeWith(ca);
  BioPtr out(BIO_new(BIO_s_mem()));
  if (PKCS7_verify(p7.get(), nullptr, store.get(), content.get(), out.get(), PKCS7_TEXT) != 1) {
    const unsigned long err = ERR_peek_last_error();
    char reason[256] = "the signature does not verify";
    if (err != 0) ERR_error_string_n(err, reason, sizeof reason);
    fail(named(f, role, path) + " is not signed by the permissions CA " + quoted(f.permissions_ca) +
         " (" + reason + ")");
  }
  char* data = nullptr;
  const long n = BIO_get_mem_data(out.get(), &data);
  return std::string(data, static_cast<std::size_t>(n));
}

std::string envOrEmpty(const char* name) {
  const char* v = std::getenv(name);
  return v != nullptr ? std::string(v) : std::string();
}

}  // namespace

namespace detail {
std::string fileUri(const std::string& path) {
  std::error_code ec;
  const auto absolute = std::filesystem::absolute(path, ec);
  return "file://" + (ec ? path : absolute.lexically_normal().string());
}

std::string permissionHint(const std::optional<SecurityFiles>& security, const char* action) {
  if (!security) return {};
  return " (DDS Security: do the permissions '" + security->permissions + "' of identity '" +
         security->identity + "' allow " + action + " it?)";
}
}  // namespace detail

SecurityFiles securityFilesIn(const std::string& dir, const std::string& name) {
  const std::string id = dir + "/" + name + "/";
  return SecurityFiles{.identity_ca = dir + "/identity_ca.pem",
                       .identity_certificate = id + "cert.pem",
                       .private_key = id + "key.pem",
                       .permissions_ca = dir + "/permissions_ca.pem",
                       .governance = dir + "/governance.p7s",
                       .permissions = id + "permissions.p7s",
                       .identity = name};
}

std::optional<SecurityFiles> securityFromEnvironment() {
  const std::string dir = envOrEmpty("STRIDE_SECURITY_DIR");
  if (dir.empty()) return std::nullopt;
  std::string name = envOrEmpty("STRIDE_SECURITY_IDENTITY");
  if (name.empty()) name = envOrEmpty("STRIDE_SERVICE");
  if (name.empty()) {
    fail("$STRIDE_SECURITY_DIR is '" + dir +
         "' but no identity is named: set $STRIDE_SECURITY_IDENTITY (or $STRIDE_SERVICE)");
  }
  return securityFilesIn(dir, name);
}

void checkSecurityFiles(const SecurityFiles& f) {
  // every file first, so that a missing one is named before any content is judged
  readFile(f, "identity CA", f.identity_ca);
  readFile(f, "identity certificate", f.identity_certificate);
  readFile(f, "private key", f.private_key);
  readFile(f, "permissions CA", f.permissions_ca);
  readFile(f, "governance", f.governance);
  readFile(f, "permissions", f.permissions);

  X509Ptr identity_ca = readCertificate(f, "identity CA", f.identity_ca);
  X509Ptr cert = readCertificate(f, "identity certificate", f.identity_certificate);
  {
    StorePtr store = storeWith(identity_ca.get());
    StoreCtxPtr ctx(X509_STORE_CTX_new());
    X509_STORE_CTX_init(ctx.get(), store.get(), cert.get(), nullptr);
    if (X509_verify_cert(ctx.get()) != 1) {
      fail(named(f, "identity certificate", f.identity_certificate) +
           " is not valid under the identity CA " + quoted(f.identity_ca) + " (" +
           X509_verify_cert_error_string(X509_STORE_CTX_get_error(ctx.get())) + ")");
    }
  }
  {
    const std::string text = readFile(f, "private key", f.private_key);
    BioPtr bio = memoryBio(text);
    // no password callback: an encrypted key fails here instead of prompting on the terminal
    KeyPtr key(PEM_read_bio_PrivateKey(
        bio.get(), nullptr, [](char*, int, int, void*) { return 0; }, nullptr));
    if (!key) {
      fail(named(f, "private key", f.private_key) +
           " is not a PEM private key (or it is password-protected)");
    }
    if (X509_check_private_key(cert.get(), key.get()) != 1) {
      fail(named(f, "private key", f.private_key) +
           " does not belong to the identity certificate " + quoted(f.identity_certificate));
    }
  }
  X509Ptr permissions_ca = readCertificate(f, "permissions CA", f.permissions_ca);
  const std::string governance = verifySmime(f, "governance", f.governance, permissions_ca.get());
  if (governance.find("domain_access_rules") == std::string::npos) {
    fail(named(f, "governance", f.governance) + " has no <domain_access_rules>");
  }
  const std::string permissions =
      verifySmime(f, "permissions", f.permissions, permissions_ca.get());
  const auto open = permissions.find("<subject_name>");
  const auto close = permissions.find("</subject_name>");
  if (open == std::string::npos || close == std::string::npos || close < open) {
    fail(named(f, "permissions", f.permissions) + " grant no <subject_name>");
  }
  const std::string granted = permissions.substr(open + 14, close - open - 14);
  const std::string subject = subjectOf(cert.get());
  if (dnParts(granted) != dnParts(subject)) {
    fail(named(f, "permissions", f.permissions) + " grant '" + granted +
         "', not the subject of the identity certificate " + quoted(f.identity_certificate) +
         " ('" + subject + "')");
  }
}

}  // namespace stride::bus

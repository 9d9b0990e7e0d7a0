#pragma once
// A self-signed certificate for the HTTPS/WSS tests, made with OpenSSL's C API (no openssl CLI
// needed): an EC P-256 key, subjectAltName IP:127.0.0.1 and DNS:localhost, valid from an hour ago
// for a day, signed with SHA-256. Used as the server's certificate and as the client's only
// trust anchor.
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>

#include <openssl/evp.h>
#include <openssl/pem.h>
#include <openssl/x509.h>
#include <openssl/x509v3.h>

namespace dockpilot::server::test {

struct TlsFiles {
  std::string certificate;  ///< PEM
  std::string private_key;  ///< PEM, unencrypted
};

namespace detail {
inline void check(bool ok, const char* what) {
  if (!ok) throw std::runtime_error(std::string("test certificate: ") + what + " failed");
}
inline void add_ext(X509* cert, int nid, const char* value) {
  X509V3_CTX ctx;
  X509V3_set_ctx_nodb(&ctx);
  X509V3_set_ctx(&ctx, cert, cert, nullptr, nullptr, 0);
  X509_EXTENSION* ext = X509V3_EXT_conf_nid(nullptr, &ctx, nid, value);
  check(ext != nullptr, "X509V3_EXT_conf_nid");
  check(X509_add_ext(cert, ext, -1) == 1, "X509_add_ext");
  X509_EXTENSION_free(ext);
}
inline void write_pem(const std::filesystem::path& p, const std::function<int(FILE*)>& write) {
  std::unique_ptr<FILE, int (*)(FILE*)> f(std::fopen(p.c_str(), "w"), &std::fclose);
  check(f != nullptr, "fopen");
  check(write(f.get()) == 1, "PEM_write");
}
}  // namespace detail

/// Lower-case hex SHA-256 of `s` (a hashed token of the configuration is "sha256:" and this).
inline std::string sha256_hex(const std::string& s) {
  unsigned char d[EVP_MAX_MD_SIZE];
  unsigned int n = 0;
  detail::check(EVP_Digest(s.data(), s.size(), d, &n, EVP_sha256(), nullptr) == 1, "EVP_Digest");
  static const char* digits = "0123456789abcdef";
  std::string out;
  for (unsigned int i = 0; i < n; ++i) {
    out += digits[d[i] >> 4];
    out += digits[d[i] & 0xf];
  }
  return out;
}

/// Writes `stem`.crt.pem and `stem`.key.pem into `dir`; a fresh key each call.
inline TlsFiles make_self_signed(const std::filesystem::path& dir,
                                 const std::string& stem = "server",
                                 const std::string& common_name = "127.0.0.1") {
  using detail::check;
  std::unique_ptr<EVP_PKEY_CTX, void (*)(EVP_PKEY_CTX*)> kctx(
      EVP_PKEY_CTX_new_id(EVP_PKEY_EC, nullptr), &EVP_PKEY_CTX_free);
  check(kctx && EVP_PKEY_keygen_init(kctx.get()) == 1, "EVP_PKEY_keygen_init");
  check(EVP_PKEY_CTX_set_ec_paramgen_curve_nid(kctx.get(), NID_X9_62_prime256v1) == 1, "set curve");
  EVP_PKEY* raw_key = nullptr;
  check(EVP_PKEY_keygen(kctx.get(), &raw_key) == 1, "EVP_PKEY_keygen");
  std::unique_ptr<EVP_PKEY, void (*)(EVP_PKEY*)> key(raw_key, &EVP_PKEY_free);

  std::unique_ptr<X509, void (*)(X509*)> cert(X509_new(), &X509_free);
  check(cert != nullptr, "X509_new");
  check(X509_set_version(cert.get(), 2) == 1, "X509_set_version");
  ASN1_INTEGER_set(X509_get_serialNumber(cert.get()), static_cast<long>(std::rand() & 0x7fffffff));
  X509_gmtime_adj(X509_getm_notBefore(cert.get()), -3600);
  X509_gmtime_adj(X509_getm_notAfter(cert.get()), 24 * 3600);
  check(X509_set_pubkey(cert.get(), key.get()) == 1, "X509_set_pubkey");
  X509_NAME* name = X509_get_subject_name(cert.get());
  X509_NAME_add_entry_by_txt(name, "O", MBSTRING_ASC,
                             reinterpret_cast<const unsigned char*>("DockPilot tests"), -1, -1, 0);
  X509_NAME_add_entry_by_txt(name, "CN", MBSTRING_ASC,
                             reinterpret_cast<const unsigned char*>(common_name.c_str()), -1, -1,
                             0);
  check(X509_set_issuer_name(cert.get(), name) == 1, "X509_set_issuer_name");
  detail::add_ext(cert.get(), NID_basic_constraints, "critical,CA:TRUE");
  detail::add_ext(cert.get(), NID_key_usage, "critical,digitalSignature,keyCertSign");
  detail::add_ext(cert.get(), NID_ext_key_usage, "serverAuth");
  detail::add_ext(cert.get(), NID_subject_alt_name, "IP:127.0.0.1,DNS:localhost");
  check(X509_sign(cert.get(), key.get(), EVP_sha256()) > 0, "X509_sign");

  TlsFiles out{(dir / (stem + ".crt.pem")).string(), (dir / (stem + ".key.pem")).string()};
  detail::write_pem(out.certificate, [&](FILE* f) { return PEM_write_X509(f, cert.get()); });
  detail::write_pem(out.private_key, [&](FILE* f) {
    return PEM_write_PrivateKey(f, key.get(), nullptr, nullptr, 0, nullptr, nullptr);
  });
  return out;
}

}  // namespace dockpilot::server::test

#include "daemon/Tls.hpp"

#include <stdexcept>

#include <openssl/err.h>
#include <openssl/ssl.h>
#include <openssl/x509.h>

namespace dockpilot::server {

static std::string openssl_reason(const boost::system::error_code& ec) {
  std::string why = ec.message();
  // Asio reports the first error of OpenSSL's queue; whatever else is queued is dropped.
  ERR_clear_error();
  return why;
}

std::unique_ptr<ssl::context> make_tls_context(const TlsConfig& tls) {
  auto ctx = std::make_unique<ssl::context>(ssl::context::tls_server);
  ctx->set_options(ssl::context::default_workarounds | ssl::context::single_dh_use |
                   ssl::context::no_compression);
  if (SSL_CTX_set_min_proto_version(ctx->native_handle(), TLS1_2_VERSION) != 1)
    throw std::runtime_error("/http/tls: cannot require TLS 1.2 or newer");
  // No renegotiation (TLS 1.2): a client cannot make the daemon redo handshakes on one connection.
  SSL_CTX_set_options(ctx->native_handle(), SSL_OP_NO_RENEGOTIATION);
  // An encrypted key would otherwise make OpenSSL ask for its passphrase on the terminal.
  ctx->set_password_callback([](std::size_t, ssl::context::password_purpose) { return ""; });
  boost::system::error_code ec;
  ctx->use_certificate_chain_file(tls.certificate, ec);
  if (ec)
    throw std::runtime_error("/http/tls/certificate: cannot use " + tls.certificate +
                             " as a PEM certificate chain: " + openssl_reason(ec));
  ctx->use_private_key_file(tls.private_key, ssl::context::pem, ec);
  if (ec && ec.category() == net::error::get_ssl_category() &&
      ERR_GET_REASON(static_cast<unsigned long>(ec.value())) == X509_R_KEY_VALUES_MISMATCH) {
    ERR_clear_error();
    throw std::runtime_error("/http/tls/private_key: " + tls.private_key +
                             " is not the key of the certificate " + tls.certificate +
                             " (/http/tls/certificate)");
  }
  if (ec)
    throw std::runtime_error("/http/tls/private_key: cannot use " + tls.private_key +
                             " as an unencrypted PEM private key: " + openssl_reason(ec));
  if (SSL_CTX_check_private_key(ctx->native_handle()) != 1) {
    ERR_clear_error();
    throw std::runtime_error("/http/tls/private_key: " + tls.private_key +
                             " is not the key of the certificate " + tls.certificate +
                             " (/http/tls/certificate)");
  }
  return ctx;
}

}  // namespace dockpilot::server

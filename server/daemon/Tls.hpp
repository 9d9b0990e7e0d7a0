#pragma once

#include <memory>

#include "daemon/Config.hpp"
#include "daemon/Net.hpp"

namespace dockpilot::server {

/// The server's TLS context for http/tls: TLS 1.2 or newer, the PEM certificate chain and the
/// unencrypted PEM private key, checked to belong together. Throws std::runtime_error naming the
/// setting (/http/tls/certificate, /http/tls/private_key) and OpenSSL's reason. A key with a
/// passphrase is refused (never a prompt on the terminal).
std::unique_ptr<ssl::context> make_tls_context(const TlsConfig& tls);

}  // namespace dockpilot::server

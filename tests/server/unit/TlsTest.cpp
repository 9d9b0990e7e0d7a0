// The server's TLS context from http/tls (make_tls_context), without a socket.
#include <gtest/gtest.h>

#include <fstream>

#include "../TestTls.hpp"
#include "TestConfig.hpp"
#include "daemon/Tls.hpp"

using namespace dockpilot::server;
using namespace dockpilot::server::test;

static std::string error_of(const TlsConfig& c) {
  try {
    make_tls_context(c);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(Tls, ASelfSignedCertificateAndItsKeyMakeAContext) {
  TempDir d;
  const auto f = make_self_signed(d.path);
  auto ctx = make_tls_context(TlsConfig{f.certificate, f.private_key});
  ASSERT_TRUE(ctx);
  EXPECT_EQ(SSL_CTX_get_min_proto_version(ctx->native_handle()), TLS1_2_VERSION);
  EXPECT_NE(SSL_CTX_get_options(ctx->native_handle()) & SSL_OP_NO_RENEGOTIATION, 0u);
}

TEST(Tls, UnusableFilesNameTheSetting) {
  TempDir d;
  const auto f = make_self_signed(d.path, "a");
  const auto other = make_self_signed(d.path, "b");
  const std::string garbage = (d.path / "garbage.pem").string();
  std::ofstream(garbage) << "-----BEGIN CERTIFICATE-----\nnot base64\n-----END CERTIFICATE-----\n";
  std::string e = error_of({garbage, f.private_key});
  EXPECT_EQ(e.rfind("/http/tls/certificate: cannot use " + garbage, 0), 0u) << e;
  e = error_of({f.certificate, garbage});
  EXPECT_EQ(e.rfind("/http/tls/private_key: cannot use " + garbage, 0), 0u) << e;
  // A certificate given as the key, and the key of another certificate.
  EXPECT_NE(error_of({f.certificate, f.certificate}).find("/http/tls/private_key"),
            std::string::npos);
  e = error_of({f.certificate, other.private_key});
  EXPECT_NE(e.find("is not the key of the certificate"), std::string::npos) << e;
}

// SHA-256 of intermediate code, for LoadOptions::expectedSha256 (OpenSSL's
// libcrypto: a corrupted file that still parses is caught only by a digest).
#include <openssl/evp.h>

#include "engine_impl.h"

namespace xabsl {

std::string sha256Hex(std::string_view data) {
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int length = 0;
  if (!EVP_Digest(data.data(), data.size(), digest, &length, EVP_sha256(), nullptr)) return {};
  static const char* const kHex = "0123456789abcdef";
  std::string hex;
  hex.reserve(2 * length);
  for (unsigned int i = 0; i < length; ++i) {
    hex += kHex[digest[i] >> 4];
    hex += kHex[digest[i] & 15];
  }
  return hex;
}

}  // namespace xabsl

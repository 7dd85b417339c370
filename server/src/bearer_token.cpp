#include "apm/server/bearer_token.hpp"

namespace apm::server {

bool constantTimeEqual(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  unsigned char diff = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    diff |= static_cast<unsigned char>(a[i] ^ b[i]);
  return diff == 0;
}

bool tokenPresented(const std::string& token, std::string_view authorization,
                    const std::map<std::string, std::string>& query, bool query_allowed) {
  constexpr std::string_view kScheme = "Bearer ";
  if (authorization.substr(0, kScheme.size()) == kScheme &&
      constantTimeEqual(authorization.substr(kScheme.size()), token))
    return true;
  if (!query_allowed) return false;
  const auto it = query.find("access_token");
  return it != query.end() && constantTimeEqual(it->second, token);
}

}  // namespace apm::server

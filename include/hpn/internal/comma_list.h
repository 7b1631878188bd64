// hpn/internal/comma_list.h: "a,b,c" -> {"a", "b", "c"} (empty fields kept), for the
// list-valued options of the CLI and the library's parsers, and back ("a, b, c") for
// messages.
#ifndef HPN_INTERNAL_COMMA_LIST_H_
#define HPN_INTERNAL_COMMA_LIST_H_

#include <algorithm>
#include <string>
#include <string_view>
#include <vector>

namespace hpn::internal {

inline std::vector<std::string_view> SplitCommaList(std::string_view text) {
  std::vector<std::string_view> parts;
  size_t start = 0;
  while (start <= text.size()) {
    const size_t comma = std::min(text.find(',', start), text.size());
    parts.push_back(text.substr(start, comma - start));
    start = comma + 1;
  }
  return parts;
}

inline std::string CommaList(const std::vector<std::string>& items) {
  std::string text;
  for (const std::string& item : items) text += (text.empty() ? "" : ", ") + item;
  return text;
}

}  // namespace hpn::internal

#endif  // HPN_INTERNAL_COMMA_LIST_H_

#pragma once
// The optimisers a --optimizer value names, for tune and study.
#include <map>
#include <string>
#include <vector>

namespace fopid::cli {

// NAME or NAME,NAME,... in that order (the names are checked by the library, which says which
// one it does not know); a whole value that is a key of `aliases` ("all") gives its list.
std::vector<std::string> optimizer_list(const std::string& text,
                                        const std::map<std::string, std::vector<std::string>>& aliases);

}  // namespace fopid::cli

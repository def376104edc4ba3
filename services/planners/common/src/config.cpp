#include "stride/planners/config.hpp"

#include <sstream>

namespace stride::planners {

void requireSetting(bool ok, const std::string& source, const std::string& key, double value,
                    const std::string& why) {
  if (ok) return;
  std::ostringstream os;
  os << source << ": " << key << " = '" << value << "': " << why;
  throw ConfigError(os.str());
}

}  // namespace stride::planners

// The planners' settings errors: the one reader and error format of stride::app (ConfigFile),
// plus the range check their validate functions share.
#pragma once

#include <string>

#include "stride/app/config.hpp"

namespace stride::planners {

using ConfigError = app::ConfigError;

/// Throws ConfigError "<source>: <key> = '<value>': <why>" unless ok (the house format; the line is
/// not known after the file is read).
void requireSetting(bool ok, const std::string& source, const std::string& key, double value,
                    const std::string& why);

}  // namespace stride::planners
